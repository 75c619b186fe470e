//! MCAP files (the MCAP specification, mcap.dev/spec) through Foxglove's `mcap` crate, read with
//! its sans-I/O readers so that only the summary and one chunk at a time are in memory: the
//! summary section (schemas, channels, statistics, chunk indexes) is read from the footer's
//! offset; each chunk record is then read whole and handed to a `LinearReader` that checks its
//! CRC before yielding any message and decompresses it (`zstd`, `lz4`, or none).
//!
//! Channels with the ROS encodings (schema `ros1msg` or `ros2msg`, messages `ros1` or `cdr`, the
//! MCAP specification's "Well-known encodings") are read; others (protobuf, JSON, ...) are listed
//! by [`crate::logs::LogReader::unsupported_channels`] and their messages skipped.

use crate::logs::atomic::AtomicFile;
use crate::logs::channel::{wanted, LogChannel, LogMessage};
use crate::logs::error::LogError;
use crate::logs::merge::{ChunkLoader, ChunkSpan, Merger};
use crate::logs::source::{check_limit, Source};
use crate::msg::{MessageEncoding, SchemaEncoding};
use mcap::records::{op, MessageHeader, Record};
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
use mcap::sans_io::{SummaryReadEvent, SummaryReader, SummaryReaderOptions};
use mcap::McapError;
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fs::File;
use std::io::{BufWriter, Read, Seek};
use std::path::{Path, PathBuf};
use std::sync::Arc;

struct Chunk {
    span: ChunkSpan,
    length: u64,
    compression: String,
    /// The channels with messages in the chunk, where the chunk index lists them.
    channels: Option<BTreeSet<u16>>,
}

/// An MCAP file's summary: its channels and chunks.
pub(crate) struct McapIndex {
    src: Source,
    limit: u64,
    channels: Vec<Arc<LogChannel>>,
    /// Channels present but not in a ROS encoding: `(topic, why)`.
    unsupported: Vec<(String, String)>,
    /// Every channel id in the summary (the unsupported ones too).
    all_ids: BTreeSet<u16>,
    message_count: Option<u64>,
    chunks: Vec<Chunk>,
}

fn summary_error(path: &Path, e: McapError) -> LogError {
    match e {
        McapError::BadMagic | McapError::BadFooter | McapError::UnexpectedEof => {
            LogError::MissingIndex {
                path: path.to_path_buf(),
                what: format!(
                    "no MCAP footer and end magic ({e}): the file is truncated or was not closed cleanly; \
                     `mcap recover` rebuilds it"
                ),
            }
        }
        e => LogError::corrupt(path, 0, format!("MCAP summary section: {e}")),
    }
}

impl McapIndex {
    /// Reads the summary section.
    pub fn read(mut src: Source, limit: u64) -> Result<Self, LogError> {
        let path = src.path.clone();
        let mut reader = SummaryReader::new_with_options(
            SummaryReaderOptions::default()
                .with_file_size(src.len)
                .with_record_length_limit(usize::try_from(limit).unwrap_or(usize::MAX)),
        );
        while let Some(event) = reader.next_event() {
            match event.map_err(|e| summary_error(&path, e))? {
                SummaryReadEvent::ReadRequest(n) => {
                    let n = src
                        .file
                        .read(reader.insert(n))
                        .map_err(|e| LogError::io(&path, "cannot read", e))?;
                    reader.notify_read(n);
                }
                SummaryReadEvent::SeekRequest(to) => {
                    let at = src
                        .file
                        .seek(to)
                        .map_err(|e| LogError::io(&path, "cannot read", e))?;
                    reader.notify_seeked(at);
                }
            }
        }
        let summary = reader.finish().ok_or_else(|| LogError::MissingIndex {
            path: path.clone(),
            what:
                "the MCAP file has no summary section (no chunk index): `mcap recover` rebuilds it"
                    .into(),
        })?;
        let counts = summary.stats.as_ref().map(|s| &s.channel_message_counts);
        let mut channels = Vec::new();
        let mut unsupported = Vec::new();
        for (&id, ch) in &summary.channels {
            match channel(ch) {
                Ok(mut c) => {
                    c.message_count = counts.map(|m| m.get(&id).copied().unwrap_or(0));
                    channels.push(Arc::new(c));
                }
                Err(why) => unsupported.push((ch.topic.clone(), why)),
            }
        }
        channels.sort_by_key(|c| c.id);
        unsupported.sort();
        let message_count = summary.stats.as_ref().map(|s| s.message_count);
        if summary.chunk_indexes.is_empty() && message_count != Some(0) {
            return Err(LogError::MissingIndex {
                path: path.clone(),
                what:
                    "the MCAP summary has no chunk indexes (messages outside chunks are not read): \
                       `mcap recover` rewrites the file chunked and indexed"
                        .into(),
            });
        }
        let mut chunks = Vec::new();
        for c in &summary.chunk_indexes {
            check_limit(
                &path,
                c.chunk_start_offset,
                c.chunk_length,
                limit,
                "chunk record",
            )?;
            src.check_range(c.chunk_start_offset, c.chunk_length, "chunk record")?;
            chunks.push(Chunk {
                span: ChunkSpan {
                    start_ns: c.message_start_time,
                    offset: c.chunk_start_offset,
                },
                length: c.chunk_length,
                compression: c.compression.clone(),
                channels: (!c.message_index_offsets.is_empty())
                    .then(|| c.message_index_offsets.keys().copied().collect()),
            });
        }
        Ok(Self {
            src,
            limit,
            channels,
            unsupported,
            all_ids: summary.channels.keys().copied().collect(),
            message_count,
            chunks,
        })
    }

