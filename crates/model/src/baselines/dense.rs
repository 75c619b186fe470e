//! [`DenseMlp`]: the momentum MLP baselines (MLP, MLP-Aug, EMLP) read out of Burn once and run
//! on the host as dense layers, `y = x W + b` on the `gemm` kernels with ELU between them, for
//! `predict`, the C API and Python. An EMLP's weights are assembled from their basis
//! coefficients once, at load: at inference it is the dense MLP its constraint spans (paper,
//! Experiments: the EMLP baseline is an MLP whose every linear map is equivariant).

use super::equivariant::emlp::Emlp;
use super::mlp::Mlp;
use crate::engine::gemm::{matmul, MatRef};
use crate::error::ModelError;
use crate::hgnn::host::read_param;
use crate::kernel::fill_rows;
use burn::nn::Linear;
use burn::tensor::{Device, Tensor};

/// One dense layer, `y = x w + b`, `w` row-major `[d_in, d_out]` (Burn's layout).
#[derive(Debug, Clone)]
struct Dense {
    d_in: usize,
    d_out: usize,
    w: Vec<f32>,
    b: Vec<f32>,
}

impl Dense {
    fn new(w: Tensor<2>, b: Option<Tensor<1>>) -> Result<Self, ModelError> {
        let [d_in, d_out] = w.dims();
        let w = read_param(w)?;
        let b = match b {
            Some(b) => read_param(b)?,
            None => vec![0.0; d_out],
        };
        Ok(Self { d_in, d_out, w, b })
    }

    fn of_linear(linear: &Linear) -> Result<Self, ModelError> {
        Self::new(linear.weight.val(), linear.bias.as_ref().map(|b| b.val()))
    }

    /// `y = x w + b` over `rows` rows; `y` is resized (kept allocation).
    fn forward(&self, x: &[f32], rows: usize, y: &mut Vec<f32>) {
        fill_rows(y, &self.b, rows);
        matmul(
            y,
            MatRef::new(x, rows, self.d_in),
            MatRef::new(&self.w, self.d_in, self.d_out),
            true,
        );
    }
}

/// The reference's ELU (alpha 1), as Burn's: `x` for `x > 0`, else `exp(x) - 1`, with `exp`
/// evaluated by [`exp_nonpositive`] so the loop vectorises (a libm call per element was most of
/// a batch's time at the reference's width).
fn elu_inplace(x: &mut [f32]) {
    for v in x {
        let e = exp_nonpositive(v.min(0.0)) - 1.0;
        *v = if *v > 0.0 { *v } else { e };
    }
}

/// `e^t` for `t <= 0`, within 1e-6 relative (the test's bound): `e^t = 2^n e^r` with
/// `n = floor(t log2 e)` placed in the exponent bits and `r = t - n ln 2` in `[0, ln 2)`, reduced
/// in two parts (Cody and Waite: `ln 2 = LN2_HI + LN2_LO` with `LN2_HI` short enough that
/// `n LN2_HI` is exact), and `e^r` from its Taylor series to degree 7 (remainder below
/// `(ln 2)^8 / 8! < 1.4e-7`). Below -87 (where `e^t` leaves f32's normal range) it returns about
/// `e^-87`, which `exp(x) - 1` cannot tell from 0 anyway. Written without branches or calls, so
/// it vectorises on plain SSE2.
#[inline]
fn exp_nonpositive(t: f32) -> f32 {
    const LN2_HI: f32 = 0.693_359_4;
    const LN2_LO: f32 = -2.121_944_4e-4;
    let t = t.max(-87.0);
    let z = t * std::f32::consts::LOG2_E;
    // floor(z) through truncation (z <= 0 truncates upwards).
    let trunc = z as i32;
    let n = if (trunc as f32) > z { trunc - 1 } else { trunc };
    let nf = n as f32;
    let r = (t - nf * LN2_HI) - nf * LN2_LO;
    // e^r: Horner on 1/k!.
    let p = 1.0
        + r * (1.0
            + r * (1.0 / 2.0
                + r * (1.0 / 6.0
                    + r * (1.0 / 24.0
                        + r * (1.0 / 120.0 + r * (1.0 / 720.0 + r * (1.0 / 5040.0)))))));
    // 2^n for n in [-126, 0]: the exponent bits of a normal f32.
    let two_n = f32::from_bits(((n + 127) as u32) << 23);
    p * two_n
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_nonpositive_is_exp_to_f32_round_off() {
        let mut worst = 0f64;
        for k in 0..=200_000 {
            let t = -87.0 * k as f32 / 200_000.0;
            let want = f64::from(t).exp();
            let got = f64::from(exp_nonpositive(t));
            worst = worst.max((got - want).abs() / want);
        }
        assert!(worst < 1e-6, "worst relative error {worst:e}");
        assert_eq!(exp_nonpositive(0.0), 1.0);
    }

    #[test]
    fn elu_is_the_identity_above_zero_and_exp_minus_one_below() {
        let mut x = vec![2.5, 0.0, -0.5, -3.0, -100.0];
        elu_inplace(&mut x);
        assert_eq!(x[0], 2.5);
        assert_eq!(x[1], 0.0);
        assert!((x[2] - ((-0.5f32).exp() - 1.0)).abs() < 1e-7);
        assert!((x[3] - ((-3.0f32).exp() - 1.0)).abs() < 1e-7);
        assert!((x[4] + 1.0).abs() < 1e-7);
    }
}

