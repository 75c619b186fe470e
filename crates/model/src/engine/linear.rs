//! The training pass's side of a host `Linear` ([`HostLinear`], read out of Burn by
//! `crate::hgnn::host`): its forward and backward products, the gradient buffers of one worker, and the
//! registration of gradients for Burn's optimiser.

use super::gemm::{matmul, MatRef};
pub(crate) use crate::hgnn::host::HostLinear;
use crate::kernel::{add_inplace, fill_rows};
use burn::optim::GradientsParams;
use burn::tensor::{Device, Tensor, TensorData};

/// The gradients of one `Linear` from one worker's share of a batch.
///
/// The buffers are not zeroed between steps: the first product of a backward pass into a buffer
/// overwrites it (`fresh`), later ones add to it. At the paper's size that saves clearing 8.6 MB per
/// worker and step.
#[derive(Debug, Clone)]
pub(crate) struct Grad {
    pub(crate) w: Vec<f32>,
    pub(crate) b: Vec<f32>,
    /// Whether the last backward pass reached this layer. Burn's autodiff gives no gradient to
    /// a parameter the loss does not depend on (the last layer's relations into node types the
    /// decoder does not read), and its Adam leaves such a parameter and its moments alone; a
    /// zero gradient would instead decay the moments and still move the weight.
    pub(crate) reached: bool,
    /// `w` and `b` hold nothing of the current backward pass yet.
    fresh: [bool; 2],
}

impl Grad {
    /// Zero gradients of a `d_in x d_out` layer, not reached.
    pub(crate) fn zeros(lin: &HostLinear) -> Self {
        Self {
            w: vec![0.0; lin.d_in * lin.d_out],
            b: vec![0.0; lin.d_out],
            reached: false,
            fresh: [true, true],
        }
    }

    /// Starts a backward pass: not reached, nothing in the buffers.
    pub(crate) fn clear(&mut self) {
        self.reached = false;
        self.fresh = [true, true];
    }

    /// The weight buffer to add a product into, and whether to add to it (`false`: the product
    /// overwrites it).
    pub(crate) fn weight_sink(&mut self) -> (&mut Vec<f32>, bool) {
        let accumulate = !self.fresh[0];
        self.fresh[0] = false;
        self.reached = true;
        (&mut self.w, accumulate)
    }

    /// `w += x`.
    pub(crate) fn add_weight(&mut self, x: &[f32]) {
        let (w, accumulate) = self.weight_sink();
        if accumulate {
            add_inplace(w, x);
        } else {
            w.copy_from_slice(x);
        }
    }

    /// The bias buffer, to add to.
    pub(crate) fn bias_sink(&mut self) -> &mut [f32] {
        if self.fresh[1] {
            self.b.fill(0.0);
            self.fresh[1] = false;
        }
        self.reached = true;
        &mut self.b
    }

    /// Ends a backward pass: a reached layer's buffer that got nothing is zero.
    pub(crate) fn settle(&mut self) {
        if self.reached {
            if self.fresh[0] {
                self.w.fill(0.0);
            }
            if self.fresh[1] {
                self.b.fill(0.0);
            }
            self.fresh = [false, false];
        }
    }
}

/// The gradient of a whole batch from its shares' (weight, gradient) pairs: `sum_k w_k g_k`,
/// summed in share order.
pub(crate) fn combine_into(parts: &[(f32, &[f32])], out: &mut Vec<f32>) {
    out.clear();
    let Some(((w0, g0), rest)) = parts.split_first() else {
        return;
    };
    out.extend(g0.iter().map(|g| w0 * g));
    for (w, g) in rest {
        for (o, x) in out.iter_mut().zip(*g) {
            *o += w * x;
        }
    }
}

impl HostLinear {
    /// `y = x w + b` over `rows` rows of `x`; `y` is resized.
    pub(crate) fn forward(&self, x: &[f32], rows: usize, y: &mut Vec<f32>) {
        fill_rows(y, &self.b, rows);
        matmul(
            y,
            MatRef::new(x, rows, self.d_in),
            MatRef::new(&self.w, self.d_in, self.d_out),
            true,
        );
    }

    /// Adds this layer's weight and bias gradients for input rows `x` and output gradient `dy`
    /// to `g`: `dw += x^T dy`, `db += sum_rows dy`.
    pub(crate) fn accumulate_grads(&self, g: &mut Grad, x: &[f32], dy: &[f32], rows: usize) {
        let (w, accumulate) = g.weight_sink();
        matmul(
            w,
            MatRef::new(x, rows, self.d_in).t(),
            MatRef::new(dy, rows, self.d_out),
            accumulate,
        );
        add_column_sums(g.bias_sink(), dy, self.d_out);
    }

    /// `dx += dy w^T` (or `dx = dy w^T` without `accumulate`), `dx` resized to `rows * d_in`.
    pub(crate) fn backward_input(
        &self,
        dy: &[f32],
        rows: usize,
        dx: &mut Vec<f32>,
        accumulate: bool,
    ) {
        dx.resize(rows * self.d_in, 0.0);
        matmul(
            dx,
            MatRef::new(dy, rows, self.d_out),
            MatRef::new(&self.w, self.d_in, self.d_out).t(),
            accumulate,
        );
    }

    /// Registers the batch's gradient, `sum_k w_k g_k` over the shares' `(w_k, g_k)`, under the
    /// parameters' ids, as tensors on `device`. Nothing is registered for a layer the last
    /// backward pass did not reach in any share (see [`Grad::reached`]).
    pub(crate) fn register(
        &self,
        shares: &[(f32, &Grad)],
        grads: &mut GradientsParams,
        device: &Device,
    ) {
        let reached: Vec<_> = shares.iter().filter(|(_, g)| g.reached).collect();
        if reached.is_empty() {
            return;
        }
        let mut values = Vec::new();
        let parts: Vec<_> = reached.iter().map(|(w, g)| (*w, g.w.as_slice())).collect();
        combine_into(&parts, &mut values);
        grads.register(
            self.w_id,
            Tensor::<2>::from_data(TensorData::new(values, [self.d_in, self.d_out]), device),
        );
        if let Some(id) = self.b_id {
            let mut values = Vec::new();
            let parts: Vec<_> = reached.iter().map(|(w, g)| (*w, g.b.as_slice())).collect();
            combine_into(&parts, &mut values);
            grads.register(
                id,
                Tensor::<1>::from_data(TensorData::new(values, [self.d_out]), device),
            );
        }
    }
}

/// `acc[c] += sum_r m[r * width + c]`.
pub(crate) fn add_column_sums(acc: &mut [f32], m: &[f32], width: usize) {
    for row in m.chunks_exact(width) {
        for (a, v) in acc.iter_mut().zip(row) {
            *a += v;
        }
    }
}
