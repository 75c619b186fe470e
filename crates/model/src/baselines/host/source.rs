//! Where a host layer's dense weight comes from: the trainable parameters as Burn holds them
//! ([`HostParam`], Burn's ids, shapes and layout, so records and the Adam state cross over
//! unchanged), and the linear map from a parameter to the dense tensor the products read
//! ([`Source`]).
//!
//! A `Linear`'s weight `[in, out]` and a plain bias are read as they are. Everything else is a
//! sparse map `dense[e] = sum_t value[t, e] * param[index[t, e]]`: the plain `Conv1d`'s
//! `[out, in, kernel]` weight permuted to the im2col layout `[kernel * in, out]` (one term of
//! value 1 per entry), and every equivariant weight and bias assembled from its basis
//! coefficients (paper, Experiments: the EMLP and ECNN baselines; the terms are the basis
//! elements' non-zero entries). The map is linear, so a coefficient's gradient is the adjoint
//! applied to the dense gradient, `g_param[index[t, e]] += value[t, e] * g_dense[e]`: the chain
//! rule through the basis.

use crate::error::ModelError;
use burn::module::{Param, ParamId};
use burn::tensor::Tensor;

/// A trainable parameter: its id and shape in the Burn module, its values in Burn's layout.
#[derive(Debug, Clone)]
pub(crate) struct HostParam {
    pub(crate) id: ParamId,
    pub(crate) shape: Vec<usize>,
    pub(crate) value: Vec<f32>,
}

impl HostParam {
    /// The values of a Burn parameter, checked against the `shape` the layer expects (a record
    /// from another model of other sizes fails here, not in a product).
    pub(crate) fn read<const D: usize>(
        param: &Param<Tensor<D>>,
        shape: &[usize],
    ) -> Result<Self, ModelError> {
        let value = param.val();
        let dims = value.dims().to_vec();
        if dims != shape {
            return Err(ModelError::Spec(format!(
                "a parameter has shape {dims:?} where the model needs {shape:?}"
            )));
        }
        Ok(Self {
            id: param.id,
            shape: dims,
            value: crate::hgnn::host::read_param(value)?,
        })
    }
}

/// Terms of a sparse map onto `entries` dense values, term-major: entry `e`'s term `t` is
/// `value[t * entries + e] * param[index[t * entries + e]]` (value 0: padding).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Terms {
    pub(crate) entries: usize,
    pub(crate) terms: usize,
    pub(crate) index: Vec<u32>,
    pub(crate) value: Vec<f32>,
}

impl Terms {
    /// One term per entry: `dense[e] = param[perm[e]]`.
    pub(crate) fn permutation(perm: impl Iterator<Item = usize>) -> Self {
        let index: Vec<u32> = perm.map(|i| i as u32).collect();
        Self {
            entries: index.len(),
            terms: 1,
            value: vec![1.0; index.len()],
            index,
        }
    }

    /// `entries` entries of `terms` (at least one) padding terms, to [`set`](Self::set).
    pub(crate) fn zeros(entries: usize, terms: usize) -> Self {
        let terms = terms.max(1);
        Self {
            entries,
            terms,
            index: vec![0; terms * entries],
            value: vec![0.0; terms * entries],
        }
    }

    /// Term `t` of entry `e` is `v * param[k]`.
    pub(crate) fn set(&mut self, e: usize, t: usize, k: usize, v: f32) {
        self.index[t * self.entries + e] = k as u32;
        self.value[t * self.entries + e] = v;
    }

    /// From a list of `(param index, value)` terms per entry, padded to the longest list.
    #[cfg(test)]
    pub(crate) fn from_lists(lists: &[Vec<(usize, f32)>]) -> Self {
        let mut terms = Self::zeros(lists.len(), lists.iter().map(Vec::len).max().unwrap_or(0));
        for (e, list) in lists.iter().enumerate() {
            for (t, &(k, v)) in list.iter().enumerate() {
                terms.set(e, t, k, v);
            }
        }
        terms
    }

    /// The same map read through a permutation of its entries: entry `e` of the result is
    /// entry `perm[e]` of `self` (an equivariant convolution's Burn layout to im2col's).
    pub(crate) fn permuted(&self, perm: &[usize]) -> Self {
        let n = perm.len();
        let mut index = vec![0u32; self.terms * n];
        let mut value = vec![0f32; self.terms * n];
        for t in 0..self.terms {
            for (e, &from) in perm.iter().enumerate() {
                index[t * n + e] = self.index[t * self.entries + from];
                value[t * n + e] = self.value[t * self.entries + from];
            }
        }
        Self {
            entries: n,
            terms: self.terms,
            index,
            value,
        }
    }

    /// The largest parameter index a term reads (for the bounds check at load).
    fn max_index(&self) -> usize {
        self.index.iter().map(|&i| i as usize).max().unwrap_or(0)
    }