/// An MLP or EMLP as dense host layers, with the two buffers its layers alternate between.
#[derive(Debug, Clone)]
pub struct DenseMlp {
    layers: Vec<Dense>,
    a: Vec<f32>,
    b: Vec<f32>,
}

impl DenseMlp {
    /// The layers of a Burn MLP (MLP and MLP-Aug).
    ///
    /// # Errors
    /// [`ModelError::TensorRead`] when a weight cannot be read back.
    pub fn from_mlp(mlp: &Mlp) -> Result<Self, ModelError> {
        Self::of(mlp.linears().iter().map(Dense::of_linear))
    }

    /// The layers of an EMLP, each weight assembled from its coefficients (`W^T`, the dense
    /// layout) and each bias from its invariant coefficients (zero where it has none).
    ///
    /// # Errors
    /// [`ModelError::TensorRead`] when a weight cannot be read back.
    pub fn from_emlp(emlp: &Emlp, device: &Device) -> Result<Self, ModelError> {
        Self::of(emlp.linears.iter().map(|l| {
            let bias = l.bias.as_ref().map(|m| m.assemble());
            Dense::new(l.weight_t(device), bias)
        }))
    }

    fn of(layers: impl Iterator<Item = Result<Dense, ModelError>>) -> Result<Self, ModelError> {
        Ok(Self {
            layers: layers.collect::<Result<_, _>>()?,
            a: Vec::new(),
            b: Vec::new(),
        })
    }

    /// Inputs per row.
    pub fn d_in(&self) -> usize {
        self.layers.first().map_or(0, |l| l.d_in)
    }

    /// Outputs per row.
    pub fn d_out(&self) -> usize {
        self.layers.last().map_or(0, |l| l.d_out)
    }

    /// `[rows, d_in]` row-major to `[rows, d_out]`, borrowed until the next call; allocates
    /// nothing once its buffers have grown to the batch.
    ///
    /// # Panics
    /// If `x` holds fewer than `rows * d_in` values (a bug of the caller in this crate).
    pub fn forward(&mut self, x: &[f32], rows: usize) -> &[f32] {
        let last = self.layers.len().saturating_sub(1);
        let (mut src, mut dst) = (std::mem::take(&mut self.a), std::mem::take(&mut self.b));
        for (i, layer) in self.layers.iter().enumerate() {
            let input: &[f32] = if i == 0 { x } else { &src };
            layer.forward(input, rows, &mut dst);
            if i < last {
                elu_inplace(&mut dst);
            }
            std::mem::swap(&mut src, &mut dst);
        }
        // The last product is in `src` after the swap.
        self.a = src;
        self.b = dst;
        &self.a
    }
}
