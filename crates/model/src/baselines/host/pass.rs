//! The forward and backward of a [`Plan`] over one share of a batch, and the task losses with
//! their gradients: the baselines' one implementation of each, for training
//! ([`super::BaselinePass`]) and inference ([`super::HostBaseline`]).

use super::ops::{self, MaskKey};
use super::plan::{Act, Op, Output, Plan, Shape};
use super::winograd::WinogradConv;
use crate::error::ModelError;
use crate::kernel::PackedWeight;
use crate::spec::Task;

/// A worker's buffers: every op's output (kept for the backward), the dropout masks, the
/// pools' argmax, and the backward's scratch.
#[derive(Debug, Clone, Default)]
pub(crate) struct Cache {
    input: Vec<f32>,
    outs: Vec<Vec<f32>>,
    masks: Vec<Vec<f32>>,
    args: Vec<Vec<u8>>,
    grad: Vec<f32>,
    scratch: Vec<f32>,
    dcol: Vec<f32>,
    /// The two column halves of a product split over two threads.
    halves: [Vec<f32>; 2],
    /// A Winograd convolution's transformed tiles.
    tiles: Vec<f32>,
}

/// The gradients of one layer's dense weight and bias.
#[derive(Debug, Clone, Default)]
pub(crate) struct LayerGrad {
    pub(crate) w: Vec<f32>,
    pub(crate) b: Vec<f32>,
}

/// Dropout in a training forward: the masks' key and the share's first row in the batch.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Training {
    pub(crate) key: MaskKey,
    pub(crate) start: usize,
}

impl Cache {
    /// The last forward's output, `[rows, n_out]`.
    pub(crate) fn output(&self) -> &[f32] {
        self.outs.last().map_or(&[], Vec::as_slice)
    }
}

/// The input of op `i`: the previous op's output, skipping dropout ops that did not run, or
/// the model's input for the first.
fn input_of<'a>(
    plan: &Plan,
    i: usize,
    train: bool,
    x: &'a [f32],
    padded: &'a [f32],
    outs: &'a [Vec<f32>],
) -> &'a [f32] {
    let mut j = i;
    while j > 0 {
        j -= 1;
        if train || !matches!(plan.ops[j], Op::Dropout { .. }) {
            return &outs[j];
        }
    }
    if matches!(plan.ops.first(), Some(Op::Conv { .. })) {
        padded
    } else {
        x
    }
}

/// Where a forward pass starts and how it runs.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Span<'a> {
    /// The first op to run: 0 for the whole plan (`x` the windows), else `x` is the output of
    /// op `first - 1` for these rows.
    pub(crate) first: usize,
    /// One past the last op to run.
    pub(crate) end: usize,
    /// Threads a product may split its columns over (1: this thread only; see
    /// [`PackedLayer::split`]).
    pub(crate) threads: usize,
    /// Inference: the layers' weights prepared once ([`super::HostBaseline`]), by layer;
    /// `None` where a layer runs on its plan weight through `gemm` (always in training, whose
    /// weights change every step).
    pub(crate) prepared: &'a [Option<Prepared>],
}

/// A layer's weight prepared once for inference.
#[derive(Debug, Clone)]
pub(crate) enum Prepared {
    /// A fully connected layer's, packed.
    Linear(PackedLayer),
    /// A convolution's, in the Winograd domain.
    Conv(WinogradConv),
}

/// A fully connected layer's weight packed for inference.
#[derive(Debug, Clone)]
pub(crate) struct PackedLayer {
    pub(crate) w: PackedWeight,
    /// Whether its columns are split over two threads where the span has them: worth it only
    /// for a weight whose product outlasts a Rayon join (about 30 us here).
    pub(crate) split: bool,
}

/// Runs `plan` on `rows` windows `x` (`[rows, history, width]` row-major); with `train`, dropout
/// draws its masks. The output is [`Cache::output`].
pub(crate) fn forward(
    plan: &Plan,
    cache: &mut Cache,
    x: &[f32],
    rows: usize,
    train: Option<Training>,
) {
    let span = Span {
        first: 0,
        end: plan.ops.len(),
        threads: 1,
        prepared: &[],
    };
    forward_span(plan, cache, x, rows, train, span);
}