    /// `dense = map(param)`.
    pub(crate) fn assemble(&self, param: &[f32], dense: &mut Vec<f32>) {
        let n = self.entries;
        dense.clear();
        dense.resize(n, 0.0);
        for t in 0..self.terms {
            let (index, value) = (
                &self.index[t * n..(t + 1) * n],
                &self.value[t * n..(t + 1) * n],
            );
            for ((d, &i), &v) in dense.iter_mut().zip(index).zip(value) {
                *d += v * param[i as usize];
            }
        }
    }

    /// `g_param += map^T(g_dense)`.
    pub(crate) fn scatter(&self, g_dense: &[f32], g_param: &mut [f32]) {
        let n = self.entries;
        for t in 0..self.terms {
            let (index, value) = (
                &self.index[t * n..(t + 1) * n],
                &self.value[t * n..(t + 1) * n],
            );
            for ((&g, &i), &v) in g_dense.iter().zip(index).zip(value) {
                g_param[i as usize] += v * g;
            }
        }
    }
}

/// The dense tensor of a layer's weight or bias.
#[derive(Debug, Clone)]
pub(crate) enum Source {
    /// Parameter `p` itself, in the layout the products read.
    Direct(usize),
    /// `Terms` applied to parameter `p`.
    Sparse(usize, Terms),
    /// Nothing to learn: `len` zeros (an equivariant map with no free coefficient).
    Zero(usize),
}

impl Source {
    /// The parameter this source reads, if any.
    pub(crate) fn param(&self) -> Option<usize> {
        match self {
            Self::Direct(p) | Self::Sparse(p, _) => Some(*p),
            Self::Zero(_) => None,
        }
    }

    /// Checks that the source reads `len` dense values from its parameter in `params`.
    pub(crate) fn check(&self, params: &[HostParam], len: usize) -> Result<(), ModelError> {
        let bad = |what: String| Err(ModelError::Spec(what));
        match self {
            Self::Direct(p) if params[*p].value.len() != len => bad(format!(
                "a parameter holds {} values where the layer needs {len}",
                params[*p].value.len()
            )),
            Self::Sparse(p, t)
                if t.entries != len
                    || (!t.index.is_empty() && t.max_index() >= params[*p].value.len()) =>
            {
                bad(format!(
                    "a basis map of {} entries over {} coefficients does not fit a layer of {len}",
                    t.entries,
                    params[*p].value.len()
                ))
            }
            Self::Zero(n) if *n != len => bad(format!("a zero map of {n} values for {len}")),
            _ => Ok(()),
        }
    }
}

/// The permutation from Burn's `Conv1d` weight `[out, in, kernel]` to the im2col layout
/// `[kernel * in, out]` the products read: entry `(k * in + c) * out + o` is Burn's
/// `(o * in + c) * kernel + k`.
pub(crate) fn conv_permutation(c_in: usize, c_out: usize, kernel: usize) -> Vec<usize> {
    let mut perm = Vec::with_capacity(kernel * c_in * c_out);
    for k in 0..kernel {
        for c in 0..c_in {
            for o in 0..c_out {
                perm.push((o * c_in + c) * kernel + k);
            }
        }
    }
    perm
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scatter_is_the_adjoint_of_assemble() {
        // <map(p), g> = <p, map^T(g)> for a two-term map with padding.
        let lists = vec![
            vec![(0, 1.0), (2, -0.5)],
            vec![(1, 2.0)],
            vec![],
            vec![(2, 0.25), (0, 3.0)],
        ];
        let terms = Terms::from_lists(&lists);
        let p = [0.3, -1.2, 0.7];
        let g = [1.0, -2.0, 0.5, 0.1];
        let mut dense = Vec::new();
        terms.assemble(&p, &mut dense);
        assert_eq!(dense[2], 0.0);
        assert!((dense[0] - (0.3 - 0.35)).abs() < 1e-7);
        let mut gp = [0.0; 3];
        terms.scatter(&g, &mut gp);
        let lhs: f32 = dense.iter().zip(&g).map(|(a, b)| a * b).sum();
        let rhs: f32 = p.iter().zip(&gp).map(|(a, b)| a * b).sum();
        assert!((lhs - rhs).abs() < 1e-6, "{lhs} vs {rhs}");
    }

    #[test]
    fn conv_permutation_reads_every_burn_entry_once() {
        let perm = conv_permutation(3, 5, 3);
        let mut seen = perm.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..45).collect::<Vec<_>>());
        // im2col entry (k = 2, c = 1, o = 4) is Burn's (o = 4, c = 1, k = 2).
        assert_eq!(perm[(2 * 3 + 1) * 5 + 4], (4 * 3 + 1) * 3 + 2);
    }
}
