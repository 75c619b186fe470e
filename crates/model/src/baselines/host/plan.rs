//! [`Plan`]: a baseline read out of Burn once as a sequence of host operations, its layers and
//! its parameters. The four Burn modules (the [`Mlp`], the [`Cnn`], the [`Emlp`] and the
//! [`Ecnn`]) are each one reader here; the forward, backward, training step and inference all
//! run on the plan, so the kinds share one implementation of every operation.
//!
//! # Layouts
//!
//! Activations are row-major per sample. The convolutions run time-major with one zero row
//! before and after each window (`[batch, steps + 2, channels]`), so a `Conv1d` of kernel 3 and
//! padding 1 is one product over overlapping rows (see [`super::ops`]). The CNN's flatten is
//! Burn's `[batch, channels, steps]` reshape, channel-major, so the plan transposes there; the
//! ECNN's is time-major already (its docs: the action on the flattened vector is
//! `I_time (x) rho_channels`).

use super::source::{conv_permutation, HostParam, Source, Terms};
use crate::baselines::cnn::Cnn;
use crate::baselines::equivariant::conv::EquivariantConv1d;
use crate::baselines::equivariant::ecnn::Ecnn;
use crate::baselines::equivariant::emlp::Emlp;
use crate::baselines::equivariant::linear::EquivariantLinear;
use crate::baselines::mlp::Mlp;
use crate::error::ModelError;
use burn::nn::conv::Conv1d;
use burn::nn::Linear;

/// Taps of every baseline convolution (kernel 3, padding 1: the reference's).
pub(crate) const TAPS: usize = 3;

/// The activation after a layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Act {
    None,
    Relu,
    /// ELU with alpha 1 (the momentum MLPs').
    Elu,
}

/// A layer's shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Shape {
    /// `y = x W + b`, `W` `[d_in, d_out]`.
    Linear { d_in: usize, d_out: usize },
    /// A `Conv1d` of kernel [`TAPS`] and padding 1 from `c_in` to `c_out` channels, its weight
    /// in the im2col layout `[TAPS * c_in, c_out]`.
    Conv { c_in: usize, c_out: usize },
}

impl Shape {
    /// Rows and columns of the dense weight.
    pub(crate) fn weight_dims(self) -> (usize, usize) {
        match self {
            Self::Linear { d_in, d_out } => (d_in, d_out),
            Self::Conv { c_in, c_out } => (TAPS * c_in, c_out),
        }
    }

    /// Output width per row (channels for a convolution).
    pub(crate) fn d_out(self) -> usize {
        self.weight_dims().1
    }
}

/// A layer with parameters, and the dense tensors the products read (assembled each step from
/// a sparse source; empty for a direct one, which is read in place).
#[derive(Debug, Clone)]
pub(crate) struct HostLayer {
    pub(crate) shape: Shape,
    pub(crate) weight: Source,
    pub(crate) bias: Source,
    pub(crate) dense_w: Vec<f32>,
    pub(crate) dense_b: Vec<f32>,
}

/// One step of the forward pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Op {
    /// Convolution `layer` over `steps` time steps, padded time-major in and out, then ReLU.
    Conv { layer: usize, steps: usize },
    /// Dropout (training only); `site` numbers the dropout layers, for their masks.
    Dropout { site: usize },
    /// Max-pool of 2 (stride 2) over the `steps` padded time steps of `channels` channels: to
    /// `steps / 2` steps, padded for a next convolution when `pad_out`.
    Pool {
        steps: usize,
        channels: usize,
        pad_out: bool,
    },
    /// Time-major `[steps, channels]` to Burn's channel-major flatten `[channels * steps]`.
    Flatten { steps: usize, channels: usize },
    /// Linear `layer`, then `act`.
    Linear { layer: usize, act: Act },
}

/// What the last layer's values are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Output {
    /// Logits over the `2^feet` joint contact states (the CNNs): cross-entropy.
    States { feet: usize },
    /// Physical values (the MLPs): mean squared error.
    Values,
}

/// A baseline as host operations.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    pub(crate) ops: Vec<Op>,
    pub(crate) layers: Vec<HostLayer>,
    pub(crate) params: Vec<HostParam>,
    /// Window `[history, width]` the model reads.
    pub(crate) history: usize,
    pub(crate) width: usize,
    /// Outputs per sample.
    pub(crate) n_out: usize,
    pub(crate) output: Output,
    /// Dropout probability of every dropout layer.
    pub(crate) dropout: f32,
}

