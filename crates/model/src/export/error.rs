//! Why a network cannot be exported.

use crate::checkpoint::CheckpointError;
use crate::error::ModelError;
use std::path::PathBuf;
use thiserror::Error;

/// Why a network cannot be exported.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ExportError {
    /// [`super::baseline_to_onnx`] was given a graph network (export it with [`super::to_onnx`]).
    #[error("a graph network is exported by to_onnx, not baseline_to_onnx")]
    NotBaseline,
    /// The frozen network could not be built from the model.
    #[error("{}: cannot freeze the network: {source}", path.display())]
    Freeze {
        /// The weights file.
        path: PathBuf,
        /// Why.
        #[source]
        source: ModelError,
    },
    /// A saved standardisation does not fit the network's inputs or outputs.
    #[error("the {which} standardisation has {actual} columns, the network {expected}")]
    StandardizationWidth {
        /// `input` or `target`.
        which: &'static str,
        /// The network's columns.
        expected: usize,
        /// The standardisation's.
        actual: usize,
    },
    /// The run folder's manifest or weights could not be read for the checksum.
    // Boxed: a checkpoint error is large, and every export result would carry its size.
    #[error(transparent)]
    Checkpoint(Box<CheckpointError>),
}

impl From<CheckpointError> for ExportError {
    fn from(e: CheckpointError) -> Self {
        Self::Checkpoint(Box::new(e))
    }
}
