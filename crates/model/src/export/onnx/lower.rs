//! The frozen network lowered into an ONNX graph: one more executor of the [`Plan`], reading
//! the folded weights of [`FrozenNet`](crate::FrozenNet) (`frozen::Folded`), so that every
//! decision (summed roots, product sides, liveness, activation, residual, the composed decoder)
//! is the one the frozen path runs.
//!
//! Tensors are sample-major, `[batch, nodes, H]` per node type (the frozen path is node-major;
//! the sums are the same), so that the batch dimension stays the leading, dynamic one. The graph,
//! in order:
//!
//! 1. the run's input [`Standardizer`] (history-1 runs): `(x - mean) / scale`;
//! 2. the per-window normalisation (docs/architecture.md; `hgnn/normalize.rs`): centre every
//!    column over the window, divide joint scalars by their own Bessel std and each 3-vector by
//!    one shared factor; a column of zero spread becomes 0;
//! 3. the morphological encoder (paper, step 6, `rho(g_p)^-1` per node): per node type a constant
//!    `[nodes * channels, width]` matrix applied to every time step, then the encoder `Linear` and
//!    ReLU; a type that reads no channel gets its constant input, broadcast over the batch;
//! 4. each layer's steps (paper, Methodology; `hgnn/plan.rs`):
//!    `m_t = h_t (sum_e W_root_e) + sum_e b_e + sum_e A_e h_src W_rel_e`, the product on the side
//!    the plan chose, `A_e` a constant `[n_dst, n_src]` matrix; then ReLU or the base MLP, and the
//!    residual, for every step of the layer from the layer's input;
//! 5. the folded decoder: `c + sum_p h_out[p] D_p` as one product over `[batch, nodes * H]`;
//! 6. the inverse of the run's target [`Standardizer`] (momentum runs), so the outputs are in
//!    physical units.

use super::builder::Builder;
use super::ir::AttrValue;
use crate::channels::ChannelKind;
use crate::frozen::Folded;
use crate::hgnn::encoder::InputEncoder;
use crate::hgnn::plan::{Activation, ProductSide};
use crate::spec::WindowNorm;
use crate::standardize::Standardizer;
use mshgnn_graph::{NodeType, PerType};

/// The graph's input and output names.
pub(crate) const INPUT: &str = "windows";
pub(crate) const OUTPUT: &str = "prediction";

