//! Automorphism check (paper, Theorem "Permutation Automorphism"): for every group element `h`,
//! the node permutation `rho_b(h)` (left multiplication on `p`) must map every edge type onto
//! itself, `rho_b A_t rho_b^T = A_t`, and preserve node types.

use crate::error::GraphError;
use crate::hetero::{GraphKind, HeteroGraph};
use crate::types::NodeType;

/// Node permutation of one element, per node type: `perm[t][i]` is the image of node `i` of type `t`.
pub type NodePermutation = [Vec<usize>; 3];

impl HeteroGraph {
    /// The node permutation of left multiplication by element `h`: `(p, q, k) -> (h p, q, k)`.
    pub fn node_permutation(&self, h: usize) -> Result<NodePermutation, GraphError> {
        let cayley = &self.group.cayley;
        // MI-HGNN instances all carry element 0; there they are told apart by their branch.
        let mi = self.kind == GraphKind::MiHgnn;
        let base = self.base.iter().map(|b| cayley[h][b.element]).collect();
        let find = |pred: &dyn Fn(usize) -> bool, n: usize, what: &str| {
            (0..n).find(|&i| pred(i)).ok_or_else(|| {
                GraphError::Invalid(format!("no {what} node is the image under element {h}"))
            })
        };
        let joints = self
            .joints
            .iter()
            .map(|j| {
                let p = cayley[h][j.element];
                find(
                    &|i| {
                        let o = &self.joints[i];
                        o.element == p
                            && o.class == j.class
                            && o.dof == j.dof
                            && (!mi || o.branch == j.branch)
                    },
                    self.joints.len(),
                    "joint",
                )
            })
            .collect::<Result<_, _>>()?;
        let feet = self
            .feet
            .iter()
            .map(|f| {
                let p = cayley[h][f.element];
                find(
                    &|i| {
                        let o = &self.feet[i];
                        o.element == p && o.class == f.class && (!mi || o.branch == f.branch)
                    },
                    self.feet.len(),
                    "foot",
                )
            })
            .collect::<Result<_, _>>()?;
        Ok([base, joints, feet])
    }

    /// Checks that a node permutation maps every edge type onto itself; the first violation is
    /// described in the error.
    pub fn check_permutation(
        &self,
        element: &str,
        perm: &NodePermutation,
    ) -> Result<(), GraphError> {
        for t in NodeType::ALL {
            let p = &perm[t.index()];
            let mut hit = vec![false; p.len()];
            for &i in p {
                if i >= p.len() || std::mem::replace(&mut hit[i], true) {
                    return Err(GraphError::NotAutomorphism {
                        element: element.into(),
                        problem: format!("the {t} node map is not a permutation"),
                    });
                }
            }
        }
        for et in &self.edge_types {
            let mut edges = et.edges.clone();
            edges.sort_unstable();
            let mut mapped: Vec<(usize, usize)> = et
                .edges
                .iter()
                .map(|&(s, d)| (perm[et.src.index()][s], perm[et.dst.index()][d]))
                .collect();
            mapped.sort_unstable();
            if mapped != edges {
                let missing = mapped
                    .iter()
                    .find(|e| edges.binary_search(e).is_err())
                    .copied()
                    .unwrap_or_default();
                return Err(GraphError::NotAutomorphism {
                    element: element.into(),
                    problem: format!("edge type {} maps an edge onto {} {} -> {} {}, which is not one of its edges", et.name, et.src, missing.0, et.dst, missing.1),
                });
            }
        }
        Ok(())
    }

    /// Checks every group element; returns how many were checked.
    pub fn check_automorphisms(&self) -> Result<usize, GraphError> {
        for (h, e) in self.group.elements.iter().enumerate() {
            let perm = self.node_permutation(h)?;
            self.check_permutation(&e.name, &perm)?;
        }
        Ok(self.group.order())
    }
}
