//! The network's plan: the graph topology and the core's configuration lowered once into the
//! steps every compute path executes.
//!
//! The layer formula of [`HgnnCore`](crate::HgnnCore) (paper, Methodology; the reference's
//! `HeteroConv` of `GraphConv`s) leaves several decisions to whoever runs it: which relations'
//! root weights are summed into one product, which side of a relation its weight multiplies,
//! which activation a node type takes, whether the residual applies, and which products reach
//! the decoder at all. Each is made here, once; the Burn modules, the fused training pass
//! ([`crate::engine`]) and the frozen inference path ([`crate::frozen`]) read them from a
//! [`Plan`] instead of deriving them again. The `f64` reference the tests check them against
//! ([`crate::reference`]) stays independent: it runs the formula per edge.
//!
//! A layer runs in two phases, in every executor: first every step's pre-activation
//! `m_t = h_t (sum_e W_root_e) + sum_e b_e + sum_e W_rel_e (A_e h_src_e)` from the layer's input
//! features, then every step's activation and residual. Steps are in [`NodeType::ALL`] order and
//! a step's messages in relation order, so every path sums in the same order.

use crate::hgnn::liveness::{live_inputs, live_outputs};
use crate::hgnn::sparse::SparseRows;
use crate::hgnn::topology::Topology;
use mshgnn_graph::{NodeType, PerType};

/// Which side of a relation its weight `W_rel` multiplies.
///
/// `W_rel (A h)` equals `A (h W_rel)`; the product with `W_rel` is the expensive part, so it runs
/// on whichever of the source and destination node sets has fewer rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProductSide {
    /// `A (h_src W_rel)`: fewer source nodes than destinations.
    WeightFirst,
    /// `(A h_src) W_rel`: at least as many source nodes as destinations.
    AggregateFirst,
}

impl ProductSide {
    /// The side for a relation from `n_src` to `n_dst` nodes: the product with `W_rel` on the
    /// fewer rows.
    pub fn for_counts(n_src: usize, n_dst: usize) -> Self {
        if n_src < n_dst {
            ProductSide::WeightFirst
        } else {
            ProductSide::AggregateFirst
        }
    }
}

/// What a destination node type's pre-activation goes through.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Activation {
    /// `ReLU(m_t)`.
    Relu,
    /// The shared base MLP `Linear -> ReLU -> Linear` (MS-HGNN's base nodes).
    BaseMlp,
}

/// One relation's message into a step's destination type.
#[derive(Debug, Clone, PartialEq)]
pub struct MessageStep {
    /// The relation's position in the topology (and in each layer's convolutions).
    pub relation: usize,
    /// The node type the messages come from.
    pub src: NodeType,
    /// The relation's aggregation matrix `A` (`[n_dst, n_src]`), as its non-zeros.
    pub(crate) adjacency: SparseRows,
    /// Which side `W_rel` multiplies.
    pub side: ProductSide,
}

/// Everything one layer computes for one destination node type.
#[derive(Debug, Clone, PartialEq)]
pub struct DstStep {
    /// The destination node type.
    pub dst: NodeType,
    /// The relations into `dst`, whose root weights `W_root_e` and biases `b_e` are summed
    /// before one product (same forward and gradients as separate products).
    pub roots: Vec<usize>,
    /// The messages into `dst`, in relation order.
    pub messages: Vec<MessageStep>,
    /// The activation of the pre-activation.
    pub activation: Activation,
    /// Whether the layer's input features of `dst` are added to its output.
    pub residual: bool,
}

/// One message-passing layer: the steps of the node types whose output reaches the decoder.
#[derive(Debug, Clone, PartialEq)]
pub struct LayerPlan {
    /// One step per live destination type with incoming relations, in [`NodeType::ALL`] order.
    /// A type without a step here is not computed: nothing the network returns depends on it
    /// (see `liveness`).
    pub steps: Vec<DstStep>,
    /// The node types whose input features this layer reads (its steps' own types and their
    /// messages' sources): the types the layer below must compute, and the ones a backward pass
    /// sends gradients to.
    pub reads: PerType<bool>,
}

/// The whole network as steps; see the module documentation.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Hidden width `H`.
    pub hidden: usize,
    /// Nodes per node type.
    pub counts: PerType<usize>,
    /// Input width per node type.
    pub in_widths: PerType<usize>,
    /// The node type the decoder reads.
    pub out_node: NodeType,
    /// Output width per output node.
    pub out_width: usize,
    /// Node types whose encoder runs: those with nodes that the first layer (or, without layers,
    /// the decoder) reads.
    pub encoded: PerType<bool>,
    /// `(source, destination)` node types of every relation, in topology order.
    pub relations: Vec<(NodeType, NodeType)>,
    /// Each layer adds its input to its output (the MS-HGNN setting every step carries).
    pub residual: bool,
    /// The layers.
    pub layers: Vec<LayerPlan>,
}

