//! The morphological input encoder (paper, step 6; docs/architecture.md's convention).
//!
//! Node `(p, q)` reads the physical data of branch `g_p . b_q` and brings it into the frame of the
//! class representative `b_q` by `rho(g_p)^-1`: joint scalars by the sign of `rho_Q(g_p)^-1`, base
//! and foot vectors by `R_p^T`, pseudo-vectors by `det(R_p) R_p^T`. Acting with `g` on the input
//! then permutes the encoded features by `p -> g p`, which the graph automorphism carries through.
//! The paper's theorem writes `rho(g_p)`; that variant is kept behind
//! [`ModelSpec::paper_literal_encoder`] for the negative test (it is wrong for C3).

use crate::channels::{Channel, ChannelKind};
use crate::error::ModelError;
use crate::spec::{ModelSpec, Task, WindowNorm};
use mshgnn_graph::{HeteroGraph, NodeType};
use mshgnn_morphology::{KinematicTree, Representation};
use nalgebra::Matrix3;

/// Where each input channel sits in one time step of physical data.
#[derive(Debug, Clone, PartialEq)]
pub struct InputLayout {
    /// Channels and their first column, in column order.
    pub channels: Vec<(Channel, usize)>,
    /// Columns per time step.
    pub width: usize,
    /// Joints of the robot.
    pub n_joints: usize,
    /// Feet of the robot.
    pub n_feet: usize,
}

impl InputLayout {
    /// Lays out `channels` base first, then joints, then feet (each group in the order given).
    pub fn new(channels: &[Channel], n_joints: usize, n_feet: usize) -> Self {
        let mut ordered = Vec::new();
        for t in NodeType::ALL {
            ordered.extend(channels.iter().copied().filter(|c| c.node_type() == t));
        }
        let mut width = 0;
        let channels = ordered
            .into_iter()
            .map(|c| {
                let at = width;
                width += c.columns(n_joints, n_feet);
                (c, at)
            })
            .collect();
        Self {
            channels,
            width,
            n_joints,
            n_feet,
        }
    }

    /// First column of a channel, if present.
    pub fn offset(&self, channel: Channel) -> Option<usize> {
        self.channels
            .iter()
            .find(|(c, _)| *c == channel)
            .map(|(_, o)| *o)
    }

    /// Column groups that transform together: `(first column, size, kind)`; joint channels are
    /// one group per joint, vectors one group of 3. An iterator, because per-window
    /// normalisation walks it for every window of a control loop.
    pub fn groups(&self) -> impl Iterator<Item = (usize, usize, ChannelKind)> + '_ {
        self.channels.iter().flat_map(move |&(c, at)| {
            let kind = c.kind();
            let (count, stride, size) = match kind {
                ChannelKind::JointScalar => (self.n_joints, 1, 1),
                ChannelKind::FootVector => (self.n_feet, 3, 3),
                _ => (1, 3, 3),
            };
            (0..count).map(move |i| (at + stride * i, size, kind))
        })
    }

    /// The group action on one time step, as a dense `[width, width]` row-major matrix.
    pub fn action(&self, rep: &Representation) -> Vec<f64> {
        let w = self.width;
        let mut m = vec![0.0; w * w];
        for &(c, at) in &self.channels {
            let n = c.columns(self.n_joints, self.n_feet);
            let block = |r: usize, col: usize| -> f64 {
                match c.kind() {
                    ChannelKind::BaseVector => rep.vector[(r, col)],
                    ChannelKind::BasePseudoVector => rep.pseudo_vector[(r, col)],
                    ChannelKind::JointScalar => rep.joints[(r, col)],
                    ChannelKind::FootVector => rep.foot_vectors[(r, col)],
                }
            };
            for r in 0..n {
                for col in 0..n {
                    m[(at + r) * w + at + col] = block(r, col);
                }
            }
        }
        m
    }
}

