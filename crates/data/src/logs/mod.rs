//! Robot logs: ROS 1 bags (v2.0, ROS wiki Bags/Format/2.0) and MCAP files (the MCAP
//! specification), read through one API that hands out each message's bytes, its channel (topic,
//! type and the schema text the file carries) and its log time; [`crate::msg`] decodes the bytes.
//!
//! [`open_log`] chooses the format by the file's first bytes, not its name. A [`LogReader`] lists
//! its channels up front and the message count its index gives (for a progress bar), and
//! [`LogReader::messages`] streams the messages in log-time order, optionally of some topics only,
//! holding one decompressed chunk at a time (more only while chunks overlap in time) plus the
//! index, never the whole file.
//!
//! Both readers need the file's index (a bag's connection and chunk info records, an MCAP's
//! summary section with its chunk indexes): a file without one (a recording that was not closed
//! cleanly) is refused with [`LogError::MissingIndex`], which says how to rebuild the index
//! (`rosbag reindex`, `mcap recover`), rather than read linearly.
//!
//! [`BagWriter`] and [`McapWriter`] write such files, for the simulator and the tests.

mod bag;
mod error;
mod mcap;
mod merge;
mod source;

pub use bag::{BagCompression, BagConnection, BagWriter, DEFAULT_BAG_CHUNK_BYTES};
pub use error::LogError;
pub use mcap::{McapChannel, McapCompression, McapWriter};

use crate::msg::{MessageEncoding, SchemaEncoding};
use source::Source;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The largest record or chunk (compressed or not) a reader accepts: 1 GiB. Recorders write
/// chunks of about 768 KiB (`rosbag record`) to a few MiB (MCAP writers); the limit refuses a
/// corrupt length before it becomes an allocation.
pub const MAX_RECORD_BYTES: u64 = 1 << 30;

/// The bag magic, first line of a ROS 1 bag v2.0 (ROS wiki Bags/Format/2.0).
pub const BAG_MAGIC: &[u8] = b"#ROSBAG V2.0\n";

/// The MCAP magic, at the start and end of an MCAP file (the MCAP specification).
pub const MCAP_MAGIC: &[u8] = b"\x89MCAP0\r\n";

/// The container a log is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogFormat {
    /// A ROS 1 bag, version 2.0.
    Bag,
    /// An MCAP file.
    Mcap,
}

/// One channel of a log: a bag connection or an MCAP channel with its schema.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogChannel {
    /// The connection id (bag) or channel id (MCAP), unique within the file.
    pub id: u32,
    /// The topic, e.g. `/joint_states`.
    pub topic: String,
    /// The message type, e.g. `sensor_msgs/JointState` (MCAP: the schema's name).
    pub type_name: String,
    /// The message definition the file carries, with its dependencies.
    pub schema: String,
    /// How [`Self::schema`] is written.
    pub schema_encoding: SchemaEncoding,
    /// How the messages' bytes are laid out.
    pub message_encoding: MessageEncoding,
    /// How many messages the index counts on this channel, where it does.
    pub message_count: Option<u64>,
}

/// One message: its channel, its log (receive) time and its serialised bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogMessage {
    /// The channel it was logged on.
    pub channel: Arc<LogChannel>,
    /// The time it was logged, in nanoseconds since the Unix epoch (a bag's record time, an MCAP
    /// message's `log_time`).
    pub log_time_ns: u64,
    /// Its bytes, in [`LogChannel::message_encoding`].
    pub data: Vec<u8>,
}

/// An open log file, its channels and index read.
pub struct LogReader {
    format: LogFormat,
    channels: Vec<Arc<LogChannel>>,
    message_count: Option<u64>,
    inner: Inner,
}

enum Inner {
    Bag(bag::BagIndex),
    Mcap(mcap::McapIndex),
}

/// The messages of a log in log-time order: each item a message or the error that ended the
/// stream (nothing follows an error).
pub struct Messages {
    inner: Box<dyn Iterator<Item = Result<LogMessage, LogError>> + Send>,
}

impl Iterator for Messages {
    type Item = Result<LogMessage, LogError>;
    fn next(&mut self) -> Option<Self::Item> {
        self.inner.next()
    }
}

/// Opens a ROS 1 bag or an MCAP file, chosen by its magic bytes, and reads its index.
///
/// # Errors
/// [`LogError`] naming the file: it cannot be read, is neither format, has no index, or its
/// index is corrupt.
pub fn open_log(path: &Path) -> Result<LogReader, LogError> {
    open_log_with_limit(path, MAX_RECORD_BYTES)
}

