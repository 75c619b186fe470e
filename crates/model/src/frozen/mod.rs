//! The frozen inference path: a trained [`MsHgnn`] read out of Burn once, its weights folded, and
//! run on plain buffers that are reused from call to call (a control loop's path: issue 7).
//!
//! It computes the same function as [`MsHgnn::forward`] on [`encode_batch`](crate::encode_batch)
//! inputs (tests check 1e-5 against Burn and against the per-edge reference), with these folds:
//!
//! - per destination node type and layer, the `W_root_e` of all incoming relations and their
//!   biases `b_e` are summed once (Burn's path sums them on every call);
//! - each relation's `W_rel_e (A_e h)` multiplies `W_rel_e` with the fewer of `n_src`, `n_dst`
//!   rows, and `A_e` is a sparse row list (it holds a handful of non-zeros);
//! - the output `Linear`, `rho(g_p)` of every output node and the averaging onto physical
//!   targets are one `[H, n_out]` matrix per output node and one bias: the decoder is linear;
//! - the products whose results never reach the decoder (the last layers' messages into node
//!   types other than the output's: `liveness.rs`) are left out.
//!
//! Rows are node-major, `node * batch + sample`, as in Burn's path, so a `Linear` shared by a
//! node type is one product over all its nodes and samples.

use crate::dense::read_host;
use crate::encoder::InputEncoder;
use crate::error::ModelError;
use crate::kernel::{
    add_inplace, axpy, fill_rows, gemm_acc, relu_inplace, split_point, PackedWeight,
};
use crate::liveness::{live_inputs, live_outputs};
use crate::model::MsHgnn;
use crate::normalize::normalize_window_with;
use crate::sparse::SparseRows;
use burn::nn::Linear;
use mshgnn_graph::NodeType;

mod helper;
mod split;

pub use helper::SPIN as HELPER_SPIN;

/// A `Linear` read out: `y = x w + b`, `w` row-major `[d_in, d_out]` (before packing).
#[derive(Debug, Clone)]
struct Raw {
    w: Vec<f32>,
    b: Vec<f32>,
    d_in: usize,
    d_out: usize,
}

impl Raw {
    fn from_linear(linear: &Linear) -> Result<Self, ModelError> {
        let [d_in, d_out] = linear.weight.val().dims();
        Ok(Self {
            w: read_host(linear.weight.val())?,
            b: match &linear.bias {
                Some(b) => read_host(b.val())?,
                None => vec![0.0; d_out],
            },
            d_in,
            d_out,
        })
    }

    fn pack(self) -> Dense {
        Dense {
            w: PackedWeight::new(&self.w, self.d_in, self.d_out),
            b: self.b,
        }
    }
}

/// A `Linear` ready to run: packed weight and bias.
#[derive(Debug, Clone)]
struct Dense {
    w: PackedWeight,
    b: Vec<f32>,
}

impl Dense {
    fn from_linear(linear: &Linear) -> Result<Self, ModelError> {
        Ok(Raw::from_linear(linear)?.pack())
    }

    /// `y = x w + b` over `rows` rows; `y` is resized.
    fn forward(&self, x: &[f32], rows: usize, y: &mut Vec<f32>) {
        fill_rows(y, &self.b, rows);
        gemm_acc(x, rows, &self.w, y);
    }
}

/// One relation's message term `W_rel (A h_src)`.
#[derive(Debug, Clone)]
struct Message {
    src: usize,
    dst: usize,
    /// `W_rel`, `[H, H]`.
    w: PackedWeight,
    /// Non-zeros of `A` per destination node.
    rows: SparseRows,
    /// `A (h W)` (fewer source nodes) rather than `(A h) W`.
    product_first: bool,
}

/// One message-passing layer, folded.
#[derive(Debug, Clone)]
struct Layer {
    /// Per node type: `sum_e W_root_e` and `sum_e b_e` over the relations into it.
    root: [Option<Dense>; 3],
    messages: Vec<Message>,
}

/// A trained network ready for fast inference on the CPU, without Burn.
#[derive(Debug, Clone)]
pub struct FrozenNet {
    encoder: InputEncoder,
    counts: [usize; 3],
    hidden: usize,
    in_widths: [usize; 3],
    encoders: [Option<Dense>; 3],
    layers: Vec<Layer>,
    base_mlp: Option<(Dense, Dense)>,
    residual: bool,
    out_node: usize,
    /// Per output node `p`: `W_dec P_p`, `[H, n_out]`.
    decoder: Vec<PackedWeight>,
    /// `sum_p b_dec P_p`.
    decoder_bias: Vec<f32>,
    n_out: usize,
    /// Column where a two-thread forward splits every hidden product (0: no split).
    split: usize,
}

