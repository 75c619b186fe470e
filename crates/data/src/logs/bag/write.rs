//! Writing a ROS 1 bag v2.0 (ROS wiki Bags/Format/2.0) as `rosbag record` does: a padded bag
//! header, chunks (each followed by its index data records), then the index section (every
//! connection record and one chunk info record per chunk), and finally the bag header rewritten
//! with the index position. The file is written under a temporary name beside the target and
//! renamed into place by [`BagWriter::finish`], so a reader never sees a half-written bag.

use super::{op, BAG_HEADER_RECORD_LEN};
use crate::logs::atomic::AtomicFile;
use crate::logs::channel::BAG_MAGIC;
use crate::logs::error::LogError;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// How a [`BagWriter`] compresses its chunks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BagCompression {
    /// Uncompressed chunks (`none`).
    None,
    /// bzip2 (`bz2`).
    Bz2,
    /// LZ4 frames (`lz4`).
    Lz4,
}

impl BagCompression {
    fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Bz2 => "bz2",
            Self::Lz4 => "lz4",
        }
    }
}

/// A connection added to a [`BagWriter`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BagConnection(u32);

impl BagConnection {
    /// The connection id written in the bag.
    pub fn id(self) -> u32 {
        self.0
    }
}

struct Conn {
    topic: String,
    record: Vec<u8>,
    in_file: bool,
}

struct ChunkInfo {
    pos: u64,
    start: u64,
    end: u64,
    counts: BTreeMap<u32, u32>,
}

/// Writes a ROS 1 bag, chunk by chunk; [`Self::finish`] writes the index and puts the file in place.
pub struct BagWriter {
    file: AtomicFile,
    out: BufWriter<File>,
    pos: u64,
    compression: BagCompression,
    chunk_threshold: usize,
    conns: Vec<Conn>,
    chunk: Vec<u8>,
    chunk_start: u64,
    chunk_end: u64,
    chunk_index: BTreeMap<u32, Vec<(u64, u32)>>,
    chunk_infos: Vec<ChunkInfo>,
    finished: bool,
}

/// The uncompressed size at which `rosbag record` starts a new chunk: 768 KiB.
pub const DEFAULT_BAG_CHUNK_BYTES: usize = 768 * 1024;

impl BagWriter {
    /// Starts a bag at `path` (written under a temporary name until [`Self::finish`]).
    ///
    /// # Errors
    /// [`LogError::Io`] when the folder or the temporary file cannot be created or written.
    pub fn create(path: &Path, compression: BagCompression) -> Result<Self, LogError> {
        let (file, f) = AtomicFile::create(path)?;
        let mut w = Self {
            file,
            out: BufWriter::new(f),
            pos: 0,
            compression,
            chunk_threshold: DEFAULT_BAG_CHUNK_BYTES,
            conns: Vec::new(),
            chunk: Vec::new(),
            chunk_start: u64::MAX,
            chunk_end: 0,
            chunk_index: BTreeMap::new(),
            chunk_infos: Vec::new(),
            finished: false,
        };
        let header = bag_header(0, 0, 0);
        w.put(BAG_MAGIC)?;
        w.put(&header)?;
        Ok(w)
    }

    /// Sets the uncompressed size at which a chunk is closed (default
    /// [`DEFAULT_BAG_CHUNK_BYTES`]); small sizes make many chunks, for tests.
    pub fn with_chunk_size(mut self, bytes: usize) -> Self {
        self.chunk_threshold = bytes.max(1);
        self
    }

    /// The file this writer will put in place.
    pub fn path(&self) -> &Path {
        &self.file.target
    }

    /// Adds a connection: its topic, message type (`pkg/Type`), the type's MD5 sum and its full
    /// message definition (the schema readers decode with).
    pub fn add_connection(
        &mut self,
        topic: &str,
        type_name: &str,
        md5sum: &str,
        definition: &str,
    ) -> BagConnection {
        let id = u32::try_from(self.conns.len()).unwrap_or(u32::MAX);
        let mut header = Vec::new();
        field(&mut header, "op", &[op::CONNECTION]);
        field(&mut header, "conn", &id.to_le_bytes());
        field(&mut header, "topic", topic.as_bytes());
        let mut data = Vec::new();
        field(&mut data, "topic", topic.as_bytes());
        field(&mut data, "type", type_name.as_bytes());
        field(&mut data, "md5sum", md5sum.as_bytes());
        field(&mut data, "message_definition", definition.as_bytes());
        let mut record = Vec::new();
        put_record(&mut record, &header, &data);
        self.conns.push(Conn {
            topic: topic.to_string(),
            record,
            in_file: false,
        });
        BagConnection(id)
    }

