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
pub(crate) struct Folded {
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

/// A folded `Linear` as plain values: `y = x w + b`, `w` row-major `[d_in, d_out]`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PlainLinear {
    pub(crate) w: Vec<f32>,
    pub(crate) b: Vec<f32>,
    pub(crate) d_in: usize,
    pub(crate) d_out: usize,
}

impl Dense {
    fn plain(&self) -> PlainLinear {
        let (d_in, d_out) = self.w.shape();
        PlainLinear {
            w: self.w.to_row_major(),
            b: self.b.clone(),
            d_in,
            d_out,
        }
    }
}

/// Read access for other executors of the same folded weights (the ONNX export,
/// `crate::export`): they walk the [`Plan`] and take each step's weights from here, so the folds
/// (summed roots, composed decoder) are made once, in [`FrozenNet::fold`](super::FrozenNet).
impl Folded {
    /// The plan these weights follow.
    pub(crate) fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The window normalisation and morphological encoder.
    pub(crate) fn input_encoder(&self) -> &InputEncoder {
        &self.encoder
    }

    /// The encoder `Linear` of node type `t`, if the plan encodes it.
    pub(crate) fn encoder_linear(&self, t: mshgnn_graph::NodeType) -> Option<PlainLinear> {
        self.encoders[t].as_ref().map(Dense::plain)
    }

    /// Layer `l`, step `s`: the summed root weight and bias, and each message's `W_rel` (`[H,
    /// H]` row-major) in the step's order.
    pub(crate) fn step_weights(&self, l: usize, s: usize) -> (PlainLinear, Vec<Vec<f32>>) {
        let sw = &self.steps[l][s];
        (
            sw.root.plain(),
            sw.rels.iter().map(PackedWeight::to_row_major).collect(),
        )
    }

    /// The base MLP's two `Linear`s.
    pub(crate) fn base_mlp_linears(&self) -> Option<(PlainLinear, PlainLinear)> {
        self.base_mlp.as_ref().map(|(a, b)| (a.plain(), b.plain()))
    }

    /// The folded decoder: per output node `W_dec P_p` (`[H, n_out]` row-major), and the bias.
    pub(crate) fn decoder_matrices(&self) -> (Vec<Vec<f32>>, &[f32]) {
        (
            self.decoder
                .iter()
                .map(PackedWeight::to_row_major)
                .collect(),
            &self.decoder_bias,
        )
    }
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
