//! A Burn `Linear` read out to host buffers, the gradient buffers of one worker, and the
//! registration of gradients for Burn's optimiser.

use super::gemm::{matmul, MatRef};
use crate::dense::read_host;
use crate::error::ModelError;
use crate::kernel::fill_rows;
use burn::module::ParamId;
use burn::nn::Linear;
use burn::optim::GradientsParams;
use burn::tensor::{Device, Tensor, TensorData};

/// `y = x w + b` on host rows, `w` row-major `[d_in, d_out]` as Burn stores it.
#[derive(Debug, Clone)]
pub(crate) struct HostLinear {
    pub(crate) w_id: ParamId,
    pub(crate) b_id: Option<ParamId>,
    pub(crate) d_in: usize,
    pub(crate) d_out: usize,
    pub(crate) w: Vec<f32>,
    /// Zeros when the `Linear` has no bias.
    pub(crate) b: Vec<f32>,
    /// Index of this layer's [`Grad`] in a worker's gradient list.
    pub(crate) slot: usize,
}

/// The gradients of one `Linear` from one worker's share of a batch.
#[derive(Debug, Clone)]
pub(crate) struct Grad {
    pub(crate) w: Vec<f32>,
    pub(crate) b: Vec<f32>,
    /// Whether the last backward pass reached this layer. Burn's autodiff gives no gradient to
    /// a parameter the loss does not depend on (the last layer's relations into node types the
    /// decoder does not read), and its Adam leaves such a parameter and its moments alone; a
    /// zero gradient would instead decay the moments and still move the weight.
    pub(crate) reached: bool,
}

impl Grad {
    /// Zero gradients of a `d_in x d_out` layer, not reached.
    pub(crate) fn zeros(lin: &HostLinear) -> Self {
        Self {
            w: vec![0.0; lin.d_in * lin.d_out],
            b: vec![0.0; lin.d_out],
            reached: false,
        }
    }

    /// Zeroes the buffers and marks the layer not reached.
    pub(crate) fn clear(&mut self) {
        self.w.fill(0.0);
        self.b.fill(0.0);
        self.reached = false;
    }

    /// `self = a self + b other` (gradients of two shares of a batch, weighted by their sizes).
    pub(crate) fn combine(&mut self, a: f32, other: &Self, b: f32) {
        for (x, y) in self.w.iter_mut().zip(&other.w) {
            *x = a * *x + b * y;
        }
        for (x, y) in self.b.iter_mut().zip(&other.b) {
            *x = a * *x + b * y;
        }
        self.reached |= other.reached;
    }
}

impl HostLinear {
    /// Reads `linear`'s parameters (any device, with or without autodiff).
    pub(crate) fn read(linear: &Linear) -> Result<Self, ModelError> {
        let [d_in, d_out] = linear.weight.val().dims();
        let mut this = Self {
            w_id: linear.weight.id,
            b_id: linear.bias.as_ref().map(|b| b.id),
            d_in,
            d_out,
            w: Vec::new(),
            b: Vec::new(),
            slot: 0,
        };
        this.refresh(linear)?;
        Ok(this)
    }

    /// Reads the current values again (after an optimiser step).
    pub(crate) fn refresh(&mut self, linear: &Linear) -> Result<(), ModelError> {
        if linear.weight.id != self.w_id {
            return Err(ModelError::Spec(
                "the model's parameters are not the ones this pass was built from".into(),
            ));
        }
        self.w = read_param(linear.weight.val())?;
        self.b = match &linear.bias {
            Some(b) => read_param(b.val())?,
            None => vec![0.0; self.d_out],
        };
        Ok(())
    }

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
        matmul(
            &mut g.w,
            MatRef::new(x, rows, self.d_in).t(),
            MatRef::new(dy, rows, self.d_out),
            true,
        );
        add_column_sums(&mut g.b, dy, self.d_out);
        g.reached = true;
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

    /// Registers `g` under the parameters' ids, as tensors on `device`. Nothing is registered
    /// for a layer the last backward pass did not reach (see [`Grad::reached`]).
    pub(crate) fn register(&self, g: &Grad, grads: &mut GradientsParams, device: &Device) {
        if !g.reached {
            return;
        }
        grads.register(
            self.w_id,
            Tensor::<2>::from_data(
                TensorData::new(g.w.clone(), [self.d_in, self.d_out]),
                device,
            ),
        );
        if let Some(id) = self.b_id {
            grads.register(
                id,
                Tensor::<1>::from_data(TensorData::new(g.b.clone(), [self.d_out]), device),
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

/// A parameter's values, read every step. NdArray hands out the values of an array it shares
/// (the module keeps the parameter) one element at a time, which cost a third of a training step
/// at the paper's size; a product with 1 (exact, signs of zeros included) off the autodiff graph
/// makes a fresh array that it hands over whole.
fn read_param<const D: usize>(tensor: Tensor<D>) -> Result<Vec<f32>, ModelError> {
    read_host(tensor.inner().mul_scalar(1.0))
}
