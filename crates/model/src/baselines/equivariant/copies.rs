//! The weight of an equivariant map between copies of two small representations, assembled by
//! one matrix product: with `rho_out = I_m (x) A` and `rho_in = I_n (x) B`, every equivariant `W`
//! has blocks `W_ij = sum_k theta[i, j, k] K_k`, where `K_k` is a basis of the equivariant
//! `A <- B` maps. Hidden layers in copies of the regular representation are of this form.
//!
//! - [`CopiesMap`] (convolutions): `theta @ K`, one product, assembles the kernel; far cheaper
//!   than gathering each of its `m a n b taps` entries.
//! - [`CopiesLinear`] (linear layers): the weight is never assembled. `y = W x` is computed as
//!   `z[j, k, alpha] = (K_k x_j)[alpha]` (a product with the small stacked `K`) and then
//!   `y[i, alpha] = sum_{j,k} theta[j k, i] z[j, k, alpha]`, one product with the coefficient
//!   matrix itself: the FLOPs of the dense layer, with the permutations on activations instead
//!   of on a `4736 x 2048` weight (the ECNN's first fully connected layer).

use crate::baselines::equivariant::basis::EquivariantBasis;
use crate::baselines::equivariant::representation::GroupRep;
use crate::baselines::host::source::Terms;
use crate::error::ModelError;
use burn::module::{Module, Param};
use burn::nn::Initializer;
use burn::tensor::{Device, Tensor, TensorData};

/// Block basis `K_k` of the equivariant `A <- B` maps, and the coefficient bound for PyTorch's
/// fan-in scale (entries of mean variance `bound^2/3 * ||K||^2 / (a b)` = `1 / (3 fan_in)`).
fn block_basis(a: &GroupRep, b: &GroupRep, fan_in: usize) -> Option<(EquivariantBasis, f64)> {
    let k = EquivariantBasis::new(a, b);
    if k.dim == 0 {
        return None;
    }
    let bound = ((a.dim * b.dim) as f64 / (fan_in.max(1) as f64 * k.norm_sq())).sqrt();
    Some((k, bound))
}

/// The non-zero `(k, K_k[alpha, beta])` of each block entry `alpha * b + beta`, from the basis
/// rows `[dim, a b]`.
fn block_terms(
    basis: &Tensor<2>,
    d: usize,
    a: usize,
    b: usize,
) -> Result<Vec<Vec<(usize, f32)>>, ModelError> {
    let rows = crate::hgnn::dense::read_host(basis.clone())?;
    Ok((0..a * b)
        .map(|e| {
            (0..d)
                .filter_map(|k| {
                    let v = rows[k * a * b + e];
                    (v != 0.0).then_some((k, v))
                })
                .collect()
        })
        .collect())
}

/// `I_n (x) B -> I_m (x) A` without assembling the weight (see the module docs).
#[derive(Module, Debug)]
pub struct CopiesLinear {
    /// The free parameters `theta`, `[n * dim, m]`: row `j * dim + k`, column `i`.
    pub coefficients: Param<Tensor<2>>,
    /// Stacked basis, `[b, dim * a]`: entry `(beta, k * a + alpha)` is `K_k[alpha, beta]`.
    stacked: Tensor<2>,
    /// The basis, `[dim, a b]`, row `k` is `K_k` row-major (for [`CopiesLinear::weight_t`]).
    basis: Tensor<2>,
    /// `m`, `n`, `a`, `b`, `dim`.
    shape: [usize; 5],
}

impl CopiesLinear {
    /// The map from `n` copies of `b` to `m` copies of `a`, drawn at the fan-in scale of
    /// `n b` inputs; `None` when the only equivariant block map is zero.
    pub fn new(a: &GroupRep, m: usize, b: &GroupRep, n: usize, device: &Device) -> Option<Self> {
        let (k, bound) = block_basis(a, b, n * b.dim)?;
        let (da, db, d) = (a.dim, b.dim, k.dim);
        let mut stacked = vec![0.0f32; db * d * da];
        let mut rows = vec![0.0f32; d * da * db];
        for kk in 0..d {
            let e = k.element(kk);
            for al in 0..da {
                for be in 0..db {
                    stacked[be * d * da + kk * da + al] = e[(al, be)] as f32;
                    rows[kk * da * db + al * db + be] = e[(al, be)] as f32;
                }
            }
        }
        Some(Self {
            coefficients: Initializer::Uniform {
                min: -bound,
                max: bound,
            }
            .init([n * d, m], device),
            stacked: Tensor::<2>::from_data(TensorData::new(stacked, [db, d * da]), device),
            basis: Tensor::<2>::from_data(TensorData::new(rows, [d, da * db]), device),
            shape: [m, n, da, db, d],
        })
    }

