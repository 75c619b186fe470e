//! The folded weights of a [`FrozenNet`](super::FrozenNet) and the buffers a forward runs on:
//! what one call of the frozen path reads and writes.

use crate::hgnn::encoder::InputEncoder;
use crate::hgnn::host::HostLinear;
use crate::hgnn::normalize::normalize_window_with;
use crate::hgnn::plan::Plan;
use crate::kernel::PackedWeight;
use mshgnn_graph::PerType;
use std::sync::Arc;

/// A `Linear` ready to run: packed weight and bias.
#[derive(Debug, Clone)]
pub(super) struct Dense {
    pub(super) w: PackedWeight,
    pub(super) b: Vec<f32>,
}

impl Dense {
    /// `w` (`[d_in, d_out]` row-major) packed, with its bias.
    pub(super) fn new(w: &[f32], b: &[f32], d_in: usize, d_out: usize) -> Self {
        Self {
            w: PackedWeight::new(w, d_in, d_out),
            b: b.to_vec(),
        }
    }

    pub(super) fn from_host(lin: &HostLinear) -> Self {
        Self::new(&lin.w, &lin.b, lin.d_in, lin.d_out)
    }
}

/// A plan step's weights, folded: `sum_e W_root_e` and `sum_e b_e` over its roots, and each
/// message's `W_rel`, in the step's order.
#[derive(Debug, Clone)]
pub(super) struct StepWeights {
    pub(super) root: Dense,
    pub(super) rels: Vec<PackedWeight>,
}

/// The folded weights behind a [`FrozenNet`](super::FrozenNet), in the order of the network's [`Plan`].
#[derive(Debug)]
pub(super) struct Folded {
    pub(super) encoder: InputEncoder,
    pub(super) plan: Arc<Plan>,
    /// Per node type the plan encodes.
    pub(super) encoders: PerType<Option<Dense>>,
    /// Per layer, per step.
    pub(super) steps: Vec<Vec<StepWeights>>,
    pub(super) base_mlp: Option<(Dense, Dense)>,
    /// Per output node `p`: `W_dec P_p`, `[H, n_out]`.
    pub(super) decoder: Vec<PackedWeight>,
    /// `sum_p b_dec P_p`.
    pub(super) decoder_bias: Vec<f32>,
    pub(super) n_out: usize,
    /// Column where a two-thread forward splits every hidden product (0: no split).
    pub(super) split: usize,
}

/// The window-encoding scratch of one call (the caller's alone).
#[derive(Debug, Default)]
pub(super) struct Scratch {
    pub(super) window: Vec<f32>,
    pub(super) stats: Vec<f64>,
    pub(super) columns: Vec<f32>,
    pub(super) encoded: [Vec<f32>; 3],
}
/// The node inputs and feature buffers of one forward.
#[derive(Debug, Default)]
pub(super) struct Buffers {
    pub(super) input: PerType<Vec<f32>>,
    pub(super) h: PerType<Vec<f32>>,
    pub(super) m: PerType<Vec<f32>>,
    pub(super) tmp: Vec<f32>,
    pub(super) mlp: Vec<f32>,
}

impl Folded {
    /// Normalises and encodes each window, then lays the node inputs out node-major in `input`.
    pub(super) fn encode(
        &self,
        windows: &[&[f32]],
        sc: &mut Scratch,
        input: &mut PerType<Vec<f32>>,
    ) {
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
