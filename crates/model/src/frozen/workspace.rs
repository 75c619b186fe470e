//! [`Workspace`]: the buffers of [`FrozenNet::predict`](super::FrozenNet::predict) kept between
//! calls, the helper thread of a two-thread workspace, and when a call gives up on it.

use super::folded::{Buffers, Scratch};
use super::helper;
use std::time::{Duration, Instant};

/// How long a two-thread call waits at a meeting for a helper that is late before it finishes
/// the call alone (see [`Workspace::with_patience`]), or the caller's own time on the phase
/// before the meeting if that is longer (large batches).
///
/// A phase between meetings takes 5-20 us on the K4 contact net at batch 1, so a helper this
/// late has almost always lost its core (on the 2-vCPU VM it was tuned on such stalls last 0.3-5
/// ms); finishing alone then costs at most one layer twice plus the rest of the call at
/// one-thread speed. Chosen by measurement (`mshgnn bench --infer-threads 2`, alternating runs):
/// 40 us gave up on 3-20 % of calls on a quiet host, for a p99 of 0.51-0.62 ms; 80 us on 1-4 %,
/// for 0.41-0.55 ms.
pub const HELPER_PATIENCE: Duration = Duration::from_micros(80);

/// Extra patience at the first meeting of a call that had to wake a parked helper: waking a
/// thread on an idle vCPU takes tens of microseconds.
pub(super) const WAKE_ALLOWANCE: Duration = Duration::from_micros(200);

/// Debt of an abandoned call and of a call that found the helper still busy with one (a clean
/// call pays back 1), and the debt that starts a one-thread spell: three abandoned calls close
/// together, about one attempt in four abandoned, or a helper that stays busy with an abandoned
/// call for several calls (it is waiting for a core). With a limit of 8 (two late calls) spells
/// ran on a quiet host too, for up to 60 % of the calls. Measured with a busy process on the second
/// vCPU: the helper then made most calls in time but, once late, needed 3-4 ms (13 calls) to get
/// a core back, and the three threads taking turns on two cores put the p99 at 2.4-2.6 ms.
pub(super) const DEBT_PER_LATE: u32 = 4;
pub(super) const DEBT_PER_BUSY: u32 = 1;
pub(super) const DEBT_LIMIT: u32 = 12;

/// The first spell, doubled for every spell that starts within [`MAX_SPELL`] of the end of the
/// one before, up to [`MAX_SPELL`]. A helper that keeps losing its core would otherwise cost a
/// wait and a redone layer on most calls, and its spinning would take turns with the caller's.
pub(super) const FIRST_SPELL: Duration = Duration::from_millis(10);
pub(super) const MAX_SPELL: Duration = Duration::from_secs(1);

/// Buffers of [`FrozenNet::predict`], kept between calls so that a steady loop allocates nothing.
///
/// [`Workspace::with_threads`]`(2)` splits every product's output columns between the calling
/// thread and a helper thread that the workspace starts at its first call and stops when it is
/// dropped: at batch 1 the weights stream from L3 on every call, and two cores stream twice as
/// fast as one. The helper spins for [`HELPER_SPIN`] after each call before it sleeps, so it keeps
/// the second core busy while calls keep coming.
///
/// A control loop cannot wait for a helper whose core the OS has given to someone else: when the
/// helper is more than the workspace's patience ([`HELPER_PATIENCE`] unless
/// [`Workspace::with_patience`] says otherwise) late at a meeting, the caller finishes the call
/// alone on its own buffers, from the start of the layer it was in, and calls run on one thread
/// until the helper has dropped the abandoned call. When the helper is late often (three
/// abandoned calls close together, about one in four, or a helper that takes several calls to
/// drop an abandoned one) the workspace keeps to one thread for 10 ms, doubled for each spell that
/// follows within a second of the last, up to 1 s, so that a helper sharing its core with a busy
/// process costs little more than one thread would. Every path computes the same sums in the
/// same order, so the answer is bit-for-bit the same whichever way a call ends.
/// [`Workspace::solo_calls`] counts the calls that ran alone.
#[derive(Debug, Default)]
pub struct Workspace {
    /// The helper thread and the buffers it shares with the caller (dropping it joins the
    /// thread, which may still be finishing an abandoned call).
    pub(super) helper: HelperCell,
    pub(super) threads: usize,
    pub(super) patience: Option<Duration>,
    pub(super) solo: u64,
    /// Lateness not yet paid off by clean calls ([`DEBT_PER_LATE`]).
    pub(super) debt: u32,
    /// The last one-thread spell's length.
    pub(super) spell: Duration,
    /// Calls keep to one thread until then (the end of the last spell).
    pub(super) solo_until: Option<Instant>,
    pub(super) scratch: Scratch,
    /// The caller's own buffers: one-thread calls and the rest of an abandoned call. The
    /// buffers of two-thread calls belong to the helper's shared state ([`helper::Helper`]):
    /// nothing the helper reads moves with the workspace.
    pub(super) own: Buffers,
    pub(super) out: Vec<f32>,
}

impl Clone for Workspace {
    /// A fresh workspace with the same settings: the buffers are scratch, and the helper's are
    /// not ours to read while it may be using them.
    fn clone(&self) -> Self {
        Self {
            threads: self.threads,
            patience: self.patience,
            ..Self::default()
        }
    }
}
/// A workspace's helper thread, started on first use (a clone of a workspace is fresh and starts
/// its own).
#[derive(Debug, Default)]
pub(super) struct HelperCell {
    pub(super) helper: Option<helper::Helper>,
    /// The OS refused the thread once: do not ask again.
    pub(super) refused: bool,
}

