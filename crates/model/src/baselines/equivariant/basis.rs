//! The space of equivariant weights `{W : rho_out(g) W = W rho_in(g) for every g}` (the
//! constraint of an equivariant layer; paper, Experiments: the ECNN and EMLP baselines), solved
//! once per layer.
//!
//! Two exact paths:
//! - **signed permutations** (every `rho(g)` has one `+-1` per row and column: joint signs, the
//!   diagonal `R_g` of C2 and K4, the regular and contact-state permutations). With
//!   `rho(g) e_c = s_g(c) e_{pi_g(c)}` the constraint reads `W[pi_out(r), pi_in(c)] =
//!   s_out(r) s_in(c) W[r, c]`: the group acts on index pairs, each orbit carries one free
//!   coefficient, and an orbit whose signs contradict themselves is zero. No linear algebra, so it
//!   scales to 512 x 512 hidden layers.
//! - **general orthogonal** (C3's 120-degree `R_g` on 3-vectors): the coordinates split into the
//!   connected blocks the matrices couple; on each pair of blocks, the Reynolds projector
//!   `P = (1/|G|) sum_g rho_out(g) (x) rho_in(g)` on row-major `vec(W)` is the orthogonal projector
//!   onto the solutions, and its singular vectors of singular value 1 are an orthonormal basis.
//!
//! Either way the result is a list of terms per weight entry, `W[r, c] = sum_t value_t *
//! theta[index_t]`, which the layers gather inside Burn's autodiff.

use crate::baselines::equivariant::representation::GroupRep;
use nalgebra::DMatrix;

/// Entries closer than this are equal.
const TOL: f64 = 1e-9;

/// A basis of the equivariant maps from one representation to another, as the terms of each
/// weight entry.
#[derive(Debug, Clone, PartialEq)]
pub struct EquivariantBasis {
    /// Rows of `W` (dimension of `rho_out`).
    pub n_out: usize,
    /// Columns of `W` (dimension of `rho_in`).
    pub n_in: usize,
    /// Number of free coefficients (the dimension of the solution space).
    pub dim: usize,
    /// Terms per entry (1 on the signed-permutation path), padded with value 0.
    pub terms: usize,
    /// Coefficient of term `t` of entry `e = r * n_in + c`, at `e * terms + t`. Flat arrays, not
    /// a list per entry: a flattened convolution trunk feeds a 4736 x 2048 layer.
    pub index: Vec<u32>,
    /// Value of the same term (0: padding).
    pub value: Vec<f64>,
}

impl EquivariantBasis {
    /// Solves the constraint for `rho_out`, `rho_in` (of the same group, element order alike).
    pub fn new(rho_out: &GroupRep, rho_in: &GroupRep) -> Self {
        match (signed_permutation(rho_out), signed_permutation(rho_in)) {
            (Some(o), Some(i)) => orbits(&o, &i),
            _ => general(rho_out, rho_in),
        }
    }

    /// The biases an equivariant layer may have: the invariant vectors of `rho_out`, as maps
    /// from the one-dimensional trivial representation.
    pub fn bias(rho_out: &GroupRep) -> Self {
        Self::new(rho_out, &GroupRep::trivial(rho_out.order(), 1))
    }

    /// Term `t` of entry `e` (`e = r * n_in + c`): `(coefficient, value)`.
    pub fn term(&self, e: usize, t: usize) -> (usize, f64) {
        let i = e * self.terms + t;
        (self.index[i] as usize, self.value[i])
    }

    /// `W` for coefficients `theta` (length [`dim`](Self::dim)).
    pub fn weight(&self, theta: &[f64]) -> DMatrix<f64> {
        DMatrix::from_fn(self.n_out, self.n_in, |r, c| {
            (0..self.terms)
                .map(|t| {
                    let (k, v) = self.term(r * self.n_in + c, t);
                    if v == 0.0 {
                        0.0
                    } else {
                        v * theta[k]
                    }
                })
                .sum()
        })
    }

    /// Basis element `k` (the weight with `theta = e_k`).
    pub fn element(&self, k: usize) -> DMatrix<f64> {
        let mut theta = vec![0.0; self.dim];
        theta[k] = 1.0;
        self.weight(&theta)
    }

    /// `sum_k ||B_k||_F^2`: with coefficients of variance `s^2`, the entries' mean variance is
    /// `s^2 * norm_sq / (n_out n_in)`, which the layers' initialisation uses.
    pub fn norm_sq(&self) -> f64 {
        self.value.iter().map(|v| v * v).sum()
    }