/// Collects parameters and layers while a reader walks a model.
#[derive(Default)]
struct Builder {
    layers: Vec<HostLayer>,
    params: Vec<HostParam>,
}

impl Builder {
    fn push_param(&mut self, p: HostParam) -> usize {
        self.params.push(p);
        self.params.len() - 1
    }

    fn push_layer(
        &mut self,
        shape: Shape,
        weight: Source,
        bias: Source,
    ) -> Result<usize, ModelError> {
        let (rows, cols) = shape.weight_dims();
        weight.check(&self.params, rows * cols)?;
        bias.check(&self.params, cols)?;
        self.layers.push(HostLayer {
            shape,
            weight,
            bias,
            dense_w: Vec::new(),
            dense_b: Vec::new(),
        });
        Ok(self.layers.len() - 1)
    }

    /// A Burn `Linear` of `d_in -> d_out`.
    fn linear(&mut self, l: &Linear, d_in: usize, d_out: usize) -> Result<usize, ModelError> {
        let w = self.push_param(HostParam::read(&l.weight, &[d_in, d_out])?);
        let bias = match &l.bias {
            Some(b) => Source::Direct(self.push_param(HostParam::read(b, &[d_out])?)),
            None => Source::Zero(d_out),
        };
        self.push_layer(Shape::Linear { d_in, d_out }, Source::Direct(w), bias)
    }

    /// A Burn `Conv1d` of `c_in -> c_out` (kernel 3, padding 1).
    fn conv(&mut self, c: &Conv1d, c_in: usize, c_out: usize) -> Result<usize, ModelError> {
        let w = self.push_param(HostParam::read(&c.weight, &[c_out, c_in, TAPS])?);
        let perm = Terms::permutation(conv_permutation(c_in, c_out, TAPS).into_iter());
        let bias = match &c.bias {
            Some(b) => Source::Direct(self.push_param(HostParam::read(b, &[c_out])?)),
            None => Source::Zero(c_out),
        };
        self.push_layer(Shape::Conv { c_in, c_out }, Source::Sparse(w, perm), bias)
    }

    /// An equivariant bias map onto `len` values.
    fn eq_bias(
        &mut self,
        map: Option<&crate::baselines::equivariant::linear::CoefficientMap>,
        len: usize,
    ) -> Result<Source, ModelError> {
        Ok(match map {
            Some(m) => {
                let p = self.push_param(HostParam::read(&m.coefficients, &[m.dim()])?);
                Source::Sparse(p, m.host_terms()?)
            }
            None => Source::Zero(len),
        })
    }

    /// An [`EquivariantLinear`]: its weight `W^T` from its coefficients.
    fn eq_linear(&mut self, l: &EquivariantLinear) -> Result<usize, ModelError> {
        let (d_in, d_out) = (l.n_in, l.n_out);
        let weight = match (&l.copies, &l.weight) {
            (Some(c), _) => {
                let dims = c.coefficients.val().dims().to_vec();
                let p = self.push_param(HostParam::read(&c.coefficients, &dims)?);
                Source::Sparse(p, c.host_terms()?)
            }
            (None, Some(m)) => {
                let p = self.push_param(HostParam::read(&m.coefficients, &[m.dim()])?);
                Source::Sparse(p, m.host_terms()?)
            }
            (None, None) => Source::Zero(d_in * d_out),
        };
        let bias = self.eq_bias(l.bias.as_ref(), d_out)?;
        self.push_layer(Shape::Linear { d_in, d_out }, weight, bias)
    }

    /// An [`EquivariantConv1d`]: its taps from its coefficients, in the im2col layout.
    fn eq_conv(&mut self, c: &EquivariantConv1d) -> Result<usize, ModelError> {
        if c.kernel != TAPS || c.padding != 1 {
            return Err(ModelError::Spec(format!(
                "an equivariant convolution of kernel {} and padding {}: the host engine runs kernel {TAPS}, padding 1",
                c.kernel, c.padding
            )));
        }
        let (c_in, c_out) = (c.n_in, c.n_out);
        let perm = conv_permutation(c_in, c_out, TAPS);
        let weight = match (&c.copies, &c.weight) {
            (Some(m), _) => {
                let p = self.push_param(HostParam::read(&m.coefficients, &[m.dim()])?);
                Source::Sparse(p, m.host_terms()?.permuted(&perm))
            }
            (None, Some(m)) => {
                let p = self.push_param(HostParam::read(&m.coefficients, &[m.dim()])?);
                Source::Sparse(p, m.host_terms()?.permuted(&perm))
            }
            (None, None) => Source::Zero(TAPS * c_in * c_out),
        };
        let bias = self.eq_bias(c.bias.as_ref(), c_out)?;
        self.push_layer(Shape::Conv { c_in, c_out }, weight, bias)
    }
}

