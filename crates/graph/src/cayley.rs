//! The Cayley graph of the base nodes (paper, step 5).
//!
//! One edge type per generator `s`, with edges `p -> p*s` (right multiplication). Left
//! multiplication by any `h` maps `p -> p*s` onto `h p -> h p s`, an edge of the same type, so it is
//! a graph automorphism that preserves edge types.

use crate::edges::EdgeType;
use crate::types::{Aggregation, NodeType};
use mshgnn_morphology::Group;

/// The Cayley edge types of `group`, one per generator, in generator order.
pub fn cayley_edge_types(group: &Group) -> Vec<EdgeType> {
    group
        .generator_names
        .iter()
        .zip(&group.generators)
        .map(|(name, &s)| EdgeType {
            name: format!("base->base/{name}"),
            src: NodeType::Base,
            dst: NodeType::Base,
            edges: (0..group.order())
                .map(|p| (p, group.cayley[p][s]))
                .collect(),
            aggregation: Aggregation::Mean,
        })
        .collect()
}