    fn from_lists(n_out: usize, n_in: usize, dim: usize, lists: &[Vec<(usize, f64)>]) -> Self {
        let terms = lists.iter().map(Vec::len).max().unwrap_or(0).max(1);
        let mut index = vec![0u32; lists.len() * terms];
        let mut value = vec![0.0; lists.len() * terms];
        for (e, list) in lists.iter().enumerate() {
            for (t, &(k, v)) in list.iter().enumerate() {
                index[e * terms + t] = k as u32;
                value[e * terms + t] = v;
            }
        }
        Self {
            n_out,
            n_in,
            dim,
            terms,
            index,
            value,
        }
    }
}

/// The dimension of the equivariant maps by the character formula,
/// `(1/|G|) sum_g tr(rho_out(g)) tr(rho_in(g))` (real orthogonal representations), for checking
/// [`EquivariantBasis::new`] against an independent count.
pub fn character_dimension(rho_out: &GroupRep, rho_in: &GroupRep) -> f64 {
    let sum: f64 = rho_out
        .characters()
        .iter()
        .zip(rho_in.characters())
        .map(|(a, b)| a * b)
        .sum();
    sum / rho_out.order() as f64
}

/// `rho(g) e_c = sign[g][c] e_{perm[g][c]}` for every element, when every matrix is a signed
/// permutation.
struct SignedPermutation {
    perm: Vec<Vec<usize>>,
    sign: Vec<Vec<f64>>,
}

fn signed_permutation(rep: &GroupRep) -> Option<SignedPermutation> {
    let n = rep.dim;
    let mut perm = Vec::with_capacity(rep.order());
    let mut sign = Vec::with_capacity(rep.order());
    for m in &rep.matrices {
        let (mut p, mut s) = (vec![0; n], vec![0.0; n]);
        for c in 0..n {
            let mut found = None;
            for r in 0..n {
                let v = m[(r, c)];
                if v.abs() > TOL {
                    if found.is_some() || (v.abs() - 1.0).abs() > TOL {
                        return None;
                    }
                    found = Some((r, v.signum()));
                }
            }
            let (r, v) = found?;
            p[c] = r;
            s[c] = v;
        }
        perm.push(p);
        sign.push(s);
    }
    Some(SignedPermutation { perm, sign })
}

/// The signed-permutation path: one coefficient per sign-consistent orbit of index pairs.
fn orbits(out: &SignedPermutation, inp: &SignedPermutation) -> EquivariantBasis {
    let n_out = out.perm.first().map_or(0, Vec::len);
    let n_in = inp.perm.first().map_or(0, Vec::len);
    let mut index = vec![0u32; n_out * n_in];
    let mut value = vec![0.0; n_out * n_in];
    let mut seen = vec![false; n_out * n_in];
    // The orbit of the current representative, with each member's sign (0: not reached yet).
    let mut orbit_sign = vec![0.0f64; n_out * n_in];
    let mut members = Vec::new();
    let mut dim = 0;
    for p0 in 0..n_out * n_in {
        if seen[p0] {
            continue;
        }
        let (r0, c0) = (p0 / n_in, p0 % n_in);
        let mut consistent = true;
        members.clear();
        for g in 0..out.perm.len() {
            let q = out.perm[g][r0] * n_in + inp.perm[g][c0];
            let s = out.sign[g][r0] * inp.sign[g][c0];
            if orbit_sign[q] == 0.0 {
                orbit_sign[q] = s;
                members.push(q);
            } else if orbit_sign[q] != s {
                consistent = false;
            }
        }
        for &q in &members {
            seen[q] = true;
            if consistent {
                index[q] = dim as u32;
                value[q] = orbit_sign[q];
            }
            orbit_sign[q] = 0.0;
        }
        if consistent {
            dim += 1;
        }
    }
    EquivariantBasis {
        n_out,
        n_in,
        dim,
        terms: 1,
        index,
        value,
    }
}

/// Blocks of coordinates that the matrices couple (connected components of their supports);
/// every `rho(g)` is block-diagonal on them.
fn blocks(rep: &GroupRep) -> Vec<Vec<usize>> {
    let n = rep.dim;
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for m in &rep.matrices {
        for r in 0..n {
            for c in 0..n {
                if m[(r, c)].abs() > TOL {
                    let (a, b) = (root(&mut parent, r), root(&mut parent, c));
                    parent[a] = b;
                }
            }
        }
    }
    let mut by_root: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 0..n {
        let r = root(&mut parent, i);
        by_root[r].push(i);
    }
    by_root.into_iter().filter(|b| !b.is_empty()).collect()
}