/// Builds the nodes from `INPUT` (`[batch, history, width]`) to `OUTPUT` (`[batch, n_out]`).
/// The standardisers must fit (`width` and `n_out` columns; the caller checks).
pub(crate) fn lower(
    b: &mut Builder,
    net: &Folded,
    inputs: Option<&Standardizer>,
    targets: Option<&Standardizer>,
) {
    let plan = net.plan();
    let enc = net.input_encoder();
    let (history, width) = (enc.history, enc.layout.width);
    let mut x = INPUT.to_string();
    if let Some(s) = inputs {
        x = standardize(b, &x, s);
    }
    if enc.window_norm != WindowNorm::None && history > 0 && width > 0 {
        x = window_norm(b, &x, enc);
    }
    // [batch, width, history]: a time step's columns on the axis the encoder matrices contract.
    let xt = b.op(
        "Transpose",
        &[&x],
        vec![("perm", AttrValue::Ints(vec![0, 2, 1]))],
    );
    let shape = b.op("Shape", &[&x], Vec::new());
    let (start, end) = (b.ints("start", &[0]), b.ints("end", &[1]));
    let batch = b.op("Slice", &[&shape, &start, &end], Vec::new());
    let hid = plan.hidden;
    let mut h: PerType<Option<String>> = PerType::default();
    for t in NodeType::ALL {
        let Some(lin) = net.encoder_linear(t) else {
            continue;
        };
        let te = &enc.types[t.index()];
        let n = te.nodes;
        let input = if te.per_node == 0 {
            let c: Vec<f32> = (0..n).flat_map(|_| te.constant.iter().copied()).collect();
            let c = b.constant("constant_input", &[1, n, te.constant.len()], c);
            let rest = b.ints("node_shape", &[n as i64, te.constant.len() as i64]);
            let full = b.op(
                "Concat",
                &[&batch, &rest],
                vec![("axis", AttrValue::Int(0))],
            );
            b.op("Expand", &[&c, &full], Vec::new())
        } else {
            // E[n * per_node + c, col]: the coefficients of node n's channel c.
            let mut e = vec![0.0f32; te.rows.len() * width];
            for (r, row) in te.rows.iter().enumerate() {
                for &(col, k) in row {
                    e[r * width + col] += k;
                }
            }
            let e = b.constant("encoder_map", &[te.rows.len(), width], e);
            // [batch, nodes * per_node, history], then channel-major within a node (c * H + t).
            let y = b.matmul(&e, &xt);
            b.reshape(&y, &[0, n as i64, (te.per_node * history) as i64])
        };
        let w = b.constant("encoder_w", &[lin.d_in, lin.d_out], lin.w);
        let bias = b.constant("encoder_b", &[lin.d_out], lin.b);
        let y = b.linear(&input, &w, &bias);
        h[t] = Some(b.relu(&y));
    }
    for (l, layer) in plan.layers.iter().enumerate() {
        // Phase 1: every step's pre-activation from the layer's input features.
        let mut pre = Vec::with_capacity(layer.steps.len());
        for (s, step) in layer.steps.iter().enumerate() {
            let (root, rels) = net.step_weights(l, s);
            let t = step.dst;
            let own = feature(&h, t);
            let w = b.constant("root_w", &[hid, hid], root.w);
            let bias = b.constant("root_b", &[hid], root.b);
            let mut m = b.linear(&own, &w, &bias);
            for (msg, w_rel) in step.messages.iter().zip(rels) {
                let a = &msg.adjacency;
                let mut dense = vec![0.0f32; a.n_dst() * a.n_src()];
                for (i, row) in a.rows().iter().enumerate() {
                    for &(j, v) in row {
                        dense[i * a.n_src() + j] = v;
                    }
                }
                let a = b.constant("adjacency", &[a.n_dst(), a.n_src()], dense);
                let w = b.constant("rel_w", &[hid, hid], w_rel);
                let src = feature(&h, msg.src);
                let message = match msg.side {
                    ProductSide::WeightFirst => {
                        let hw = b.matmul(&src, &w);
                        b.matmul(&a, &hw)
                    }
                    ProductSide::AggregateFirst => {
                        let ah = b.matmul(&a, &src);
                        b.matmul(&ah, &w)
                    }
                };
                m = b.add(&m, &message);
            }
            pre.push(m);
        }
        // Phase 2: activation and residual; then the layer's outputs replace its inputs.
        let mut next = h.clone();
        for (step, m) in layer.steps.iter().zip(pre) {
            let t = step.dst;
            let mut out = match (step.activation, net.base_mlp_linears()) {
                (Activation::BaseMlp, Some((l1, l2))) => {
                    let (w1, b1) = (
                        b.constant("mlp1_w", &[hid, hid], l1.w),
                        b.constant("mlp1_b", &[hid], l1.b),
                    );
                    let (w2, b2) = (
                        b.constant("mlp2_w", &[hid, hid], l2.w),
                        b.constant("mlp2_b", &[hid], l2.b),
                    );
                    let y = b.linear(&m, &w1, &b1);
                    let y = b.relu(&y);
                    b.linear(&y, &w2, &b2)
                }
                _ => b.relu(&m),
            };
            if step.residual {
                out = b.add(&out, &feature(&h, t));
            }
            next[t] = Some(out);
        }
        h = next;
    }
    let (decoder, bias) = net.decoder_matrices();
    let n_nodes = decoder.len();
    let n_out = bias.len();
    let stacked: Vec<f32> = decoder.into_iter().flatten().collect();
    let d = b.constant("decoder_w", &[n_nodes * hid, n_out], stacked);
    let c = b.constant("decoder_b", &[n_out], bias.to_vec());
    let flat = b.reshape(&feature(&h, plan.out_node), &[0, (n_nodes * hid) as i64]);
    let mut y = b.linear(&flat, &d, &c);
    if let Some(s) = targets {
        y = unstandardize(b, &y, s);
    }
    b.rename(&y, OUTPUT);
}