    /// `y = W x` for rows `x` of `n b` (copy-major) values.
    ///
    /// # Shapes
    /// `[batch, n b] -> [batch, m a]`.
    pub fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        let [m, n, a, b, d] = self.shape;
        let [batch, _] = x.dims();
        x.reshape([batch * n, b])
            .matmul(self.stacked.clone())
            .reshape([batch, n, d, a])
            .permute([0, 3, 1, 2])
            .reshape([batch * a, n * d])
            .matmul(self.coefficients.val())
            .reshape([batch, a, m])
            .swap_dims(1, 2)
            .reshape([batch, m * a])
    }

    /// `W^T` `[n b, m a]` as host [`Terms`] over the coefficients: entry
    /// `(j b + beta, i a + alpha)` is `sum_k theta[j dim + k, i] K_k[alpha, beta]`.
    ///
    /// # Errors
    /// [`ModelError::TensorRead`] when the basis cannot be read back.
    pub(crate) fn host_terms(&self) -> Result<Terms, ModelError> {
        let [m, n, a, b, d] = self.shape;
        let k = block_terms(&self.basis, d, a, b)?;
        let mut terms = Terms::zeros(n * b * m * a, k.iter().map(Vec::len).max().unwrap_or(0));
        for j in 0..n {
            for beta in 0..b {
                for i in 0..m {
                    for alpha in 0..a {
                        let e = (j * b + beta) * (m * a) + i * a + alpha;
                        for (t, &(kk, v)) in k[alpha * b + beta].iter().enumerate() {
                            terms.set(e, t, (j * d + kk) * m + i, v);
                        }
                    }
                }
            }
        }
        Ok(terms)
    }

    /// `W^T`, `[n b, m a]`, assembled (for inspection and tests; the forward does without).
    pub fn weight_t(&self) -> Tensor<2> {
        let [m, n, a, b, d] = self.shape;
        self.coefficients
            .val()
            .reshape([n, d, m])
            .swap_dims(1, 2)
            .reshape([n * m, d])
            .matmul(self.basis.clone())
            .reshape([n, m, a, b])
            .permute([0, 3, 1, 2])
            .reshape([n * b, m * a])
    }
}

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
        let (k, bound) = block_basis(a, b, fan_in)?;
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

    /// The convolution weight `[m a, n b, taps]` as host [`Terms`] over the coefficients: entry
    /// `(i a + alpha, j b + beta, t)` is `sum_k theta[((t m + i) n + j) dim + k] K_k[alpha, beta]`.
    ///
    /// # Errors
    /// [`ModelError::TensorRead`] when the basis cannot be read back.
    pub(crate) fn host_terms(&self) -> Result<Terms, ModelError> {
        let [m, n, a, b, taps, d] = self.shape;
        let k = block_terms(&self.basis, d, a, b)?;
        let entries = m * a * n * b * taps;
        let mut terms = Terms::zeros(entries, k.iter().map(Vec::len).max().unwrap_or(0));
        for i in 0..m {
            for alpha in 0..a {
                for j in 0..n {
                    for beta in 0..b {
                        for t in 0..taps {
                            let e = ((i * a + alpha) * (n * b) + j * b + beta) * taps + t;
                            for (s, &(kk, v)) in k[alpha * b + beta].iter().enumerate() {
                                terms.set(e, s, ((t * m + i) * n + j) * d + kk, v);
                            }
                        }
                    }
                }
            }
        }
        Ok(terms)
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

    /// The convolution weight `[m a, n b, taps]` (Burn's `Conv1d` layout).
    pub fn conv(&self) -> Tensor<3> {
        let [m, n, a, b, taps, _] = self.shape;
        self.blocks()
            .permute([1, 3, 2, 4, 0])
            .reshape([m * a, n * b, taps])
    }
}