impl HelperCell {
    /// The helper, if it is running.
    pub(super) fn get(&self) -> Option<&helper::Helper> {
        self.helper.as_ref()
    }

    /// The helper, started now if it is not running (`None` if the OS has no thread for it).
    pub(super) fn start(&mut self) -> Option<&helper::Helper> {
        if self.helper.is_none() && !self.refused {
            match helper::Helper::start() {
                Ok(h) => self.helper = Some(h),
                Err(_) => self.refused = true,
            }
        }
        self.helper.as_ref()
    }
}

impl Workspace {
    /// A workspace whose predictions use `threads` threads (1 or 2; more are treated as 2).
    pub fn with_threads(threads: usize) -> Self {
        Self {
            threads,
            ..Self::default()
        }
    }

    /// How long a two-thread call waits for a late helper at a meeting before it finishes alone
    /// (default [`HELPER_PATIENCE`]; `Duration::MAX` always waits).
    pub fn with_patience(mut self, patience: Duration) -> Self {
        self.patience = Some(patience);
        self
    }

    /// Calls of a two-thread workspace that ran or ended on the calling thread alone: the helper
    /// was late at a meeting, still busy with such a call when the next one came, or late in
    /// several calls in a row (see [`Workspace`]).
    pub fn solo_calls(&self) -> u64 {
        self.solo
    }

    /// Whether a one-thread spell is running. The end of a past spell is kept: a spell soon
    /// after it is longer.
    pub(super) fn in_spell(&self) -> bool {
        self.solo_until.is_some_and(|until| Instant::now() < until)
    }

    /// Books the end of a two-thread call (`abandoned`: the caller finished it alone; `woke`: it
    /// had to wake the helper, so a late helper says nothing about its core and adds no debt).
    pub(super) fn record(&mut self, abandoned: bool, woke: bool) {
        if !abandoned {
            self.debt = self.debt.saturating_sub(1);
            return;
        }
        self.solo += 1;
        if !woke {
            self.charge(DEBT_PER_LATE);
        }
    }

    /// Adds lateness debt, starting a one-thread spell at [`DEBT_LIMIT`].
    pub(super) fn charge(&mut self, debt: u32) {
        self.debt = self.debt.saturating_add(debt);
        if self.debt >= DEBT_LIMIT {
            let now = Instant::now();
            let soon_after = self.solo_until.is_some_and(|end| now < end + MAX_SPELL);
            self.spell = if soon_after {
                self.spell.saturating_mul(2).clamp(FIRST_SPELL, MAX_SPELL)
            } else {
                FIRST_SPELL
            };
            self.solo_until = Some(now + self.spell);
            // One more late call soon after the spell starts the next.
            self.debt = DEBT_LIMIT - DEBT_PER_LATE;
        }
    }

    /// Test support: the helper sleeps for `pause` before it arrives at meeting `meeting` of the
    /// next call (0: before it starts the call; 1: the end of the encoders), as if its core had
    /// been taken.
    #[cfg(test)]
    pub(crate) fn pause_helper_once(&mut self, meeting: u32, pause: Duration) {
        if let Some(helper) = self.helper.start() {
            helper.pause_once(meeting, pause);
        }
    }

    pub(super) fn patience(&self) -> Duration {
        self.patience.unwrap_or(HELPER_PATIENCE)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn late_calls_close_together_start_one_thread_spells_that_double_up_to_a_second() {
        let mut ws = Workspace::with_threads(2);
        let running = |ws: &Workspace| ws.solo_until.is_some_and(|t| t > Instant::now());
        // A call that had to wake the helper is counted but adds no debt; one late call is bad
        // luck, and four clean calls pay it off.
        ws.record(true, true);
        assert_eq!((ws.solo, ws.debt), (1, 0));
        ws.record(true, false);
        assert_eq!((ws.solo, ws.debt), (2, DEBT_PER_LATE));
        for _ in 0..4 {
            ws.record(false, false);
        }
        assert_eq!(ws.debt, 0);
        assert!(!running(&ws));
        // Late every other call: a spell all the same, within a few calls.
        let mut late = 0;
        loop {
            ws.record(true, false);
            late += 1;
            if running(&ws) {
                break;
            }
            ws.record(false, false);
            assert!(
                late <= 6,
                "no spell after {late} of {} calls late",
                2 * late
            );
        }
        assert_eq!(ws.spell, FIRST_SPELL);
        // One more soon after: twice as long; then on up to the cap.
        ws.record(true, false);
        assert_eq!(ws.spell, FIRST_SPELL * 2);
        for _ in 0..40 {
            ws.record(true, false);
        }
        assert_eq!(ws.spell, MAX_SPELL);
        assert_eq!(ws.solo, 2 + late + 1 + 40);
        // Long after the last spell the next starts short again, here from a helper that stays
        // busy with an abandoned call for four calls after it.
        ws.solo_until = Instant::now().checked_sub(MAX_SPELL * 2);
        for _ in 0..DEBT_LIMIT {
            ws.record(false, false);
        }
        ws.record(true, false);
        for _ in 0..(DEBT_LIMIT - DEBT_PER_LATE) / DEBT_PER_BUSY - 1 {
            ws.charge(DEBT_PER_BUSY);
        }
        assert!(!running(&ws));
        ws.charge(DEBT_PER_BUSY);
        assert!(running(&ws));
        assert_eq!(ws.spell, FIRST_SPELL);
    }
}
