//! The graph crate's error type.

use thiserror::Error;

/// Why a graph could not be built or fails its checks.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum GraphError {
    /// The robot and group do not allow the requested construction.
    #[error("cannot build the {kind} graph of {robot}: {problem}")]
    Construction {
        /// Graph kind (`ms-hgnn` or `mi-hgnn`).
        kind: String,
        /// Robot name.
        robot: String,
        /// What prevents it.
        problem: String,
    },
    /// The built graph breaks one of its invariants (index bounds, orbit completeness, Cayley closure,
    /// node types nothing sends to).
    #[error("invalid graph: {0}")]
    Invalid(String),
    /// A node permutation that should be an automorphism is not.
    #[error("element \"{element}\" is not an automorphism: {problem}")]
    NotAutomorphism {
        /// The group element.
        element: String,
        /// The first violation found.
        problem: String,
    },
}
