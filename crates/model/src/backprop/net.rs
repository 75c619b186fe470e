//! The network's weights on the host, and its forward and backward pass on one share of a batch.

// Loops over the three node types index several parallel per-type arrays at once.
#![allow(clippy::needless_range_loop)]

use super::gemm::{matmul, MatRef};
use super::linear::{add_column_sums, Grad, HostLinear};
use crate::dense::read_host;
use crate::error::ModelError;
use crate::kernel::{add_inplace, fill_rows, relu_inplace};
use crate::liveness::live_outputs;
use crate::model::MsHgnn;
use crate::reference::{read_relations, RelationWeights};
use crate::sparse::SparseRows;
use mshgnn_graph::NodeType;

/// One layer's relations and the per-node-type sums of their root weights and biases to fill.
type RootSumJob<'a> = (
    &'a Vec<Conv>,
    (&'a mut [Vec<f32>; 3], &'a mut [Vec<f32>; 3]),
);

/// One relation's two `Linear`s.
pub(crate) type Conv = RelationWeights<HostLinear>;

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

/// An [`MsHgnn`]'s weights and fixed maps, read out (shared by the workers of a pass).
#[derive(Debug, Clone)]
pub(crate) struct Net {
    pub(crate) counts: [usize; 3],
    pub(crate) in_widths: [usize; 3],
    hidden: usize,
    residual: bool,
    pub(crate) out_node: usize,
    encoders: [Option<HostLinear>; 3],
    layers: Vec<Vec<Conv>>,
    mlp: Option<[HostLinear; 2]>,
    decoder: HostLinear,
    adjacency: Vec<SparseRows>,
    rel_src: Vec<usize>,
    rel_dst: Vec<usize>,
    per_instance_t: Vec<f32>,
    pub(crate) pool_t: Vec<f32>,
    pub(crate) nodes: usize,
    pub(crate) node_width: usize,
    pub(crate) n_out: usize,
    /// Per layer, the node types whose outputs reach the decoder ([`crate::liveness`]): the
    /// forward pass computes only those.
    live: Vec<[bool; 3]>,
    /// `sum_e W_root_e` and `sum_e b_e` over the relations into each node type, per layer (empty
    /// for a type nothing flows into): summed once per step for all workers
    /// ([`sum_roots`](Self::sum_roots)).
    root_sum: Vec<[Vec<f32>; 3]>,
    bias_sum: Vec<[Vec<f32>; 3]>,
}

impl Net {
    /// Reads `model`'s weights and fixed maps; every `Linear` gets its slot, in
    /// [`linears`](Self::linears) order.
    pub(crate) fn read(model: &MsHgnn) -> Result<Self, ModelError> {
        let core = &model.core;
        let mut encoders: [Option<HostLinear>; 3] = Default::default();
        for (slot, lin) in encoders.iter_mut().zip(&core.encoders) {
            *slot = lin.as_ref().map(HostLinear::read).transpose()?;
        }
        let layers = read_relations(core, HostLinear::read)?;
        let mlp = match &core.base_mlp {
            Some(m) => Some([HostLinear::read(&m.lin1)?, HostLinear::read(&m.lin2)?]),
            None => None,
        };
        let adjacency = core
            .adjacency
            .iter()
            .zip(core.rel_src.iter().zip(&core.rel_dst))
            .map(|(a, (&s, &d))| {
                Ok(SparseRows::from_dense(
                    &read_host(a.clone())?,
                    core.counts[d],
                    core.counts[s],
                ))
            })
            .collect::<Result<Vec<_>, ModelError>>()?;
        let pool_t = read_host(model.pool_t.clone())?;
        let n = model.nodes * model.node_width;
        let mut net = Self {
            counts: core.counts,
            in_widths: core.in_widths,
            hidden: core.hidden,
            residual: core.residual,
            out_node: core.out_node,
            encoders,
            layers,
            mlp,
            decoder: HostLinear::read(&core.decoder)?,
            adjacency,
            live: live_outputs(
                &core.rel_src,
                &core.rel_dst,
                core.layers.len(),
                core.out_node,
            ),
            root_sum: Vec::new(),
            bias_sum: Vec::new(),
            rel_src: core.rel_src.clone(),
            rel_dst: core.rel_dst.clone(),
            per_instance_t: read_host(model.per_instance_t.clone())?,
            n_out: pool_t.len() / n.max(1),
            pool_t,
            nodes: model.nodes,
            node_width: model.node_width,
        };
        for (i, lin) in net.linears_mut().enumerate() {
            lin.slot = i;
        }
        net.sum_roots(1);
        Ok(net)
    }

