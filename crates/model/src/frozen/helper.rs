//! The second thread of a two-thread [`Workspace`](super::Workspace), started once and kept.
//!
//! Why not a thread per call: spawning and joining a thread costs tens of microseconds and the new
//! thread starts on cold caches, which ate the whole gain of splitting a 0.35 ms forward over two
//! cores (issue 7). The helper here lives as long as its workspace. Between calls it spins on an
//! atomic counter for [`SPIN`], so a control loop calling at 1 kHz or faster never waits for it to
//! wake; after that it parks, and the next call pays one wake-up. Spinning keeps the second core
//! busy while calls keep coming: the price of the shorter latency.

use super::split::Shared;
use super::FrozenNet;
use crate::spin_barrier::SpinBarrier;
use std::cell::UnsafeCell;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How long the helper spins for the next call before it parks.
pub const SPIN: Duration = Duration::from_millis(2);

/// What the helper computes for one call: its half of [`FrozenNet::forward_split`].
#[derive(Clone, Copy)]
pub(super) struct Job {
    pub net: *const FrozenNet,
    pub batch: usize,
    pub shared: Shared,
    pub input: *const [Vec<f32>; 3],
}

impl Job {
    const IDLE: Job = Job {
        net: std::ptr::null(),
        batch: 0,
        shared: Shared::NULL,
        input: std::ptr::null(),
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
    /// Written by the caller only while no job is in flight (`finished == posted`), read by the
    /// helper only after it has seen `posted` move.
    job: UnsafeCell<Job>,
    barrier: SpinBarrier,
}

// SAFETY: `job` is the only non-`Sync` field; the protocol on `posted`/`finished` above makes
// its writes and reads happen-before each other (release on post, acquire on seeing it, and the
// caller waits for `finished` before it writes again).
unsafe impl Sync for Slot {}
// SAFETY: as for `Sync`; the raw pointers in `Job` are only dereferenced while the caller that
// posted them waits for the job to finish.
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
            barrier: SpinBarrier::new(2),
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

    /// Runs `job` on the helper and `mine` on this thread, both meeting at the same barrier, and
    /// returns when both are done.
    ///
    /// # Safety
    ///
    /// The pointers in `job` must stay valid until this returns, and `mine` and the helper's half
    /// must be the two halves of one [`FrozenNet::forward_split`] (same barrier count).
    pub unsafe fn run(&self, job: Job, mine: impl FnOnce(&SpinBarrier)) {
        let slot = &*self.slot;
        // SAFETY: no job is in flight (every `run` waits for its job below), so the helper does
        // not read `job` now.
        unsafe { *slot.job.get() = job };
        let n = slot.posted.fetch_add(1, Ordering::SeqCst) + 1;
        if slot.sleeping.load(Ordering::SeqCst) {
            if let Some(t) = &self.thread {
                t.thread().unpark();
            }
        }
        // The helper holds pointers into the caller's buffers and waits at the barrier for this
        // half: a panic here (a bug; user data cannot cause one) must not unwind past it.
        let mine = std::panic::AssertUnwindSafe(|| mine(&slot.barrier));
        if std::panic::catch_unwind(mine).is_err() {
            abort_halfway();
        }
        let mut spins = 0u32;
        while slot.finished.load(Ordering::Acquire) != n {
            spins = spins.saturating_add(1);
            if spins < 20_000 {
                std::hint::spin_loop();
            } else {
                std::thread::yield_now();
            }
        }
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
        // SAFETY: `posted` moved (acquire), so the caller wrote this job before posting it and
        // waits in `run` until `finished` says it is done.
        let job = unsafe { *slot.job.get() };
        // SAFETY: the job's pointers are valid while the caller waits (`Helper::run`'s contract),
        // and the caller runs the other half with the same barrier.
        let half = std::panic::AssertUnwindSafe(|| unsafe {
            let net = &*job.net;
            net.half(
                job.batch,
                (net.split, net.hidden),
                job.shared,
                &*job.input,
                &mut tmp,
                &slot.barrier,
            );
        });
        // The caller waits at the barrier for this half: a panic (a bug) would leave it waiting.
        if std::panic::catch_unwind(half).is_err() {
            abort_halfway();
        }
        slot.finished.store(seen, Ordering::Release);
    }
}

/// Ends the process after a panic inside one half of a two-thread call: the other half waits at
/// the barrier (or still reads the buffers), so neither unwinding nor returning is safe.
fn abort_halfway() -> ! {
    eprintln!("mshgnn: a two-thread frozen forward panicked half-way (a bug); aborting");
    std::process::abort()
}
