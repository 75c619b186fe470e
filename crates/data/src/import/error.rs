//! The importer's error: every variant names the file and, where there is one, the topic or
//! column and the field, so the command line prints it as it is.

use crate::logs::LogError;
use crate::DataError;
use std::path::PathBuf;
use thiserror::Error;

/// Why an import stopped. Nothing is written before every input is read and checked, so an error
/// leaves no store behind.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ImportError {
    /// The mapping file is not valid.
    #[error("mapping {path}: {problem}")]
    Mapping {
        /// The mapping file.
        path: PathBuf,
        /// What is wrong, naming the key.
        problem: String,
    },
    /// Names in the mapping or the log do not match the robot's URDF names.
    #[error("{file}: {what}: {problem}")]
    Names {
        /// The mapping file or the log.
        file: PathBuf,
        /// Where the names are (a mapping key, or a topic and field).
        what: String,
        /// What is missing, matched twice or unknown, and the names there are.
        problem: String,
    },
    /// A topic the mapping names is not in the log.
    #[error("{file}: topic {topic} (signal {signal}) is not in the log; it has {known}")]
    MissingTopic {
        /// The log.
        file: PathBuf,
        /// The topic.
        topic: String,
        /// The signal that reads it.
        signal: String,
        /// The topics the log has.
        known: String,
    },
    /// A field is missing, of the wrong kind or of the wrong length, or its value is not finite.
    #[error("{file}: topic {topic}: field {field}: {problem}")]
    Field {
        /// The log.
        file: PathBuf,
        /// The topic.
        topic: String,
        /// The field path.
        field: String,
        /// What is wrong (with the message's time where it is about one message).
        problem: String,
    },
    /// A CSV file's header lacks columns, or a row is wrong.
    #[error("{file}: {location}column {column}: {problem}")]
    Csv {
        /// The CSV file.
        file: PathBuf,
        /// `row N: ` (1-based line number), or empty for the header.
        location: String,
        /// The column (or pattern).
        column: String,
        /// What is wrong.
        problem: String,
    },
    /// A whole file is unusable: too short for one sample, signals that do not overlap.
    #[error("{file}: {problem}")]
    File {
        /// The input file.
        file: PathBuf,
        /// What is wrong.
        problem: String,
    },
    /// The log container could not be read.
    #[error(transparent)]
    Log(#[from] LogError),
    /// A file could not be read, or the robot's kinematics failed.
    #[error(transparent)]
    Data(#[from] DataError),
}
