//! Typed heterogeneous graph of an MS-HGNN (paper, Methodology steps 2-5).
//!
//! Builds node instances `(p, q)` with orbit completion, the Cayley graph of the base nodes and the
//! typed edges between base, joint and foot nodes, and checks that left multiplication by every group
//! element is a graph automorphism. Plain Rust: the model crate turns it into tensors.

mod automorphism;
mod cayley;
mod edges;
mod error;
mod hetero;
mod nodes;
mod per_type;
pub mod render;
mod types;

pub use automorphism::NodePermutation;
pub use cayley::cayley_edge_types;
pub use edges::EdgeType;
pub use error::GraphError;
pub use hetero::{GraphKind, GraphOptions, HeteroGraph};
pub use nodes::{BaseNode, BranchClass, FootNode, JointNode};
pub use per_type::PerType;
pub use types::{Aggregation, NodeType};