/// Buffers of [`FrozenNet::predict`], kept between calls so that a steady loop allocates nothing.
///
/// [`Workspace::with_threads`]`(2)` splits every product's output columns between the calling
/// thread and a helper thread that the workspace starts at its first call and stops when it is
/// dropped: at batch 1 the weights stream from L3 on every call, and two cores stream twice as
/// fast as one. The helper spins for [`HELPER_SPIN`] after each call before it sleeps, so it keeps
/// the second core busy while calls keep coming.
#[derive(Debug, Default, Clone)]
pub struct Workspace {
    threads: usize,
    helper: HelperCell,
    window: Vec<f32>,
    stats: Vec<f64>,
    columns: Vec<f32>,
    encoded: [Vec<f32>; 3],
    input: [Vec<f32>; 3],
    h: [Vec<f32>; 3],
    m: [Vec<f32>; 3],
    tmp: Vec<f32>,
    mlp: Vec<f32>,
    out: Vec<f32>,
}

/// A workspace's helper thread, started on first use; a clone of a workspace starts its own.
#[derive(Debug, Default)]
struct HelperCell {
    helper: Option<helper::Helper>,
    /// The OS refused the thread once: do not ask again.
    refused: bool,
}

impl Clone for HelperCell {
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl HelperCell {
    /// The helper, started now if it is not running (`None` if the OS has no thread for it).
    fn get(&mut self) -> Option<&helper::Helper> {
        if self.helper.is_none() && !self.refused {
            match helper::Helper::start() {
                Ok(h) => self.helper = Some(h),
                Err(_) => self.refused = true,
            }
        }
        self.helper.as_ref()
    }
}

impl Workspace {
    /// A workspace whose predictions use `threads` threads (1 or 2; more are treated as 2).
    pub fn with_threads(threads: usize) -> Self {
        Self {
            threads,
            ..Self::default()
        }
    }
}

impl FrozenNet {
    /// Reads `model`'s weights (on any device, with or without autodiff) and folds them.
    ///
    /// `encoder` must be the one the model was built with ([`crate::Network::encoder`]).
    ///
    /// # Errors
    ///
    /// [`ModelError::TensorRead`] if a weight cannot be read back; [`ModelError::Spec`] if the
    /// encoder does not match the model's input widths.
    pub fn new(model: &MsHgnn, encoder: &InputEncoder) -> Result<Self, ModelError> {
        let core = &model.core;
        if encoder.in_widths() != core.in_widths() {
            return Err(ModelError::Spec(format!(
                "encoder widths {:?} do not match the model's {:?}",
                encoder.in_widths(),
                core.in_widths()
            )));
        }
        let h = core.hidden;
        let live = live_outputs(
            &core.rel_src,
            &core.rel_dst,
            core.layers.len(),
            core.out_node,
        );
        let mut encoded = [false; 3];
        encoded[core.out_node] = true;
        if let Some(first) = live.first() {
            encoded = live_inputs(&core.rel_src, &core.rel_dst, *first);
        }
        let mut encoders: [Option<Dense>; 3] = Default::default();
        for (t, (slot, lin)) in encoders.iter_mut().zip(&core.encoders).enumerate() {
            if encoded[t] {
                *slot = lin.as_ref().map(Dense::from_linear).transpose()?;
            }
        }
        let mut layers = Vec::with_capacity(core.layers.len());
        for (layer, live) in core.layers.iter().zip(&live) {
            let mut root: [Option<Raw>; 3] = Default::default();
            let mut messages = Vec::new();
            for (e, conv) in layer.convs.iter().enumerate() {
                let (src, dst) = (core.rel_src[e], core.rel_dst[e]);
                if !live[dst] {
                    continue;
                }
                let r = Raw::from_linear(&conv.root)?;
                let rel = Raw::from_linear(&conv.rel)?;
                let acc = root[dst].get_or_insert_with(|| Raw {
                    w: vec![0.0; h * h],
                    b: vec![0.0; h],
                    d_in: h,
                    d_out: h,
                });
                add_inplace(&mut acc.w, &r.w);
                add_inplace(&mut acc.b, &rel.b);
                let (n_dst, n_src) = (core.counts[dst], core.counts[src]);
                let a = read_host(core.adjacency[e].clone())?;
                let rows = SparseRows::from_dense(&a, n_dst, n_src);
                messages.push(Message {
                    src,
                    dst,
                    w: PackedWeight::new(&rel.w, h, h),
                    rows,
                    product_first: n_src < n_dst,
                });
            }
            layers.push(Layer {
                root: root.map(|r| r.map(Raw::pack)),
                messages,
            });
        }
        let base_mlp = match &core.base_mlp {
            Some(mlp) => Some((
                Dense::from_linear(&mlp.lin1)?,
                Dense::from_linear(&mlp.lin2)?,
            )),
            None => None,
        };
        let (decoder, decoder_bias, n_out) = fold_decoder(model)?;
        let split = layers
            .first()
            .and_then(|l| l.root.iter().flatten().next())
            .map_or(0, |d| split_point(&d.w));
        Ok(Self {
            encoder: encoder.clone(),
            counts: core.counts,
            hidden: h,
            in_widths: core.in_widths,
            encoders,
            layers,
            base_mlp,
            residual: core.residual,
            out_node: core.out_node,
            decoder,
            decoder_bias,
            n_out,
            split,
        })
    }

