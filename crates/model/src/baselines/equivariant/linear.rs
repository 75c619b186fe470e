//! [`EquivariantLinear`]: `y = x W^T + b` with `W` and `b` confined to the equivariant
//! subspaces of [`EquivariantBasis`]; the free parameters are the basis coefficients, and the
//! weight is assembled from them in the forward pass, inside Burn's autodiff (a gather of the
//! coefficients by a fixed index tensor times a fixed value tensor: the sparse form of
//! `coefficients.matmul(basis)`, since every basis element is supported on one block).

use crate::baselines::equivariant::basis::EquivariantBasis;
use crate::baselines::equivariant::copies::CopiesLinear;
use crate::baselines::equivariant::representation::GroupRep;
use crate::baselines::host::source::Terms;
use crate::error::ModelError;
use burn::module::{Module, Param};
use burn::nn::Initializer;
use burn::tensor::module::linear;
use burn::tensor::{Device, Int, Tensor, TensorData};

/// Free coefficients and the fixed map that spreads them over a weight tensor's entries:
/// `entry[e] = sum_t values[t, e] * coefficients[index[t, e]]`.
#[derive(Module, Debug)]
pub struct CoefficientMap {
    /// The free parameters, `[dim]`.
    pub coefficients: Param<Tensor<1>>,
    /// Coefficient of each term, `[terms * entries]` (term-major; padding points at 0 with value 0).
    index: Tensor<1, Int>,
    /// Value of each term, `[terms, entries]`.
    values: Tensor<2>,
    /// Entries of the assembled tensor.
    entries: usize,
    /// Terms per entry.
    terms: usize,
}

impl CoefficientMap {
    /// `entries` entries of `terms` terms each, `term(e, t)` giving `(coefficient, value)`
    /// (value 0: padding); `dim` coefficients in all, drawn uniformly from `[-bound, bound]`.
    /// `None` when there is nothing to learn (`dim = 0`).
    pub fn new(
        entries: usize,
        terms: usize,
        term: impl Fn(usize, usize) -> (usize, f64),
        dim: usize,
        bound: f64,
        device: &Device,
    ) -> Option<Self> {
        if dim == 0 {
            return None;
        }
        let n = entries;
        let mut index = vec![0i64; terms * n];
        let mut values = vec![0.0f32; terms * n];
        for t in 0..terms {
            for e in 0..n {
                let (k, v) = term(e, t);
                if v != 0.0 {
                    index[t * n + e] = k as i64;
                    values[t * n + e] = v as f32;
                }
            }
        }
        Some(Self {
            coefficients: Initializer::Uniform {
                min: -bound,
                max: bound,
            }
            .init([dim], device),
            index: Tensor::<1, Int>::from_data(TensorData::new(index, [terms * n]), device),
            values: Tensor::<2>::from_data(TensorData::new(values, [terms, n]), device),
            entries: n,
            terms,
        })
    }

    /// Free coefficients.
    pub fn dim(&self) -> usize {
        self.coefficients.val().dims()[0]
    }

    /// The map as host [`Terms`] over the coefficients (the host engine assembles with them and
    /// maps gradients back through them).
    ///
    /// # Errors
    /// [`ModelError::TensorRead`] when the fixed tensors cannot be read back.
    pub(crate) fn host_terms(&self) -> Result<Terms, ModelError> {
        let index = self
            .index
            .clone()
            .into_data()
            .convert::<i64>()
            .try_into_vec::<i64>()
            .map_err(|e| ModelError::Spec(format!("a basis index does not read back: {e:?}")))?;
        let value = crate::hgnn::dense::read_host(self.values.clone())?;
        Ok(Terms {
            entries: self.entries,
            terms: self.terms,
            index: index.into_iter().map(|i| i.max(0) as u32).collect(),
            value,
        })
    }

    /// The assembled entries, `[entries]`.
    pub fn assemble(&self) -> Tensor<1> {
        let gathered = self
            .coefficients
            .val()
            .select(0, self.index.clone())
            .reshape([self.terms, self.entries]);
        (gathered * self.values.clone())
            .sum_dim(0)
            .reshape([self.entries])
    }
}

/// The uniform bound that gives the assembled entries PyTorch's fan-in scale: entries of
/// variance `1 / (3 fan_in)`, as `U(-1/sqrt(fan_in), 1/sqrt(fan_in))`. Coefficients of variance
/// `a^2 / 3` give entries of mean variance `a^2/3 * norm_sq / entries`.
pub fn fan_in_bound(basis: &EquivariantBasis, fan_in: usize) -> f64 {
    let entries = (basis.n_out * basis.n_in) as f64;
    let norm_sq = basis.norm_sq().max(f64::MIN_POSITIVE);
    (entries / (fan_in.max(1) as f64 * norm_sq)).sqrt()
}

