//! Where the two halves of a two-thread call meet, and how the calling thread stops waiting.
//!
//! The column-split forward ([`super::split`]) meets about 10 to 25 times per sample, a few
//! microseconds apart, so both sides spin (`std::sync::Barrier` parks on a futex, which costs tens
//! of microseconds per wake-up). Unlike a barrier, the meeting is lopsided: the calling thread waits
//! for the helper only for its patience. On a shared machine the helper's core is sometimes taken
//! for a millisecond or more (measured on a 2-vCPU VM: in slow calls about half the
//! time went on waiting for the helper), and a control loop would rather finish the call alone than
//! wait. The caller then *gives up* on the helper: one compare-and-swap that the helper's own arrival
//! races against, so exactly one of "the helper arrived" and "the caller went on alone" happens, and
//! a helper that was given up on learns it at its next meeting and drops the rest of the call.

use std::sync::atomic::{AtomicU32, Ordering};
use std::time::{Duration, Instant};

/// The helper's count once the caller has given up on it.
const GAVE_UP: u32 = u32::MAX;

/// The helper spins this many times before it yields its core while waiting for the caller.
const SPINS_BEFORE_YIELD: u32 = 20_000;

/// Meetings passed by each side in the current call (both reset to 0 before a call is posted).
#[derive(Debug, Default)]
pub(super) struct Meet {
    caller: AtomicU32,
    helper: AtomicU32,
}

impl Meet {
    /// Starts a new call. Only while the helper runs no call (its last one has finished).
    pub fn reset(&self) {
        self.caller.store(0, Ordering::Relaxed);
        self.helper.store(0, Ordering::Relaxed);
    }

    /// The caller has finished the work before meeting `i` (1, 2, ...): waits until the helper has
    /// too, or for `patience`. Returns `false` if it gave up: the helper's work since meeting
    /// `i - 1` is then never read, and the helper stops at its next meeting.
    pub fn caller_arrives(&self, i: u32, patience: Duration) -> bool {
        self.caller.store(i, Ordering::Release);
        let start = Instant::now();
        let mut spins = 0u32;
        loop {
            let h = self.helper.load(Ordering::Acquire);
            if h >= i && h != GAVE_UP {
                return true;
            }
            spins = spins.wrapping_add(1);
            if spins.is_multiple_of(64) && start.elapsed() >= patience {
                // The helper is still before meeting i; unless it arrives this very moment, it is
                // given up on.
                return self
                    .helper
                    .compare_exchange(i - 1, GAVE_UP, Ordering::AcqRel, Ordering::Acquire)
                    .is_err();
            }
            std::hint::spin_loop();
        }
    }

    /// The helper has finished the work before meeting `i`: waits for the caller. Returns `false`
    /// if the caller has given up on it (the call is the caller's alone from here).
    pub fn helper_arrives(&self, i: u32) -> bool {
        if self
            .helper
            .compare_exchange(i - 1, i, Ordering::AcqRel, Ordering::Acquire)
            .is_err()
        {
            return false;
        }
        // The caller never gives up on a helper that has arrived, so it will come.
        let mut spins = 0u32;
        while self.caller.load(Ordering::Acquire) < i {
            if spins < SPINS_BEFORE_YIELD {
                spins += 1;
                std::hint::spin_loop();
            } else {
                std::thread::yield_now();
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicU64;

    #[test]
    fn neither_side_passes_a_meeting_before_the_other_has_arrived() {
        let meet = Meet::default();
        let counters = [AtomicU64::new(0), AtomicU64::new(0)];
        std::thread::scope(|s| {
            let (meet, counters) = (&meet, &counters);
            s.spawn(move || {
                for i in 1..=2000u32 {
                    counters[1].store(u64::from(i), Ordering::Relaxed);
                    assert!(meet.helper_arrives(i));
                    assert!(counters[0].load(Ordering::Relaxed) >= u64::from(i));
                }
            });
            for i in 1..=2000u32 {
                counters[0].store(u64::from(i), Ordering::Relaxed);
                // Patient enough never to give up, even on a loaded machine.
                assert!(meet.caller_arrives(i, Duration::from_secs(60)));
                assert!(counters[1].load(Ordering::Relaxed) >= u64::from(i));
            }
        });
    }

    #[test]
    fn a_helper_given_up_on_learns_it_at_its_next_meeting_and_a_reset_takes_it_back() {
        let meet = Meet::default();
        assert!(!meet.caller_arrives(1, Duration::ZERO));
        assert!(!meet.helper_arrives(1));
        assert!(!meet.helper_arrives(2));
        meet.reset();
        std::thread::scope(|s| {
            s.spawn(|| assert!(meet.helper_arrives(1)));
            assert!(meet.caller_arrives(1, Duration::from_secs(60)));
        });
    }
}