    /// Outputs per sample (the width of [`MsHgnn`]'s `prediction`).
    pub fn n_out(&self) -> usize {
        self.n_out
    }

    /// Values per window: `history * width` of one time step.
    pub fn window_len(&self) -> usize {
        self.encoder.history * self.encoder.layout.width
    }

    /// Predicts a batch of physical windows (`[history, width]` each, row-major): normalisation,
    /// morphological encoder, network and decoder. Returns `[batch, n_out]` row-major, borrowed
    /// from `ws`.
    ///
    /// # Errors
    ///
    /// [`ModelError::EmptyBatch`] for no window, [`ModelError::WindowLength`] for a window of the
    /// wrong size.
    pub fn predict<'w>(
        &self,
        windows: &[&[f32]],
        ws: &'w mut Workspace,
    ) -> Result<&'w [f32], ModelError> {
        let batch = windows.len();
        if batch == 0 {
            return Err(ModelError::EmptyBatch);
        }
        let expected = self.window_len();
        if let Some((index, w)) = windows
            .iter()
            .enumerate()
            .find(|(_, w)| w.len() != expected)
        {
            return Err(ModelError::WindowLength {
                index,
                expected,
                actual: w.len(),
            });
        }
        self.encode(windows, ws);
        let hid = self.hidden;
        if ws.threads > 1 && self.split > 0 {
            self.forward_split(batch, ws);
        } else {
            for t in 0..3 {
                if let Some(enc) = &self.encoders[t] {
                    enc.forward(&ws.input[t], self.counts[t] * batch, &mut ws.h[t]);
                    relu_inplace(&mut ws.h[t]);
                }
            }
            for layer in &self.layers {
                self.layer(layer, batch, ws);
            }
        }
        // Decoder: out[b] = c + sum_p h_out[p * batch + b] D_p.
        fill_rows(&mut ws.out, &self.decoder_bias, batch);
        let h_out = &ws.h[self.out_node];
        for (p, d) in self.decoder.iter().enumerate() {
            let rows = &h_out[p * batch * hid..(p + 1) * batch * hid];
            gemm_acc(rows, batch, d, &mut ws.out);
        }
        Ok(&ws.out)
    }

    /// Normalises and encodes each window, then lays the node inputs out node-major.
    fn encode(&self, windows: &[&[f32]], ws: &mut Workspace) {
        let batch = windows.len();
        for t in 0..3 {
            ws.input[t].clear();
            ws.input[t].resize(self.counts[t] * batch * self.in_widths[t], 0.0);
        }
        for (b, w) in windows.iter().enumerate() {
            ws.window.clear();
            ws.window.extend_from_slice(w);
            normalize_window_with(
                &mut ws.window,
                self.encoder.history,
                &self.encoder.layout,
                self.encoder.window_norm,
                &mut ws.stats,
            );
            ws.encoded.iter_mut().for_each(Vec::clear);
            self.encoder
                .encode_into(&ws.window, &mut ws.columns, &mut ws.encoded);
            for t in 0..3 {
                let width = self.in_widths[t];
                for node in 0..self.counts[t] {
                    let src = &ws.encoded[t][node * width..(node + 1) * width];
                    let at = (node * batch + b) * width;
                    ws.input[t][at..at + width].copy_from_slice(src);
                }
            }
        }
    }

    /// One layer (see [`crate::HgnnCore`]): messages into every type from the old features,
    /// then activation (or the base MLP) and the residual.
    fn layer(&self, layer: &Layer, batch: usize, ws: &mut Workspace) {
        let hid = self.hidden;
        let block = batch * hid;
        for t in 0..3 {
            match &layer.root[t] {
                Some(root) => root.forward(&ws.h[t], self.counts[t] * batch, &mut ws.m[t]),
                None => ws.m[t].clear(),
            }
        }
        for msg in &layer.messages {
            let (n_src, n_dst) = (self.counts[msg.src], self.counts[msg.dst]);
            let src = &ws.h[msg.src];
            let dst = &mut ws.m[msg.dst];
            ws.tmp.clear();
            if msg.product_first {
                ws.tmp.resize(n_src * block, 0.0);
                gemm_acc(src, n_src * batch, &msg.w, &mut ws.tmp);
                for (i, row) in msg.rows.rows().iter().enumerate() {
                    for &(j, a) in row {
                        axpy(
                            a,
                            &ws.tmp[j * block..(j + 1) * block],
                            &mut dst[i * block..(i + 1) * block],
                        );
                    }
                }
            } else {
                ws.tmp.resize(n_dst * block, 0.0);
                for (i, row) in msg.rows.rows().iter().enumerate() {
                    for &(j, a) in row {
                        axpy(
                            a,
                            &src[j * block..(j + 1) * block],
                            &mut ws.tmp[i * block..(i + 1) * block],
                        );
                    }
                }
                gemm_acc(&ws.tmp, n_dst * batch, &msg.w, dst);
            }
        }
        for t in 0..3 {
            if ws.m[t].is_empty() {
                continue;
            }
            match (&self.base_mlp, t == NodeType::Base.index()) {
                (Some((lin1, lin2)), true) => {
                    let rows = self.counts[t] * batch;
                    lin1.forward(&ws.m[t], rows, &mut ws.mlp);
                    relu_inplace(&mut ws.mlp);
                    lin2.forward(&ws.mlp, rows, &mut ws.m[t]);
                }
                _ => relu_inplace(&mut ws.m[t]),
            }
            if self.residual {
                add_inplace(&mut ws.m[t], &ws.h[t]);
            }
            std::mem::swap(&mut ws.h[t], &mut ws.m[t]);
        }
    }
}

