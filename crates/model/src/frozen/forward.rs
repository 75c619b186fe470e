//! The forward pass of [`FrozenNet`], one function ([`Folded::half`]) for one thread and for two.
//!
//! On one thread it computes every output column (`0..H`) and its meetings are no-ops. On two,
//! every product's output columns are split at one panel boundary between the calling thread and
//! the workspace's helper thread ([`super::helper`]), which meet ([`super::meet`]) wherever a
//! product needs whole rows (after the encoders, before and inside the base MLP, at the end of
//! each layer). When the helper is late at a meeting the caller redoes the stage it was in (the
//! encoders, or the whole layer, from that layer's complete input) on its own buffers and
//! finishes the call on one thread. Bit-for-bit the same result however a call runs: every output
//! element is computed by the same code in the same order.
//!
//! # Memory
//!
//! The buffers are the helper's (`Helper::lent_mut`), reached during a call only through the raw
//! views of [`Shared`], taken while the helper was idle; neither thread holds a reference into
//! them across a meeting. Between two meetings each thread writes only its own columns (through
//! `&mut` slices of its columns of one row, [`seg`]) and reads whole buffers only where no thread
//! writes in that phase (shared slices, [`whole`], [`seg_ref`]).

use super::folded::{Buffers, Folded};
use super::helper::{abort_halfway, Job};
use super::net::FrozenNet;
use super::shared::Shared;
use super::workspace::{Workspace, WAKE_ALLOWANCE};
use crate::hgnn::plan::{Activation, ProductSide};
use crate::kernel::{add_inplace, axpy, gemm_acc_cols, relu_inplace};
use mshgnn_graph::{NodeType, PerType};
use std::sync::Arc;
use std::time::Instant;

/// Columns `c0..c1` of row `row` of a `[rows, hid]` buffer, to write.
///
/// # Safety
///
/// `p` must hold more than `row` rows of `hid` values, and no other live reference may overlap
/// those columns of that row.
unsafe fn seg<'a>(p: *mut f32, row: usize, hid: usize, c0: usize, c1: usize) -> &'a mut [f32] {
    // SAFETY: the caller's contract.
    unsafe { std::slice::from_raw_parts_mut(p.add(row * hid + c0), c1 - c0) }
}

/// Columns `c0..c1` of row `row` of a `[rows, hid]` buffer, to read.
///
/// # Safety
///
/// `p` must hold more than `row` rows of `hid` values, which nobody writes while the slice lives.
unsafe fn seg_ref<'a>(p: *const f32, row: usize, hid: usize, c0: usize, c1: usize) -> &'a [f32] {
    // SAFETY: the caller's contract.
    unsafe { std::slice::from_raw_parts(p.add(row * hid + c0), c1 - c0) }
}

/// A whole buffer of `len` values, to read.
///
/// # Safety
///
/// `p` must hold `len` values that nobody writes while the slice lives (a meeting made the buffer
/// complete and both threads only write other buffers until the next one).
unsafe fn whole<'a>(p: *const f32, len: usize) -> &'a [f32] {
    // SAFETY: the caller's contract.
    unsafe { std::slice::from_raw_parts(p, len) }
}

impl Buffers {
    /// Raw views of these buffers for a forward of `batch` samples, the feature buffers sized
    /// for the node types `net` encodes (their contents are kept: every value is written before it
    /// is read, and an abandoned call's layer input may already be in `h`).
    fn views(&mut self, net: &Folded, batch: usize) -> Shared {
        let plan = &*net.plan;
        for (t, &len) in net.feature_lens(batch).iter() {
            self.h[t].resize(len, 0.0);
            self.m[t].resize(len, 0.0);
        }
        self.mlp
            .resize(plan.counts[NodeType::Base] * batch * plan.hidden, 0.0);
        Shared {
            input: PerType::from_fn(|t| (self.input[t].as_ptr(), self.input[t].len())),
            h: PerType::from_fn(|t| self.h[t].as_mut_ptr()),
            m: PerType::from_fn(|t| self.m[t].as_mut_ptr()),
            mlp: self.mlp.as_mut_ptr(),
        }
    }
}