/// The features of type `t` so far. The plan computes a type only from types it computed
/// before (its reads), so a missing one is a bug of the plan, not of user data.
fn feature(h: &PerType<Option<String>>, t: NodeType) -> String {
    h[t].clone()
        .unwrap_or_else(|| unreachable!("the plan reads node type {t:?} before computing it"))
}

fn f32s(v: &[f64]) -> Vec<f32> {
    v.iter().map(|&x| x as f32).collect()
}

/// `(x - mean) / scale` per column.
pub(crate) fn standardize(b: &mut Builder, x: &str, s: &Standardizer) -> String {
    let n = s.mean.len();
    let mean = b.constant("input_mean", &[n], f32s(&s.mean));
    let scale = b.constant("input_scale", &[n], f32s(&s.scale));
    let d = b.binary("Sub", x, &mean);
    b.binary("Div", &d, &scale)
}

/// `x * scale + mean` per column: back to physical units.
pub(crate) fn unstandardize(b: &mut Builder, y: &str, s: &Standardizer) -> String {
    let n = s.mean.len();
    let mean = b.constant("target_mean", &[n], f32s(&s.mean));
    let scale = b.constant("target_scale", &[n], f32s(&s.scale));
    let y = b.binary("Mul", y, &scale);
    b.add(&y, &mean)
}

/// The per-window normalisation of `hgnn/normalize.rs` on `[batch, history, width]`.
///
/// The squared deviations are summed over the window per column, then over each group that
/// shares one factor by a constant `[width, width]` matrix `S` (`S[c', c] = 1` when columns `c'`
/// and `c` share a factor; the identity on joint scalars, and on everything under per-channel
/// normalisation), so `std = sqrt(sum / (history - 1))` (at least 1 in the denominator).
pub(crate) fn window_norm(b: &mut Builder, x: &str, enc: &InputEncoder) -> String {
    let (layout, history, mode) = (&enc.layout, enc.history, enc.window_norm);
    let w = layout.width;
    let mut share = vec![0.0f32; w * w];
    let mut inside = vec![false; w];
    for (start, size, kind) in layout.groups() {
        let joint_like = kind == ChannelKind::JointScalar || mode == WindowNorm::PerChannel;
        inside[start..start + size].fill(true);
        for c in start..start + size {
            if joint_like {
                share[c * w + c] = 1.0;
            } else {
                for c2 in start..start + size {
                    share[c2 * w + c] = 1.0;
                }
            }
        }
    }
    let axes = || {
        vec![
            ("axes", AttrValue::Ints(vec![1])),
            ("keepdims", AttrValue::Int(1)),
        ]
    };
    let mut mean = b.op("ReduceMean", &[x], axes());
    let d = b.binary("Sub", x, &mean);
    let sq = b.op("ReduceSumSquare", &[&d], axes());
    let share = b.constant("norm_share", &[w, w], share);
    let sq = b.matmul(&sq, &share);
    let denom = b.scalar("norm_denom", (history.max(2) - 1) as f32);
    let var = b.binary("Div", &sq, &denom);
    let std = b.op("Sqrt", &[&var], Vec::new());
    let zero = b.scalar("zero", 0.0);
    let positive = b.binary("Greater", &std, &zero);
    let recip = b.op("Reciprocal", &[&std], Vec::new());
    let mut inv = b.op("Where", &[&positive, &recip, &zero], Vec::new());
    let mut d = d;
    if inside.iter().any(|i| !i) {
        // Columns outside every group keep their values: mean 0, factor 1.
        let keep: Vec<f32> = inside.iter().map(|&i| f32::from(u8::from(i))).collect();
        let pass: Vec<f32> = keep.iter().map(|k| 1.0 - k).collect();
        let keep = b.constant("norm_inside", &[w], keep);
        let pass = b.constant("norm_outside", &[w], pass);
        mean = b.binary("Mul", &mean, &keep);
        d = b.binary("Sub", x, &mean);
        let scaled = b.binary("Mul", &inv, &keep);
        inv = b.add(&scaled, &pass);
    }
    let y = b.binary("Mul", &d, &inv);
    // A zero factor gives 0 even where `x - mean` is not finite, as the frozen path does.
    let none = b.binary("Equal", &inv, &zero);
    b.op("Where", &[&none, &zero, &y], Vec::new())
}
