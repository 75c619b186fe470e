//! The frozen inference path: a trained [`MsHgnn`] read out of Burn once, its weights folded, and
//! run on plain buffers that are reused from call to call (a control loop's path).
//!
//! It executes the network's [`Plan`] and computes the same function as [`MsHgnn::forward`] on
//! [`encode_batch`](crate::encode_batch) inputs (tests check 1e-5 against Burn and against the
//! per-edge reference), with these folds:
//!
//! - per plan step, the `W_root_e` of its relations and their biases `b_e` are summed once
//!   (Burn's path sums them on every call);
//! - each message multiplies `W_rel_e` on the side the plan chose, and `A_e` is a sparse row list
//!   (it holds a handful of non-zeros);
//! - the output `Linear`, `rho(g_p)` of every output node and the averaging onto physical
//!   targets are one `[H, n_out]` matrix per output node and one bias: the decoder is linear;
//! - the products whose results never reach the decoder have no step in the plan and are not
//!   run.
//!
//! Rows are node-major, `node * batch + sample`, as in Burn's path, so a `Linear` shared by a
//! node type is one product over all its nodes and samples.
//!
//! # Two threads
//!
//! `Workspace::with_threads(2)` is opt-in. It splits every product's output columns between the
//! calling thread and a helper thread (`helper.rs`, `forward.rs`); the price is a second core that
//! spins for [`HELPER_SPIN`] after every call, so a loop calling at 1 kHz keeps it busy all the
//! time. The tuning below ([`HELPER_PATIENCE`], the lateness debt, the one-thread spells) was
//! measured with `mshgnn bench --infer-threads 2` on a 2-vCPU VM, alternating runs; the figures
//! are in the repository's `docs/performance.md`.

use crate::encoder::InputEncoder;
use crate::error::ModelError;
use crate::host::{DecoderMaps, HostLinear, HostWeights};
use crate::kernel::{add_inplace, fill_rows, gemm_acc, split_point, PackedWeight};
use crate::model::MsHgnn;
use crate::normalize::normalize_window_with;
use crate::plan::Plan;
use mshgnn_graph::PerType;
use std::sync::Arc;
use std::time::{Duration, Instant};

mod forward;
mod helper;
mod meet;
#[cfg(test)]
mod two_thread_tests;

pub use helper::SPIN as HELPER_SPIN;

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
const WAKE_ALLOWANCE: Duration = Duration::from_micros(200);

/// Debt of an abandoned call and of a call that found the helper still busy with one (a clean
/// call pays back 1), and the debt that starts a one-thread spell: three abandoned calls close
/// together, about one attempt in four abandoned, or a helper that stays busy with an abandoned
/// call for several calls (it is waiting for a core). With a limit of 8 (two late calls) spells
/// ran on a quiet host too, for up to 60 % of the calls. Measured with a busy process on the second
/// vCPU: the helper then made most calls in time but, once late, needed 3-4 ms (13 calls) to get
/// a core back, and the three threads taking turns on two cores put the p99 at 2.4-2.6 ms.
const DEBT_PER_LATE: u32 = 4;
const DEBT_PER_BUSY: u32 = 1;
const DEBT_LIMIT: u32 = 12;

/// The first spell, doubled for every spell that starts within [`MAX_SPELL`] of the end of the
/// one before, up to [`MAX_SPELL`]. A helper that keeps losing its core would otherwise cost a
/// wait and a redone layer on most calls, and its spinning would take turns with the caller's.
const FIRST_SPELL: Duration = Duration::from_millis(10);
const MAX_SPELL: Duration = Duration::from_secs(1);

/// A `Linear` ready to run: packed weight and bias.
#[derive(Debug, Clone)]
struct Dense {
    w: PackedWeight,
    b: Vec<f32>,
}

impl Dense {
    /// `w` (`[d_in, d_out]` row-major) packed, with its bias.
    fn new(w: &[f32], b: &[f32], d_in: usize, d_out: usize) -> Self {
        Self {
            w: PackedWeight::new(w, d_in, d_out),
            b: b.to_vec(),
        }
    }

    fn from_host(lin: &HostLinear) -> Self {
        Self::new(&lin.w, &lin.b, lin.d_in, lin.d_out)
    }
}