impl Folded {
    /// Values of each node type's feature buffer for `batch` samples (0 for a type the plan
    /// does not encode, which no layer computes).
    fn feature_lens(&self, batch: usize) -> PerType<usize> {
        let plan = &*self.plan;
        PerType::from_fn(|t| {
            if self.encoders[t].is_some() {
                plan.counts[t] * batch * plan.hidden
            } else {
                0
            }
        })
    }

    /// The forward on this thread alone, on `own` (whose `input` holds the node inputs, or, from
    /// layer `from`, whose `h` holds that layer's input features). Returns where the final
    /// features are (inside `own`).
    pub(super) fn alone(&self, batch: usize, own: &mut Buffers, from: Option<usize>) -> *const f32 {
        let shared = own.views(self, batch);
        let hid = self.plan.hidden;
        // SAFETY: `shared` points into `own`'s buffers, sized by `views`, which nothing else
        // reaches while this thread runs every column of the call (`tmp` is another buffer).
        let done = unsafe { self.half(batch, (0, hid), shared, from, &mut own.tmp, &mut || true) };
        match done {
            Ok(h) => h[self.plan.out_node].cast_const(),
            Err(_) => unreachable!("a call on one thread has no one to wait for"),
        }
    }
}

impl FrozenNet {
    /// Encoders and layers with every product's output columns split at [`Folded::split`]: this
    /// thread computes columns `0..split`, the workspace's helper thread `split..H`, meeting
    /// wherever a product needs whole rows. The node inputs must be in the helper's buffers
    /// (`Helper::lent_mut`), and the helper must be idle (`Helper::wait_idle`).
    ///
    /// Returns where the final features are, whether the helper was late (this thread then
    /// finished alone, on `ws.own`), and whether it had to be woken.
    pub(super) fn forward_split(
        &self,
        batch: usize,
        ws: &mut Workspace,
    ) -> (*const f32, bool, bool) {
        let net = &*self.0;
        let plan = &*net.plan;
        let patience = ws.patience();
        let Some(helper) = ws.helper.get() else {
            unreachable!("forward_split runs only with an idle helper")
        };
        let lens = net.feature_lens(batch);
        // SAFETY: the helper is idle (the caller's contract); this borrow ends before the post.
        let shared = unsafe { helper.lent_mut() }.views(net, batch);
        let job = Job {
            net: Some(Arc::clone(&self.0)),
            batch,
            shared,
        };
        // SAFETY: the helper is idle, and `shared` points into its own buffers, which nothing
        // borrows until it is idle again (`predict` checks `wait_idle` first).
        let woke = unsafe { helper.post(job) };
        let meet = helper.meet();
        let mut met = 0u32;
        let mut last = Instant::now();
        let mut arrive = || {
            met += 1;
            // The caller's own time on the phase, at least: at batch 64 a phase takes hundreds
            // of microseconds, and the halves drift apart by more than the patience.
            let mut wait = patience.max(last.elapsed());
            if woke && met == 1 {
                wait = wait.saturating_add(WAKE_ALLOWANCE);
            }
            let together = meet.caller_arrives(met, wait);
            last = Instant::now();
            together
        };
        // SAFETY: the helper runs the other half of the same columns over the same buffers.
        let mine = std::panic::AssertUnwindSafe(|| unsafe {
            net.half(
                batch,
                (0, net.split),
                shared,
                None,
                &mut ws.own.tmp,
                &mut arrive,
            )
        });
        // The helper reads and writes the same buffers: a panic here (a bug; user data cannot
        // cause one) must not unwind past it.
        let stop = std::panic::catch_unwind(mine).unwrap_or_else(|_| abort_halfway());
        let stop = match stop {
            Ok(done) => return (done[plan.out_node].cast_const(), false, woke),
            Err(stop) => stop,
        };
        // The helper was late: finish alone on the own buffers, from the start of the stage the
        // call was in. Its inputs are complete, and the helper only reads them.
        let own = &mut ws.own;
        match stop.layer {
            None => {
                for (t, dst) in own.input.iter_mut() {
                    let (p, len) = shared.input[t];
                    // SAFETY: the call's node inputs, which nobody writes during the call.
                    let input = unsafe { whole(p, len) };
                    dst.clear();
                    dst.extend_from_slice(input);
                }
            }
            Some(_) => {
                for (t, dst) in own.h.iter_mut() {
                    // SAFETY: `stop.h[t]` is the layer's input buffer of `lens[t]` values,
                    // complete since the last meeting both sides passed; in this layer the
                    // helper only reads it.
                    let h = unsafe { whole(stop.h[t], lens[t]) };
                    dst.clear();
                    dst.extend_from_slice(h);
                }
            }
        }
        (net.alone(batch, own, stop.layer), true, woke)
    }
}

