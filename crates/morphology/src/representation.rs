//! Representations of group elements on the spaces the data live in (docs/architecture.md, "The construction").
//!
//! - joints: `rho_Q(g) = P_g diag(s_g)` on positions, velocities and torques;
//! - base vectors (e.g. IMU acceleration): `R_g`; base pseudo-vectors (angular velocity): `det(R_g) R_g`;
//! - per-foot vectors (positions, forces): the branch permutation with `R_g` on each foot;
//! - per-foot labels (contact): the branch permutation.

use crate::group::Action;
use crate::tree::KinematicTree;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// Dense representation matrices of one group element on a given robot.
#[derive(Debug, Clone)]
pub struct Representation {
    /// `rho_Q(g)`, `[n_joints, n_joints]`.
    pub joints: DMatrix<f64>,
    /// `R_g`.
    pub vector: Matrix3<f64>,
    /// `det(R_g) R_g`.
    pub pseudo_vector: Matrix3<f64>,
    /// Block permutation with `R_g` blocks, `[3 n_feet, 3 n_feet]`.
    pub foot_vectors: DMatrix<f64>,
    /// Permutation of per-foot labels, `[n_feet, n_feet]`.
    pub foot_labels: DMatrix<f64>,
}

impl Representation {
    /// Builds all representation matrices of `action` on `tree`.
    pub fn new(action: &Action, tree: &KinematicTree) -> Self {
        let n = tree.joints.len();
        let nf = tree.feet.len();
        let mut joints = DMatrix::zeros(n, n);
        for (i, branch) in tree.branches.iter().enumerate() {
            let target = &tree.branches[action.perm[i]];
            for (k, (&src, &dst)) in branch.joints.iter().zip(&target.joints).enumerate() {
                joints[(dst, src)] = action.signs[i][k];
            }
        }
        let mut foot_vectors = DMatrix::zeros(3 * nf, 3 * nf);
        let mut foot_labels = DMatrix::zeros(nf, nf);
        for (i, branch) in tree.branches.iter().enumerate() {
            let (src, dst) = (branch.foot, tree.branches[action.perm[i]].foot);
            foot_labels[(dst, src)] = 1.0;
            foot_vectors
                .view_mut((3 * dst, 3 * src), (3, 3))
                .copy_from(&action.rotation);
        }
        Self {
            joints,
            vector: action.rotation,
            pseudo_vector: action.rotation * action.det(),
            foot_vectors,
            foot_labels,
        }
    }

    /// Acts on a joint-space vector (positions, velocities or torques).
    pub fn act_joints(&self, q: &DVector<f64>) -> DVector<f64> {
        &self.joints * q
    }

    /// Acts on centroidal momentum `[linear, angular]`: `R_g (+) det(R_g) R_g`.
    pub fn act_momentum(&self, h: &[f64; 6]) -> [f64; 6] {
        let l = self.vector * Vector3::new(h[0], h[1], h[2]);
        let k = self.pseudo_vector * Vector3::new(h[3], h[4], h[5]);
        [l.x, l.y, l.z, k.x, k.y, k.z]
    }

    /// The permutation this element induces on joint contact states (the 16-way label of the
    /// CNN baseline on a quadruped; paper, Experiments): state `s` has bit `f` set when foot `f`
    /// (in the tree's foot order) is in contact, and `g` carries foot `src` onto foot `dst`, so
    /// bit `dst` of `g . s` is bit `src` of `s`. Entry `s` of the result is `g . s`; there are
    /// `2^n_feet` states.
    pub fn contact_states(&self) -> Vec<usize> {
        let nf = self.foot_labels.nrows();
        let mut moves = vec![0usize; nf];
        for dst in 0..nf {
            for (src, to) in moves.iter_mut().enumerate() {
                if self.foot_labels[(dst, src)] != 0.0 {
                    *to = dst;
                }
            }
        }
        (0..1usize << nf)
            .map(|s| {
                moves
                    .iter()
                    .enumerate()
                    .filter(|&(src, _)| s >> src & 1 == 1)
                    .fold(0, |t, (_, &dst)| t | 1 << dst)
            })
            .collect()
    }
}