/// Runs ops `span.first .. span.end` of `plan` (see [`Span`]).
pub(crate) fn forward_span(
    plan: &Plan,
    cache: &mut Cache,
    x: &[f32],
    rows: usize,
    train: Option<Training>,
    span: Span<'_>,
) {
    let n = plan.ops.len();
    cache.outs.resize_with(n, Vec::new);
    cache.masks.resize_with(n, Vec::new);
    cache.args.resize_with(n, Vec::new);
    if span.first == 0 && matches!(plan.ops.first(), Some(Op::Conv { .. })) {
        ops::pad_input(x, rows, plan.history, plan.width, &mut cache.input);
    }
    for i in span.first..span.end {
        let (done, rest) = cache.outs.split_at_mut(i);
        let out = &mut rest[0];
        let input = if i == span.first && i > 0 {
            x
        } else {
            input_of(plan, i, train.is_some(), x, &cache.input, done)
        };
        match plan.ops[i] {
            Op::Conv { layer, steps } => {
                let Shape::Conv { c_in, c_out } = plan.layers[layer].shape else {
                    unreachable!("checked by Plan::chain")
                };
                match span.prepared.get(layer) {
                    Some(Some(Prepared::Conv(conv))) => {
                        conv.forward(input, rows, steps, plan.bias(layer), out, &mut cache.tiles);
                    }
                    _ => ops::conv_relu_forward(
                        input,
                        rows,
                        steps,
                        c_in,
                        plan.weight(layer),
                        plan.bias(layer),
                        c_out,
                        out,
                    ),
                }
            }
            Op::Dropout { site } => match train {
                Some(t) if plan.dropout > 0.0 => {
                    ops::dropout_forward(
                        input,
                        rows,
                        t.start,
                        site,
                        plan.dropout,
                        t.key,
                        &mut cache.masks[i],
                        out,
                    );
                }
                Some(_) => {
                    out.clear();
                    out.extend_from_slice(input);
                    cache.masks[i].clear();
                    cache.masks[i].resize(input.len(), 1.0);
                }
                None => {
                    // Skipped: the next op reads this op's input. At a span's end, pass it on.
                    if i + 1 == span.end {
                        out.clear();
                        out.extend_from_slice(input);
                    }
                }
            },
            Op::Pool {
                steps,
                channels,
                pad_out,
            } => {
                ops::pool_forward(
                    input,
                    rows,
                    steps,
                    channels,
                    pad_out,
                    out,
                    &mut cache.args[i],
                );
            }
            Op::Flatten { steps, channels } => {
                ops::transpose_samples(input, rows, steps, channels, out)
            }
            Op::Linear { layer, act } => {
                let d_out = plan.layers[layer].shape.d_out();
                let (w, b) = (plan.weight(layer), plan.bias(layer));
                // Many rows of a small weight: `gemm`'s own packing pays off again.
                let packed = match span.prepared.get(layer) {
                    Some(Some(Prepared::Linear(p))) => Some(p),
                    _ => None,
                };
                match packed.filter(|p| p.split || rows < ops::FEW_ROWS) {
                    Some(p) => ops::linear_forward_packed(
                        input,
                        rows,
                        &p.w,
                        b,
                        p.split && span.threads > 1,
                        out,
                        &mut cache.halves,
                    ),
                    None => ops::linear_forward(input, rows, w, b, d_out, out),
                }
                match act {
                    Act::None => {}
                    Act::Relu => crate::kernel::relu_inplace(out),
                    Act::Elu => ops::elu_inplace(out),
                }
            }
        }
    }
}

/// The output of op `i` of the last forward (what a span ending at `i + 1` leaves).
pub(crate) fn output_of(cache: &Cache, i: usize) -> &[f32] {
    &cache.outs[i]
}

/// The backward of the last training [`forward`] from the output's gradient (what
/// [`loss_and_grad`] left in the cache): every layer's gradients into `grads`.
pub(crate) fn backward(
    plan: &Plan,
    cache: &mut Cache,
    grads: &mut [LayerGrad],
    x: &[f32],
    rows: usize,
) {
    let Cache {
        input: padded,
        outs,
        masks,
        args,
        grad,
        scratch,
        dcol,
        ..
    } = cache;
    for i in (0..plan.ops.len()).rev() {
        let input = input_of(plan, i, true, x, padded, outs);
        match plan.ops[i] {
            Op::Conv { layer, steps } => {
                let Shape::Conv { c_in, c_out } = plan.layers[layer].shape else {
                    unreachable!("checked by Plan::chain")
                };
                let g = &mut grads[layer];
                g.w.resize(3 * c_in * c_out, 0.0);
                g.b.resize(c_out, 0.0);
                let dx = (i > 0).then_some((&mut *scratch, &mut *dcol));
                ops::conv_relu_backward(
                    input,
                    &outs[i],
                    grad,
                    rows,
                    steps,
                    c_in,
                    plan.weight(layer),
                    c_out,
                    &mut g.w,
                    &mut g.b,
                    dx,
                );
                std::mem::swap(grad, scratch);
            }
            Op::Dropout { .. } => ops::dropout_backward(grad, &masks[i]),
            Op::Pool {
                steps,
                channels,
                pad_out,
            } => {
                ops::pool_backward(grad, &args[i], rows, steps, channels, pad_out, scratch);
                std::mem::swap(grad, scratch);
            }
            Op::Flatten { steps, channels } => {
                ops::transpose_samples(grad, rows, channels, steps, scratch);
                std::mem::swap(grad, scratch);
            }
            Op::Linear { layer, act } => {
                match act {
                    Act::None => {}
                    Act::Relu => ops::relu_grad(grad, &outs[i]),
                    Act::Elu => ops::elu_grad(grad, &outs[i]),
                }
                let (d_in, d_out) = plan.layers[layer].shape.weight_dims();
                let g = &mut grads[layer];
                g.w.resize(d_in * d_out, 0.0);
                g.b.resize(d_out, 0.0);
                let dx = (i > 0).then_some((&mut *scratch, &mut *dcol));
                ops::linear_backward(
                    input,
                    grad,
                    rows,
                    plan.weight(layer),
                    d_out,
                    &mut g.w,
                    &mut g.b,
                    dx,
                );
                std::mem::swap(grad, scratch);
            }
        }
    }
}

