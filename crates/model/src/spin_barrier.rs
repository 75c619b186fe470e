//! A two-party (or n-party) barrier that spins instead of sleeping.
//!
//! The frozen path's column-split forward ([`crate::frozen`]) meets its second thread about 25 times
//! per sample, a few microseconds apart; `std::sync::Barrier` parks on a futex and costs tens of
//! microseconds per wake-up, more than the work between meetings.

use std::sync::atomic::{AtomicUsize, Ordering};

/// Spins this many times before yielding the CPU while waiting (the other party may have been
/// descheduled on a busy machine).
const SPINS_BEFORE_YIELD: u32 = 20_000;

/// A reusable barrier for a fixed number of threads.
#[derive(Debug)]
pub struct SpinBarrier {
    parties: usize,
    arrived: AtomicUsize,
    generation: AtomicUsize,
}

impl SpinBarrier {
    /// A barrier for `parties` threads.
    pub fn new(parties: usize) -> Self {
        Self {
            parties: parties.max(1),
            arrived: AtomicUsize::new(0),
            generation: AtomicUsize::new(0),
        }
    }

    /// Waits until all parties have called `wait` for this round. Writes made before `wait` by any
    /// party are visible to every party after it returns.
    pub fn wait(&self) {
        let generation = self.generation.load(Ordering::Acquire);
        if self.arrived.fetch_add(1, Ordering::AcqRel) + 1 == self.parties {
            self.arrived.store(0, Ordering::Relaxed);
            self.generation.fetch_add(1, Ordering::Release);
            return;
        }
        let mut spins = 0u32;
        while self.generation.load(Ordering::Acquire) == generation {
            if spins < SPINS_BEFORE_YIELD {
                spins += 1;
                std::hint::spin_loop();
            } else {
                std::thread::yield_now();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicU64;

    #[test]
    fn no_party_passes_a_round_before_every_party_has_arrived() {
        let barrier = SpinBarrier::new(2);
        let counters = [AtomicU64::new(0), AtomicU64::new(0)];
        std::thread::scope(|s| {
            for me in 0..2 {
                let (barrier, counters) = (&barrier, &counters);
                s.spawn(move || {
                    for round in 1..=2000u64 {
                        counters[me].store(round, Ordering::Relaxed);
                        barrier.wait();
                        // After round r's barrier the other party has written at least r.
                        assert!(counters[1 - me].load(Ordering::Relaxed) >= round);
                        barrier.wait();
                    }
                });
            }
        });
    }
}
