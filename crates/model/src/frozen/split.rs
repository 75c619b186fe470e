//! The two-thread forward of [`FrozenNet`]: every product's output columns split at one panel
//! boundary between the calling thread and the workspace's helper thread ([`super::helper`]),
//! which meet ([`super::meet`]) wherever a product needs whole rows (after the encoders, before
//! and inside the base MLP, at the end of each layer). When the helper is late at a meeting the
//! caller redoes the stage it was in (the encoders, or the whole layer, from that layer's
//! complete input) on its own buffers and finishes the call with the one-thread code. Bit-for-bit
//! the same result as one thread either way: every output element is computed by the same kernel
//! code in the same order.

use super::helper::{abort_halfway, Job};
use super::{Folded, FrozenNet, Workspace};
use crate::kernel::{add_inplace, axpy, gemm_acc_cols, relu_inplace};
use mshgnn_graph::NodeType;
use std::sync::Arc;
use std::time::Instant;

/// Raw views of the feature buffers shared by the two halves of a column-split forward.
#[derive(Clone, Copy)]
pub(super) struct Shared {
    h: [*mut f32; 3],
    m: [*mut f32; 3],
    mlp: *mut f32,
}

impl Shared {
    /// No buffers (a helper's mailbox before its first job).
    pub(super) const NULL: Shared = Shared {
        h: [std::ptr::null_mut(); 3],
        m: [std::ptr::null_mut(); 3],
        mlp: std::ptr::null_mut(),
    };
}

// SAFETY: the pointers are only dereferenced inside `Folded::half` (and, for a stage's complete
// input, by a caller that went on alone), where the two threads write disjoint column ranges and
// read only buffers that no thread writes in the same phase (the phases are separated by
// meetings); the buffers outlive the helper's use of them (`Workspace` drops the helper first).
unsafe impl Send for Shared {}
// SAFETY: as for `Send`.
unsafe impl Sync for Shared {}

/// Columns `c0..c1` of row `row` of a `[rows, hid]` buffer.
///
/// # Safety
///
/// `p` must hold more than `row` rows of `hid` values, and no other live reference may overlap
/// those columns of that row.
unsafe fn seg<'a>(p: *mut f32, row: usize, hid: usize, c0: usize, c1: usize) -> &'a mut [f32] {
    // SAFETY: the caller's contract.
    unsafe { std::slice::from_raw_parts_mut(p.add(row * hid + c0), c1 - c0) }
}

impl FrozenNet {
    /// Encoders and layers with every product's output columns split at [`Folded::split`]: this
    /// thread computes columns `0..split`, the workspace's helper thread `split..H`, meeting
    /// wherever a product needs whole rows. The node inputs must be in `ws.lent.input`, and the
    /// helper must be idle ([`Helper::wait_idle`]).
    ///
    /// Returns whether the helper was late and this thread finished alone (the final features
    /// are then in `ws.own.h`, else in `ws.lent.h`), and whether the helper had to be woken.
    pub(super) fn forward_split(&self, batch: usize, ws: &mut Workspace) -> (bool, bool) {
        let net = &*self.0;
        let hid = net.hidden;
        let lent = &mut ws.lent;
        let lens = [0, 1, 2].map(|t| {
            if net.counts[t] > 0 && net.encoders[t].is_some() {
                net.counts[t] * batch * hid
            } else {
                0
            }
        });
        for ((h, m), &len) in lent.h.iter_mut().zip(&mut lent.m).zip(&lens) {
            h.clear();
            h.resize(len, 0.0);
            m.clear();
            m.resize(len, 0.0);
        }
        lent.mlp.clear();
        lent.mlp
            .resize(net.counts[NodeType::Base.index()] * batch * hid, 0.0);
        let shared = Shared {
            h: [0, 1, 2].map(|t| lent.h[t].as_mut_ptr()),
            m: [0, 1, 2].map(|t| lent.m[t].as_mut_ptr()),
            mlp: lent.mlp.as_mut_ptr(),
        };
        let job = Job {
            net: Some(Arc::clone(&self.0)),
            batch,
            shared,
            input: &lent.input,
        };
        let patience = ws.patience();
        let Some(helper) = ws.helper.get() else {
            unreachable!("forward_split runs only with an idle helper")
        };
        // SAFETY: the helper is idle (the caller's contract). The buffers behind `shared` and
        // `input` are `ws.lent`'s, which nothing touches until the helper has finished this job
        // (`predict` checks `wait_idle` first, and `Workspace` drops the helper before them).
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
                wait = wait.saturating_add(super::WAKE_ALLOWANCE);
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
                &ws.lent.input,
                &mut ws.own.tmp,
                &mut arrive,
            )
        });
        // The helper holds pointers into the lent buffers: a panic here (a bug; user data cannot
        // cause one) must not unwind past it.
        let stop = std::panic::catch_unwind(mine).unwrap_or_else(|_| abort_halfway());
        let Some(stop) = stop else {
            if net.layers.len() % 2 == 1 {
                std::mem::swap(&mut ws.lent.h, &mut ws.lent.m);
            }
            return (false, woke);
        };
        // The helper was late: finish alone on the own buffers, from the start of the stage the
        // call was in. Its inputs are complete, and the helper only reads them.
        let own = &mut ws.own;
        match stop.layer {
            None => net.encoders(&ws.lent.input, batch, &mut own.h),
            Some(_) => {
                for ((dst, &src), &len) in own.h.iter_mut().zip(&stop.h).zip(&lens) {
                    // SAFETY: `src` is the layer's input buffer of `len` values, complete since
                    // the last meeting both sides passed; in this layer the helper only reads it.
                    let h = unsafe { std::slice::from_raw_parts(src, len) };
                    dst.clear();
                    dst.extend_from_slice(h);
                }
            }
        }
        for layer in &net.layers[stop.layer.unwrap_or(0)..] {
            net.layer(layer, batch, own);
        }
        (true, woke)
    }
}

