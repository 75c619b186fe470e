//! Edge types and their fixed dense adjacency.

use crate::types::{Aggregation, NodeType};

/// One edge type (relation): its end node types, its edges and how messages aggregate.
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeType {
    /// Name, e.g. `base->joint/FL`, `base->base/gs`.
    pub name: String,
    /// Source node type.
    pub src: NodeType,
    /// Destination node type.
    pub dst: NodeType,
    /// Edges as `(source index, destination index)`, indices within their node types.
    pub edges: Vec<(usize, usize)>,
    /// Aggregation of the messages arriving at one destination node.
    pub aggregation: Aggregation,
}

impl EdgeType {
    /// Dense aggregation matrix, row-major `[n_dst, n_src]` (row = destination, column = source):
    /// edge counts for `Add`, rows divided by the in-degree for `Mean` (rows without edges stay 0).
    pub fn dense(&self, n_src: usize, n_dst: usize) -> Vec<f64> {
        let mut a = vec![0.0; n_dst * n_src];
        for &(s, d) in &self.edges {
            a[d * n_src + s] += 1.0;
        }
        if self.aggregation == Aggregation::Mean {
            for row in a.chunks_mut(n_src.max(1)) {
                let deg: f64 = row.iter().sum();
                if deg > 0.0 {
                    row.iter_mut().for_each(|x| *x /= deg);
                }
            }
        }
        a
    }
}
