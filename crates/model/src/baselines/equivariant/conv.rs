//! [`EquivariantConv1d`]: a 1-D convolution over time in which the group acts on the channels
//! only, so that `conv(I_t (x) rho_in(g) x) = I_t (x) rho_out(g) conv(x)` exactly when every
//! kernel tap `W_t` solves `rho_out(g) W_t = W_t rho_in(g)`. Each tap has its own coefficients in
//! the basis of [`EquivariantBasis`]; the bias is invariant under `rho_out`.

use crate::baselines::equivariant::basis::EquivariantBasis;
use crate::baselines::equivariant::copies::CopiesMap;
use crate::baselines::equivariant::linear::{copies_bias, fan_in_bound, CoefficientMap};
use crate::baselines::equivariant::representation::GroupRep;
use burn::module::Module;
use burn::tensor::module::conv1d;
use burn::tensor::ops::ConvOptions;
use burn::tensor::{Device, Tensor};

/// An equivariant `Conv1d` (stride 1, symmetric zero padding).
///
/// Parameters: `kernel * dim` weight coefficients plus the invariants of `rho_out`; the dense
/// `Conv1d` it stands for has `n_out n_in kernel + n_out`.
#[derive(Module, Debug)]
pub struct EquivariantConv1d {
    /// Weight coefficients, assembled into `[n_out, n_in, kernel]` (Burn's `Conv1d` layout) by
    /// a gather.
    pub weight: Option<CoefficientMap>,
    /// The same between copies of two small representations, by a matrix product.
    pub copies: Option<CopiesMap>,
    /// Bias coefficients, assembled into `[n_out]`.
    pub bias: Option<CoefficientMap>,
    /// Input channels.
    pub n_in: usize,
    /// Output channels.
    pub n_out: usize,
    /// Kernel taps.
    pub kernel: usize,
    /// Zero padding on each side.
    pub padding: usize,
}

impl EquivariantConv1d {
    /// Solves the per-tap constraint for `rho_in -> rho_out` and draws the coefficients.
    pub fn new(
        rho_in: &GroupRep,
        rho_out: &GroupRep,
        kernel: usize,
        padding: usize,
        device: &Device,
    ) -> Self {
        let basis = EquivariantBasis::new(rho_out, rho_in);
        let (n_in, n_out, dim) = (basis.n_in, basis.n_out, basis.dim);
        // Entry (r, c, t) of [n_out, n_in, kernel] row-major; tap t owns coefficients
        // t * dim .. (t + 1) * dim.
        // PyTorch's fan-in: input channels times taps.
        let fan_in = n_in * kernel;
        let weight = CoefficientMap::new(
            n_out * n_in * kernel,
            basis.terms,
            |e, s| {
                let (rc, t) = (e / kernel, e % kernel);
                let (k, v) = basis.term(rc, s);
                (t * dim + k, v)
            },
            dim * kernel,
            fan_in_bound(&basis, fan_in),
            device,
        );
        let b = EquivariantBasis::bias(rho_out);
        let bias = CoefficientMap::new(
            b.n_out,
            b.terms,
            |e, t| b.term(e, t),
            b.dim,
            fan_in_bound(&b, fan_in),
            device,
        );
        Self {
            weight,
            copies: None,
            bias,
            n_in,
            n_out,
            kernel,
            padding,
        }
    }

    /// The convolution from `n` copies of `b` to `m` copies of `a` (hidden channels in copies of
    /// the regular representation), its taps assembled by one matrix product.
    pub fn between_copies(
        a: &GroupRep,
        m: usize,
        b: &GroupRep,
        n: usize,
        kernel: usize,
        padding: usize,
        device: &Device,
    ) -> Self {
        let fan_in = n * b.dim * kernel;
        Self {
            weight: None,
            copies: CopiesMap::new(a, m, b, n, kernel, fan_in, device),
            bias: copies_bias(a, m, fan_in, device),
            n_in: n * b.dim,
            n_out: m * a.dim,
            kernel,
            padding,
        }
    }

    /// Parameters of the dense `Conv1d` of the same shape.
    pub fn dense_params(&self) -> usize {
        self.n_out * self.n_in * self.kernel + self.n_out
    }

    /// The convolution.
    ///
    /// # Shapes
    /// `[batch, n_in, length] -> [batch, n_out, length + 2 padding - kernel + 1]`.
    pub fn forward(&self, x: Tensor<3>) -> Tensor<3> {
        let device = x.device();
        let shape = [self.n_out, self.n_in, self.kernel];
        let w = match (&self.copies, &self.weight) {
            (Some(c), _) => c.conv(),
            (None, Some(m)) => m.assemble().reshape(shape),
            (None, None) => Tensor::zeros(shape, &device),
        };
        let b = self.bias.as_ref().map(CoefficientMap::assemble);
        conv1d(x, w, b, ConvOptions::new([1], [self.padding], [1], 1))
    }
}