/// Where the caller stopped waiting for the helper in [`Folded::half`].
pub(super) struct Stop {
    /// The layer whose meeting it was (`None`: the encoders').
    layer: Option<usize>,
    /// That layer's input features.
    h: PerType<*const f32>,
}

impl Folded {
    /// One thread's columns `c0..c1` of the forward, from the encoders (`from` `None`) or from
    /// layer `from`'s input in `h`. `arrive` is this side's meeting ([`super::meet::Meet`], or
    /// always `true` on one thread); when it returns `false` the call stops there, and the
    /// caller learns where (`Err`). Otherwise returns where the final features are.
    ///
    /// # Safety
    ///
    /// `shared` points at buffers of `counts[t] * batch * H` values (and the base count for
    /// `mlp`, the input widths for `input`) that outlive the call; exactly two threads run
    /// `half` with the same `shared` and one [`super::meet::Meet`], one with columns `0..split`,
    /// the other `split..H`; or one thread runs it alone with columns `0..H`.
    pub(super) unsafe fn half(
        &self,
        batch: usize,
        (c0, c1): (usize, usize),
        shared: Shared,
        from: Option<usize>,
        tmp: &mut Vec<f32>,
        arrive: &mut dyn FnMut() -> bool,
    ) -> Result<PerType<*mut f32>, Stop> {
        let plan = &*self.plan;
        let hid = plan.hidden;
        let width = c1 - c0;
        let rows = plan.counts.map(|n| n * batch);
        let (mut h, mut m) = (shared.h, shared.m);
        let encoders = self.encoders.iter().filter(|_| from.is_none());
        for (t, enc) in encoders {
            let Some(enc) = enc else {
                continue;
            };
            for r in 0..rows[t] {
                // SAFETY: row r < rows[t]; columns c0..c1 are this thread's.
                unsafe { seg(h[t], r, hid, c0, c1) }.copy_from_slice(&enc.b[c0..c1]);
            }
            let (p, len) = shared.input[t];
            // SAFETY: `input` is read-only in the whole call; this thread's columns of h[t].
            unsafe { gemm_acc_cols(whole(p, len), rows[t], &enc.w, c0, c1, h[t].add(c0), hid) };
            for r in 0..rows[t] {
                // SAFETY: as above.
                relu_inplace(unsafe { seg(h[t], r, hid, c0, c1) });
            }
        }
        if from.is_none() && !arrive() {
            return Err(Stop {
                layer: None,
                h: h.map(<*mut f32>::cast_const),
            });
        }
        let block = batch * width;
        let base = NodeType::Base;
        let layers = plan.layers.iter().zip(&self.steps).enumerate();
        for (l, (layer, weights)) in layers.skip(from.unwrap_or(0)) {
            let stop = || Stop {
                layer: Some(l),
                h: h.map(<*mut f32>::cast_const),
            };
            for (step, sw) in layer.steps.iter().zip(weights) {
                let t = step.dst;
                for r in 0..rows[t] {
                    // SAFETY: this thread's columns of m[t].
                    unsafe { seg(m[t], r, hid, c0, c1) }.copy_from_slice(&sw.root.b[c0..c1]);
                }
                // SAFETY: h is read-only in this phase; this thread's columns of m[t].
                unsafe {
                    gemm_acc_cols(
                        whole(h[t], rows[t] * hid),
                        rows[t],
                        &sw.root.w,
                        c0,
                        c1,
                        m[t].add(c0),
                        hid,
                    )
                };
                for (msg, w) in step.messages.iter().zip(&sw.rels) {
                    let (n_src, n_dst) = (plan.counts[msg.src], plan.counts[t]);
                    // SAFETY: h is read-only in this phase.
                    let src = unsafe { whole(h[msg.src], rows[msg.src] * hid) };
                    tmp.clear();
                    match msg.side {
                        ProductSide::WeightFirst => {
                            // This thread's columns of h_src W, compact (`width` wide), then A.
                            tmp.resize(n_src * block, 0.0);
                            // SAFETY: `tmp` is this thread's own buffer of n_src * batch rows of
                            // `width`.
                            unsafe {
                                gemm_acc_cols(
                                    src,
                                    n_src * batch,
                                    w,
                                    c0,
                                    c1,
                                    tmp.as_mut_ptr(),
                                    width,
                                )
                            };
                            for (i, row) in msg.adjacency.rows().iter().enumerate() {
                                for &(j, a) in row {
                                    for b in 0..batch {
                                        let at = (j * batch + b) * width;
                                        // SAFETY: this thread's columns of row i * batch + b of
                                        // m[dst].
                                        axpy(a, &tmp[at..at + width], unsafe {
                                            seg(m[t], i * batch + b, hid, c0, c1)
                                        });
                                    }
                                }
                            }
                        }
                        ProductSide::AggregateFirst => {
                            // A h_src on whole rows (both threads compute it; it is cheap), then
                            // W.
                            tmp.resize(n_dst * batch * hid, 0.0);
                            msg.adjacency.apply(src, batch * hid, tmp, true);
                            // SAFETY: this thread's columns of m[dst].
                            unsafe {
                                gemm_acc_cols(tmp, n_dst * batch, w, c0, c1, m[t].add(c0), hid)
                            };
                        }
                    }
                }
            }
            let mlp_step = layer
                .steps
                .iter()
                .any(|s| s.dst == base && s.activation == Activation::BaseMlp);
            if let (Some((lin1, lin2)), true) = (&self.base_mlp, mlp_step) {
                if !arrive() {
                    return Err(stop());
                }
                for r in 0..rows[base] {
                    // SAFETY: this thread's columns of the MLP buffer.
                    unsafe { seg(shared.mlp, r, hid, c0, c1) }.copy_from_slice(&lin1.b[c0..c1]);
                }
                // SAFETY: m[base] is complete and read-only in this phase.
                unsafe {
                    gemm_acc_cols(
                        whole(m[base], rows[base] * hid),
                        rows[base],
                        &lin1.w,
                        c0,
                        c1,
                        shared.mlp.add(c0),
                        hid,
                    )
                };
                for r in 0..rows[base] {
                    // SAFETY: as above.
                    relu_inplace(unsafe { seg(shared.mlp, r, hid, c0, c1) });
                }
                if !arrive() {
                    return Err(stop());
                }
                for r in 0..rows[base] {
                    // SAFETY: nobody reads m[base] in this phase; this thread's columns.
                    unsafe { seg(m[base], r, hid, c0, c1) }.copy_from_slice(&lin2.b[c0..c1]);
                }
                // SAFETY: the MLP buffer is complete and read-only in this phase.
                unsafe {
                    gemm_acc_cols(
                        whole(shared.mlp, rows[base] * hid),
                        rows[base],
                        &lin2.w,
                        c0,
                        c1,
                        m[base].add(c0),
                        hid,
                    )
                };
            }
            for step in &layer.steps {
                let t = step.dst;
                let mlp_done = mlp_step && t == base && self.base_mlp.is_some();
                for r in 0..rows[t] {
                    // SAFETY: this thread's columns of m[t]; h is not written in this phase.
                    let out = unsafe { seg(m[t], r, hid, c0, c1) };
                    if !mlp_done {
                        relu_inplace(out);
                    }
                    if step.residual {
                        // SAFETY: as above.
                        add_inplace(out, unsafe { seg_ref(h[t], r, hid, c0, c1) });
                    }
                }
            }
            if !arrive() {
                return Err(stop());
            }
            for step in &layer.steps {
                let t = step.dst;
                std::mem::swap(&mut h[t], &mut m[t]);
            }
        }
        Ok(h)
    }
}