    /// Appends one message on `conn`, logged at `time_ns` (nanoseconds since the Unix epoch).
    ///
    /// # Errors
    /// [`LogError::Write`] for a connection this writer did not add, a time past the year 2106
    /// (ROS 1 times are `u32` seconds) or a message over 4 GiB; [`LogError::Io`] when a full chunk
    /// cannot be written.
    pub fn write(
        &mut self,
        conn: BagConnection,
        time_ns: u64,
        bytes: &[u8],
    ) -> Result<(), LogError> {
        let time = ros_time(time_ns).ok_or_else(|| {
            self.write_error(format!(
                "time {time_ns} ns is past what a ROS 1 time holds (u32 seconds)"
            ))
        })?;
        if u32::try_from(bytes.len()).is_err() {
            return Err(
                self.write_error(format!("a message of {} bytes is over 4 GiB", bytes.len()))
            );
        }
        if conn.0 as usize >= self.conns.len() {
            return Err(self.write_error(format!(
                "connection {} was not added to this writer",
                conn.0
            )));
        }
        let c = &mut self.conns[conn.0 as usize];
        if !c.in_file {
            // rosbag writes a connection's record into the chunk of its first message too.
            self.chunk.extend_from_slice(&c.record);
            c.in_file = true;
        }
        let offset = u32::try_from(self.chunk.len())
            .map_err(|_| self.write_error("a chunk grew past 4 GiB".into()))?;
        let mut header = Vec::new();
        field(&mut header, "op", &[op::MESSAGE_DATA]);
        field(&mut header, "conn", &conn.0.to_le_bytes());
        field(&mut header, "time", &time);
        put_record(&mut self.chunk, &header, bytes);
        self.chunk_index
            .entry(conn.0)
            .or_default()
            .push((time_ns, offset));
        self.chunk_start = self.chunk_start.min(time_ns);
        self.chunk_end = self.chunk_end.max(time_ns);
        if self.chunk.len() >= self.chunk_threshold {
            self.flush_chunk()?;
        }
        Ok(())
    }

    /// Writes the last chunk and the index, fills in the bag header and renames the file into place.
    ///
    /// # Errors
    /// [`LogError::Io`] when writing, flushing or renaming fails (the temporary file is removed).
    pub fn finish(mut self) -> Result<PathBuf, LogError> {
        let result = self.finish_inner();
        if result.is_err() {
            self.file.discard();
        }
        self.finished = true;
        result.map(|()| self.file.target.clone())
    }

    fn finish_inner(&mut self) -> Result<(), LogError> {
        self.flush_chunk()?;
        let index_pos = self.pos;
        let conns: Vec<Vec<u8>> = self.conns.iter().map(|c| c.record.clone()).collect();
        for record in &conns {
            self.put(record)?;
        }
        let infos = std::mem::take(&mut self.chunk_infos);
        for info in &infos {
            let mut header = Vec::new();
            field(&mut header, "op", &[op::CHUNK_INFO]);
            field(&mut header, "ver", &1u32.to_le_bytes());
            field(&mut header, "chunk_pos", &info.pos.to_le_bytes());
            field(
                &mut header,
                "start_time",
                &ros_time(info.start).unwrap_or_default(),
            );
            field(
                &mut header,
                "end_time",
                &ros_time(info.end).unwrap_or_default(),
            );
            field(
                &mut header,
                "count",
                &(info.counts.len() as u32).to_le_bytes(),
            );
            let mut data = Vec::new();
            for (conn, n) in &info.counts {
                data.extend_from_slice(&conn.to_le_bytes());
                data.extend_from_slice(&n.to_le_bytes());
            }
            let mut record = Vec::new();
            put_record(&mut record, &header, &data);
            self.put(&record)?;
        }
        let header = bag_header(index_pos, self.conns.len() as u32, infos.len() as u32);
        let tmp = self.file.tmp.clone();
        let io = |e| LogError::io(&tmp, "cannot write", e);
        self.out.flush().map_err(io)?;
        let f = self.out.get_mut();
        f.seek(SeekFrom::Start(BAG_MAGIC.len() as u64))
            .map_err(io)?;
        f.write_all(&header).map_err(io)?;
        self.file.commit(self.out.get_ref())
    }

