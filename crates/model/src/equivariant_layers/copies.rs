//! The weight of an equivariant map between copies of two small representations, assembled by
//! one matrix product: with `rho_out = I_m (x) A` and `rho_in = I_n (x) B`, every equivariant `W`
//! has blocks `W_ij = sum_k theta[i, j, k] K_k`, where `K_k` is a basis of the equivariant
//! `A <- B` maps. Hidden layers in copies of the regular representation are of this form, and
//! `theta @ K` (backward: two products) is far cheaper than gathering each of the `m a n b`
//! entries (a 4736 x 2048 layer behind the ECNN's convolutions).

use crate::equivariant_layers::basis::EquivariantBasis;
use crate::equivariant_layers::representation::GroupRep;
use burn::module::{Module, Param};
use burn::nn::Initializer;
use burn::tensor::{Device, Tensor, TensorData};

/// Coefficients `theta [taps, m, n, dim]` and the block basis `K [dim, a b]`.
#[derive(Module, Debug)]
pub struct CopiesMap {
    /// The free parameters, `[taps * m * n * dim]`.
    pub coefficients: Param<Tensor<1>>,
    /// Block basis, row `k` is `K_k` row-major `[a, b]`.
    basis: Tensor<2>,
    /// Output copies `m`, input copies `n`, block sizes `a`, `b`, kernel taps, basis dimension.
    shape: [usize; 6],
}

impl CopiesMap {
    /// `taps` independent equivariant maps `I_n (x) B -> I_m (x) A`, coefficients drawn from
    /// `U(-bound, bound)` with the bound that gives every entry PyTorch's fan-in scale for
    /// `fan_in` inputs. `None` when the only equivariant block map is zero.
    pub fn new(
        a: &GroupRep,
        m: usize,
        b: &GroupRep,
        n: usize,
        taps: usize,
        fan_in: usize,
        device: &Device,
    ) -> Option<Self> {
        let k = EquivariantBasis::new(a, b);
        if k.dim == 0 {
            return None;
        }
        let (da, db) = (a.dim, b.dim);
        let mut rows = vec![0.0f32; k.dim * da * db];
        for i in 0..k.dim {
            let e = k.element(i);
            for r in 0..da {
                for c in 0..db {
                    rows[i * da * db + r * db + c] = e[(r, c)] as f32;
                }
            }
        }
        // Entries have mean variance a^2/3 * ||K||^2 / (a b); PyTorch's is 1 / (3 fan_in).
        let bound = ((da * db) as f64 / (fan_in.max(1) as f64 * k.norm_sq())).sqrt();
        Some(Self {
            coefficients: Initializer::Uniform {
                min: -bound,
                max: bound,
            }
            .init([taps * m * n * k.dim], device),
            basis: Tensor::<2>::from_data(TensorData::new(rows, [k.dim, da * db]), device),
            shape: [m, n, da, db, taps, k.dim],
        })
    }

    /// Number of free coefficients.
    pub fn dim(&self) -> usize {
        let [m, n, _, _, taps, d] = self.shape;
        taps * m * n * d
    }

    /// `[taps, m, n, a, b]`: block `(i, j)` of tap `t`.
    fn blocks(&self) -> Tensor<5> {
        let [m, n, a, b, taps, d] = self.shape;
        self.coefficients
            .val()
            .reshape([taps * m * n, d])
            .matmul(self.basis.clone())
            .reshape([taps, m, n, a, b])
    }

    /// `W^T`, `[n b, m a]` (Burn's `Linear` layout); tap 0.
    pub fn linear_t(&self) -> Tensor<2> {
        let [m, n, a, b, _, _] = self.shape;
        // [1, m, n, a, b] -> [n, b, m, a] (the leading tap axis has size 1).
        self.blocks()
            .reshape([m, n, a, b])
            .permute([1, 3, 0, 2])
            .reshape([n * b, m * a])
    }

    /// The convolution weight `[m a, n b, taps]` (Burn's `Conv1d` layout).
    pub fn conv(&self) -> Tensor<3> {
        let [m, n, a, b, taps, _] = self.shape;
        self.blocks()
            .permute([1, 3, 2, 4, 0])
            .reshape([m * a, n * b, taps])
    }
}
