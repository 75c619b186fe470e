//! The second thread of a two-thread [`Workspace`](super::Workspace), started once and kept.
//!
//! Why not a thread per call: spawning and joining a thread costs tens of microseconds and the new
//! thread starts on cold caches, which ate the whole gain of splitting a 0.35 ms forward over two
//! cores. The helper here lives as long as its workspace. Between calls it spins on an
//! atomic counter for [`SPIN`], so a control loop calling at 1 kHz or faster never waits for it to
//! wake; after that it parks, and the next call pays one wake-up. Spinning keeps the second core
//! busy while calls keep coming: the price of the shorter latency.
//!
//! The caller does not wait for the helper to report a call finished: after the last meeting the
//! helper touches no buffer, and a caller that gave up on it ([`super::meet`]) must not wait at
//! all. The next call checks that the helper is idle ([`Helper::wait_idle`]) before it posts.
//!
//! The buffers of two-thread calls live here, in the state the helper thread shares by `Arc`, not
//! in the [`Workspace`](super::Workspace): a workspace may be moved (returned, pushed into a `Vec`)
//! while the helper still finishes an abandoned call, and the helper must find its buffers where
//! they were. Its job holds raw views of their heap data, taken while it was idle.

use super::folded::{Buffers, Folded};
use super::meet::Meet;
use super::shared::Shared;
use std::cell::UnsafeCell;
#[cfg(test)]
use std::sync::atomic::AtomicU32;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How long the helper spins for the next call before it parks.
pub const SPIN: Duration = Duration::from_millis(2);

/// What the helper computes for one call: its half of
/// [`FrozenNet::forward_split`](super::FrozenNet::forward_split).
pub(super) struct Job {
    /// The weights, shared: an abandoned call may outlive the caller's `FrozenNet`.
    pub net: Option<Arc<Folded>>,
    pub batch: usize,
    pub shared: Shared,
}

impl Job {
    const IDLE: Job = Job {
        net: None,
        batch: 0,
        shared: Shared::NULL,
    };
}

/// State shared by the calling thread and the helper.
struct Slot {
    /// Jobs posted by the caller.
    posted: AtomicU64,
    /// Jobs the helper has finished.
    finished: AtomicU64,
    /// The helper is parked, or about to park: the caller must unpark it.
    sleeping: AtomicBool,
    quit: AtomicBool,
    /// Written by the caller only while no job is in flight (`finished == posted`), taken by the
    /// helper only after it has seen `posted` move.
    job: UnsafeCell<Job>,
    /// The buffers of two-thread calls: written through `&mut` by the caller only while no job
    /// is in flight ([`Helper::lent_mut`]), otherwise only through the job's raw views.
    lent: UnsafeCell<Buffers>,
    meet: Meet,
    /// Test support ([`Helper::pause_once`]): the meeting before which the next job pauses
    /// (`u32::MAX`: none; 0: before the job starts), and for how many microseconds.
    #[cfg(test)]
    pause_at: AtomicU32,
    #[cfg(test)]
    pause_us: AtomicU64,
}

// SAFETY: `job` and `lent` are the non-`Sync` fields. For `job`, the protocol on
// `posted`/`finished` makes its writes and reads happen-before each other (release on post,
// acquire on seeing it; the helper takes the job before it releases `finished`, and the caller
// acquires `finished` before it writes again). `lent` is borrowed (`&mut`) only by the caller and
// only while no job is in flight; during a job both threads reach it through the job's raw views
// alone, writing disjoint columns between meetings (see `forward`).
unsafe impl Sync for Slot {}
// SAFETY: as for `Sync`; the raw pointers in `Job` point into `lent`, which lives as long as the
// last `Arc` of this slot, the helper thread's included.
unsafe impl Send for Slot {}

/// The helper thread and its mailbox.
pub(super) struct Helper {
    slot: Arc<Slot>,
    thread: Option<JoinHandle<()>>,
}

impl std::fmt::Debug for Helper {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Helper")
            .field("posted", &self.slot.posted.load(Ordering::Relaxed))
            .finish()
    }
}

impl Helper {
    /// Starts the helper thread.
    ///
    /// # Errors
    ///
    /// The OS refused a thread; the caller then runs on one thread.
    pub fn start() -> std::io::Result<Self> {
        let slot = Arc::new(Slot {
            posted: AtomicU64::new(0),
            finished: AtomicU64::new(0),
            sleeping: AtomicBool::new(false),
            quit: AtomicBool::new(false),
            job: UnsafeCell::new(Job::IDLE),
            lent: UnsafeCell::new(Buffers::default()),
            meet: Meet::default(),
            #[cfg(test)]
            pause_at: AtomicU32::new(u32::MAX),
            #[cfg(test)]
            pause_us: AtomicU64::new(0),
        });
        let theirs = Arc::clone(&slot);
        let thread = std::thread::Builder::new()
            .name("mshgnn-frozen-helper".into())
            .spawn(move || serve(&theirs))?;
        Ok(Self {
            slot,
            thread: Some(thread),
        })
    }

    /// Whether the helper has finished every job posted to it, waiting up to `patience` for it
    /// to finish the last one.
    pub fn wait_idle(&self, patience: Duration) -> bool {
        let slot = &*self.slot;
        let posted = slot.posted.load(Ordering::Relaxed);
        if slot.finished.load(Ordering::Acquire) == posted {
            return true;
        }
        let start = Instant::now();
        let mut spins = 0u32;
        while slot.finished.load(Ordering::Acquire) != posted {
            spins = spins.wrapping_add(1);
            if spins.is_multiple_of(64) && start.elapsed() >= patience {
                return false;
            }
            std::hint::spin_loop();
        }
        true
    }