/// Folds the output `Linear`, `rho(g_p)` per output node and the averaging into one `[H, n_out]`
/// matrix per output node and a bias (all linear, so composing them once is exact up to
/// rounding).
fn fold_decoder(model: &MsHgnn) -> Result<(Vec<PackedWeight>, Vec<f32>, usize), ModelError> {
    let dec = Raw::from_linear(&model.core.decoder)?;
    let (nodes, width) = (model.nodes, model.node_width);
    let n = nodes * width;
    let per = read_host(model.per_instance_t.clone())?;
    let pool = read_host(model.pool_t.clone())?;
    let n_out = pool.len() / n.max(1);
    // P = per_instance_t [n, n] x pool_t [n, n_out].
    let mut p = vec![0.0f64; n * n_out];
    for r in 0..n {
        for c in 0..n {
            let a = f64::from(per[r * n + c]);
            if a != 0.0 {
                for o in 0..n_out {
                    p[r * n_out + o] += a * f64::from(pool[c * n_out + o]);
                }
            }
        }
    }
    let h = dec.d_in;
    let mut bias = vec![0.0f64; n_out];
    let mut per_node = Vec::with_capacity(nodes);
    for node in 0..nodes {
        let mut d = vec![0.0f64; h * n_out];
        for k in 0..width {
            let prow = &p[(node * width + k) * n_out..(node * width + k + 1) * n_out];
            for (o, &pv) in prow.iter().enumerate() {
                bias[o] += f64::from(dec.b[k]) * pv;
                for i in 0..h {
                    d[i * n_out + o] += f64::from(dec.w[i * width + k]) * pv;
                }
            }
        }
        let d: Vec<f32> = d.into_iter().map(|v| v as f32).collect();
        per_node.push(PackedWeight::new(&d, h, n_out));
    }
    Ok((
        per_node,
        bias.into_iter().map(|v| v as f32).collect(),
        n_out,
    ))
}
