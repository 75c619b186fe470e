//! Exact rotations for the accepted candidates, so that their closure is a finite group.
//!
//! A candidate's `R_g` is built from axes read off the URDF (joint origins, hips, inertia). A
//! description written with a few decimals (`xyz="-0.05 0.0866 0"`, `rpy="0 0 2.0944"`) gives
//! axes that are off by about 1e-5, and two such near-reflections generate a group that never
//! closes: [`Group::generate`](crate::Group::generate) compares elements to 1e-9 and stops at
//! [`MAX_ORDER`] elements. The momentum defect of each candidate is small either way; what is
//! missing is the group. This module finds it:
//!
//! 1. close the accepted actions under composition, comparing rotations to [`CLOSE`], a tolerance
//!    far below the distance between two distinct elements of any group of at most
//!    [`MAX_ORDER`] elements (rotations by `2 pi / 128` already differ by 0.05) and far above
//!    what a few decimals in a URDF leave;
//! 2. make the closed set an exact representation by averaging over the group, `R_i <- polar(1/n
//!    sum_j R_j^T R_(j i))`: for an exact representation the sum is `R_i` itself, and for a near
//!    one each step squares the error (the ε-representation argument of Grove, Karcher and Ruh,
//!    "Group actions and curvature", Invent. Math. 23, 1974); a few steps reach round-off.
//!
//! The corrected rotations go into the symmetry file, whose generators then close exactly;
//! their momentum defect is measured again, on the corrected matrices, before anything is
//! accepted.

use crate::group::{Action, MAX_ORDER};
use nalgebra::Matrix3;

/// How far (largest entry) two rotations with the same branch permutation may be and still be
/// taken for one group element while closing.
pub(crate) const CLOSE: f64 = 1e-2;

/// Steps of the averaging at most; each squares the error, so a 1e-5 start needs three.
const MAX_STEPS: usize = 30;

/// The homomorphism defect the averaging stops at (round-off of 3x3 products of unit entries).
const EXACT: f64 = 1e-14;

/// The actions with their rotations replaced by those of an exact finite group, or `None` when
/// they do not close into at most [`MAX_ORDER`] elements within [`CLOSE`] (the caller then
/// reports the closure as it is). Permutations and joint signs are kept as they are.
pub(crate) fn exact_actions(actions: &[Action]) -> Option<Vec<Action>> {
    if actions.is_empty() {
        return Some(Vec::new());
    }
    let (perms, mut rotations, table) = close(actions)?;
    let n = rotations.len();
    for _ in 0..MAX_STEPS {
        if defect(&rotations, &table) < EXACT {
            break;
        }
        rotations = (0..n)
            .map(|i| {
                let sum: Matrix3<f64> = (0..n)
                    .map(|j| rotations[j].transpose() * rotations[table[j][i]])
                    .sum();
                polar(sum / n as f64)
            })
            .collect::<Option<_>>()?;
    }
    if defect(&rotations, &table) > 1e-12 {
        return None;
    }
    actions
        .iter()
        .map(|a| {
            let k = find(&perms, &rotations, &a.perm, &a.rotation)?;
            Some(Action {
                perm: a.perm.clone(),
                rotation: rotations[k],
                signs: a.signs.clone(),
            })
        })
        .collect()
}

/// The tolerant closure: its elements' permutations and rotations (identity first) and the
/// multiplication table `table[a][b] = index of a * b`.
#[allow(clippy::type_complexity)]
fn close(actions: &[Action]) -> Option<(Vec<Vec<usize>>, Vec<Matrix3<f64>>, Vec<Vec<usize>>)> {
    let branches = actions[0].perm.len();
    let mut perms = vec![(0..branches).collect::<Vec<_>>()];
    let mut rotations = vec![Matrix3::identity()];
    let mut next = 0;
    while next < perms.len() {
        for g in actions {
            let perm = compose_perm(&perms[next], &g.perm);
            let rotation = rotations[next] * g.rotation;
            if find(&perms, &rotations, &perm, &rotation).is_none() {
                if perms.len() == MAX_ORDER {
                    return None;
                }
                perms.push(perm);
                rotations.push(rotation);
            }
        }
        next += 1;
    }
    let n = perms.len();
    let mut table = vec![vec![0; n]; n];
    for a in 0..n {
        for b in 0..n {
            let perm = compose_perm(&perms[a], &perms[b]);
            table[a][b] = find(&perms, &rotations, &perm, &(rotations[a] * rotations[b]))?;
        }
    }
    Some((perms, rotations, table))
}

