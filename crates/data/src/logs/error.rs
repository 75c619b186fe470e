//! The one error of the log readers and writers: each variant names the file and, where it
//! applies, the byte offset of the record, the chunk or the topic it is about.

use std::path::PathBuf;

/// An error reading or writing a ROS 1 bag or an MCAP file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LogError {
    /// The file could not be opened, read, written or renamed.
    #[error("{}: {what}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What was being done.
        what: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The file starts with neither the ROS 1 bag v2.0 magic nor the MCAP magic.
    #[error(
        "{}: not a ROS 1 bag (v2.0) or MCAP file: it starts with {found:?}, not `#ROSBAG V2.0` or the MCAP magic",
        path.display()
    )]
    UnknownFormat {
        /// The file.
        path: PathBuf,
        /// Its first bytes, lossily as text.
        found: String,
    },
    /// A record, a header field or a chunk is malformed or ends early.
    #[error("{}: {what} at byte {offset}", path.display())]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// The byte offset in the file of the record or chunk.
        offset: u64,
        /// What is wrong.
        what: String,
    },
    /// A record or chunk declares a length over the reader's limit.
    #[error(
        "{}: {what} at byte {offset} declares {len} bytes, more than the limit of {limit} bytes",
        path.display()
    )]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The byte offset in the file of the record or chunk.
        offset: u64,
        /// What the length is of.
        what: String,
        /// The length declared.
        len: u64,
        /// The limit.
        limit: u64,
    },
    /// A chunk could not be decompressed, or decompressed to the wrong size or checksum.
    #[error("{}: chunk at byte {offset} ({compression}): {what}", path.display())]
    Chunk {
        /// The file.
        path: PathBuf,
        /// The byte offset in the file of the chunk record.
        offset: u64,
        /// The chunk's compression, as the file names it.
        compression: String,
        /// What is wrong.
        what: String,
    },
    /// The file has no index (a bag's connection and chunk info records, an MCAP summary):
    /// it was probably not closed cleanly.
    #[error("{}: {what}", path.display())]
    MissingIndex {
        /// The file.
        path: PathBuf,
        /// What is missing, and how to rebuild it.
        what: String,
    },
    /// A channel's schema or message encoding is not one the importer reads.
    #[error("{}: topic {topic}: {what}", path.display())]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// The channel's topic.
        topic: String,
        /// What is not supported.
        what: String,
    },
    /// A writer was given something it cannot write.
    #[error("{}: {what}", path.display())]
    Write {
        /// The file being written.
        path: PathBuf,
        /// What was wrong.
        what: String,
    },
}

impl LogError {
    pub(crate) fn io(path: &std::path::Path, what: &str, source: std::io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            what: what.to_string(),
            source,
        }
    }

    pub(crate) fn corrupt(path: &std::path::Path, offset: u64, what: impl Into<String>) -> Self {
        Self::Corrupt {
            path: path.to_path_buf(),
            offset,
            what: what.into(),
        }
    }

    /// The file the error is about.
    pub fn path(&self) -> &std::path::Path {
        match self {
            Self::Io { path, .. }
            | Self::UnknownFormat { path, .. }
            | Self::Corrupt { path, .. }
            | Self::TooLarge { path, .. }
            | Self::Chunk { path, .. }
            | Self::MissingIndex { path, .. }
            | Self::Unsupported { path, .. }
            | Self::Write { path, .. } => path,
        }
    }
}