    /// Sums the root weights and relation biases into each node type (after the weights change),
    /// the layers dealt out to `threads` threads.
    pub(crate) fn sum_roots(&mut self, threads: usize) {
        let layers = self.layers.len();
        self.root_sum.resize_with(layers, Default::default);
        self.bias_sum.resize_with(layers, Default::default);
        let rel_dst = &self.rel_dst;
        let mut jobs: Vec<_> = self
            .layers
            .iter()
            .zip(self.root_sum.iter_mut().zip(self.bias_sum.iter_mut()))
            .collect();
        let per = layers.div_ceil(threads.max(1)).max(1);
        let sum = |jobs: &mut [RootSumJob]| {
            for (convs, (root, bias)) in jobs {
                for t in 0..3 {
                    let (ws, bs) = (&mut root[t], &mut bias[t]);
                    ws.clear();
                    bs.clear();
                    for (conv, _) in convs.iter().zip(rel_dst).filter(|(_, d)| **d == t) {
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
        let core = &model.core;
        if core.layers.len() != self.layers.len() {
            return Err(ModelError::Spec(
                "the model does not have this pass's layers".into(),
            ));
        }
        for (slot, lin) in self.encoders.iter_mut().zip(&core.encoders) {
            if let (Some(s), Some(l)) = (slot, lin) {
                s.refresh(l)?;
            }
        }
        for (mine, layer) in self.layers.iter_mut().zip(&core.layers) {
            for (c, conv) in mine.iter_mut().zip(&layer.convs) {
                c.rel.refresh(&conv.rel)?;
                c.root.refresh(&conv.root)?;
            }
        }
        if let (Some([a, b]), Some(m)) = (&mut self.mlp, &core.base_mlp) {
            a.refresh(&m.lin1)?;
            b.refresh(&m.lin2)?;
        }
        self.decoder.refresh(&core.decoder)?;
        self.sum_roots(1);
        Ok(())
    }

    /// Every `Linear`, in slot order.
    pub(crate) fn linears(&self) -> impl Iterator<Item = &HostLinear> {
        self.encoders
            .iter()
            .flatten()
            .chain(self.layers.iter().flatten().flat_map(|c| [&c.rel, &c.root]))
            .chain(self.mlp.iter().flatten())
            .chain(std::iter::once(&self.decoder))
    }

    pub(crate) fn linears_mut(&mut self) -> impl Iterator<Item = &mut HostLinear> {
        self.encoders
            .iter_mut()
            .flatten()
            .chain(
                self.layers
                    .iter_mut()
                    .flatten()
                    .flat_map(|c| [&mut c.rel, &mut c.root]),
            )
            .chain(self.mlp.iter_mut().flatten())
            .chain(std::iter::once(&mut self.decoder))
    }

    /// The forward pass on one share of a batch (`inputs[t]`: `[batch, n_t, in_t]` row-major),
    /// keeping in `c` what the backward pass needs; ends with `c.flat` and `c.pred`.
    pub(crate) fn forward(&self, c: &mut Cache, inputs: [&[f32]; 3], batch: usize) {
        let (hid, layers) = (self.hidden, self.layers.len());
        c.h.resize_with(layers + 1, Default::default);
        c.m.resize_with(layers, Default::default);
        c.u.resize_with(layers, Default::default);
        c.v.resize_with(layers, Default::default);
        c.g.resize_with(layers, Default::default);
        for t in 0..3 {
            let (n, w) = (self.counts[t], self.in_widths[t]);
            swap_leading_axes(inputs[t], batch, n, w, &mut c.x[t]);
            if let Some(enc) = &self.encoders[t] {
                enc.forward(&c.x[t], n * batch, &mut c.h[0][t]);
                relu_inplace(&mut c.h[0][t]);
            }
        }
        for (l, convs) in self.layers.iter().enumerate() {
            let (before, after) = c.h.split_at_mut(l + 1);
            let (h, out) = (&before[l], &mut after[0]);
            // m_t = h_t (sum_e W_root_e) + sum_e b_e.
            for t in 0..3 {
                let rows = self.counts[t] * batch;
                let (ws, bs) = (&self.root_sum[l][t], &self.bias_sum[l][t]);
                let m = &mut c.m[l][t];
                if ws.is_empty() || !self.live[l][t] {
                    m.clear();
                    continue;
                }
                fill_rows(m, bs, rows);
                matmul(
                    m,
                    MatRef::new(&h[t], rows, hid),
                    MatRef::new(ws, hid, hid),
                    true,
                );
            }
            // m_dst += W_rel_e (A_e h_src), with W_rel applied on the fewer rows.
            c.g[l].resize_with(convs.len(), Vec::new);
            for (e, conv) in convs.iter().enumerate() {
                let (src, dst) = (self.rel_src[e], self.rel_dst[e]);
                if !self.live[l][dst] {
                    c.g[l][e].clear();
                    continue;
                }
                let a = &self.adjacency[e];
                let block = batch * hid;
                let g = &mut c.g[l][e];
                if a.n_src() < a.n_dst() {
                    g.clear();
                    c.tmp.resize(a.n_src() * block, 0.0);
                    matmul(
                        &mut c.tmp,
                        MatRef::new(&h[src], a.n_src() * batch, hid),
                        MatRef::new(&conv.rel.w, hid, hid),
                        false,
                    );
                    a.apply(&c.tmp, block, &mut c.m[l][dst], true);
                } else {
                    g.resize(a.n_dst() * block, 0.0);
                    a.apply(&h[src], block, g, false);
                    matmul(
                        &mut c.m[l][dst],
                        MatRef::new(g, a.n_dst() * batch, hid),
                        MatRef::new(&conv.rel.w, hid, hid),
                        true,
                    );
                }
            }
            // Activation (or the base MLP), then the residual.
            for t in 0..3 {
                let m = &c.m[l][t];
                let o = &mut out[t];
                if m.is_empty() {
                    o.clear();
                    continue;
                }
                let rows = self.counts[t] * batch;
                match (&self.mlp, t == NodeType::Base.index()) {
                    (Some([lin1, lin2]), true) => {
                        lin1.forward(m, rows, &mut c.u[l]);
                        c.v[l].clear();
                        c.v[l].extend(c.u[l].iter().map(|v| v.max(0.0)));
                        lin2.forward(&c.v[l], rows, o);
                    }
                    _ => {
                        o.clear();
                        o.extend(m.iter().map(|v| v.max(0.0)));
                    }
                }
                if self.residual {
                    add_inplace(o, &h[t]);
                }
            }
        }
        // Decoder: y = h_out W_dec + b, instances = y rho(g_p), prediction = instances pool.
        let (p, w, n) = (self.nodes, self.node_width, self.nodes * self.node_width);
        self.decoder
            .forward(&c.h[layers][self.out_node], p * batch, &mut c.y);
        swap_leading_axes(&c.y, p, batch, w, &mut c.tmp);
        c.flat.resize(batch * n, 0.0);
        matmul(
            &mut c.flat,
            MatRef::new(&c.tmp, batch, n),
            MatRef::new(&self.per_instance_t, n, n),
            false,
        );
        c.pred.resize(batch * self.n_out, 0.0);
        matmul(
            &mut c.pred,
            MatRef::new(&c.flat, batch, n),
            MatRef::new(&self.pool_t, n, self.n_out),
            false,
        );
    }

    /// The backward pass of the last [`forward`](Self::forward) on `c`, from `dflat` (the loss's
    /// gradient with respect to `c.flat`), into `g` (one [`Grad`] per `Linear`, by slot).
    pub(crate) fn backward(&self, c: &mut Cache, g: &mut [Grad], dflat: &[f32], batch: usize) {
        let (hid, layers) = (self.hidden, self.layers.len());
        for g in g.iter_mut() {
            g.clear();
        }
        let (p, w, n) = (self.nodes, self.node_width, self.nodes * self.node_width);
        // Decoder.
        c.tmp.resize(batch * n, 0.0);
        matmul(
            &mut c.tmp,
            MatRef::new(dflat, batch, n),
            MatRef::new(&self.per_instance_t, n, n).t(),
            false,
        );
        swap_leading_axes(&c.tmp, batch, p, w, &mut c.dy);
        let out = self.out_node;
        self.decoder.accumulate_grads(
            &mut g[self.decoder.slot],
            &c.h[layers][out],
            &c.dy,
            p * batch,
        );
        for t in 0..3 {
            let rows = self.counts[t] * batch;
            if t == out {
                self.decoder
                    .backward_input(&c.dy, rows, &mut c.dh[t], false);
            } else {
                c.dh[t].clear();
                c.dh[t].resize(rows * hid, 0.0);
            }
        }
        // Node types whose features the loss depends on (only those get gradients, as in Burn).
        let mut live = [false; 3];
        live[out] = true;
        for (l, convs) in self.layers.iter().enumerate().rev() {
            let h = &c.h[l];
            // d m_t from d h_{l+1, t}.
            for t in 0..3 {
                let m = &c.m[l][t];
                let dm = &mut c.dm[t];
                if m.is_empty() || !live[t] {
                    dm.clear();
                    continue;
                }
                let rows = self.counts[t] * batch;
                match (&self.mlp, t == NodeType::Base.index()) {
                    (Some([lin1, lin2]), true) => {
                        lin2.accumulate_grads(&mut g[lin2.slot], &c.v[l], &c.dh[t], rows);
                        lin2.backward_input(&c.dh[t], rows, &mut c.tmp, false);
                        relu_mask(&mut c.tmp, &c.u[l]);
                        lin1.accumulate_grads(&mut g[lin1.slot], m, &c.tmp, rows);
                        lin1.backward_input(&c.tmp, rows, dm, false);
                    }
                    _ => {
                        dm.clear();
                        dm.extend(c.dh[t].iter().zip(m).map(|(&d, &p)| relu_grad(d, p)));
                    }
                }
            }
            // d h_l: the residual's identity, the root products and the messages.
            for t in 0..3 {
                let dh_in = &mut c.dh_in[t];
                dh_in.clear();
                if self.residual && live[t] && !c.m[l][t].is_empty() {
                    // The identity passes d h_{l+1} on as it is; `dh` is not read again.
                    std::mem::swap(dh_in, &mut c.dh[t]);
                } else {
                    dh_in.resize(self.counts[t] * batch * hid, 0.0);
                }
            }
            for t in 0..3 {
                let dm = &c.dm[t];
                if dm.is_empty() {
                    continue;
                }
                let rows = self.counts[t] * batch;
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
                for (conv, _) in convs.iter().zip(&self.rel_dst).filter(|(_, d)| **d == t) {
                    g[conv.root.slot].add_weight(&c.grad_root);
                    add_inplace(g[conv.rel.slot].bias_sink(), &c.grad_bias);
                }
                matmul(
                    &mut c.dh_in[t],
                    MatRef::new(dm, rows, hid),
                    MatRef::new(&self.root_sum[l][t], hid, hid).t(),
                    true,
                );
            }
            for (e, conv) in convs.iter().enumerate() {
                let (src, dst) = (self.rel_src[e], self.rel_dst[e]);
                let a = &self.adjacency[e];
                let block = batch * hid;
                let dm = &c.dm[dst];
                if dm.is_empty() {
                    continue;
                }
                if a.n_src() < a.n_dst() {
                    // P = h_src W_rel, m += A P: dP = A^T dM.
                    let rows = a.n_src() * batch;
                    c.tmp.clear();
                    c.tmp.resize(rows * hid, 0.0);
                    a.apply_transposed(dm, block, &mut c.tmp);
                    let (w, accumulate) = g[conv.rel.slot].weight_sink();
                    matmul(
                        w,
                        MatRef::new(&h[src], rows, hid).t(),
                        MatRef::new(&c.tmp, rows, hid),
                        accumulate,
                    );
                    conv.rel
                        .backward_input(&c.tmp, rows, &mut c.dh_in[src], true);
                } else {
                    // G = A h_src, m += G W_rel: dG = dM W_rel^T.
                    let rows = a.n_dst() * batch;
                    let (w, accumulate) = g[conv.rel.slot].weight_sink();
                    matmul(
                        w,
                        MatRef::new(&c.g[l][e], rows, hid).t(),
                        MatRef::new(dm, rows, hid),
                        accumulate,
                    );
                    conv.rel.backward_input(dm, rows, &mut c.tmp2, false);
                    a.apply_transposed(&c.tmp2, block, &mut c.dh_in[src]);
                }
            }
            std::mem::swap(&mut c.dh, &mut c.dh_in);
            let mut reached = [false; 3];
            for t in 0..3 {
                reached[t] = !c.dm[t].is_empty();
            }
            for (e, &src) in self.rel_src.iter().enumerate() {
                reached[src] |= !c.dm[self.rel_dst[e]].is_empty();
            }
            for (r, l) in reached.iter_mut().zip(live) {
                *r |= self.residual && l;
            }
            live = reached;
        }
        // Encoders: h_0 = ReLU(x W + b).
        for t in 0..3 {
            if let (Some(enc), true) = (&self.encoders[t], live[t]) {
                let rows = self.counts[t] * batch;
                relu_mask(&mut c.dh[t], &c.h[0][t]);
                enc.accumulate_grads(&mut g[enc.slot], &c.x[t], &c.dh[t], rows);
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
