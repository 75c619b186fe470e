//! The fixed heterogeneous graph the network runs on, as dense per-relation matrices.
//!
//! Every sample of a batch shares the same graph (one robot morphology), so a relation is a small
//! constant `[n_dst, n_src]` matrix and message passing is a matrix product (see
//! [`HgnnCore`](crate::HgnnCore)).

use crate::error::TopologyError;
use mshgnn_graph::{Aggregation, NodeType};

/// One edge type (relation) of the heterogeneous graph, as a fixed dense aggregation matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct Relation {
    /// Name of the edge type, e.g. `"base_joint"` or `"base_base_gs"`.
    pub name: String,
    /// Node type the messages come from.
    pub src: NodeType,
    /// Node type the messages go to.
    pub dst: NodeType,
    /// Row-major `[n_dst, n_src]`; row = destination node, column = source node; already
    /// normalised for the aggregation (Add: entries are edge counts; Mean: each row divided by
    /// its in-degree).
    pub adjacency: Vec<f32>,
}

impl Relation {
    /// Builds a relation from its edges `(src_node, dst_node)`, normalised for `aggregation`.
    ///
    /// A repeated edge counts as many times as it is listed. With [`Aggregation::Mean`] each row
    /// is divided by the destination's in-degree; a destination without edges keeps a zero row
    /// (it receives a zero message, as PyG's scatter-mean gives).
    ///
    /// # Errors
    ///
    /// [`TopologyError::EdgeOutOfRange`] if an edge names a node outside `0..n_src` or
    /// `0..n_dst`.
    pub fn from_edges(
        name: impl Into<String>,
        (src, n_src): (NodeType, usize),
        (dst, n_dst): (NodeType, usize),
        edges: &[(usize, usize)],
        aggregation: Aggregation,
    ) -> Result<Self, TopologyError> {
        let name = name.into();
        let mut adjacency = vec![0.0f32; n_dst * n_src];
        for &(s, d) in edges {
            if s >= n_src || d >= n_dst {
                return Err(TopologyError::EdgeOutOfRange {
                    relation: name,
                    src: s,
                    dst: d,
                    n_src,
                    n_dst,
                });
            }
            adjacency[d * n_src + s] += 1.0;
        }
        if aggregation == Aggregation::Mean && n_src > 0 {
            for row in adjacency.chunks_mut(n_src) {
                let degree: f32 = row.iter().sum();
                if degree > 0.0 {
                    row.iter_mut().for_each(|a| *a /= degree);
                }
            }
        }
        Ok(Self {
            name,
            src,
            dst,
            adjacency,
        })
    }
}

/// The graph of one robot: node counts per type and the relations between them.
#[derive(Debug, Clone, PartialEq)]
pub struct Topology {
    /// Nodes per node type, indexed by [`NodeType::index`].
    pub counts: [usize; 3],
    /// The relations (edge types), in a fixed order: the order of the network's convolutions.
    pub relations: Vec<Relation>,
}

impl Topology {
    /// Number of nodes of type `node_type`.
    pub fn count(&self, node_type: NodeType) -> usize {
        self.counts[node_type.index()]
    }

    /// Checks that the network can run on this topology.
    ///
    /// # Errors
    ///
    /// - [`TopologyError::AdjacencyLength`]: an adjacency is not `n_dst * n_src` long;
    /// - [`TopologyError::EmptyEndpoint`]: a relation starts or ends at a type with no nodes;
    /// - [`TopologyError::NonFiniteEntry`]: an adjacency entry is NaN or infinite;
    /// - [`TopologyError::NoIncomingRelation`]: a type with nodes receives no relation.
    pub fn validate(&self) -> Result<(), TopologyError> {
        for relation in &self.relations {
            for node_type in [relation.src, relation.dst] {
                if self.count(node_type) == 0 {
                    return Err(TopologyError::EmptyEndpoint {
                        relation: relation.name.clone(),
                        node_type,
                    });
                }
            }
            let expected = self.count(relation.dst) * self.count(relation.src);
            if relation.adjacency.len() != expected {
                return Err(TopologyError::AdjacencyLength {
                    relation: relation.name.clone(),
                    expected,
                    actual: relation.adjacency.len(),
                });
            }
            if let Some(index) = relation.adjacency.iter().position(|a| !a.is_finite()) {
                return Err(TopologyError::NonFiniteEntry {
                    relation: relation.name.clone(),
                    index,
                });
            }
        }
        for node_type in NodeType::ALL {
            let receives = self.relations.iter().any(|r| r.dst == node_type);
            if self.count(node_type) > 0 && !receives {
                return Err(TopologyError::NoIncomingRelation { node_type });
            }
        }
        Ok(())
    }
}
