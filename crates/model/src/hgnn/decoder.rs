//! The morphological output decoder (paper, step 6) and the task heads.
//!
//! Output node `(p, q)` predicts in the frame of its class representative; the decoder applies
//! `rho(g_p)` to carry it onto the physical branch `g_p . b_q` (foot vectors by `R_p`, momentum by
//! `R_p (+) det(R_p) R_p`, labels unchanged). Instances of the same physical foot, and all base
//! nodes for momentum, are averaged for the prediction (docs/architecture.md).

use crate::error::ModelError;
use crate::spec::{ModelSpec, Task};
use mshgnn_graph::{HeteroGraph, NodeType};
use mshgnn_morphology::{KinematicTree, Representation};
use nalgebra::Matrix3;

/// Fixed linear maps from the network's output nodes to the physical prediction.
#[derive(Debug, Clone)]
pub struct OutputDecoder {
    /// The node type the head reads.
    pub out_node: NodeType,
    /// Outputs per node (2 logits, 1 or 3 force components, 6 momentum components).
    pub node_width: usize,
    /// Output nodes.
    pub nodes: usize,
    /// Block-diagonal `rho(g_p)` per node, row-major `[nodes * node_width, nodes * node_width]`.
    pub per_instance: Vec<f32>,
    /// Averaging of instances onto physical outputs, row-major `[n_out, nodes * node_width]`.
    pub pool: Vec<f32>,
    /// Physical outputs: feet x node_width, or 6 for momentum.
    pub n_out: usize,
}

impl OutputDecoder {
    /// Builds the decoder of the spec's task.
    ///
    /// # Errors
    /// [`ModelError::Spec`] for a 1-D force head under a group whose `R_g` moves the z axis (it
    /// would not be invariant), or a GRF width other than 1 or 3.
    pub fn new(
        graph: &HeteroGraph,
        tree: &KinematicTree,
        spec: &ModelSpec,
    ) -> Result<Self, ModelError> {
        let group = &graph.group;
        let reps: Vec<Representation> = group
            .elements
            .iter()
            .map(|e| Representation::new(&e.action, tree))
            .collect();
        let matrix_of = |p: usize| {
            if spec.paper_literal_encoder {
                &reps[group.inverse[p]]
            } else {
                &reps[p]
            }
        };
        let (out_node, node_width) = match spec.task {
            Task::Contact => (NodeType::Foot, 2),
            Task::Grf => match spec.grf_dims {
                1 | 3 => (NodeType::Foot, spec.grf_dims),
                d => {
                    return Err(ModelError::Spec(format!(
                        "grf_dims must be 1 or 3, not {d}"
                    )))
                }
            },
            Task::Com => (NodeType::Base, 6),
        };
        if spec.task == Task::Grf && spec.grf_dims == 1 {
            if let Some(e) = group.elements.iter().find(|e| {
                let z = e.action.rotation.column(2);
                (z - nalgebra::Vector3::z()).abs().max() > 1e-12
            }) {
                return Err(ModelError::Spec(format!(
                    "a 1-D (vertical) force head is not invariant under element \"{}\" of {}: its R_g moves the z axis; use grf_dims = 3",
                    e.name, group.name
                )));
            }
        }
        let elements: Vec<(usize, usize)> = match out_node {
            NodeType::Foot => graph.feet.iter().map(|f| (f.element, f.foot)).collect(),
            _ => graph.base.iter().map(|b| (b.element, 0)).collect(),
        };
        let nodes = elements.len();
        let n = nodes * node_width;
        let mut per_instance = vec![0.0f32; n * n];
        for (i, &(p, _)) in elements.iter().enumerate() {
            let rep = matrix_of(p);
            let block: Vec<Vec<f64>> = match (spec.task, node_width) {
                (Task::Contact, _) | (Task::Grf, 1) => identity(node_width),
                (Task::Grf, _) => to_rows(&rep.vector),
                (Task::Com, _) => {
                    let mut b = identity(6);
                    for r in 0..3 {
                        for c in 0..3 {
                            b[r][c] = rep.vector[(r, c)];
                            b[3 + r][3 + c] = rep.pseudo_vector[(r, c)];
                        }
                    }
                    b
                }
            };
            for r in 0..node_width {
                for c in 0..node_width {
                    per_instance[(i * node_width + r) * n + i * node_width + c] =
                        block[r][c] as f32;
                }
            }
        }
        let n_out = match out_node {
            NodeType::Foot => tree.feet.len() * node_width,
            _ => node_width,
        };
        let mut pool = vec![0.0f32; n_out * n];
        let targets: Vec<usize> = elements.iter().map(|&(_, f)| f).collect();
        for (i, &f) in targets.iter().enumerate() {
            let count = targets.iter().filter(|&&g| g == f).count() as f32;
            for c in 0..node_width {
                pool[(f * node_width + c) * n + i * node_width + c] = 1.0 / count;
            }
        }
        Ok(Self {
            out_node,
            node_width,
            nodes,
            per_instance,
            pool,
            n_out,
        })
    }

    /// The group action on the physical prediction, row-major `[n_out, n_out]`.
    pub fn action(&self, rep: &Representation) -> Vec<f64> {
        let n = self.n_out;
        let mut m = vec![0.0; n * n];
        match (self.out_node, self.node_width) {
            (NodeType::Foot, 3) => {
                for r in 0..n {
                    for c in 0..n {
                        m[r * n + c] = rep.foot_vectors[(r, c)];
                    }
                }
            }
            (NodeType::Foot, w) => {
                let nf = n / w;
                for r in 0..nf {
                    for c in 0..nf {
                        for k in 0..w {
                            m[(r * w + k) * n + c * w + k] = rep.foot_labels[(r, c)];
                        }
                    }
                }
            }
            _ => {
                for r in 0..3 {
                    for c in 0..3 {
                        m[r * n + c] = rep.vector[(r, c)];
                        m[(3 + r) * n + 3 + c] = rep.pseudo_vector[(r, c)];
                    }
                }
            }
        }
        m
    }
}

fn identity(n: usize) -> Vec<Vec<f64>> {
    (0..n)
        .map(|r| (0..n).map(|c| if r == c { 1.0 } else { 0.0 }).collect())
        .collect()
}

fn to_rows(m: &Matrix3<f64>) -> Vec<Vec<f64>> {
    (0..3)
        .map(|r| (0..3).map(|c| m[(r, c)]).collect())
        .collect()
}
