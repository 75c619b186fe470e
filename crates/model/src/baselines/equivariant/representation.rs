//! Finite-group representations as explicit matrices, one per group element, for the
//! equivariant baselines (EMLP and ECNN; paper, Experiments).
//!
//! The baselines see the robot only through the [`Network`]'s encoder layout, decoder and
//! symmetries, so the group's multiplication table is recovered here from the matrices of the
//! full morphological representation (joints, vectors, pseudo-vectors, feet), which tell the
//! elements apart.

use crate::error::ModelError;
use crate::hgnn::network::Network;
use mshgnn_morphology::Representation;
use nalgebra::DMatrix;

/// Entries closer than this are equal (the matrices are built from exact signs and rotations).
const TOL: f64 = 1e-9;

/// `rho(g)` for every element `g` of a finite group, in the group's element order, checked to be
/// orthogonal and a homomorphism of the group's Cayley table.
#[derive(Debug, Clone)]
pub struct GroupRep {
    /// Dimension of the space acted on.
    pub dim: usize,
    /// `rho(g)`, `[dim, dim]`, one per element.
    pub matrices: Vec<DMatrix<f64>>,
}

/// The multiplication table of the group: `cayley[a][b]` is the index of `g_a g_b`.
pub type Cayley = Vec<Vec<usize>>;

impl GroupRep {
    /// Checks and wraps `matrices` (element order as `cayley`).
    ///
    /// # Errors
    /// [`ModelError::Spec`] when a matrix is not square of side `dim` or not orthogonal, or when
    /// `rho(a) rho(b) != rho(ab)` for some pair (e.g. one sign of one matrix flipped): the layer
    /// bases assume an orthogonal homomorphism, and a wrong one would silently give a model that
    /// is equivariant to nothing.
    pub fn new(
        name: &str,
        dim: usize,
        matrices: Vec<DMatrix<f64>>,
        cayley: &Cayley,
    ) -> Result<Self, ModelError> {
        let bad = |problem: String| ModelError::Spec(format!("representation {name}: {problem}"));
        if matrices.len() != cayley.len() {
            return Err(bad(format!(
                "{} matrices for a group of order {}",
                matrices.len(),
                cayley.len()
            )));
        }
        let eye = DMatrix::<f64>::identity(dim, dim);
        for (g, m) in matrices.iter().enumerate() {
            if m.nrows() != dim || m.ncols() != dim {
                return Err(bad(format!(
                    "element {g} is {}x{}, expected {dim}x{dim}",
                    m.nrows(),
                    m.ncols()
                )));
            }
            if (m.transpose() * m - &eye).abs().max() > TOL {
                return Err(bad(format!("element {g} is not orthogonal")));
            }
        }
        for (a, row) in cayley.iter().enumerate() {
            for (b, &ab) in row.iter().enumerate() {
                if (&matrices[a] * &matrices[b] - &matrices[ab]).abs().max() > TOL {
                    return Err(bad(format!(
                        "not a homomorphism: rho({a}) rho({b}) != rho({ab})"
                    )));
                }
            }
        }
        Ok(Self { dim, matrices })
    }

    /// Number of group elements.
    pub fn order(&self) -> usize {
        self.matrices.len()
    }

    /// The trivial representation on `dim` dimensions (every `rho(g)` the identity).
    pub fn trivial(order: usize, dim: usize) -> Self {
        Self {
            dim,
            matrices: vec![DMatrix::identity(dim, dim); order],
        }
    }

    /// The regular representation: `rho(g) e_h = e_{gh}`, a permutation of the `|G|` channels
    /// indexed by the group's elements. Pointwise nonlinearities and max-pooling commute with any
    /// permutation, which is why hidden features live in copies of it.
    pub fn regular(cayley: &Cayley) -> Self {
        let n = cayley.len();
        let matrices = cayley
            .iter()
            .map(|row| {
                let mut m = DMatrix::zeros(n, n);
                for (h, &gh) in row.iter().enumerate() {
                    m[(gh, h)] = 1.0;
                }
                m
            })
            .collect();
        Self { dim: n, matrices }
    }

    /// `copies` copies of `self`: `I_copies (x) rho(g)`, channel `k * dim + i` is component `i`
    /// of copy `k` (also the action on `copies` time steps of `self`, stacked time-major).
    pub fn copies(&self, copies: usize) -> Self {
        let d = self.dim;
        let matrices = self
            .matrices
            .iter()
            .map(|m| {
                let mut big = DMatrix::zeros(copies * d, copies * d);
                for k in 0..copies {
                    big.view_mut((k * d, k * d), (d, d)).copy_from(m);
                }
                big
            })
            .collect();
        Self {
            dim: copies * d,
            matrices,
        }
    }

