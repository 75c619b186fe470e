//! The morphology crate's error type.

use std::path::PathBuf;
use thiserror::Error;

/// Everything that can go wrong while reading a robot description or a symmetry file.
///
/// Each variant names the file or element it is about, so the binary can print it as it is.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum MorphologyError {
    /// A file could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
    /// The path names something other than a regular file (a directory, a FIFO, a device), which
    /// could block the reader or never end.
    #[error("{path}: cannot read: it is {kind}, not a regular file")]
    NotAFile {
        /// The path.
        path: PathBuf,
        /// What it is instead, e.g. `a named pipe (FIFO)`.
        kind: &'static str,
    },
    /// The file is larger than [`MAX_FILE_BYTES`](crate::limits::MAX_FILE_BYTES).
    #[error(
        "{path}: cannot read: larger than the {limit}-byte maximum for robot and symmetry files"
    )]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The maximum, in bytes.
        limit: u64,
    },
    /// The URDF nests elements deeper than [`MAX_XML_DEPTH`](crate::limits::MAX_XML_DEPTH).
    #[error("{path}: line {line}: XML elements nest deeper than the maximum of {limit} levels")]
    TooDeep {
        /// The file (or `<string>`).
        path: PathBuf,
        /// The 1-based line of the first element past the limit.
        line: usize,
        /// The maximum depth.
        limit: usize,
    },
    /// The URDF is not well-formed XML or does not follow the URDF schema.
    #[error("{path}: malformed URDF: {message}")]
    UrdfSyntax {
        /// The file (or `<string>`).
        path: PathBuf,
        /// What the parser said.
        message: String,
    },
    /// A URDF element is invalid (missing link, two parents, cycle, non-finite number, ...).
    #[error("{path}: {element}: {problem}")]
    Urdf {
        /// The file (or `<string>`).
        path: PathBuf,
        /// The element, e.g. `joint "FL_hip_joint"`.
        element: String,
        /// What is wrong with it.
        problem: String,
    },
    /// The symmetry file is not valid TOML or does not follow the format.
    #[error("{path}: malformed symmetry file: {message}")]
    SymmetrySyntax {
        /// The symmetry file.
        path: PathBuf,
        /// What the parser said.
        message: String,
    },
    /// The symmetry file is well-formed but inconsistent with itself or with the robot.
    #[error("{path}: {element}: {problem}")]
    Symmetry {
        /// The symmetry file.
        path: PathBuf,
        /// The entry, e.g. `generator "gs"`.
        element: String,
        /// What is wrong with it.
        problem: String,
    },
    /// A symmetry defect could not be measured: a momentum, error or ratio is not finite.
    #[error("{path}: generator \"{generator}\": symmetry defect is not finite: {problem}")]
    NonFiniteDefect {
        /// The robot description whose values gave it.
        path: PathBuf,
        /// The generator being measured.
        generator: String,
        /// Which quantity, at which sample, and the likely cause.
        problem: String,
    },
    /// A symmetry defect over no sampled states would report a perfect symmetry it never measured.
    #[error("the symmetry defect needs at least one sampled state (0 given)")]
    NoSamples,
    /// A URDF has no body where two or more branches meet, so no symmetry can be detected.
    #[error("{path}: no detectable base: {problem}")]
    NoBase {
        /// The URDF.
        path: PathBuf,
        /// Why, naming the root link and its actuated joints.
        problem: String,
    },
    /// Symmetry detection was asked something it cannot do (e.g. a tolerance that is not positive).
    #[error("{path}: symmetry detection: {problem}")]
    Detection {
        /// The URDF.
        path: PathBuf,
        /// What is wrong.
        problem: String,
    },
    /// A state vector has the wrong length for the robot.
    #[error("state has {got} entries, the robot has {expected} joints")]
    StateLength {
        /// The number of joints.
        expected: usize,
        /// The length given.
        got: usize,
    },
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, MorphologyError>;