/// The invariant biases of `m` copies of `a`: the invariants of `a`, once per copy, at the
/// fan-in scale of `fan_in` inputs.
pub fn copies_bias(
    a: &GroupRep,
    m: usize,
    fan_in: usize,
    device: &Device,
) -> Option<CoefficientMap> {
    let one = EquivariantBasis::bias(a);
    let da = a.dim;
    CoefficientMap::new(
        m * da,
        one.terms,
        |e, t| {
            let (k, v) = one.term(e % da, t);
            ((e / da) * one.dim + k, v)
        },
        m * one.dim,
        fan_in_bound(&one, fan_in),
        device,
    )
}

/// A linear layer equivariant from `rho_in` to `rho_out`: `rho_out(g) f(x) = f(rho_in(g) x)`.
///
/// Parameters: [`EquivariantBasis::dim`] weight coefficients plus the dimension of the invariant
/// subspace of `rho_out` for the bias (Burn's `num_params` counts these); the dense layer it
/// stands for has `n_in n_out + n_out` ([`dense_params`](Self::dense_params)).
#[derive(Module, Debug)]
pub struct EquivariantLinear {
    /// Weight coefficients, assembled into `W^T` `[n_in, n_out]` by a gather (None: zero, or
    /// the weight is in `copies`).
    pub weight: Option<CoefficientMap>,
    /// Weight coefficients between copies of two small representations, applied without
    /// assembling the weight (see [`CopiesLinear`]).
    pub copies: Option<CopiesLinear>,
    /// Bias coefficients, assembled into `b` `[n_out]` (None: no invariant bias).
    pub bias: Option<CoefficientMap>,
    /// Input width.
    pub n_in: usize,
    /// Output width.
    pub n_out: usize,
    /// Whether a bias was asked for (it may still have no free coefficient).
    pub with_bias: bool,
}

impl EquivariantLinear {
    /// Solves the constraint for `rho_in -> rho_out` and draws the coefficients on `device`.
    pub fn new(rho_in: &GroupRep, rho_out: &GroupRep, bias: bool, device: &Device) -> Self {
        let w = EquivariantBasis::new(rho_out, rho_in);
        Self::from_bases(
            &w,
            bias.then(|| EquivariantBasis::bias(rho_out)).as_ref(),
            device,
        )
    }

    /// The layer of solved bases (`weight`: `rho_in -> rho_out`, `bias`: invariants of `rho_out`).
    pub fn from_bases(
        weight: &EquivariantBasis,
        bias: Option<&EquivariantBasis>,
        device: &Device,
    ) -> Self {
        let (n_in, n_out) = (weight.n_in, weight.n_out);
        // W^T row-major: entry (c, r) at c * n_out + r.
        let weight_map = CoefficientMap::new(
            n_in * n_out,
            weight.terms,
            |e, t| weight.term((e % n_out) * n_in + e / n_out, t),
            weight.dim,
            fan_in_bound(weight, n_in),
            device,
        );
        let bias_map = bias.and_then(|b| {
            // The bias's fan-in scale is the weight's: U(-1/sqrt(n_in), 1/sqrt(n_in)) per entry.
            CoefficientMap::new(
                b.n_out,
                b.terms,
                |e, t| b.term(e, t),
                b.dim,
                fan_in_bound(b, n_in),
                device,
            )
        });
        Self {
            weight: weight_map,
            copies: None,
            bias: bias_map,
            n_in,
            n_out,
            with_bias: bias.is_some(),
        }
    }

    /// The layer from `n` copies of `b` to `m` copies of `a` (e.g. between hidden layers in
    /// copies of the regular representation), applied by two matrix products without assembling
    /// its weight.
    pub fn between_copies(
        a: &GroupRep,
        m: usize,
        b: &GroupRep,
        n: usize,
        bias: bool,
        device: &Device,
    ) -> Self {
        let n_in = n * b.dim;
        Self {
            weight: None,
            copies: CopiesLinear::new(a, m, b, n, device),
            bias: if bias {
                copies_bias(a, m, n_in, device)
            } else {
                None
            },
            n_in,
            n_out: m * a.dim,
            with_bias: bias,
        }
    }

    /// `W^T`, `[n_in, n_out]`, assembled from the coefficients.
    pub fn weight_t(&self, device: &Device) -> Tensor<2> {
        match (&self.copies, &self.weight) {
            (Some(c), _) => c.weight_t(),
            (None, Some(m)) => m.assemble().reshape([self.n_in, self.n_out]),
            (None, None) => Tensor::zeros([self.n_in, self.n_out], device),
        }
    }

    /// Parameters of the dense layer of the same shape, `n_in n_out (+ n_out)`.
    pub fn dense_params(&self) -> usize {
        self.n_in * self.n_out + if self.with_bias { self.n_out } else { 0 }
    }

    /// `y = x W^T + b`.
    ///
    /// # Shapes
    /// `[batch, n_in] -> [batch, n_out]`.
    pub fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        let bias = self.bias.as_ref().map(CoefficientMap::assemble);
        match &self.copies {
            Some(c) => {
                let y = c.forward(x);
                match bias {
                    Some(b) => y + b.unsqueeze::<2>(),
                    None => y,
                }
            }
            None => {
                let w = self.weight_t(&x.device());
                linear(x, w, bias)
            }
        }
    }
}