/// Where the caller stopped waiting for the helper in [`Folded::half`].
pub(super) struct Stop {
    /// The layer whose meeting it was (`None`: the encoders').
    layer: Option<usize>,
    /// That layer's input features.
    h: [*const f32; 3],
}

impl Folded {
    /// One thread's columns `c0..c1` of [`FrozenNet::forward_split`]. `arrive` is this side's
    /// meeting ([`super::meet::Meet`]); when it returns `false` the call stops there, and the
    /// caller learns where (`Some`).
    ///
    /// # Safety
    ///
    /// `shared` points at buffers of `counts[t] * batch * H` values (and the base count for
    /// `mlp`) that outlive the call; exactly two threads run `half` with the same `shared` and
    /// one [`super::meet::Meet`], one with columns `0..split`, the other `split..H`.
    pub(super) unsafe fn half(
        &self,
        batch: usize,
        (c0, c1): (usize, usize),
        shared: Shared,
        input: &[Vec<f32>; 3],
        tmp: &mut Vec<f32>,
        arrive: &mut dyn FnMut() -> bool,
    ) -> Option<Stop> {
        let hid = self.hidden;
        let width = c1 - c0;
        let rows = self.counts.map(|n| n * batch);
        let (mut h, mut m) = (shared.h, shared.m);
        // Read-only view of a whole feature buffer, for a phase in which no thread writes it.
        // SAFETY (of every use below): the meeting before the phase made the buffer complete, and
        // both threads only write other buffers until the next meeting.
        let whole = |p: *mut f32, t: usize| unsafe { std::slice::from_raw_parts(p, rows[t] * hid) };
        for t in 0..3 {
            let Some(enc) = &self.encoders[t] else {
                continue;
            };
            for r in 0..rows[t] {
                // SAFETY: row r < rows[t]; columns c0..c1 are this thread's.
                unsafe { seg(h[t], r, hid, c0, c1) }.copy_from_slice(&enc.b[c0..c1]);
            }
            // SAFETY: this thread's columns of h[t]; `input` is read-only in the whole section.
            unsafe { gemm_acc_cols(&input[t], rows[t], &enc.w, c0, c1, h[t].add(c0), hid) };
            for r in 0..rows[t] {
                // SAFETY: as above.
                relu_inplace(unsafe { seg(h[t], r, hid, c0, c1) });
            }
        }
        if !arrive() {
            return Some(Stop {
                layer: None,
                h: h.map(<*mut f32>::cast_const),
            });
        }
        let block = batch * width;
        for (l, layer) in self.layers.iter().enumerate() {
            let stop = Stop {
                layer: Some(l),
                h: h.map(<*mut f32>::cast_const),
            };
            for t in 0..3 {
                let Some(root) = &layer.root[t] else { continue };
                for r in 0..rows[t] {
                    // SAFETY: this thread's columns of m[t].
                    unsafe { seg(m[t], r, hid, c0, c1) }.copy_from_slice(&root.b[c0..c1]);
                }
                // SAFETY: h is read-only in this phase; this thread's columns of m[t].
                unsafe {
                    gemm_acc_cols(whole(h[t], t), rows[t], &root.w, c0, c1, m[t].add(c0), hid)
                };
            }
            for msg in &layer.messages {
                let (n_src, n_dst) = (self.counts[msg.src], self.counts[msg.dst]);
                let src = whole(h[msg.src], msg.src);
                tmp.clear();
                if msg.product_first {
                    // This thread's columns of h_src W, compact (`width` wide), then A.
                    tmp.resize(n_src * block, 0.0);
                    // SAFETY: `tmp` is this thread's own buffer of n_src * batch rows of `width`.
                    unsafe {
                        gemm_acc_cols(src, n_src * batch, &msg.w, c0, c1, tmp.as_mut_ptr(), width)
                    };
                    for (i, row) in msg.rows.rows().iter().enumerate() {
                        for &(j, a) in row {
                            for b in 0..batch {
                                let from =
                                    &tmp[(j * batch + b) * width..(j * batch + b + 1) * width];
                                // SAFETY: this thread's columns of row i * batch + b of m[dst].
                                axpy(a, from, unsafe {
                                    seg(m[msg.dst], i * batch + b, hid, c0, c1)
                                });
                            }
                        }
                    }
                } else {
                    // A h_src on whole rows (both threads compute it; it is cheap), then W.
                    tmp.resize(n_dst * batch * hid, 0.0);
                    let full = batch * hid;
                    for (i, row) in msg.rows.rows().iter().enumerate() {
                        for &(j, a) in row {
                            axpy(
                                a,
                                &src[j * full..(j + 1) * full],
                                &mut tmp[i * full..(i + 1) * full],
                            );
                        }
                    }
                    // SAFETY: this thread's columns of m[dst].
                    unsafe {
                        gemm_acc_cols(tmp, n_dst * batch, &msg.w, c0, c1, m[msg.dst].add(c0), hid)
                    };
                }
            }
            let base = NodeType::Base.index();
            if let (Some((lin1, lin2)), true, true) =
                (&self.base_mlp, rows[base] > 0, layer.root[base].is_some())
            {
                if !arrive() {
                    return Some(stop);
                }
                for r in 0..rows[base] {
                    // SAFETY: this thread's columns of the MLP buffer.
                    unsafe { seg(shared.mlp, r, hid, c0, c1) }.copy_from_slice(&lin1.b[c0..c1]);
                }
                // SAFETY: m[base] is complete and read-only in this phase.
                unsafe {
                    gemm_acc_cols(
                        whole(m[base], base),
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
                    return Some(stop);
                }
                for r in 0..rows[base] {
                    // SAFETY: nobody reads m[base] in this phase; this thread's columns.
                    unsafe { seg(m[base], r, hid, c0, c1) }.copy_from_slice(&lin2.b[c0..c1]);
                }
                // SAFETY: the MLP buffer is complete and read-only in this phase.
                unsafe {
                    gemm_acc_cols(
                        whole(shared.mlp, base),
                        rows[base],
                        &lin2.w,
                        c0,
                        c1,
                        m[base].add(c0),
                        hid,
                    )
                };
            }
            for t in 0..3 {
                if layer.root[t].is_none() {
                    continue;
                }
                let mlp_done = self.base_mlp.is_some() && t == base;
                for r in 0..rows[t] {
                    // SAFETY: this thread's columns of m[t] and h[t]; h is not written here.
                    let out = unsafe { seg(m[t], r, hid, c0, c1) };
                    if !mlp_done {
                        relu_inplace(out);
                    }
                    if self.residual {
                        add_inplace(out, unsafe { seg(h[t], r, hid, c0, c1) });
                    }
                }
            }
            if !arrive() {
                return Some(stop);
            }
            std::mem::swap(&mut h, &mut m);
        }
        None
    }
}