/// The sparse linear map from one time step of physical data to one node type's channels.
#[derive(Debug, Clone)]
pub struct TypeEncoder {
    /// Nodes of this type.
    pub nodes: usize,
    /// Scalar channels each node reads per time step (0: the node gets [`constant`](Self::constant)).
    pub per_node: usize,
    /// The input of every node of a type that reads no channel: see [`constant_input`].
    pub constant: Vec<f32>,
    /// For node `n`, channel `c`: the `(column, coefficient)` terms, at `n * per_node + c`.
    pub rows: Vec<Vec<(usize, f32)>>,
}

/// Turns physical windows into per-node input features for the network.
#[derive(Debug, Clone)]
pub struct InputEncoder {
    /// Physical layout of one time step.
    pub layout: InputLayout,
    /// Time steps per window.
    pub history: usize,
    /// Per node type (`NodeType::index`).
    pub types: [TypeEncoder; 3],
    /// Per-window normalisation applied before encoding.
    pub window_norm: WindowNorm,
}

impl InputEncoder {
    /// Builds the encoder of `graph` for the spec's inputs.
    ///
    /// # Errors
    /// [`ModelError::Spec`] when per-channel normalisation is asked for a group with a
    /// non-diagonal `R_g` (it would not commute), or a channel appears twice.
    pub fn new(
        graph: &HeteroGraph,
        tree: &KinematicTree,
        spec: &ModelSpec,
    ) -> Result<Self, ModelError> {
        for (i, c) in spec.inputs.iter().enumerate() {
            if spec.inputs[..i].contains(c) {
                return Err(ModelError::Spec(format!(
                    "input channel \"{}\" is listed twice",
                    c.name()
                )));
            }
        }
        let group = &graph.group;
        if spec.window_norm == WindowNorm::PerChannel {
            if let Some(e) = group.elements.iter().find(|e| {
                let r = e.action.rotation;
                (0..3).any(|i| (0..3).any(|j| i != j && r[(i, j)].abs() > 1e-12))
            }) {
                return Err(ModelError::Spec(format!(
                    "per-channel window normalisation does not commute with element \"{}\" of {} \
                     (its R_g mixes axes); use window_norm = \"per-vector\"",
                    e.name, group.name
                )));
            }
        }
        let layout = InputLayout::new(&spec.inputs, tree.joints.len(), tree.feet.len());
        let reps: Vec<Representation> = group
            .elements
            .iter()
            .map(|e| Representation::new(&e.action, tree))
            .collect();
        let literal = spec.paper_literal_encoder;
        // The matrix node p applies: rho(g_p)^-1 (ours) or rho(g_p) (the paper's literal form).
        let rep_of = |p: usize| {
            if literal {
                &reps[p]
            } else {
                &reps[group.inverse[p]]
            }
        };
        let channels_of = |t: NodeType| -> Vec<(Channel, usize)> {
            layout
                .channels
                .iter()
                .copied()
                .filter(|(c, _)| c.node_type() == t)
                .collect()
        };
        let vector_rows = |m: &Matrix3<f64>, at: usize| -> Vec<Vec<(usize, f32)>> {
            (0..3)
                .map(|r| {
                    (0..3)
                        .filter(|&c| m[(r, c)] != 0.0)
                        .map(|c| (at + c, m[(r, c)] as f32))
                        .collect()
                })
                .collect()
        };

        let base_ch = channels_of(NodeType::Base);
        let mut base_rows = Vec::new();
        for b in &graph.base {
            let rep = rep_of(b.element);
            for &(c, at) in &base_ch {
                let m = match c.kind() {
                    ChannelKind::BasePseudoVector => rep.pseudo_vector,
                    _ => rep.vector,
                };
                base_rows.extend(vector_rows(&m, at));
            }
        }
        let joint_ch = channels_of(NodeType::Joint);
        let mut joint_rows = Vec::new();
        for j in &graph.joints {
            let rep = rep_of(j.element);
            // The coefficient rho maps physical joint `j.joint` with: the only non-zero entry of
            // its column.
            let coeff = (0..tree.joints.len())
                .map(|r| rep.joints[(r, j.joint)])
                .find(|v| *v != 0.0)
                .unwrap_or(1.0);
            for &(_, at) in &joint_ch {
                joint_rows.push(vec![(at + j.joint, coeff as f32)]);
            }
        }
        let foot_ch = channels_of(NodeType::Foot);
        let mut foot_rows = Vec::new();
        for f in &graph.feet {
            let rep = rep_of(f.element);
            for &(_, at) in &foot_ch {
                foot_rows.extend(vector_rows(&rep.vector, at + 3 * f.foot));
            }
        }
        let per = |ch: &[(Channel, usize)]| ch.iter().map(|(c, _)| c.per_node()).sum::<usize>();
        let types = [
            TypeEncoder {
                nodes: graph.base.len(),
                per_node: per(&base_ch),
                constant: constant_input(NodeType::Base, spec.task),
                rows: base_rows,
            },
            TypeEncoder {
                nodes: graph.joints.len(),
                per_node: per(&joint_ch),
                constant: constant_input(NodeType::Joint, spec.task),
                rows: joint_rows,
            },
            TypeEncoder {
                nodes: graph.feet.len(),
                per_node: per(&foot_ch),
                constant: constant_input(NodeType::Foot, spec.task),
                rows: foot_rows,
            },
        ];
        Ok(Self {
            layout,
            history: spec.history,
            types,
            window_norm: spec.window_norm,
        })
    }