/// The ops of the contact CNN's trunk and head (shared by the CNN and the ECNN): two blocks of
/// two convolutions with ReLU, dropout and a max-pool, the flatten, and the fully connected
/// layers with ReLU and dropout between them.
fn cnn_ops(
    convs: &[usize],
    fcs: &[usize],
    channels: &[usize; 2],
    history: usize,
    channel_major: bool,
) -> Vec<Op> {
    let mut ops = Vec::new();
    let mut steps = history;
    let mut site = 0;
    for (b, block) in convs.chunks(2).enumerate() {
        for &layer in block {
            ops.push(Op::Conv { layer, steps });
        }
        ops.push(Op::Dropout { site });
        site += 1;
        ops.push(Op::Pool {
            steps,
            channels: channels[b],
            pad_out: b == 0,
        });
        steps /= 2;
    }
    if channel_major {
        ops.push(Op::Flatten {
            steps,
            channels: channels[1],
        });
    }
    let last = fcs.len() - 1;
    for (i, &layer) in fcs.iter().enumerate() {
        if i < last {
            ops.push(Op::Linear {
                layer,
                act: Act::Relu,
            });
            ops.push(Op::Dropout { site });
            site += 1;
        } else {
            ops.push(Op::Linear {
                layer,
                act: Act::None,
            });
        }
    }
    ops
}

impl Plan {
    /// The momentum MLP over `[history, width]` windows (MLP and MLP-Aug).
    pub(crate) fn of_mlp(mlp: &Mlp, history: usize, width: usize) -> Result<Self, ModelError> {
        let mut b = Builder::default();
        let mut ops = Vec::new();
        let mut d_in = history * width;
        let last = mlp.linears().len().saturating_sub(1);
        for (i, l) in mlp.linears().iter().enumerate() {
            let d_out = l.weight.val().dims()[1];
            let layer = b.linear(l, d_in, d_out)?;
            let act = if i < last { Act::Elu } else { Act::None };
            ops.push(Op::Linear { layer, act });
            d_in = d_out;
        }
        Self::finish(b, ops, history, width, Output::Values, 0.0)
    }

    /// The equivariant MLP over `[history, width]` windows.
    pub(crate) fn of_emlp(emlp: &Emlp, history: usize, width: usize) -> Result<Self, ModelError> {
        let mut b = Builder::default();
        let mut ops = Vec::new();
        let last = emlp.linears.len().saturating_sub(1);
        for (i, l) in emlp.linears.iter().enumerate() {
            let layer = b.eq_linear(l)?;
            let act = if i < last { Act::Elu } else { Act::None };
            ops.push(Op::Linear { layer, act });
        }
        Self::finish(b, ops, history, width, Output::Values, 0.0)
    }

    /// The contact CNN over `[history, channels]` windows, for `feet` feet.
    pub(crate) fn of_cnn(
        cnn: &Cnn,
        history: usize,
        channels: usize,
        feet: usize,
    ) -> Result<Self, ModelError> {
        let mut b = Builder::default();
        let widths = cnn.block_channels();
        let mut c_in = channels;
        let mut convs = Vec::new();
        for (i, conv) in cnn.convs().iter().enumerate() {
            let c_out = widths[i / 2];
            convs.push(b.conv(conv, c_in, c_out)?);
            c_in = c_out;
        }
        let mut fcs = Vec::new();
        let mut d_in = widths[1] * (history / 4);
        for l in cnn.fcs() {
            let d_out = l.weight.val().dims()[1];
            fcs.push(b.linear(l, d_in, d_out)?);
            d_in = d_out;
        }
        let ops = cnn_ops(&convs, &fcs, &widths, history, true);
        Self::finish(
            b,
            ops,
            history,
            channels,
            Output::States { feet },
            cnn.dropout_prob() as f32,
        )
    }

