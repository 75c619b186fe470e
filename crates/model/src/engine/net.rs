//! The network's weights on the host, and its forward and backward pass on one share of a batch,
//! executing the network's [`Plan`].

use super::gemm::{matmul, MatRef};
use super::linear::{add_column_sums, Grad, HostLinear};
use crate::error::ModelError;
use crate::hgnn::host::{DecoderMaps, HostWeights};
use crate::hgnn::model::MsHgnn;
use crate::hgnn::plan::{Activation, LayerPlan, Plan, ProductSide};
use crate::kernel::{add_inplace, fill_rows, relu_inplace};
use mshgnn_graph::{NodeType, PerType};
use std::sync::Arc;

/// One layer's steps with its relations' weights, and the per-step sums of their root weights and
/// biases to fill.
type RootSumJob<'a> = (
    (&'a LayerPlan, &'a Vec<crate::hgnn::host::RelationLinears>),
    &'a mut Vec<(Vec<f32>, Vec<f32>)>,
);

/// Values kept from the forward pass for the backward pass, and scratch buffers, reused from
/// step to step.
#[derive(Debug, Clone, Default)]
pub(crate) struct Cache {
    /// Node-major inputs per node type.
    x: [Vec<f32>; 3],
    /// `h` before layer `l` (`l = 0..=L`; `h[0]` is the encoder's output).
    h: Vec<[Vec<f32>; 3]>,
    /// Pre-activations `m_t` of every layer.
    m: Vec<[Vec<f32>; 3]>,
    /// Base MLP: pre-activation of its hidden layer, and the activation, per layer.
    u: Vec<Vec<f32>>,
    v: Vec<Vec<f32>>,
    /// `A_e h_src` per layer and relation (empty where `W_rel` is applied first).
    g: Vec<Vec<Vec<f32>>>,
    /// Decoder output rows, per-sample instances and the prediction.
    y: Vec<f32>,
    pub(crate) flat: Vec<f32>,
    pub(crate) pred: Vec<f32>,
    pub(crate) dflat: Vec<f32>,
    dy: Vec<f32>,
    dh: [Vec<f32>; 3],
    dh_in: [Vec<f32>; 3],
    dm: [Vec<f32>; 3],
    tmp: Vec<f32>,
    tmp2: Vec<f32>,
    grad_root: Vec<f32>,
    grad_bias: Vec<f32>,
}

/// An [`MsHgnn`]'s plan, weights and fixed maps, read out (shared by the workers of a pass).
#[derive(Debug, Clone)]
pub(crate) struct Net {
    pub(crate) plan: Arc<Plan>,
    pub(crate) maps: Arc<DecoderMaps>,
    weights: HostWeights,
    /// Per layer and step: `sum_e W_root_e` and `sum_e b_e` over the step's roots, summed once
    /// per step for all workers ([`sum_roots`](Self::sum_roots)).
    root_sum: Vec<Vec<(Vec<f32>, Vec<f32>)>>,
}

impl Net {
    /// Reads `model`'s plan, weights and fixed maps.
    pub(crate) fn read(model: &MsHgnn) -> Result<Self, ModelError> {
        let mut net = Self {
            plan: Arc::clone(&model.core.plan),
            maps: Arc::clone(&model.maps),
            weights: HostWeights::read(&model.core)?,
            root_sum: Vec::new(),
        };
        net.sum_roots(1);
        Ok(net)
    }

    /// Sums the root weights and relation biases of every step (after the weights change), the
    /// layers dealt out to `threads` threads.
    pub(crate) fn sum_roots(&mut self, threads: usize) {
        let layers = self.plan.layers.len();
        self.root_sum.resize_with(layers, Vec::new);
        let mut jobs: Vec<RootSumJob> = self
            .plan
            .layers
            .iter()
            .zip(&self.weights.layers)
            .zip(self.root_sum.iter_mut())
            .collect();
        let per = layers.div_ceil(threads.max(1)).max(1);
        let sum = |jobs: &mut [RootSumJob]| {
            for ((plan, convs), sums) in jobs {
                sums.resize_with(plan.steps.len(), Default::default);
                for (step, (ws, bs)) in plan.steps.iter().zip(sums.iter_mut()) {
                    ws.clear();
                    bs.clear();
                    for &e in &step.roots {
                        let conv = &convs[e];
                        if ws.is_empty() {
                            ws.extend_from_slice(&conv.root.w);
                            bs.extend_from_slice(&conv.rel.b);
                        } else {
                            add_inplace(ws, &conv.root.w);
                            add_inplace(bs, &conv.rel.b);
                        }
                    }
                }
            }
        };
        let mut chunks = jobs.chunks_mut(per);
        let mine = chunks.next();
        std::thread::scope(|scope| {
            for chunk in chunks {
                scope.spawn(move || sum(chunk));
            }
            if let Some(chunk) = mine {
                sum(chunk);
            }
        });
    }