    pub fn path(&self) -> &Path {
        &self.src.path
    }

    pub fn channels(&self) -> Vec<Arc<LogChannel>> {
        self.channels.clone()
    }

    pub fn unsupported(&self) -> &[(String, String)] {
        &self.unsupported
    }

    pub fn message_count(&self) -> Option<u64> {
        self.message_count
    }

    /// The messages of the chunks holding a wanted channel, in log-time order.
    pub fn messages(&self, topics: Option<&[&str]>) -> Result<Merger<McapLoader>, LogError> {
        let mut ids: HashMap<u16, Option<Arc<LogChannel>>> =
            self.all_ids.iter().map(|&id| (id, None)).collect();
        for c in &self.channels {
            if wanted(topics, &c.topic) {
                ids.insert(c.id as u16, Some(c.clone()));
            }
        }
        let spans: Vec<(usize, &ChunkSpan)> = self
            .chunks
            .iter()
            .enumerate()
            .filter(|(_, c)| {
                c.channels
                    .as_ref()
                    .is_none_or(|s| s.iter().any(|id| matches!(ids.get(id), Some(Some(_)))))
            })
            .map(|(i, c)| (i, &c.span))
            .collect();
        let loader = McapLoader {
            src: self.src.reopen()?,
            limit: self.limit,
            chunks: self
                .chunks
                .iter()
                .map(|c| (c.span.offset, c.length, c.compression.clone()))
                .collect(),
            ids,
        };
        Ok(Merger::new(loader, &spans))
    }
}

/// A summary channel as a [`LogChannel`], or why it is not a ROS one.
fn channel(ch: &mcap::Channel) -> Result<LogChannel, String> {
    let schema = ch
        .schema
        .as_ref()
        .ok_or("the channel has no schema (a ROS message needs its definition)")?;
    let schema_encoding = match schema.encoding.as_str() {
        "ros1msg" => SchemaEncoding::Ros1Msg,
        "ros2msg" => SchemaEncoding::Ros2Msg,
        other => {
            return Err(format!(
                "schema encoding `{other}`, not `ros1msg` or `ros2msg`"
            ))
        }
    };
    let message_encoding = match ch.message_encoding.as_str() {
        "ros1" => MessageEncoding::Ros1,
        "cdr" => MessageEncoding::Cdr,
        other => return Err(format!("message encoding `{other}`, not `ros1` or `cdr`")),
    };
    let text = String::from_utf8(schema.data.to_vec())
        .map_err(|_| format!("the schema of {} is not UTF-8 text", schema.name))?;
    Ok(LogChannel {
        id: u32::from(ch.id),
        topic: ch.topic.clone(),
        type_name: schema.name.clone(),
        schema: text,
        schema_encoding,
        message_encoding,
        message_count: None,
    })
}