/// The branch permutation of `a * b` as [`Action::compose`] composes them (first `b`, then `a`):
/// branch `i` goes to `a[b[i]]`.
fn compose_perm(a: &[usize], b: &[usize]) -> Vec<usize> {
    b.iter().map(|&j| a[j]).collect()
}

fn find(
    perms: &[Vec<usize>],
    rotations: &[Matrix3<f64>],
    perm: &[usize],
    rotation: &Matrix3<f64>,
) -> Option<usize> {
    (0..perms.len()).find(|&k| perms[k] == perm && (rotations[k] - rotation).abs().max() < CLOSE)
}

/// Largest `|R_a R_b - R_(a b)|` over the table.
fn defect(rotations: &[Matrix3<f64>], table: &[Vec<usize>]) -> f64 {
    let n = rotations.len();
    (0..n)
        .flat_map(|a| (0..n).map(move |b| (a, b)))
        .map(|(a, b)| {
            (rotations[a] * rotations[b] - rotations[table[a][b]])
                .abs()
                .max()
        })
        .fold(0.0, f64::max)
}

/// The orthogonal factor of `m` (`U V^T` of its SVD), the orthogonal matrix nearest to it.
fn polar(m: Matrix3<f64>) -> Option<Matrix3<f64>> {
    let svd = m.svd(true, true);
    Some(svd.u? * svd.v_t?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Vector3};

    fn reflection(normal_deg: f64) -> Matrix3<f64> {
        let t = normal_deg.to_radians();
        let n = Vector3::new(t.cos(), t.sin(), 0.0);
        Matrix3::identity() - 2.0 * n * n.transpose()
    }

    fn action(perm: Vec<usize>, rotation: Matrix3<f64>) -> Action {
        let signs = vec![vec![1.0]; perm.len()];
        Action {
            perm,
            rotation,
            signs,
        }
    }

    #[test]
    fn two_near_mirrors_of_a_tripod_become_the_exact_d3() {
        // Mirrors 60 degrees apart, each off by a few 1e-5 degrees, as four decimals leave them.
        let a = action(vec![0, 2, 1], reflection(90.00003));
        let b = action(vec![1, 0, 2], reflection(29.99998));
        let exact = exact_actions(&[a, b]).expect("closes");
        let (ra, rb) = (exact[0].rotation, exact[1].rotation);
        let rot = ra * rb;
        // (ab)^3 = e exactly, and each mirror is an exact involution.
        assert!((rot * rot * rot - Matrix3::identity()).abs().max() < 1e-13);
        assert!((ra * ra - Matrix3::identity()).abs().max() < 1e-13);
        assert!((rb * rb - Matrix3::identity()).abs().max() < 1e-13);
        // The correction moves each mirror by no more than its error.
        assert!((ra - reflection(90.0)).abs().max() < 1e-5);
    }

    #[test]
    fn exact_generators_are_kept_to_round_off() {
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), 2.0 * std::f64::consts::PI / 3.0)
            .into_inner();
        let exact = exact_actions(&[action(vec![1, 2, 0], r)]).expect("closes");
        assert!((exact[0].rotation - r).abs().max() < 1e-15);
    }

    #[test]
    fn a_rotation_of_no_finite_order_does_not_close() {
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), 1.0).into_inner();
        assert!(exact_actions(&[action(vec![0], r)]).is_none());
    }
}