    /// Input width per node type: `per_node * history`, or the width of its constant input
    /// ([`constant_input`]) when a type reads no channel, or 0 when it has no nodes.
    pub fn in_widths(&self) -> [usize; 3] {
        self.types.each_ref().map(|t| {
            if t.nodes == 0 {
                0
            } else if t.per_node == 0 {
                t.constant.len()
            } else {
                t.per_node * self.history
            }
        })
    }

    /// Appends the node features of one (already normalised) window `[history, width]` to `out`:
    /// per node type, `[nodes, per_node * history]` row-major, channel-major within a node
    /// (`c * history + t`).
    ///
    /// The window is transposed into `columns` (a scratch buffer the caller keeps, so a control
    /// loop allocates nothing) first, so each node channel is a few scaled column sums over
    /// contiguous memory.
    pub fn encode_into(&self, window: &[f32], columns: &mut Vec<f32>, out: &mut [Vec<f32>; 3]) {
        let (h, w) = (self.history, self.layout.width);
        columns.clear();
        columns.resize(h * w, 0.0);
        for (step, row) in window.chunks_exact(w).take(h).enumerate() {
            for (col, &v) in row.iter().enumerate() {
                columns[col * h + step] = v;
            }
        }
        for (t, enc) in self.types.iter().enumerate() {
            let dst = &mut out[t];
            if enc.per_node == 0 {
                for _ in 0..enc.nodes {
                    dst.extend_from_slice(&enc.constant);
                }
                continue;
            }
            for row in &enc.rows {
                let at = dst.len();
                dst.resize(at + h, 0.0);
                let target = &mut dst[at..];
                for &(col, k) in row {
                    for (o, &x) in target.iter_mut().zip(&columns[col * h..(col + 1) * h]) {
                        *o += k * x;
                    }
                }
            }
        }
    }
}

/// The input a node of type `node_type` gets when it reads no channel of the task's inputs.
///
/// The momentum model's base reads nothing (its inputs are joint `q`, `dq`; paper, Experiments);
/// the reference feeds it six zeros, so its encoder is `Linear(6 -> H)`
/// (docs/reference.md#parameter-counts). Every other node without channels (a foot or a base that
/// reads nothing in a contact or GRF model) gets the constant 1. Either is the same for every
/// node and group element, so the encoding stays equivariant.
pub fn constant_input(node_type: NodeType, task: Task) -> Vec<f32> {
    match (node_type, task) {
        (NodeType::Base, Task::Com) => vec![0.0; 6],
        _ => vec![1.0],
    }
}