/// As [`open_log`], refusing any record or chunk over `max_record_bytes` (compressed or
/// decompressed) instead of [`MAX_RECORD_BYTES`].
///
/// # Errors
/// As [`open_log`].
pub fn open_log_with_limit(path: &Path, max_record_bytes: u64) -> Result<LogReader, LogError> {
    let mut src = Source::open(path)?;
    let mut head = [0u8; 13];
    let n = usize::try_from(src.len.min(head.len() as u64)).unwrap_or(0);
    src.read_into(0, &mut head[..n], "magic")?;
    let head = &head[..n];
    if head.starts_with(BAG_MAGIC) {
        let index = bag::BagIndex::read(src, max_record_bytes)?;
        Ok(LogReader {
            format: LogFormat::Bag,
            channels: index.channels(),
            message_count: Some(index.message_count()),
            inner: Inner::Bag(index),
        })
    } else if head.starts_with(MCAP_MAGIC) {
        let index = mcap::McapIndex::read(src, max_record_bytes)?;
        Ok(LogReader {
            format: LogFormat::Mcap,
            channels: index.channels(),
            message_count: index.message_count(),
            inner: Inner::Mcap(index),
        })
    } else {
        Err(LogError::UnknownFormat {
            path: path.to_path_buf(),
            found: String::from_utf8_lossy(head).into_owned(),
        })
    }
}

impl LogReader {
    /// The file.
    pub fn path(&self) -> &Path {
        match &self.inner {
            Inner::Bag(b) => b.path(),
            Inner::Mcap(m) => m.path(),
        }
    }

    /// Its container format.
    pub fn format(&self) -> LogFormat {
        self.format
    }

    /// Its channels, by id.
    pub fn channels(&self) -> &[Arc<LogChannel>] {
        &self.channels
    }

    /// The channels on `topic` (a bag may hold several connections on one topic).
    pub fn channels_on<'a>(&'a self, topic: &'a str) -> impl Iterator<Item = &'a LogChannel> + 'a {
        self.channels
            .iter()
            .filter(move |c| c.topic == topic)
            .map(|c| &**c)
    }

    /// The channels skipped because they are not in a ROS encoding, as `(topic, why)` (an MCAP
    /// file may also hold protobuf or JSON channels; a bag's are all ROS 1).
    pub fn unsupported_channels(&self) -> &[(String, String)] {
        match &self.inner {
            Inner::Bag(_) => &[],
            Inner::Mcap(m) => m.unsupported(),
        }
    }

    /// How many messages the file's index counts, where it does (MCAP statistics are optional).
    pub fn message_count(&self) -> Option<u64> {
        self.message_count
    }

    /// How many messages the index counts on `topics` (all topics for `None`), where it does.
    pub fn message_count_of(&self, topics: Option<&[&str]>) -> Option<u64> {
        self.channels
            .iter()
            .filter(|c| wanted(topics, &c.topic))
            .map(|c| c.message_count)
            .sum()
    }

    /// The messages in log-time order (ties in file order), all or those on `topics` only; a
    /// topic the file does not have gives no messages (check [`Self::channels`] first). Each call
    /// opens the file again, so a reader can be read more than once.
    ///
    /// # Errors
    /// [`LogError::Io`] when the file cannot be opened again; later errors (a corrupt chunk, a
    /// truncated file) come as the stream's last item.
    pub fn messages(&self, topics: Option<&[&str]>) -> Result<Messages, LogError> {
        let inner: Box<dyn Iterator<Item = _> + Send> = match &self.inner {
            Inner::Bag(b) => Box::new(b.messages(topics)?),
            Inner::Mcap(m) => Box::new(m.messages(topics)?),
        };
        Ok(Messages { inner })
    }
}

/// Whether a channel on `topic` passes the filter.
pub(crate) fn wanted(topics: Option<&[&str]>, topic: &str) -> bool {
    topics.is_none_or(|t| t.contains(&topic))
}

/// The writers' temporary file beside the target and its rename into place.
pub(crate) struct AtomicFile {
    pub target: PathBuf,
    pub tmp: PathBuf,
}

impl AtomicFile {
    pub fn create(target: &Path) -> Result<(Self, std::fs::File), LogError> {
        let dir = crate::fsutil::parent_of(target);
        std::fs::create_dir_all(dir).map_err(|e| LogError::io(dir, "cannot create folder", e))?;
        let tmp = crate::fsutil::temp_beside(target);
        let file =
            std::fs::File::create(&tmp).map_err(|e| LogError::io(&tmp, "cannot create", e))?;
        Ok((
            Self {
                target: target.to_path_buf(),
                tmp,
            },
            file,
        ))
    }

    /// Flushes `file` to disk and renames the temporary file onto the target.
    pub fn commit(&self, file: &std::fs::File) -> Result<(), LogError> {
        file.sync_all()
            .map_err(|e| LogError::io(&self.tmp, "cannot flush to disk", e))?;
        std::fs::rename(&self.tmp, &self.target)
            .map_err(|e| LogError::io(&self.target, "cannot rename into place", e))?;
        crate::fsutil::sync_dir(crate::fsutil::parent_of(&self.target));
        Ok(())
    }

    /// Removes the temporary file (a writer dropped or failed before `finish`).
    pub fn discard(&self) {
        let _ = std::fs::remove_file(&self.tmp);
    }
}