/// A plan step's weights, folded: `sum_e W_root_e` and `sum_e b_e` over its roots, and each
/// message's `W_rel`, in the step's order.
#[derive(Debug, Clone)]
struct StepWeights {
    root: Dense,
    rels: Vec<PackedWeight>,
}

/// A trained network ready for fast inference on the CPU, without Burn.
///
/// Cloning is cheap: clones share the folded weights (a two-thread [`Workspace`] whose caller
/// went on without its helper lets the helper finish on its own reference to them).
#[derive(Debug, Clone)]
pub struct FrozenNet(Arc<Folded>);

/// The folded weights behind a [`FrozenNet`], in the order of the network's [`Plan`].
#[derive(Debug)]
struct Folded {
    encoder: InputEncoder,
    plan: Arc<Plan>,
    /// Per node type the plan encodes.
    encoders: PerType<Option<Dense>>,
    /// Per layer, per step.
    steps: Vec<Vec<StepWeights>>,
    base_mlp: Option<(Dense, Dense)>,
    /// Per output node `p`: `W_dec P_p`, `[H, n_out]`.
    decoder: Vec<PackedWeight>,
    /// `sum_p b_dec P_p`.
    decoder_bias: Vec<f32>,
    n_out: usize,
    /// Column where a two-thread forward splits every hidden product (0: no split).
    split: usize,
}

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
    helper: HelperCell,
    threads: usize,
    patience: Option<Duration>,
    solo: u64,
    /// Lateness not yet paid off by clean calls ([`DEBT_PER_LATE`]).
    debt: u32,
    /// The last one-thread spell's length.
    spell: Duration,
    /// Calls keep to one thread until then (the end of the last spell).
    solo_until: Option<Instant>,
    scratch: Scratch,
    /// The caller's own buffers: one-thread calls and the rest of an abandoned call. The
    /// buffers of two-thread calls belong to the helper's shared state ([`helper::Helper`]):
    /// nothing the helper reads moves with the workspace.
    own: Buffers,
    out: Vec<f32>,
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

/// The window-encoding scratch of one call (the caller's alone).
#[derive(Debug, Default)]
struct Scratch {
    window: Vec<f32>,
    stats: Vec<f64>,
    columns: Vec<f32>,
    encoded: [Vec<f32>; 3],
}

/// The node inputs and feature buffers of one forward.
#[derive(Debug, Default)]
struct Buffers {
    input: PerType<Vec<f32>>,
    h: PerType<Vec<f32>>,
    m: PerType<Vec<f32>>,
    tmp: Vec<f32>,
    mlp: Vec<f32>,
}

/// A workspace's helper thread, started on first use (a clone of a workspace is fresh and starts
/// its own).
#[derive(Debug, Default)]
struct HelperCell {
    helper: Option<helper::Helper>,
    /// The OS refused the thread once: do not ask again.
    refused: bool,
}

impl HelperCell {
    /// The helper, if it is running.
    fn get(&self) -> Option<&helper::Helper> {
        self.helper.as_ref()
    }