/// Reads, checks and decompresses one chunk at a time.
pub(crate) struct McapLoader {
    src: Source,
    limit: u64,
    /// `(offset, length, compression)` of each chunk record.
    chunks: Vec<(u64, u64, String)>,
    /// Every channel id in the summary, with its channel where it is wanted.
    ids: HashMap<u16, Option<Arc<LogChannel>>>,
}

impl ChunkLoader for McapLoader {
    fn load(&mut self, chunk: usize, out: &mut Vec<LogMessage>) -> Result<(), LogError> {
        let (at, length, compression) = self.chunks[chunk].clone();
        let path = self.src.path.clone();
        let chunk_error = |what: String| LogError::Chunk {
            path: path.clone(),
            offset: at,
            compression: if compression.is_empty() {
                "uncompressed".into()
            } else {
                compression.clone()
            },
            what,
        };
        let len = usize::try_from(length).unwrap_or(usize::MAX);
        let mut reader = LinearReader::new_with_options(
            LinearReaderOptions::default()
                .with_skip_start_magic(true)
                .with_skip_end_magic(true)
                .with_prevalidate_chunk_crcs(true)
                .with_record_length_limit(usize::try_from(self.limit).unwrap_or(usize::MAX)),
        );
        let mut fed = false;
        while let Some(event) = reader.next_event() {
            match event.map_err(|e| chunk_error(mcap_problem(e)))? {
                LinearReadEvent::ReadRequest(_) if fed => reader.notify_read(0),
                LinearReadEvent::ReadRequest(_) => {
                    // The whole chunk record (length checked against the file and the limit when
                    // the summary was read), straight into the reader's buffer.
                    let buf = reader.insert(len);
                    self.src.read_into(at, buf, "chunk record")?;
                    if buf.first() != Some(&op::CHUNK) {
                        return Err(chunk_error(
                            "the chunk index points at a record that is not a chunk".into(),
                        ));
                    }
                    reader.notify_read(len);
                    fed = true;
                }
                LinearReadEvent::Record { opcode, data } if opcode == op::MESSAGE => {
                    let (header, data) = match mcap::parse_record(opcode, data) {
                        Ok(Record::Message { header, data }) => (header, data),
                        Ok(_) => continue,
                        Err(e) => return Err(chunk_error(format!("a message record: {e}"))),
                    };
                    let MessageHeader {
                        channel_id,
                        log_time,
                        ..
                    } = header;
                    match self.ids.get(&channel_id) {
                        None => {
                            return Err(chunk_error(format!(
                            "a message on channel {channel_id}, which the summary does not define"
                        )))
                        }
                        Some(None) => {}
                        Some(Some(channel)) => out.push(LogMessage {
                            channel: channel.clone(),
                            log_time_ns: log_time,
                            data: data.into_owned(),
                        }),
                    }
                }
                LinearReadEvent::Record { .. } => {}
            }
        }
        Ok(())
    }
}

fn mcap_problem(e: McapError) -> String {
    match e {
        McapError::BadChunkCrc { saved, calculated } => format!(
            "CRC mismatch (the chunk says {saved:08x}, its bytes give {calculated:08x}): the chunk is corrupt"
        ),
        e => e.to_string(),
    }
}

/// How an [`McapWriter`] compresses its chunks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum McapCompression {
    /// Uncompressed chunks.
    None,
    /// Zstandard (`zstd`).
    Zstd,
    /// LZ4 frames (`lz4`).
    Lz4,
}

/// A channel added to an [`McapWriter`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct McapChannel(u16);

impl McapChannel {
    /// The channel id written in the file.
    pub fn id(self) -> u16 {
        self.0
    }
}

/// Writes an MCAP file with chunks, message indexes and a summary (through the `mcap` crate's
/// writer), under a temporary name until [`Self::finish`] renames it into place.
pub struct McapWriter {
    file: AtomicFile,
    writer: Option<mcap::Writer<BufWriter<File>>>,
    sequence: u32,
}

impl McapWriter {
    /// Starts an MCAP file at `path` with the `mcap` crate's default chunk size.
    ///
    /// # Errors
    /// [`LogError::Io`] when the file cannot be created or written.
    pub fn create(path: &Path, compression: McapCompression) -> Result<Self, LogError> {
        Self::create_with_chunk_size(path, compression, None)
    }