    /// Reads `model`'s current weights (after an optimiser step).
    pub(crate) fn refresh(&mut self, model: &MsHgnn) -> Result<(), ModelError> {
        self.weights.refresh(&model.core)?;
        self.sum_roots(1);
        Ok(())
    }

    /// Every `Linear`, in slot order.
    pub(crate) fn linears(&self) -> impl Iterator<Item = &HostLinear> {
        self.weights.linears()
    }

    pub(crate) fn linears_mut(&mut self) -> impl Iterator<Item = &mut HostLinear> {
        self.weights.linears_mut()
    }

    /// The forward pass on one share of a batch (`inputs[t]`: `[batch, n_t, in_t]` row-major),
    /// keeping in `c` what the backward pass needs; ends with `c.flat` and `c.pred`.
    pub(crate) fn forward(&self, c: &mut Cache, inputs: [&[f32]; 3], batch: usize) {
        let (plan, w) = (&*self.plan, &self.weights);
        let (hid, layers) = (plan.hidden, plan.layers.len());
        c.h.resize_with(layers + 1, Default::default);
        c.m.resize_with(layers, Default::default);
        c.u.resize_with(layers, Default::default);
        c.v.resize_with(layers, Default::default);
        c.g.resize_with(layers, Default::default);
        for t in NodeType::ALL {
            let (n, i) = (plan.counts[t], t.index());
            swap_leading_axes(inputs[i], batch, n, plan.in_widths[t], &mut c.x[i]);
            if let (Some(enc), true) = (&w.encoders[t], plan.encoded[t]) {
                enc.forward(&c.x[i], n * batch, &mut c.h[0][i]);
                relu_inplace(&mut c.h[0][i]);
            }
        }
        for (l, (layer, convs)) in plan.layers.iter().zip(&w.layers).enumerate() {
            let (before, after) = c.h.split_at_mut(l + 1);
            let (h, out) = (&before[l], &mut after[0]);
            c.m[l].iter_mut().for_each(Vec::clear);
            c.g[l].resize_with(convs.len(), Vec::new);
            c.g[l].iter_mut().for_each(Vec::clear);
            let block = batch * hid;
            for (step, (ws, bs)) in layer.steps.iter().zip(&self.root_sum[l]) {
                // m_t = h_t (sum_e W_root_e) + sum_e b_e.
                let dst = step.dst.index();
                let rows = plan.counts[step.dst] * batch;
                let m = &mut c.m[l][dst];
                fill_rows(m, bs, rows);
                matmul(
                    m,
                    MatRef::new(&h[dst], rows, hid),
                    MatRef::new(ws, hid, hid),
                    true,
                );
                // m_t += W_rel_e (A_e h_src) on the side the plan says.
                for msg in &step.messages {
                    let (a, src) = (&msg.adjacency, msg.src.index());
                    let rel = &convs[msg.relation].rel;
                    match msg.side {
                        ProductSide::WeightFirst => {
                            c.tmp.resize(a.n_src() * block, 0.0);
                            matmul(
                                &mut c.tmp,
                                MatRef::new(&h[src], a.n_src() * batch, hid),
                                MatRef::new(&rel.w, hid, hid),
                                false,
                            );
                            a.apply(&c.tmp, block, &mut c.m[l][dst], true);
                        }
                        ProductSide::AggregateFirst => {
                            let g = &mut c.g[l][msg.relation];
                            g.resize(a.n_dst() * block, 0.0);
                            a.apply(&h[src], block, g, false);
                            matmul(
                                &mut c.m[l][dst],
                                MatRef::new(g, a.n_dst() * batch, hid),
                                MatRef::new(&rel.w, hid, hid),
                                true,
                            );
                        }
                    }
                }
            }
            // Activation (or the base MLP), then the residual.
            out.iter_mut().for_each(Vec::clear);
            for step in &layer.steps {
                let t = step.dst.index();
                let (m, o) = (&c.m[l][t], &mut out[t]);
                let rows = plan.counts[step.dst] * batch;
                match (step.activation, &w.base_mlp) {
                    (Activation::BaseMlp, Some([lin1, lin2])) => {
                        lin1.forward(m, rows, &mut c.u[l]);
                        c.v[l].clear();
                        c.v[l].extend(c.u[l].iter().map(|v| v.max(0.0)));
                        lin2.forward(&c.v[l], rows, o);
                    }
                    _ => o.extend(m.iter().map(|v| v.max(0.0))),
                }
                if step.residual {
                    add_inplace(o, &h[t]);
                }
            }
        }
        // Decoder: y = h_out W_dec + b, instances = y rho(g_p), prediction = instances pool.
        let maps = &*self.maps;
        let (p, width, n) = (maps.nodes, maps.node_width, maps.nodes * maps.node_width);
        w.decoder
            .forward(&c.h[layers][plan.out_node.index()], p * batch, &mut c.y);
        swap_leading_axes(&c.y, p, batch, width, &mut c.tmp);
        c.flat.resize(batch * n, 0.0);
        matmul(
            &mut c.flat,
            MatRef::new(&c.tmp, batch, n),
            MatRef::new(&maps.per_instance_t, n, n),
            false,
        );
        c.pred.resize(batch * maps.n_out, 0.0);
        matmul(
            &mut c.pred,
            MatRef::new(&c.flat, batch, n),
            MatRef::new(&maps.pool_t, n, maps.n_out),
            false,
        );
    }