/// Target values per sample of `task` for a plan's output.
pub(crate) fn target_width(plan: &Plan, task: Task) -> usize {
    match (plan.output, task) {
        (Output::States { feet }, _) => feet,
        (Output::Values, Task::Contact) => plan.n_out / 2,
        (Output::Values, _) => plan.n_out,
    }
}

/// The task loss of the last forward's output against `targets` (`[rows, target_width]`), as
/// [`crate::task_loss`] computes it for the baselines, and its gradient into the cache:
///
/// - the CNNs' contact states: cross-entropy of the state whose bit `f` is foot `f`'s label,
///   mean over samples;
/// - an MLP's contact pairs: cross-entropy per foot over its logit pair, mean over feet and
///   samples;
/// - forces and momentum: the mean squared error over every value.
///
/// # Errors
/// [`ModelError::Spec`] for a contact label that names no state (not 0 or 1).
pub(crate) fn loss_and_grad(
    plan: &Plan,
    cache: &mut Cache,
    task: Task,
    targets: &[f32],
    rows: usize,
) -> Result<f32, ModelError> {
    let pred = cache.outs.last().map_or(&[][..], Vec::as_slice);
    loss_of(plan, pred, task, targets, rows, &mut cache.grad)
}

/// [`loss_and_grad`] of the predictions `pred` (`[rows, n_out]`), the gradient into `grad`.
pub(crate) fn loss_of(
    plan: &Plan,
    pred: &[f32],
    task: Task,
    targets: &[f32],
    rows: usize,
    grad: &mut Vec<f32>,
) -> Result<f32, ModelError> {
    let n = plan.n_out;
    grad.clear();
    grad.resize(rows * n, 0.0);
    match (plan.output, task) {
        (Output::States { feet }, _) => {
            let mut total = 0f32;
            let scale = 1.0 / rows as f32;
            for ((z, y), g) in pred
                .chunks_exact(n)
                .zip(targets.chunks_exact(feet))
                .zip(grad.chunks_exact_mut(n))
            {
                let state: f32 = y
                    .iter()
                    .enumerate()
                    .map(|(f, v)| v * (1u32 << f) as f32)
                    .sum();
                let state = state.round();
                if !(0.0..n as f32).contains(&state) {
                    return Err(ModelError::Spec(format!(
                        "contact labels {y:?} name no contact state of {feet} feet"
                    )));
                }
                let s = state as usize;
                let lse = softmax_into(z, g);
                total -= z[s] - lse;
                g[s] -= 1.0;
                for gj in g.iter_mut() {
                    *gj *= scale;
                }
            }
            Ok(total / rows as f32)
        }
        (Output::Values, Task::Contact) => {
            let pairs = rows * n / 2;
            let scale = 1.0 / pairs as f32;
            let mut total = 0f32;
            for ((z, &y), g) in pred
                .chunks_exact(2)
                .zip(targets)
                .zip(grad.chunks_exact_mut(2))
            {
                let onehot = [1.0 - y, y];
                let m = z[0].max(z[1]);
                let lse = m + ((z[0] - m).exp() + (z[1] - m).exp()).ln();
                total -= onehot[0] * (z[0] - lse) + onehot[1] * (z[1] - lse);
                let sum = onehot[0] + onehot[1];
                for j in 0..2 {
                    g[j] = ((z[j] - lse).exp() * sum - onehot[j]) * scale;
                }
            }
            Ok(total * scale)
        }
        (Output::Values, _) => {
            let count = (rows * n) as f32;
            let mut total = 0f32;
            for ((p, t), g) in pred.iter().zip(targets).zip(grad.iter_mut()) {
                let d = p - t;
                total += d * d;
                *g = 2.0 * d / count;
            }
            Ok(total / count)
        }
    }
}

/// The softmax of `z` written into `out`; returns `log sum exp z`.
fn softmax_into(z: &[f32], out: &mut [f32]) -> f32 {
    let m = z.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let mut sum = 0f32;
    for (o, &v) in out.iter_mut().zip(z) {
        *o = (v - m).exp();
        sum += *o;
    }
    for o in out.iter_mut() {
        *o /= sum;
    }
    m + sum.ln()
}