    fn flush_chunk(&mut self) -> Result<(), LogError> {
        if self.chunk_index.is_empty() {
            return Ok(());
        }
        let tmp = self.file.tmp.clone();
        let chunk = std::mem::take(&mut self.chunk);
        let compressed = compress(self.compression, &chunk)
            .map_err(|e| LogError::io(&tmp, "cannot compress a chunk", e))?;
        let mut header = Vec::new();
        field(&mut header, "op", &[op::CHUNK]);
        field(
            &mut header,
            "compression",
            self.compression.name().as_bytes(),
        );
        field(&mut header, "size", &(chunk.len() as u32).to_le_bytes());
        let pos = self.pos;
        let mut record = Vec::new();
        put_record(&mut record, &header, &compressed);
        self.put(&record)?;
        let index = std::mem::take(&mut self.chunk_index);
        let mut counts = BTreeMap::new();
        for (conn, entries) in &index {
            let mut header = Vec::new();
            field(&mut header, "op", &[op::INDEX_DATA]);
            field(&mut header, "ver", &1u32.to_le_bytes());
            field(&mut header, "conn", &conn.to_le_bytes());
            field(&mut header, "count", &(entries.len() as u32).to_le_bytes());
            let mut data = Vec::with_capacity(entries.len() * 12);
            for &(time, offset) in entries {
                data.extend_from_slice(&ros_time(time).unwrap_or_default());
                data.extend_from_slice(&offset.to_le_bytes());
            }
            let mut record = Vec::new();
            put_record(&mut record, &header, &data);
            self.put(&record)?;
            counts.insert(*conn, entries.len() as u32);
        }
        self.chunk_infos.push(ChunkInfo {
            pos,
            start: self.chunk_start,
            end: self.chunk_end,
            counts,
        });
        self.chunk_start = u64::MAX;
        self.chunk_end = 0;
        Ok(())
    }

    fn put(&mut self, bytes: &[u8]) -> Result<(), LogError> {
        self.out
            .write_all(bytes)
            .map_err(|e| LogError::io(&self.file.tmp, "cannot write", e))?;
        self.pos += bytes.len() as u64;
        Ok(())
    }

    fn write_error(&self, what: String) -> LogError {
        LogError::Write {
            path: self.file.target.clone(),
            what,
        }
    }

    /// The topics of the connections added, by id.
    pub fn topics(&self) -> impl Iterator<Item = &str> {
        self.conns.iter().map(|c| c.topic.as_str())
    }
}

impl Drop for BagWriter {
    fn drop(&mut self) {
        if !self.finished {
            self.file.discard();
        }
    }
}

/// The bag header record, padded with spaces to [`BAG_HEADER_RECORD_LEN`] bytes in all.
fn bag_header(index_pos: u64, conn_count: u32, chunk_count: u32) -> Vec<u8> {
    let mut header = Vec::new();
    field(&mut header, "op", &[op::BAG_HEADER]);
    field(&mut header, "index_pos", &index_pos.to_le_bytes());
    field(&mut header, "conn_count", &conn_count.to_le_bytes());
    field(&mut header, "chunk_count", &chunk_count.to_le_bytes());
    let padding = vec![b' '; BAG_HEADER_RECORD_LEN - 8 - header.len()];
    let mut record = Vec::with_capacity(BAG_HEADER_RECORD_LEN);
    put_record(&mut record, &header, &padding);
    record
}

/// Appends a header field `len: u32, name=value`.
fn field(out: &mut Vec<u8>, name: &str, value: &[u8]) {
    out.extend_from_slice(&((name.len() + 1 + value.len()) as u32).to_le_bytes());
    out.extend_from_slice(name.as_bytes());
    out.push(b'=');
    out.extend_from_slice(value);
}

/// Appends a record `header_len, header, data_len, data`.
fn put_record(out: &mut Vec<u8>, header: &[u8], data: &[u8]) {
    out.extend_from_slice(&(header.len() as u32).to_le_bytes());
    out.extend_from_slice(header);
    out.extend_from_slice(&(data.len() as u32).to_le_bytes());
    out.extend_from_slice(data);
}

/// Nanoseconds as a ROS time (`sec: u32, nsec: u32`), if the seconds fit.
fn ros_time(ns: u64) -> Option<[u8; 8]> {
    let sec = u32::try_from(ns / 1_000_000_000).ok()?;
    let nsec = (ns % 1_000_000_000) as u32;
    let mut b = [0u8; 8];
    b[..4].copy_from_slice(&sec.to_le_bytes());
    b[4..].copy_from_slice(&nsec.to_le_bytes());
    Some(b)
}

fn compress(compression: BagCompression, chunk: &[u8]) -> std::io::Result<Vec<u8>> {
    match compression {
        BagCompression::None => Ok(chunk.to_vec()),
        BagCompression::Bz2 => {
            let mut e = bzip2::write::BzEncoder::new(Vec::new(), bzip2::Compression::best());
            e.write_all(chunk)?;
            e.finish()
        }
        BagCompression::Lz4 => {
            // With a content checksum, so that a corrupt chunk is caught by the decoder.
            let info = lz4_flex::frame::FrameInfo::new().content_checksum(true);
            let mut e = lz4_flex::frame::FrameEncoder::with_frame_info(info, Vec::new());
            e.write_all(chunk)?;
            e.finish().map_err(std::io::Error::other)
        }
    }
}