    /// The backward pass of the last [`forward`](Self::forward) on `c`, from `dflat` (the loss's
    /// gradient with respect to `c.flat`), into `g` (one [`Grad`] per `Linear`, by slot).
    ///
    /// Only the plan's steps get gradients, as in Burn: the loss depends on nothing else.
    pub(crate) fn backward(&self, c: &mut Cache, g: &mut [Grad], dflat: &[f32], batch: usize) {
        let (plan, w, maps) = (&*self.plan, &self.weights, &*self.maps);
        let (hid, layers) = (plan.hidden, plan.layers.len());
        for g in g.iter_mut() {
            g.clear();
        }
        let (p, width, n) = (maps.nodes, maps.node_width, maps.nodes * maps.node_width);
        // Decoder.
        c.tmp.resize(batch * n, 0.0);
        matmul(
            &mut c.tmp,
            MatRef::new(dflat, batch, n),
            MatRef::new(&maps.per_instance_t, n, n).t(),
            false,
        );
        swap_leading_axes(&c.tmp, batch, p, width, &mut c.dy);
        let out = plan.out_node.index();
        w.decoder
            .accumulate_grads(&mut g[w.decoder.slot], &c.h[layers][out], &c.dy, p * batch);
        for t in NodeType::ALL {
            let (i, rows) = (t.index(), plan.counts[t] * batch);
            if i == out {
                w.decoder.backward_input(&c.dy, rows, &mut c.dh[i], false);
            } else {
                c.dh[i].clear();
                c.dh[i].resize(rows * hid, 0.0);
            }
        }
        for (l, (layer, convs)) in plan.layers.iter().zip(&w.layers).enumerate().rev() {
            let h = &c.h[l];
            // d m_t from d h_{l+1, t}.
            c.dm.iter_mut().for_each(Vec::clear);
            for step in &layer.steps {
                let t = step.dst.index();
                let (m, dm) = (&c.m[l][t], &mut c.dm[t]);
                let rows = plan.counts[step.dst] * batch;
                match (step.activation, &w.base_mlp) {
                    (Activation::BaseMlp, Some([lin1, lin2])) => {
                        lin2.accumulate_grads(&mut g[lin2.slot], &c.v[l], &c.dh[t], rows);
                        lin2.backward_input(&c.dh[t], rows, &mut c.tmp, false);
                        relu_mask(&mut c.tmp, &c.u[l]);
                        lin1.accumulate_grads(&mut g[lin1.slot], m, &c.tmp, rows);
                        lin1.backward_input(&c.tmp, rows, dm, false);
                    }
                    _ => dm.extend(c.dh[t].iter().zip(m).map(|(&d, &p)| relu_grad(d, p))),
                }
            }
            // d h_l: the residual's identity, the root products and the messages.
            let residual: PerType<bool> =
                PerType::from_fn(|t| plan.step(l, t).is_some_and(|s| s.residual));
            for t in NodeType::ALL {
                let dh_in = &mut c.dh_in[t.index()];
                dh_in.clear();
                if residual[t] {
                    // The identity passes d h_{l+1} on as it is; `dh` is not read again.
                    std::mem::swap(dh_in, &mut c.dh[t.index()]);
                } else {
                    dh_in.resize(plan.counts[t] * batch * hid, 0.0);
                }
            }
            for (step, (root_sum, _)) in layer.steps.iter().zip(&self.root_sum[l]) {
                let t = step.dst.index();
                let dm = &c.dm[t];
                let rows = plan.counts[step.dst] * batch;
                // Every W_root_e into t gets h_t^T dM_t, every relation bias sum_rows dM_t.
                c.grad_root.resize(hid * hid, 0.0);
                matmul(
                    &mut c.grad_root,
                    MatRef::new(&h[t], rows, hid).t(),
                    MatRef::new(dm, rows, hid),
                    false,
                );
                c.grad_bias.clear();
                c.grad_bias.resize(hid, 0.0);
                add_column_sums(&mut c.grad_bias, dm, hid);
                for &e in &step.roots {
                    g[convs[e].root.slot].add_weight(&c.grad_root);
                    add_inplace(g[convs[e].rel.slot].bias_sink(), &c.grad_bias);
                }
                matmul(
                    &mut c.dh_in[t],
                    MatRef::new(dm, rows, hid),
                    MatRef::new(root_sum, hid, hid).t(),
                    true,
                );
            }
            for step in &layer.steps {
                let dm = &c.dm[step.dst.index()];
                let block = batch * hid;
                for msg in &step.messages {
                    let (a, src) = (&msg.adjacency, msg.src.index());
                    let rel = &convs[msg.relation].rel;
                    match msg.side {
                        ProductSide::WeightFirst => {
                            // P = h_src W_rel, m += A P: dP = A^T dM.
                            let rows = a.n_src() * batch;
                            c.tmp.clear();
                            c.tmp.resize(rows * hid, 0.0);
                            a.apply_transposed(dm, block, &mut c.tmp);
                            let (gw, accumulate) = g[rel.slot].weight_sink();
                            matmul(
                                gw,
                                MatRef::new(&h[src], rows, hid).t(),
                                MatRef::new(&c.tmp, rows, hid),
                                accumulate,
                            );
                            rel.backward_input(&c.tmp, rows, &mut c.dh_in[src], true);
                        }
                        ProductSide::AggregateFirst => {
                            // G = A h_src, m += G W_rel: dG = dM W_rel^T.
                            let rows = a.n_dst() * batch;
                            let (gw, accumulate) = g[rel.slot].weight_sink();
                            matmul(
                                gw,
                                MatRef::new(&c.g[l][msg.relation], rows, hid).t(),
                                MatRef::new(dm, rows, hid),
                                accumulate,
                            );
                            rel.backward_input(dm, rows, &mut c.tmp2, false);
                            a.apply_transposed(&c.tmp2, block, &mut c.dh_in[src]);
                        }
                    }
                }
            }
            std::mem::swap(&mut c.dh, &mut c.dh_in);
        }
        // Encoders: h_0 = ReLU(x W + b), for the types the first layer reads.
        for t in NodeType::ALL {
            if let (Some(enc), true) = (&w.encoders[t], plan.encoded[t]) {
                let (i, rows) = (t.index(), plan.counts[t] * batch);
                relu_mask(&mut c.dh[i], &c.h[0][i]);
                enc.accumulate_grads(&mut g[enc.slot], &c.x[i], &c.dh[i], rows);
            }
        }
        for g in g.iter_mut() {
            g.settle();
        }
    }
}

/// `out` becomes `x` (`[d0, d1, w]` row-major) with its first two axes swapped (`[d1, d0, w]`):
/// batch-major `[batch, n, w]` to node-major rows `[n * batch, w]` and back.
fn swap_leading_axes(x: &[f32], d0: usize, d1: usize, w: usize, out: &mut Vec<f32>) {
    out.clear();
    out.resize(d0 * d1 * w, 0.0);
    for i in 0..d0 {
        for j in 0..d1 {
            out[(j * d0 + i) * w..(j * d0 + i + 1) * w]
                .copy_from_slice(&x[(i * d1 + j) * w..(i * d1 + j + 1) * w]);
        }
    }
}

/// `d[i] = 0` where `pre[i] <= 0` (the ReLU's derivative; `pre` may be the pre-activation or the
/// activation itself).
fn relu_mask(d: &mut [f32], pre: &[f32]) {
    for (d, &p) in d.iter_mut().zip(pre) {
        *d = relu_grad(*d, p);
    }
}

/// `d` through the ReLU at `pre`: a select, not a branch, so that the loops vectorise.
#[inline]
fn relu_grad(d: f32, pre: f32) -> f32 {
    if pre <= 0.0 {
        0.0
    } else {
        d
    }
}