    /// The buffers of two-thread calls, for the caller to fill before it posts a job.
    ///
    /// # Safety
    ///
    /// The helper must be idle ([`Self::wait_idle`] said so, and nothing was posted since), and
    /// the borrow must end before the next [`Self::post`]: during a job the buffers are reached
    /// only through the job's raw views.
    #[allow(clippy::mut_from_ref)]
    pub unsafe fn lent_mut(&self) -> &mut Buffers {
        // SAFETY: the caller's contract: no job is in flight, so no other access exists.
        unsafe { &mut *self.slot.lent.get() }
    }

    /// Hands `job` to the helper, which runs its half of the call at [`Self::meet`]. Returns
    /// whether the helper was parked (and had to be woken).
    ///
    /// # Safety
    ///
    /// The helper must be idle ([`Self::wait_idle`] said so, and nothing was posted since), and
    /// `job`'s views must point into [`Self::lent_mut`]'s buffers, which must not be borrowed
    /// again until the helper is idle.
    pub unsafe fn post(&self, job: Job) -> bool {
        let slot = &*self.slot;
        // SAFETY: the helper is idle, so it does not read `job` now; the old job was taken.
        unsafe { *slot.job.get() = job };
        slot.meet.reset();
        slot.posted.fetch_add(1, Ordering::SeqCst);
        let asleep = slot.sleeping.load(Ordering::SeqCst);
        if asleep {
            if let Some(t) = &self.thread {
                t.thread().unpark();
            }
        }
        asleep
    }

    /// The meetings of the posted job.
    pub fn meet(&self) -> &Meet {
        &self.slot.meet
    }

    /// Test support: the next job sleeps `pause` before meeting `meeting` (0: before it starts).
    #[cfg(test)]
    pub fn pause_once(&self, meeting: u32, pause: Duration) {
        let us = u64::try_from(pause.as_micros()).unwrap_or(u64::MAX);
        self.slot.pause_us.store(us, Ordering::Relaxed);
        self.slot.pause_at.store(meeting, Ordering::Relaxed);
    }
}

impl Drop for Helper {
    fn drop(&mut self) {
        self.slot.quit.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            t.thread().unpark();
            // A helper that panicked has nothing left to clean up.
            let _ = t.join();
        }
    }
}

/// The helper's loop: wait for a job (spin, then park), run its half, report.
fn serve(slot: &Slot) {
    let mut tmp = Vec::new();
    let mut seen = 0u64;
    loop {
        let mut since = Instant::now();
        let mut spins = 0u32;
        loop {
            if slot.quit.load(Ordering::SeqCst) {
                return;
            }
            if slot.posted.load(Ordering::Acquire) != seen {
                break;
            }
            spins = spins.wrapping_add(1);
            if !spins.is_multiple_of(256) || since.elapsed() < SPIN {
                std::hint::spin_loop();
                continue;
            }
            // Announce the nap, then look once more: either the caller sees `sleeping` and
            // unparks, or this load sees its post (both sides use SeqCst).
            slot.sleeping.store(true, Ordering::SeqCst);
            if slot.posted.load(Ordering::SeqCst) == seen && !slot.quit.load(Ordering::SeqCst) {
                std::thread::park();
            }
            slot.sleeping.store(false, Ordering::SeqCst);
            since = Instant::now();
        }
        seen += 1;
        // SAFETY: `posted` moved (acquire), so the caller wrote this job before posting it, and
        // it writes the cell again only after `finished` below.
        let job = unsafe { std::mem::replace(&mut *slot.job.get(), Job::IDLE) };
        #[cfg(test)]
        let (pause_at, pause) = (
            slot.pause_at.swap(u32::MAX, Ordering::Relaxed),
            Duration::from_micros(slot.pause_us.load(Ordering::Relaxed)),
        );
        #[cfg(test)]
        if pause_at == 0 {
            std::thread::sleep(pause);
        }
        let mut met = 0u32;
        let mut arrive = || {
            met += 1;
            #[cfg(test)]
            if met == pause_at {
                std::thread::sleep(pause);
            }
            slot.meet.helper_arrives(met)
        };
        if let Some(net) = &job.net {
            // SAFETY: the job's views point into `slot.lent`, which nobody borrows until
            // `finished` (`Helper::post`'s contract), and the caller runs the other half at the
            // same meetings.
            let half = std::panic::AssertUnwindSafe(|| unsafe {
                // Where the call ended is the caller's business: it reads the buffers itself.
                let _ = net.half(
                    job.batch,
                    (net.split, net.plan.hidden),
                    job.shared,
                    None,
                    &mut tmp,
                    &mut arrive,
                );
            });
            // The caller may wait at a meeting for this half: a panic (a bug) would leave it
            // reading half-written buffers.
            if std::panic::catch_unwind(half).is_err() {
                abort_halfway();
            }
        }
        drop(job);
        slot.finished.store(seen, Ordering::Release);
    }
}

/// Ends the process after a panic inside one half of a two-thread call: the other half waits at
/// a meeting (or still reads the buffers), so neither unwinding nor returning is safe.
pub(super) fn abort_halfway() -> ! {
    eprintln!("mshgnn: a two-thread frozen forward panicked half-way (a bug); aborting");
    std::process::abort()
}