impl Plan {
    /// Lowers `topology` and the core's settings into steps. The topology must have passed
    /// [`Topology::validate`] (every type with nodes receives a relation).
    pub(crate) fn new(
        topology: &Topology,
        (hidden, layers): (usize, usize),
        in_widths: [usize; 3],
        (out_node, out_width): (NodeType, usize),
        (base_mlp, residual): (bool, bool),
    ) -> Self {
        let counts = PerType(topology.counts);
        let rel_src: Vec<usize> = topology.relations.iter().map(|r| r.src.index()).collect();
        let rel_dst: Vec<usize> = topology.relations.iter().map(|r| r.dst.index()).collect();
        let live = live_outputs(&rel_src, &rel_dst, layers, out_node.index());
        let adjacency: Vec<SparseRows> = topology
            .relations
            .iter()
            .map(|r| SparseRows::from_dense(&r.adjacency, counts[r.dst], counts[r.src]))
            .collect();
        let layers: Vec<LayerPlan> = live
            .iter()
            .map(|live| {
                let steps: Vec<DstStep> = NodeType::ALL
                    .into_iter()
                    .filter(|&t| live[t.index()] && counts[t] > 0)
                    .filter_map(|dst| {
                        let into: Vec<usize> = (0..topology.relations.len())
                            .filter(|&e| topology.relations[e].dst == dst)
                            .collect();
                        (!into.is_empty()).then(|| DstStep {
                            dst,
                            messages: into
                                .iter()
                                .map(|&e| {
                                    let src = topology.relations[e].src;
                                    MessageStep {
                                        relation: e,
                                        src,
                                        adjacency: adjacency[e].clone(),
                                        side: ProductSide::for_counts(counts[src], counts[dst]),
                                    }
                                })
                                .collect(),
                            roots: into,
                            activation: if base_mlp && dst == NodeType::Base {
                                Activation::BaseMlp
                            } else {
                                Activation::Relu
                            },
                            residual,
                        })
                    })
                    .collect();
                LayerPlan {
                    reads: PerType(live_inputs(&rel_src, &rel_dst, *live)),
                    steps,
                }
            })
            .collect();
        let encoded = match layers.first() {
            Some(first) => first.reads,
            None => PerType::from_fn(|t| t == out_node),
        };
        Self {
            hidden,
            counts,
            in_widths: PerType(in_widths),
            out_node,
            out_width,
            encoded: PerType::from_fn(|t| encoded[t] && counts[t] > 0),
            relations: topology.relations.iter().map(|r| (r.src, r.dst)).collect(),
            residual,
            layers,
        }
    }

    /// Whether any layer runs the base MLP (the model then has one).
    pub fn uses_base_mlp(&self) -> bool {
        self.layers
            .iter()
            .flat_map(|l| &l.steps)
            .any(|s| s.activation == Activation::BaseMlp)
    }

    /// The step of layer `l` for `dst`, if that type is computed there.
    pub fn step(&self, l: usize, dst: NodeType) -> Option<&DstStep> {
        self.layers[l].steps.iter().find(|s| s.dst == dst)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hgnn::topology::Relation;
    use mshgnn_graph::Aggregation;

    /// Base 1 node, joints 2, feet 1: base <-> joints, joint -> joint, joint -> foot.
    fn small() -> Topology {
        let (b, j, f) = (
            (NodeType::Base, 1),
            (NodeType::Joint, 2),
            (NodeType::Foot, 1),
        );
        let rel = |name, src, dst, edges: &[(usize, usize)]| {
            Relation::from_edges(name, src, dst, edges, Aggregation::Add).unwrap()
        };
        Topology {
            counts: [1, 2, 1],
            relations: vec![
                rel("base_joint", b, j, &[(0, 0)]),
                rel("joint_base", j, b, &[(0, 0)]),
                rel("joint_joint", j, j, &[(0, 1), (1, 0)]),
                rel("joint_foot", j, f, &[(1, 0)]),
            ],
        }
    }

    #[test]
    fn the_last_layer_computes_only_what_reaches_the_feet() {
        let plan = Plan::new(
            &small(),
            (8, 3),
            [2, 2, 2],
            (NodeType::Foot, 2),
            (true, true),
        );
        let dsts =
            |l: usize| -> Vec<NodeType> { plan.layers[l].steps.iter().map(|s| s.dst).collect() };
        assert_eq!(dsts(2), [NodeType::Foot]);
        assert_eq!(dsts(1), [NodeType::Joint, NodeType::Foot]);
        assert_eq!(dsts(0), NodeType::ALL);
        assert_eq!(plan.layers[2].reads.0, [false, true, true]);
        assert_eq!(plan.encoded.0, [true, true, true]);
        let base = plan.step(0, NodeType::Base).unwrap();
        assert_eq!(base.activation, Activation::BaseMlp);
        assert_eq!(base.roots, [1]);
        let joint = plan.step(0, NodeType::Joint).unwrap();
        assert_eq!(joint.roots, [0, 2]);
        assert_eq!(joint.activation, Activation::Relu);
        // One base node sends to two joints: the weight runs on the single source row first.
        assert_eq!(joint.messages[0].side, ProductSide::WeightFirst);
        assert_eq!(joint.messages[1].side, ProductSide::AggregateFirst);
        assert!(plan.uses_base_mlp());
    }

    #[test]
    fn without_a_base_mlp_every_type_takes_a_relu() {
        let plan = Plan::new(
            &small(),
            (8, 2),
            [2, 2, 2],
            (NodeType::Base, 2),
            (false, false),
        );
        assert!(!plan.uses_base_mlp());
        let steps = plan.layers.iter().flat_map(|l| &l.steps);
        assert!(steps
            .clone()
            .all(|s| s.activation == Activation::Relu && !s.residual));
        // The feet never reach the base: no foot step and no foot encoder.
        assert!(plan
            .layers
            .iter()
            .all(|l| l.steps.iter().all(|s| s.dst != NodeType::Foot)));
        assert_eq!(plan.encoded.0, [true, true, false]);
    }
}
