//! A baseline lowered into an ONNX graph: one more executor of its host plan
//! ([`crate::baselines::host`]), reading the same dense tensors the host path runs (an
//! equivariant layer's as assembled from its basis coefficients), so that the file computes
//! what `predict` computes.
//!
//! The graph, in order: the run's input standardisation (history-1 runs), the per-window
//! normalisation (shared with the graph networks' lowering), then the plan's ops on
//! `[batch, channels, steps]` tensors (ONNX's `Conv` and `MaxPool` layout): `Conv` (kernel 3,
//! padding 1) and `Relu`, `MaxPool` of 2, the flatten (channel-major for the CNN, as Burn's
//! reshape; time-major for the ECNN), `MatMul` + `Add` with `Relu` or `Elu`; dropout is the
//! identity at inference. Outputs:
//!
//! - the MLPs: the physical values, through the inverse of the run's target standardisation;
//! - the CNNs: per foot the pair `[log P(no contact), log P(contact)]`, the logarithms of the
//!   marginals of the contact-state softmax (`Softmax`, a constant `[2^feet, 2 feet]` 0/1 matrix,
//!   `Log`, the marginal floored at 1e-30). A softmax of the pair is the foot's probability, the one `predict` reports, and
//!   the file keeps the graph networks' output layout (two logits per foot).

use super::builder::Builder;
use super::ir::AttrValue;
use super::lower::{standardize, unstandardize, window_norm, OUTPUT};
use crate::baselines::host::plan::{Act, Op, Output, Plan, Shape, TAPS};
use crate::hgnn::encoder::InputEncoder;
use crate::spec::WindowNorm;
use crate::standardize::Standardizer;

/// Builds the nodes from the input (`[batch, history, width]`) to `OUTPUT` (`[batch, n_out]`:
/// the values, or two log-marginals per foot). The standardisers must fit (the caller checks).
pub(crate) fn lower_baseline(
    b: &mut Builder,
    plan: &Plan,
    enc: &InputEncoder,
    inputs: Option<&Standardizer>,
    targets: Option<&Standardizer>,
) {
    let (history, width) = (plan.history, plan.width);
    let mut x = super::lower::INPUT.to_string();
    if let Some(s) = inputs {
        x = standardize(b, &x, s);
    }
    if enc.window_norm != WindowNorm::None && history > 0 && width > 0 {
        x = window_norm(b, &x, enc);
    }
    // The trunk runs on [batch, channels, steps]; the fully connected layers on [batch, d].
    let mut trunk = matches!(plan.ops.first(), Some(Op::Conv { .. }));
    x = if trunk {
        b.op(
            "Transpose",
            &[&x],
            vec![("perm", AttrValue::Ints(vec![0, 2, 1]))],
        )
    } else {
        b.reshape(&x, &[0, (history * width) as i64])
    };
    for op in &plan.ops {
        match *op {
            Op::Conv { layer, .. } => {
                let Shape::Conv { c_in, c_out } = plan.layers[layer].shape else {
                    continue;
                };
                // im2col [TAPS * c_in, c_out] to ONNX's [c_out, c_in, TAPS].
                let dense = plan.weight(layer);
                let mut w = vec![0.0f32; c_out * c_in * TAPS];
                for k in 0..TAPS {
                    for c in 0..c_in {
                        for o in 0..c_out {
                            w[(o * c_in + c) * TAPS + k] = dense[(k * c_in + c) * c_out + o];
                        }
                    }
                }
                let w = b.constant("conv_w", &[c_out, c_in, TAPS], w);
                let bias = b.constant("conv_b", &[c_out], plan.bias(layer).to_vec());
                let y = b.op(
                    "Conv",
                    &[&x, &w, &bias],
                    vec![
                        ("kernel_shape", AttrValue::Ints(vec![TAPS as i64])),
                        ("pads", AttrValue::Ints(vec![1, 1])),
                    ],
                );
                x = b.relu(&y);
            }
            Op::Dropout { .. } => {}
            Op::Pool { .. } => {
                x = b.op(
                    "MaxPool",
                    &[&x],
                    vec![
                        ("kernel_shape", AttrValue::Ints(vec![2])),
                        ("strides", AttrValue::Ints(vec![2])),
                    ],
                );
            }
            Op::Flatten { steps, channels } => {
                // [batch, channels, steps] row-major is Burn's channel-major flatten.
                x = b.reshape(&x, &[0, (channels * steps) as i64]);
                trunk = false;
            }
            Op::Linear { layer, act } => {
                if trunk {
                    // The ECNN's time-major flatten: [batch, steps, channels], then rows.
                    let t = b.op(
                        "Transpose",
                        &[&x],
                        vec![("perm", AttrValue::Ints(vec![0, 2, 1]))],
                    );
                    x = b.reshape(&t, &[0, -1]);
                    trunk = false;
                }
                let (d_in, d_out) = plan.layers[layer].shape.weight_dims();
                let w = b.constant("fc_w", &[d_in, d_out], plan.weight(layer).to_vec());
                let bias = b.constant("fc_b", &[d_out], plan.bias(layer).to_vec());
                let y = b.linear(&x, &w, &bias);
                x = match act {
                    Act::None => y,
                    Act::Relu => b.relu(&y),
                    Act::Elu => b.op("Elu", &[&y], Vec::new()),
                };
            }
        }
    }
    match plan.output {
        Output::Values => {
            if let Some(s) = targets {
                x = unstandardize(b, &x, s);
            }
        }
        Output::States { feet } => {
            let states = 1usize << feet;
            // Column 2f: states with foot f off; 2f + 1: with it on.
            let mut bits = vec![0.0f32; states * 2 * feet];
            for s in 0..states {
                for f in 0..feet {
                    bits[s * 2 * feet + 2 * f + (s >> f & 1)] = 1.0;
                }
            }
            let p = b.op("Softmax", &[&x], vec![("axis", AttrValue::Int(1))]);
            let bits = b.constant("state_bits", &[states, 2 * feet], bits);
            let marginal = b.matmul(&p, &bits);
            // A marginal that underflows gives -69, not -inf.
            let floor = b.scalar("marginal_floor", 1e-30);
            let marginal = b.binary("Max", &marginal, &floor);
            x = b.op("Log", &[&marginal], Vec::new());
        }
    }
    b.rename(&x, OUTPUT);
}