fn restrict(rep: &GroupRep, idx: &[usize]) -> Vec<DMatrix<f64>> {
    rep.matrices
        .iter()
        .map(|m| DMatrix::from_fn(idx.len(), idx.len(), |r, c| m[(idx[r], idx[c])]))
        .collect()
}

/// Orthonormal basis of the equivariant `[a, b]` blocks, as row-major vectors: the range of the
/// Reynolds projector.
fn block_basis(a: &[DMatrix<f64>], b: &[DMatrix<f64>]) -> Vec<Vec<f64>> {
    let (na, nb) = (a[0].nrows(), b[0].nrows());
    let mut p = DMatrix::<f64>::zeros(na * nb, na * nb);
    for (ag, bg) in a.iter().zip(b) {
        p += ag.kronecker(bg);
    }
    p /= a.len() as f64;
    let svd = p.svd(true, false);
    let Some(u) = svd.u else {
        return Vec::new();
    };
    svd.singular_values
        .iter()
        .enumerate()
        .filter(|(_, &s)| s > 0.5)
        .map(|(k, _)| u.column(k).iter().copied().collect())
        .collect()
}

/// The general path: Reynolds projector per pair of coupled blocks; blocks with the same
/// matrices (the copies of a hidden representation) share one solve.
fn general(rho_out: &GroupRep, rho_in: &GroupRep) -> EquivariantBasis {
    let (n_out, n_in) = (rho_out.dim, rho_in.dim);
    let out_blocks = blocks(rho_out);
    let in_blocks = blocks(rho_in);
    let out_mats: Vec<_> = out_blocks.iter().map(|b| restrict(rho_out, b)).collect();
    let in_mats: Vec<_> = in_blocks.iter().map(|b| restrict(rho_in, b)).collect();
    let same = |x: &[DMatrix<f64>], y: &[DMatrix<f64>]| {
        x.len() == y.len()
            && x.iter()
                .zip(y)
                .all(|(p, q)| p.shape() == q.shape() && (p - q).abs().max() < TOL)
    };
    let mut cache: Vec<(usize, usize, Vec<Vec<f64>>)> = Vec::new();
    let mut entries: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n_out * n_in];
    let mut dim = 0;
    for (bo, rows) in out_blocks.iter().enumerate() {
        for (bi, cols) in in_blocks.iter().enumerate() {
            let hit = cache.iter().position(|(co, ci, _)| {
                same(&out_mats[*co], &out_mats[bo]) && same(&in_mats[*ci], &in_mats[bi])
            });
            let at = match hit {
                Some(at) => at,
                None => {
                    cache.push((bo, bi, block_basis(&out_mats[bo], &in_mats[bi])));
                    cache.len() - 1
                }
            };
            for v in &cache[at].2 {
                for (i, &r) in rows.iter().enumerate() {
                    for (j, &c) in cols.iter().enumerate() {
                        let x = v[i * cols.len() + j];
                        if x.abs() > 1e-12 {
                            entries[r * n_in + c].push((dim, x));
                        }
                    }
                }
                dim += 1;
            }
        }
    }
    EquivariantBasis::from_lists(n_out, n_in, dim, &entries)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::baselines::equivariant::representation::Cayley;

    fn cyclic(n: usize) -> Cayley {
        (0..n)
            .map(|a| (0..n).map(|b| (a + b) % n).collect())
            .collect()
    }

    fn klein() -> Cayley {
        (0..4).map(|a| (0..4).map(|b| a ^ b).collect()).collect()
    }

    fn diag(signs: &[f64]) -> DMatrix<f64> {
        DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(signs))
    }

    /// C3 acting on R^3 by 120-degree rotations about z.
    fn c3_rotation() -> GroupRep {
        let rot = |k: usize| {
            let t = 2.0 * std::f64::consts::PI * k as f64 / 3.0;
            DMatrix::from_row_slice(
                3,
                3,
                &[t.cos(), -t.sin(), 0.0, t.sin(), t.cos(), 0.0, 0.0, 0.0, 1.0],
            )
        };
        GroupRep::new("c3 rotation", 3, (0..3).map(rot).collect(), &cyclic(3)).unwrap()
    }

    fn assert_solves(basis: &EquivariantBasis, out: &GroupRep, inp: &GroupRep) {
        for k in 0..basis.dim {
            let w = basis.element(k);
            assert!(w.abs().max() > 0.0, "basis element {k} is zero");
            for (a, b) in out.matrices.iter().zip(&inp.matrices) {
                let err = (a * &w - &w * b).abs().max();
                assert!(err < 1e-12, "element {k}: constraint violated by {err:e}");
            }
        }
        // Linearly independent: the Gram matrix of the flattened elements has full rank.
        let flat = DMatrix::from_fn(basis.n_out * basis.n_in, basis.dim, |e, k| {
            basis.element(k)[(e / basis.n_in, e % basis.n_in)]
        });
        assert_eq!(flat.rank(1e-9), basis.dim);
        let expected = character_dimension(out, inp);
        assert_eq!(basis.dim as f64, expected.round());
        assert!((expected - expected.round()).abs() < 1e-9);
    }

    #[test]
    fn c2_regular_to_sign_flip_has_the_character_dimension() {
        let c2 = cyclic(2);
        let reg = GroupRep::regular(&c2).copies(3);
        let inp = GroupRep::new(
            "x",
            3,
            vec![diag(&[1.0, 1.0, 1.0]), diag(&[1.0, -1.0, 1.0])],
            &c2,
        )
        .unwrap();
        let basis = EquivariantBasis::new(&reg, &inp);
        assert_solves(&basis, &reg, &inp);
        assert_eq!(basis.dim, 9);
        assert_eq!(basis.terms, 1);
        let bias = EquivariantBasis::bias(&inp);
        assert_eq!(bias.dim, 2);
    }

    #[test]
    fn k4_regular_layers_have_the_character_dimension() {
        let k4 = klein();
        let reg = GroupRep::regular(&k4).copies(2);
        let inp = GroupRep::new(
            "x",
            4,
            vec![
                diag(&[1.0, 1.0, 1.0, 1.0]),
                diag(&[-1.0, 1.0, -1.0, 1.0]),
                diag(&[1.0, -1.0, -1.0, 1.0]),
                diag(&[-1.0, -1.0, 1.0, 1.0]),
            ],
            &k4,
        )
        .unwrap();
        for (o, i) in [(&reg, &inp), (&inp, &reg), (&reg, &reg), (&inp, &inp)] {
            let basis = EquivariantBasis::new(o, i);
            assert_solves(&basis, o, i);
        }
        // Regular to regular: |G| free values per pair of copies.
        assert_eq!(EquivariantBasis::new(&reg, &reg).dim, 2 * 2 * 4);
    }

    #[test]
    fn c3_rotation_takes_the_general_path_with_the_character_dimension() {
        let c3 = cyclic(3);
        let rot = c3_rotation();
        let reg = GroupRep::regular(&c3).copies(2);
        for (o, i) in [(&reg, &rot), (&rot, &reg), (&rot, &rot)] {
            let basis = EquivariantBasis::new(o, i);
            assert_solves(&basis, o, i);
        }
        // Hom(R^3, R^3) under rotations about z: a rotation-scaling in the plane plus z -> z.
        assert_eq!(EquivariantBasis::new(&rot, &rot).dim, 3);
        assert!(EquivariantBasis::new(&reg, &rot).terms > 1);
        assert_eq!(EquivariantBasis::bias(&rot).dim, 1);
    }

    #[test]
    fn general_path_agrees_with_the_orbit_path_on_signed_permutations() {
        // Hiding a signed permutation behind a rotation of the z axis by 180 degrees (still a
        // signed permutation) and behind a general rotation must give the same dimension.
        let k4 = klein();
        let reg = GroupRep::regular(&k4);
        let fast = EquivariantBasis::new(&reg, &reg);
        let slow = general(&reg, &reg);
        assert_eq!(fast.dim, slow.dim);
        assert_solves(&slow, &reg, &reg);
    }

    #[test]
    fn a_flipped_sign_is_refused_as_not_a_homomorphism() {
        let c2 = cyclic(2);
        let good = vec![diag(&[1.0, 1.0]), diag(&[1.0, -1.0])];
        assert!(GroupRep::new("x", 2, good.clone(), &c2).is_ok());
        let mut bad = good;
        bad[0][(1, 1)] = -1.0; // the identity with one sign flipped: rho(e)^2 != rho(e)
        let err = GroupRep::new("x", 2, bad, &c2).unwrap_err();
        assert!(err.to_string().contains("not a homomorphism"), "{err}");
    }
}
