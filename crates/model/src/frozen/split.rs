//! The two-thread forward of [`FrozenNet`]: every product's output columns split at one panel
//! boundary between the calling thread and the workspace's helper thread ([`super::helper`]),
//! which meet at a [`SpinBarrier`]
//! wherever a product needs whole rows (after the encoders, before and inside the base MLP, at the
//! end of each layer). Bit-for-bit the same result as one thread: every output element is computed
//! by the same kernel code in the same order.

use super::helper::Job;
use super::{FrozenNet, Workspace};
use crate::kernel::{add_inplace, axpy, gemm_acc_cols, relu_inplace};
use crate::spin_barrier::SpinBarrier;
use mshgnn_graph::NodeType;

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

// SAFETY: the pointers are only dereferenced inside `FrozenNet::half`, where the two threads write
// disjoint column ranges and read only buffers that no thread writes in the same phase (the phases
// are separated by a `SpinBarrier`); the buffers outlive the scoped threads.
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
    /// Encoders and layers with every product's output columns split at [`Self::split`]: this
    /// thread computes columns `0..split`, the workspace's helper thread `split..H`, meeting at a spin barrier
    /// wherever a product needs whole rows. Leaves the final features in `ws.h`.
    pub(super) fn forward_split(&self, batch: usize, ws: &mut Workspace) {
        let hid = self.hidden;
        for t in 0..3 {
            let len = if self.counts[t] > 0 && self.encoders[t].is_some() {
                self.counts[t] * batch * hid
            } else {
                0
            };
            ws.h[t].clear();
            ws.h[t].resize(len, 0.0);
            ws.m[t].clear();
            ws.m[t].resize(len, 0.0);
        }
        ws.mlp.clear();
        ws.mlp
            .resize(self.counts[NodeType::Base.index()] * batch * hid, 0.0);
        let shared = Shared {
            h: [0, 1, 2].map(|t| ws.h[t].as_mut_ptr()),
            m: [0, 1, 2].map(|t| ws.m[t].as_mut_ptr()),
            mlp: ws.mlp.as_mut_ptr(),
        };
        let input = &ws.input;
        let tmp = &mut ws.tmp;
        let job = Job {
            net: self,
            batch,
            shared,
            input,
        };
        match ws.helper.get() {
            // SAFETY: `self`, the buffers behind `shared` and `input` outlive `run`, which waits
            // for the helper; both sides run `half` once with the helper's barrier.
            Some(helper) => unsafe {
                helper.run(job, |barrier| {
                    self.half(batch, (0, self.split), shared, input, tmp, barrier)
                })
            },
            None => {
                // No second thread to be had: both halves in turn would deadlock at the barrier,
                // so run the whole width here (the same sums in the same order).
                let barrier = SpinBarrier::new(1);
                // SAFETY: one party; the buffers outlive the call.
                unsafe { self.half(batch, (0, hid), shared, input, tmp, &barrier) };
            }
        }
        if self.layers.len() % 2 == 1 {
            std::mem::swap(&mut ws.h, &mut ws.m);
        }
    }

    /// One thread's columns `c0..c1` of [`Self::forward_split`].
    ///
    /// # Safety
    ///
    /// `shared` points at buffers of `counts[t] * batch * H` values (and the base count for
    /// `mlp`) that outlive the call; either exactly two threads run `half` with the same `shared`
    /// and a two-party `barrier`, one with columns `0..split`, the other `split..H`, or one thread
    /// runs it with `0..H` and a one-party barrier.
    pub(super) unsafe fn half(
        &self,
        batch: usize,
        (c0, c1): (usize, usize),
        shared: Shared,
        input: &[Vec<f32>; 3],
        tmp: &mut Vec<f32>,
        barrier: &SpinBarrier,
    ) {
        let hid = self.hidden;
        let width = c1 - c0;
        let rows = self.counts.map(|n| n * batch);
        let (mut h, mut m) = (shared.h, shared.m);
        // Read-only view of a whole feature buffer, for a phase in which no thread writes it.
        // SAFETY (of every use below): the barrier before the phase made the buffer complete, and
        // both threads only write other buffers until the next barrier.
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
        barrier.wait();
        let block = batch * width;
        for layer in &self.layers {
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
                barrier.wait();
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
                barrier.wait();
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
            barrier.wait();
            std::mem::swap(&mut h, &mut m);
        }
    }
}
