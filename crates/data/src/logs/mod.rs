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

mod atomic;
mod bag;
mod channel;
mod error;
mod mcap;
mod merge;
mod source;

pub use bag::{BagCompression, BagConnection, BagWriter, DEFAULT_BAG_CHUNK_BYTES};
pub use channel::{LogChannel, LogFormat, LogMessage, BAG_MAGIC, MAX_RECORD_BYTES, MCAP_MAGIC};
pub use error::LogError;
pub use mcap::{McapChannel, McapCompression, McapWriter};

use channel::wanted;
use source::Source;
use std::path::Path;
use std::sync::Arc;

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