    /// The permutation representation of `perms` (`perms[g][s]` is `g . s`):
    /// `rho(g) e_s = e_{g.s}`.
    pub fn permutation(perms: &[Vec<usize>]) -> Self {
        let n = perms.first().map_or(0, Vec::len);
        let matrices = perms
            .iter()
            .map(|p| {
                let mut m = DMatrix::zeros(n, n);
                for (s, &gs) in p.iter().enumerate() {
                    m[(gs, s)] = 1.0;
                }
                m
            })
            .collect();
        Self { dim: n, matrices }
    }

    /// `tr(rho(g))` per element, for the character formula of [`crate::baselines::equivariant::basis`].
    pub fn characters(&self) -> Vec<f64> {
        self.matrices.iter().map(|m| m.trace()).collect()
    }
}

/// The full morphological representation of one element as one block-diagonal matrix; two
/// elements with equal matrices act identically on everything a model can read or predict.
fn full_matrix(rep: &Representation) -> DMatrix<f64> {
    let blocks: [DMatrix<f64>; 5] = [
        rep.joints.clone(),
        DMatrix::from_iterator(3, 3, rep.vector.iter().copied()),
        DMatrix::from_iterator(3, 3, rep.pseudo_vector.iter().copied()),
        rep.foot_vectors.clone(),
        rep.foot_labels.clone(),
    ];
    let n: usize = blocks.iter().map(DMatrix::nrows).sum();
    let mut m = DMatrix::zeros(n, n);
    let mut at = 0;
    for b in &blocks {
        m.view_mut((at, at), (b.nrows(), b.ncols())).copy_from(b);
        at += b.nrows();
    }
    m
}

/// The Cayley table of `net.symmetries`, recovered from their matrices.
///
/// # Errors
/// [`ModelError::Spec`] when the symmetries are not a group acting faithfully (two elements
/// with the same matrices, or a product that is not among them).
pub fn cayley_of(net: &Network) -> Result<Cayley, ModelError> {
    let full: Vec<DMatrix<f64>> = net.symmetries.iter().map(|(_, r)| full_matrix(r)).collect();
    let find = |m: &DMatrix<f64>| -> Vec<usize> {
        full.iter()
            .enumerate()
            .filter(|(_, f)| (*f - m).abs().max() < TOL)
            .map(|(i, _)| i)
            .collect()
    };
    let names = |i: usize| net.symmetries[i].0.clone();
    (0..full.len())
        .map(|a| {
            (0..full.len())
                .map(|b| match find(&(&full[a] * &full[b])).as_slice() {
                    [c] => Ok(*c),
                    [] => Err(ModelError::Spec(format!(
                        "the symmetries are not closed: {} * {} is none of them",
                        names(a),
                        names(b)
                    ))),
                    _ => Err(ModelError::Spec(format!(
                        "the symmetries do not act faithfully: {} * {} matches several elements",
                        names(a),
                        names(b)
                    ))),
                })
                .collect()
        })
        .collect()
}

/// A row-major `[n, n]` action (as [`crate::InputLayout::action`] and
/// [`crate::OutputDecoder::action`] return) as a matrix.
pub fn from_row_major(n: usize, m: &[f64]) -> DMatrix<f64> {
    DMatrix::from_row_slice(n, n, m)
}

/// The representations the baselines read from a network: one time step of input, the
/// physical output, and the group's Cayley table.
#[derive(Debug, Clone)]
pub struct NetworkReps {
    /// Cayley table of `net.symmetries`.
    pub cayley: Cayley,
    /// `net.encoder.layout.action(rep)` per element, on `layout.width`.
    pub input: GroupRep,
    /// `net.decoder.action(rep)` per element, on `decoder.n_out`.
    pub output: GroupRep,
}

impl NetworkReps {
    /// Reads them from `net`.
    ///
    /// # Errors
    /// [`ModelError::Spec`] when the symmetries are not a faithful group or a representation is
    /// not an orthogonal homomorphism (see [`GroupRep::new`]).
    pub fn new(net: &Network) -> Result<Self, ModelError> {
        let cayley = cayley_of(net)?;
        let w = net.encoder.layout.width;
        let n_out = net.decoder.n_out;
        let input = GroupRep::new(
            "of the input",
            w,
            net.symmetries
                .iter()
                .map(|(_, r)| from_row_major(w, &net.encoder.layout.action(r)))
                .collect(),
            &cayley,
        )?;
        let output = GroupRep::new(
            "of the output",
            n_out,
            net.symmetries
                .iter()
                .map(|(_, r)| from_row_major(n_out, &net.decoder.action(r)))
                .collect(),
            &cayley,
        )?;
        Ok(Self {
            cayley,
            input,
            output,
        })
    }
}