    /// The equivariant CNN over `[history, width]` windows, for `feet` feet.
    pub(crate) fn of_ecnn(
        ecnn: &Ecnn,
        history: usize,
        width: usize,
        feet: usize,
    ) -> Result<Self, ModelError> {
        let mut b = Builder::default();
        let convs = ecnn
            .convs
            .iter()
            .map(|c| b.eq_conv(c))
            .collect::<Result<Vec<_>, _>>()?;
        let fcs = ecnn
            .fcs
            .iter()
            .map(|l| b.eq_linear(l))
            .collect::<Result<Vec<_>, _>>()?;
        let widths = [ecnn.convs[1].n_out, ecnn.convs[3].n_out];
        let ops = cnn_ops(&convs, &fcs, &widths, history, false);
        Self::finish(
            b,
            ops,
            history,
            width,
            Output::States { feet },
            ecnn.dropout.prob as f32,
        )
    }

    /// Checks that the layers chain from the window to the output, and assembles the dense
    /// tensors.
    fn finish(
        b: Builder,
        ops: Vec<Op>,
        history: usize,
        width: usize,
        output: Output,
        dropout: f32,
    ) -> Result<Self, ModelError> {
        let mut plan = Self {
            ops,
            layers: b.layers,
            params: b.params,
            history,
            width,
            n_out: 0,
            output,
            dropout,
        };
        plan.n_out = plan.chain()?;
        if let Output::States { feet } = output {
            if plan.n_out != 1 << feet {
                return Err(ModelError::Spec(format!(
                    "the contact-state head has {} logits for {feet} feet",
                    plan.n_out
                )));
            }
        }
        plan.assemble();
        Ok(plan)
    }

    /// Walks the ops with the width of each row; returns the output width.
    fn chain(&self) -> Result<usize, ModelError> {
        let mismatch = |what: &str, have: usize, want: usize| {
            Err(ModelError::Spec(format!(
                "the baseline's {what} reads {want} values per row where its input has {have}"
            )))
        };
        // Per-row width; for the convolution trunk, channels per time step.
        let mut width = if matches!(self.ops.first(), Some(Op::Conv { .. })) {
            self.width
        } else {
            self.history * self.width
        };
        let mut steps = self.history;
        for op in &self.ops {
            match *op {
                Op::Conv { layer, steps: s } => {
                    let Shape::Conv { c_in, c_out } = self.layers[layer].shape else {
                        return Err(ModelError::Spec(
                            "a convolution op on a linear layer".into(),
                        ));
                    };
                    if c_in != width || s != steps {
                        return mismatch("convolution", width, c_in);
                    }
                    width = c_out;
                }
                Op::Dropout { .. } => {}
                Op::Pool {
                    steps: s, channels, ..
                } => {
                    if s != steps || channels != width {
                        return mismatch("max-pool", width, channels);
                    }
                    steps /= 2;
                    if steps == 0 {
                        return Err(ModelError::Spec(format!(
                            "model.history = {}: nothing is left after the max-pools",
                            self.history
                        )));
                    }
                }
                Op::Flatten { steps: s, channels } => {
                    if s != steps || channels != width {
                        return mismatch("flatten", width, channels);
                    }
                    width *= steps;
                    steps = 1;
                }
                Op::Linear { layer, .. } => {
                    let Shape::Linear { d_in, d_out } = self.layers[layer].shape else {
                        return Err(ModelError::Spec("a linear op on a convolution".into()));
                    };
                    // After the trunk the rows are whole samples.
                    let have = width * steps;
                    if d_in != have {
                        return mismatch("linear layer", have, d_in);
                    }
                    width = d_out;
                    steps = 1;
                }
            }
        }
        Ok(width)
    }

    /// Assembles every sparse weight and bias from its parameter (after each optimiser step).
    pub(crate) fn assemble(&mut self) {
        let params = &self.params;
        for layer in &mut self.layers {
            for (source, dense) in [
                (&layer.weight, &mut layer.dense_w),
                (&layer.bias, &mut layer.dense_b),
            ] {
                match source {
                    Source::Sparse(p, terms) => terms.assemble(&params[*p].value, dense),
                    Source::Zero(n) => {
                        dense.clear();
                        dense.resize(*n, 0.0);
                    }
                    Source::Direct(_) => dense.clear(),
                }
            }
        }
    }

    /// Layer `layer`'s dense weight.
    pub(crate) fn weight(&self, layer: usize) -> &[f32] {
        let l = &self.layers[layer];
        match l.weight {
            Source::Direct(p) => &self.params[p].value,
            _ => &l.dense_w,
        }
    }

    /// Layer `layer`'s dense bias.
    pub(crate) fn bias(&self, layer: usize) -> &[f32] {
        let l = &self.layers[layer];
        match l.bias {
            Source::Direct(p) => &self.params[p].value,
            _ => &l.dense_b,
        }
    }
}