    /// As [`Self::create`], closing each chunk at about `chunk_bytes` (uncompressed).
    ///
    /// # Errors
    /// As [`Self::create`].
    pub fn create_with_chunk_size(
        path: &Path,
        compression: McapCompression,
        chunk_bytes: Option<u64>,
    ) -> Result<Self, LogError> {
        let (file, f) = AtomicFile::create(path)?;
        let compression = match compression {
            McapCompression::None => None,
            McapCompression::Zstd => Some(mcap::Compression::Zstd),
            McapCompression::Lz4 => Some(mcap::Compression::Lz4),
        };
        let mut options = mcap::WriteOptions::new().compression(compression);
        if let Some(bytes) = chunk_bytes {
            options = options.chunk_size(Some(bytes));
        }
        let writer = options
            .create(BufWriter::new(f))
            .map_err(|e| LogError::Write {
                path: path.to_path_buf(),
                what: e.to_string(),
            });
        match writer {
            Ok(w) => Ok(Self {
                file,
                writer: Some(w),
                sequence: 0,
            }),
            Err(e) => {
                file.discard();
                Err(e)
            }
        }
    }

    fn error(&self, e: McapError) -> LogError {
        LogError::Write {
            path: self.file.target.clone(),
            what: e.to_string(),
        }
    }

    /// Adds a channel on `topic` whose messages are `type_name` (`pkg/Type` or `pkg/msg/Type`),
    /// defined by `schema` in `schema_encoding`, laid out in `message_encoding`.
    ///
    /// # Errors
    /// [`LogError::Write`] when the writer refuses it (too many channels or schemas).
    pub fn add_channel(
        &mut self,
        topic: &str,
        type_name: &str,
        schema_encoding: SchemaEncoding,
        schema: &str,
        message_encoding: MessageEncoding,
    ) -> Result<McapChannel, LogError> {
        let w = self.writer.as_mut().ok_or_else(|| LogError::Write {
            path: self.file.target.clone(),
            what: "the writer failed earlier".into(),
        })?;
        let schema_encoding = match schema_encoding {
            SchemaEncoding::Ros1Msg => "ros1msg",
            SchemaEncoding::Ros2Msg => "ros2msg",
        };
        let message_encoding = match message_encoding {
            MessageEncoding::Ros1 => "ros1",
            MessageEncoding::Cdr => "cdr",
        };
        let added = w
            .add_schema(type_name, schema_encoding, schema.as_bytes())
            .and_then(|s| w.add_channel(s, topic, message_encoding, &BTreeMap::new()));
        added.map(McapChannel).map_err(|e| self.error(e))
    }

    /// Appends one message on `channel`, logged (and published) at `time_ns`.
    ///
    /// # Errors
    /// [`LogError::Write`] for an unknown channel or a failed write.
    pub fn write(
        &mut self,
        channel: McapChannel,
        time_ns: u64,
        bytes: &[u8],
    ) -> Result<(), LogError> {
        let header = MessageHeader {
            channel_id: channel.0,
            sequence: self.sequence,
            log_time: time_ns,
            publish_time: time_ns,
        };
        self.sequence = self.sequence.wrapping_add(1);
        let result = match self.writer.as_mut() {
            Some(w) => w.write_to_known_channel(&header, bytes),
            None => Err(McapError::AttemptedWriteAfterFailure),
        };
        result.map_err(|e| self.error(e))
    }

    /// Writes the last chunk and the summary and renames the file into place.
    ///
    /// # Errors
    /// [`LogError::Write`] or [`LogError::Io`]; the temporary file is removed.
    pub fn finish(mut self) -> Result<PathBuf, LogError> {
        let result = self.finish_inner();
        if result.is_err() {
            self.file.discard();
        }
        result.map(|()| self.file.target.clone())
    }

    fn finish_inner(&mut self) -> Result<(), LogError> {
        let mut w = self.writer.take().ok_or_else(|| LogError::Write {
            path: self.file.target.clone(),
            what: "the writer failed earlier".into(),
        })?;
        w.finish().map_err(|e| self.error(e))?;
        let file = w
            .into_inner()
            .into_inner()
            .map_err(|e| LogError::io(&self.file.tmp, "cannot write", e.into_error()))?;
        self.file.commit(&file)
    }
}

impl Drop for McapWriter {
    fn drop(&mut self) {
        if let Some(mut w) = self.writer.take() {
            let _ = w.finish();
            drop(w);
            self.file.discard();
        }
    }
}
