//! Error types of the model crate.

use mshgnn_graph::NodeType;
use thiserror::Error;

/// Why a [`Topology`](crate::Topology) cannot be used by the network.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum TopologyError {
    /// A relation's adjacency matrix does not have `n_dst * n_src` entries.
    #[error("relation `{relation}`: adjacency has {actual} entries, expected {expected} (n_dst x n_src)")]
    AdjacencyLength {
        /// Name of the relation.
        relation: String,
        /// `n_dst * n_src`.
        expected: usize,
        /// Length of the given adjacency.
        actual: usize,
    },
    /// A relation starts or ends at a node type that has no nodes.
    #[error("relation `{relation}` references node type `{node_type}`, which has no nodes")]
    EmptyEndpoint {
        /// Name of the relation.
        relation: String,
        /// The node type without nodes.
        node_type: NodeType,
    },
    /// A node type has nodes but no relation sends messages to it.
    #[error("node type `{node_type}` has nodes but no incoming relation")]
    NoIncomingRelation {
        /// The node type without incoming relation.
        node_type: NodeType,
    },
    /// An adjacency entry is NaN or infinite.
    #[error("relation `{relation}`: adjacency entry {index} is not finite")]
    NonFiniteEntry {
        /// Name of the relation.
        relation: String,
        /// Position of the entry in the row-major adjacency.
        index: usize,
    },
    /// An edge given to [`Relation::from_edges`](crate::Relation::from_edges) names a node
    /// outside its node type.
    #[error("relation `{relation}`: edge ({src} -> {dst}) is out of range ({n_src} sources, {n_dst} destinations)")]
    EdgeOutOfRange {
        /// Name of the relation.
        relation: String,
        /// Source node index of the edge.
        src: usize,
        /// Destination node index of the edge.
        dst: usize,
        /// Number of source nodes.
        n_src: usize,
        /// Number of destination nodes.
        n_dst: usize,
    },
}

/// Why a network cannot be built, run or inspected.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The model spec does not fit the robot or its group.
    #[error("{0}")]
    Spec(String),
    /// The robot or its symmetry file could not be used.
    #[error("{0}")]
    Robot(#[from] mshgnn_morphology::MorphologyError),
    /// The graph could not be built.
    #[error("{0}")]
    Graph(#[from] mshgnn_graph::GraphError),
    /// The topology is invalid.
    #[error("invalid topology: {0}")]
    Topology(#[from] TopologyError),
    /// The hidden width is zero.
    #[error("hidden width must be positive")]
    ZeroHidden,
    /// The output width is zero.
    #[error("output width must be positive")]
    ZeroOutWidth,
    /// A node type with nodes has input width zero.
    #[error("node type `{node_type}` has nodes but input width 0")]
    ZeroInWidth {
        /// The node type.
        node_type: NodeType,
    },
    /// The output node type has no nodes.
    #[error("output node type `{node_type}` has no nodes")]
    EmptyOutNode {
        /// The node type.
        node_type: NodeType,
    },
    /// An input tensor does not have the shape `[batch, n_t, in_width_t]`.
    #[error("input for node type `{node_type}` has shape {actual:?}, expected {expected:?}")]
    InputShape {
        /// The node type of the input.
        node_type: NodeType,
        /// Expected `[batch, n_t, in_width_t]`.
        expected: [usize; 3],
        /// Actual shape.
        actual: [usize; 3],
    },
    /// The batch is empty.
    #[error("batch size must be positive")]
    EmptyBatch,
    /// A backend name that is not compiled in.
    #[error("unknown backend \"{name}\" (available: {available})")]
    UnknownBackend {
        /// The name asked for.
        name: String,
        /// The names that work.
        available: String,
    },
    /// A window handed to the frozen path has the wrong number of values.
    #[error("window {index} has {actual} values, expected {expected} (history x columns)")]
    WindowLength {
        /// Position of the window in the batch.
        index: usize,
        /// `history * width`.
        expected: usize,
        /// What was given.
        actual: usize,
    },
    /// A batch's targets do not have `batch x target width` values.
    #[error("targets have {actual} values, expected {expected} (batch x target width)")]
    TargetLength {
        /// `batch * target width`.
        expected: usize,
        /// What was given.
        actual: usize,
    },
    /// A weight tensor could not be read back to the host.
    #[error("cannot read a weight tensor: {0}")]
    TensorRead(#[from] burn::tensor::TensorReadError),
    /// A window handed to a predictor holds a NaN or an infinity.
    #[error("window {index} holds a value that is not finite (time step {step}, column {column})")]
    NonFiniteInput {
        /// Position of the window in the batch.
        index: usize,
        /// The time step within the window.
        step: usize,
        /// The column's name.
        column: String,
    },
    /// A prediction came out NaN or infinite (a non-finite input, or weights that overflow).
    #[error("the prediction of window {index} is not finite (column {column})")]
    NonFinite {
        /// Position of the window in the batch.
        index: usize,
        /// The first column that is not finite.
        column: String,
    },
}

/// Refuses an empty batch and a window of another length than `expected`: what every path that
/// takes physical windows checks first ([`crate::FrozenNet::predict`], [`crate::Predictor`]).
pub(crate) fn check_windows(windows: &[&[f32]], expected: usize) -> Result<(), ModelError> {
    if windows.is_empty() {
        return Err(ModelError::EmptyBatch);
    }
    match windows.iter().position(|w| w.len() != expected) {
        Some(index) => Err(ModelError::WindowLength {
            index,
            expected,
            actual: windows[index].len(),
        }),
        None => Ok(()),
    }
}

/// `e` and its sources, joined by ": " as the command line prints them (`{:#}` of anyhow). A
/// source whose text the message already ends with (a `#[error("{0}")]` wrapper) is not
/// repeated.
pub fn error_chain(e: &dyn std::error::Error) -> String {
    let mut msg = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        let text = s.to_string();
        if !msg.ends_with(&text) {
            msg.push_str(": ");
            msg.push_str(&text);
        }
        source = s.source();
    }
    msg
}