    /// The helper, started now if it is not running (`None` if the OS has no thread for it).
    fn start(&mut self) -> Option<&helper::Helper> {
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
    fn in_spell(&self) -> bool {
        self.solo_until.is_some_and(|until| Instant::now() < until)
    }

    /// Books the end of a two-thread call (`abandoned`: the caller finished it alone; `woke`: it
    /// had to wake the helper, so a late helper says nothing about its core and adds no debt).
    fn record(&mut self, abandoned: bool, woke: bool) {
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
    fn charge(&mut self, debt: u32) {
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

    fn patience(&self) -> Duration {
        self.patience.unwrap_or(HELPER_PATIENCE)
    }
}

impl FrozenNet {
    /// Reads `model`'s weights (on any device, with or without autodiff) and folds them.
    ///
    /// `encoder` must be the one the model was built with ([`crate::Network::encoder`]).
    ///
    /// # Errors
    ///
    /// [`ModelError::TensorRead`] if a weight cannot be read back; [`ModelError::Spec`] if the
    /// encoder does not match the model's input widths.
    pub fn new(model: &MsHgnn, encoder: &InputEncoder) -> Result<Self, ModelError> {
        let weights = HostWeights::read(&model.core)?;
        Self::fold(&model.core.plan, &weights, &model.maps, encoder)
    }

    /// Folds host weights laid out as `plan` says (the plain-Rust half of [`FrozenNet::new`]).
    fn fold(
        plan: &Arc<Plan>,
        weights: &HostWeights,
        maps: &DecoderMaps,
        encoder: &InputEncoder,
    ) -> Result<Self, ModelError> {
        if encoder.in_widths() != plan.in_widths.0 {
            return Err(ModelError::Spec(format!(
                "encoder widths {:?} do not match the model's {:?}",
                encoder.in_widths(),
                plan.in_widths.0
            )));
        }
        let h = plan.hidden;
        let encoders = PerType::from_fn(|t| match (&weights.encoders[t], plan.encoded[t]) {
            (Some(lin), true) => Some(Dense::from_host(lin)),
            _ => None,
        });
        let steps: Vec<Vec<StepWeights>> = plan
            .layers
            .iter()
            .zip(&weights.layers)
            .map(|(layer, convs)| {
                layer
                    .steps
                    .iter()
                    .map(|step| {
                        let (mut w, mut b) = (vec![0.0; h * h], vec![0.0; h]);
                        for &e in &step.roots {
                            add_inplace(&mut w, &convs[e].root.w);
                            add_inplace(&mut b, &convs[e].rel.b);
                        }
                        StepWeights {
                            root: Dense::new(&w, &b, h, h),
                            rels: step
                                .messages
                                .iter()
                                .map(|m| PackedWeight::new(&convs[m.relation].rel.w, h, h))
                                .collect(),
                        }
                    })
                    .collect()
            })
            .collect();
        let base_mlp = weights
            .base_mlp
            .as_ref()
            .map(|[a, b]| (Dense::from_host(a), Dense::from_host(b)));
        let (decoder, decoder_bias, n_out) = fold_decoder(&weights.decoder, maps);
        let split = steps
            .first()
            .and_then(|l| l.first())
            .map_or(0, |s| split_point(&s.root.w));
        Ok(Self(Arc::new(Folded {
            encoder: encoder.clone(),
            plan: Arc::clone(plan),
            encoders,
            steps,
            base_mlp,
            decoder,
            decoder_bias,
            n_out,
            split,
        })))
    }

    /// Outputs per sample (the width of [`MsHgnn`]'s `prediction`).
    pub fn n_out(&self) -> usize {
        self.0.n_out
    }

    /// Values per window: `history * width` of one time step.
    pub fn window_len(&self) -> usize {
        self.0.encoder.history * self.0.encoder.layout.width
    }

    /// Predicts a batch of physical windows (`[history, width]` each, row-major): normalisation,
    /// morphological encoder, network and decoder. Returns `[batch, n_out]` row-major, borrowed
    /// from `ws`.
    ///
    /// # Errors
    ///
    /// [`ModelError::EmptyBatch`] for no window, [`ModelError::WindowLength`] for a window of the
    /// wrong size.
    pub fn predict<'w>(
        &self,
        windows: &[&[f32]],
        ws: &'w mut Workspace,
    ) -> Result<&'w [f32], ModelError> {
        let batch = windows.len();
        if batch == 0 {
            return Err(ModelError::EmptyBatch);
        }
        let expected = self.window_len();
        if let Some((index, w)) = windows
            .iter()
            .enumerate()
            .find(|(_, w)| w.len() != expected)
        {
            return Err(ModelError::WindowLength {
                index,
                expected,
                actual: w.len(),
            });
        }
        let net = &*self.0;
        let two_thread = ws.threads > 1 && net.split > 0;
        let two = two_thread && !ws.in_spell();
        let helper_free = two && {
            let patience = ws.patience();
            ws.helper
                .start()
                .is_some_and(|helper| helper.wait_idle(patience))
        };
        let h_out = if helper_free {
            let Some(helper) = ws.helper.get() else {
                unreachable!("the helper was just found idle")
            };
            // SAFETY: the helper is idle (`wait_idle` said so) and nothing was posted since.
            let lent = unsafe { helper.lent_mut() };
            net.encode(windows, &mut ws.scratch, &mut lent.input);
            let (out, abandoned, woke) = self.forward_split(batch, ws);
            ws.record(abandoned, woke);
            out
        } else {
            // Counted: in a one-thread spell, or the helper is still in an abandoned call (not
            // when the OS had no thread for it).
            let started = ws.helper.get().is_some();
            ws.solo += u64::from(two_thread && started);
            if two && started {
                ws.charge(DEBT_PER_BUSY);
            }
            net.encode(windows, &mut ws.scratch, &mut ws.own.input);
            net.alone(batch, &mut ws.own, None)
        };
        // Decoder: out[b] = c + sum_p h_out[p * batch + b] D_p.
        let hid = net.plan.hidden;
        let out_node = net.plan.out_node;
        let len = net.plan.counts[out_node] * batch * hid;
        fill_rows(&mut ws.out, &net.decoder_bias, batch);
        // SAFETY: the final features of the call, complete: on the caller's own buffers, or on
        // the helper's after the last meeting, after which the helper writes nothing.
        let h_out = unsafe { std::slice::from_raw_parts(h_out, len) };
        for (p, d) in net.decoder.iter().enumerate() {
            let rows = &h_out[p * batch * hid..(p + 1) * batch * hid];
            gemm_acc(rows, batch, d, &mut ws.out);
        }
        Ok(&ws.out)
    }
}

impl Folded {
    /// Normalises and encodes each window, then lays the node inputs out node-major in `input`.
    fn encode(&self, windows: &[&[f32]], sc: &mut Scratch, input: &mut PerType<Vec<f32>>) {
        let batch = windows.len();
        let plan = &*self.plan;
        for (t, input) in input.iter_mut() {
            input.clear();
            input.resize(plan.counts[t] * batch * plan.in_widths[t], 0.0);
        }
        for (b, w) in windows.iter().enumerate() {
            sc.window.clear();
            sc.window.extend_from_slice(w);
            normalize_window_with(
                &mut sc.window,
                self.encoder.history,
                &self.encoder.layout,
                self.encoder.window_norm,
                &mut sc.stats,
            );
            sc.encoded.iter_mut().for_each(Vec::clear);
            self.encoder
                .encode_into(&sc.window, &mut sc.columns, &mut sc.encoded);
            for (t, input) in input.iter_mut() {
                let width = plan.in_widths[t];
                for node in 0..plan.counts[t] {
                    let src = &sc.encoded[t.index()][node * width..(node + 1) * width];
                    let at = (node * batch + b) * width;
                    input[at..at + width].copy_from_slice(src);
                }
            }
        }
    }
}

/// Folds the output `Linear`, `rho(g_p)` per output node and the averaging into one `[H, n_out]`
/// matrix per output node and a bias (all linear, so composing them once is exact up to
/// rounding).
fn fold_decoder(dec: &HostLinear, maps: &DecoderMaps) -> (Vec<PackedWeight>, Vec<f32>, usize) {
    let (nodes, width, n_out) = (maps.nodes, maps.node_width, maps.n_out);
    let n = nodes * width;
    let (per, pool) = (&maps.per_instance_t, &maps.pool_t);
    // P = per_instance_t [n, n] x pool_t [n, n_out].
    let mut p = vec![0.0f64; n * n_out];
    for r in 0..n {
        for c in 0..n {
            let a = f64::from(per[r * n + c]);
            if a != 0.0 {
                for o in 0..n_out {
                    p[r * n_out + o] += a * f64::from(pool[c * n_out + o]);
                }
            }
        }
    }
    let h = dec.d_in;
    let mut bias = vec![0.0f64; n_out];
    let mut per_node = Vec::with_capacity(nodes);
    for node in 0..nodes {
        let mut d = vec![0.0f64; h * n_out];
        for k in 0..width {
            let prow = &p[(node * width + k) * n_out..(node * width + k + 1) * n_out];
            for (o, &pv) in prow.iter().enumerate() {
                bias[o] += f64::from(dec.b[k]) * pv;
                for i in 0..h {
                    d[i * n_out + o] += f64::from(dec.w[i * width + k]) * pv;
                }
            }
        }
        let d: Vec<f32> = d.into_iter().map(|v| v as f32).collect();
        per_node.push(PackedWeight::new(&d, h, n_out));
    }
    (
        per_node,
        bias.into_iter().map(|v| v as f32).collect(),
        n_out,
    )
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
