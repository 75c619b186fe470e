//! Typed heterogeneous graph of an MS-HGNN (paper, Methodology steps 2-5).
//!
//! Builds node instances `(p, q)` with orbit completion, the Cayley graph of the base nodes and the
//! typed edges between base, joint and foot nodes, and checks that left multiplication by every group
//! element is a graph automorphism.

mod types;

pub use types::{Aggregation, NodeType};
