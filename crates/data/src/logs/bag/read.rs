//! Reading a ROS 1 bag v2.0 (ROS wiki Bags/Format/2.0) through its index: the bag header's
//! `index_pos` leads to the connection records (the channels) and the chunk info records (each
//! chunk's position, time range and per-connection message counts); chunks are then read one at a
//! time, decompressed (`none`, `bz2`, `lz4` frames) to exactly the size their header declares.

use super::{op, record_in, Header, BAG_HEADER_RECORD_LEN};
use crate::logs::channel::{wanted, LogChannel, LogMessage, BAG_MAGIC};
use crate::logs::error::LogError;
use crate::logs::merge::{ChunkLoader, ChunkSpan, Merger};
use crate::logs::source::{check_limit, Source};
use crate::msg::{MessageEncoding, SchemaEncoding};
use std::collections::HashMap;
use std::io::Read;
use std::path::Path;
use std::sync::Arc;

/// A chunk as its chunk info record describes it.
#[derive(Debug, Clone)]
struct ChunkInfo {
    span: ChunkSpan,
    /// `(connection id, message count)` of each connection in the chunk.
    counts: Vec<(u32, u32)>,
}

/// A bag's index: its channels and chunks.
pub(crate) struct BagIndex {
    src: Source,
    limit: u64,
    channels: Vec<Arc<LogChannel>>,
    chunks: Vec<ChunkInfo>,
}

/// A record read from the file: its header and data bytes, and where the next record starts.
struct FileRecord {
    header: Vec<u8>,
    data: Vec<u8>,
    next: u64,
}

fn read_record(src: &mut Source, offset: u64, limit: u64) -> Result<FileRecord, LogError> {
    let mut len = [0u8; 4];
    src.read_into(offset, &mut len, "record header length")?;
    let hlen = u64::from(u32::from_le_bytes(len));
    let header = src.read_vec(offset + 4, hlen, limit, "record header")?;
    let data_at = offset + 4 + hlen;
    src.read_into(data_at, &mut len, "record data length")?;
    let dlen = u64::from(u32::from_le_bytes(len));
    let data = src.read_vec(data_at + 4, dlen, limit, "record data")?;
    Ok(FileRecord {
        header,
        data,
        next: data_at + 4 + dlen,
    })
}

impl BagIndex {
    /// Reads the bag header and the index section.
    pub fn read(mut src: Source, limit: u64) -> Result<Self, LogError> {
        let path = src.path.clone();
        let at = BAG_MAGIC.len() as u64;
        let bad = |offset: u64, what: String| LogError::corrupt(&path, offset, what);
        let rec = read_record(&mut src, at, limit.max(BAG_HEADER_RECORD_LEN as u64))?;
        let h = Header::parse(&rec.header).map_err(|e| bad(at, format!("bag header: {e}")))?;
        let field = |r: Result<u64, String>| r.map_err(|e| bad(at, format!("bag header: {e}")));
        if field(h.op().map(u64::from))? != u64::from(op::BAG_HEADER) {
            return Err(bad(at, "the first record is not a bag header".into()));
        }
        let index_pos = field(h.u64("index_pos"))?;
        let conn_count = field(h.u32("conn_count").map(u64::from))?;
        let chunk_count = field(h.u32("chunk_count").map(u64::from))?;
        if index_pos == 0 || index_pos < rec.next || index_pos > src.len {
            return Err(LogError::MissingIndex {
                path: path.clone(),
                what: format!(
                    "the bag header gives no index position ({index_pos}, the file has {} bytes): \
                     the recording was probably not closed cleanly; `rosbag reindex` rebuilds the index",
                    src.len
                ),
            });
        }
        let mut channels = Vec::new();
        let mut chunks = Vec::new();
        let mut pos = index_pos;
        while pos < src.len {
            let rec = read_record(&mut src, pos, limit)?;
            let h = Header::parse(&rec.header).map_err(|e| bad(pos, e))?;
            match h.op().map_err(|e| bad(pos, e))? {
                op::CONNECTION => channels.push(Arc::new(
                    connection(&h, &rec.data).map_err(|e| bad(pos, e))?,
                )),
                op::CHUNK_INFO => chunks.push(chunk_info(&h, &rec.data).map_err(|e| bad(pos, e))?),
                _ => {}
            }
            pos = rec.next;
        }
        if channels.len() as u64 != conn_count || chunks.len() as u64 != chunk_count {
            return Err(LogError::MissingIndex {
                path: path.clone(),
                what: format!(
                    "the index holds {} connection and {} chunk info records, the bag header announces {conn_count} and {chunk_count}: \
                     the file is truncated; `rosbag reindex` rebuilds the index",
                    channels.len(),
                    chunks.len()
                ),
            });
        }
        if let Some(c) = chunks.iter().find(|c| c.span.offset >= index_pos) {
            return Err(bad(
                c.span.offset,
                "a chunk info record points at or past the index".into(),
            ));
        }
        let mut counts: HashMap<u32, u64> = HashMap::new();
        for c in &chunks {
            for &(conn, n) in &c.counts {
                *counts.entry(conn).or_default() += u64::from(n);
            }
        }
        channels.sort_by_key(|c| c.id);
        if let Some(w) = channels.windows(2).find(|w| w[0].id == w[1].id) {
            return Err(bad(
                index_pos,
                format!("connection {} is defined twice", w[0].id),
            ));
        }
        for c in &mut channels {
            Arc::make_mut(c).message_count = Some(counts.get(&c.id).copied().unwrap_or(0));
        }
        if let Some((conn, _)) = chunks
            .iter()
            .flat_map(|c| &c.counts)
            .find(|(conn, _)| channels.binary_search_by_key(conn, |c| c.id).is_err())
        {
            return Err(bad(
                index_pos,
                format!("a chunk info record counts messages on connection {conn}, which the index does not define"),
            ));
        }
        Ok(Self {
            src,
            limit,
            channels,
            chunks,
        })
    }

    pub fn path(&self) -> &Path {
        &self.src.path
    }

    pub fn channels(&self) -> Vec<Arc<LogChannel>> {
        self.channels.clone()
    }

    pub fn message_count(&self) -> u64 {
        self.chunks
            .iter()
            .flat_map(|c| &c.counts)
            .map(|&(_, n)| u64::from(n))
            .sum()
    }

    /// The messages of the chunks holding a wanted connection, in log-time order.
    pub fn messages(&self, topics: Option<&[&str]>) -> Result<Merger<BagLoader>, LogError> {
        let conns: HashMap<u32, Option<Arc<LogChannel>>> = self
            .channels
            .iter()
            .map(|c| (c.id, wanted(topics, &c.topic).then(|| c.clone())))
            .collect();
        let spans: Vec<(usize, &ChunkSpan)> = self
            .chunks
            .iter()
            .enumerate()
            .filter(|(_, c)| {
                c.counts
                    .iter()
                    .any(|(conn, n)| *n > 0 && matches!(conns.get(conn), Some(Some(_))))
            })
            .map(|(i, c)| (i, &c.span))
            .collect();
        let loader = BagLoader {
            src: self.src.reopen()?,
            limit: self.limit,
            offsets: self.chunks.iter().map(|c| c.span.offset).collect(),
            conns,
            bytes: Vec::new(),
        };
        Ok(Merger::new(loader, &spans))
    }
}

fn connection(h: &Header, data: &[u8]) -> Result<LogChannel, String> {
    let id = h.u32("conn")?;
    let topic = h.string("topic")?;
    let d = Header::parse(data).map_err(|e| format!("connection {id} ({topic}): {e}"))?;
    let field = |name: &str| {
        d.string(name)
            .map_err(|e| format!("connection {id} ({topic}): {e}"))
    };
    Ok(LogChannel {
        id,
        type_name: field("type")?,
        schema: field("message_definition")?,
        topic,
        schema_encoding: SchemaEncoding::Ros1Msg,
        message_encoding: MessageEncoding::Ros1,
        message_count: None,
    })
}

fn chunk_info(h: &Header, data: &[u8]) -> Result<ChunkInfo, String> {
    let ver = h.u32("ver")?;
    if ver != 1 {
        return Err(format!("chunk info version {ver}, not 1"));
    }
    let count = h.u32("count")? as usize;
    if data.len() != count.saturating_mul(8) {
        return Err(format!(
            "a chunk info record for {count} connections has {} data bytes, not {}",
            data.len(),
            count.saturating_mul(8)
        ));
    }
    let counts = data
        .chunks_exact(8)
        .map(|p| {
            (
                u32::from_le_bytes([p[0], p[1], p[2], p[3]]),
                u32::from_le_bytes([p[4], p[5], p[6], p[7]]),
            )
        })
        .collect();
    Ok(ChunkInfo {
        span: ChunkSpan {
            start_ns: h.time_ns("start_time")?,
            offset: h.u64("chunk_pos")?,
        },
        counts,
    })
}

/// Reads, decompresses and splits one chunk at a time.
pub(crate) struct BagLoader {
    src: Source,
    limit: u64,
    offsets: Vec<u64>,
    /// Every connection the index defines, with its channel where it is wanted.
    conns: HashMap<u32, Option<Arc<LogChannel>>>,
    /// The decompressed chunk, its allocation kept from one chunk to the next.
    bytes: Vec<u8>,
}

impl ChunkLoader for BagLoader {
    fn load(&mut self, chunk: usize, out: &mut Vec<LogMessage>) -> Result<(), LogError> {
        let at = self.offsets[chunk];
        let path = self.src.path.clone();
        let rec = read_record(&mut self.src, at, self.limit)?;
        let h = Header::parse(&rec.header).map_err(|e| LogError::corrupt(&path, at, e))?;
        let bad = |e: String| LogError::corrupt(&path, at, format!("chunk: {e}"));
        if h.op().map_err(bad)? != op::CHUNK {
            return Err(bad(
                "the chunk info points at a record that is not a chunk".into()
            ));
        }
        let compression = h.string("compression").map_err(bad)?;
        let size = u64::from(h.u32("size").map_err(bad)?);
        check_limit(&path, at, size, self.limit, "decompressed chunk")?;
        let mut bytes = std::mem::take(&mut self.bytes);
        decompress(&compression, &rec.data, size, &mut bytes).map_err(|what| LogError::Chunk {
            path: path.clone(),
            offset: at,
            compression: compression.clone(),
            what,
        })?;
        let mut pos = 0;
        while pos < bytes.len() {
            let (header, data, next) = record_in(&bytes, pos).map_err(bad)?;
            let h = Header::parse(header).map_err(bad)?;
            if h.op().map_err(bad)? == op::MESSAGE_DATA {
                let conn = h.u32("conn").map_err(bad)?;
                let time = h.time_ns("time").map_err(bad)?;
                match self.conns.get(&conn) {
                    None => {
                        return Err(bad(format!(
                            "a message on connection {conn}, which the index does not define"
                        )))
                    }
                    Some(None) => {}
                    Some(Some(channel)) => out.push(LogMessage {
                        channel: channel.clone(),
                        log_time_ns: time,
                        data: data.to_vec(),
                    }),
                }
            }
            pos = next;
        }
        self.bytes = bytes;
        Ok(())
    }
}

/// Decompresses a chunk's data to exactly `size` bytes into `out` (cleared first).
fn decompress(compression: &str, data: &[u8], size: u64, out: &mut Vec<u8>) -> Result<(), String> {
    out.clear();
    out.reserve(usize::try_from(size).unwrap_or(0));
    let read = match compression {
        "none" => {
            out.extend_from_slice(data);
            Ok(())
        }
        "bz2" => bzip2::read::BzDecoder::new(data)
            .take(size + 1)
            .read_to_end(out)
            .map(drop),
        "lz4" => lz4_flex::frame::FrameDecoder::new(data)
            .take(size + 1)
            .read_to_end(out)
            .map(drop),
        other => {
            return Err(format!(
                "unknown compression `{other}` (a bag's chunks are `none`, `bz2` or `lz4`)"
            ))
        }
    };
    read.map_err(|e| format!("cannot decompress: {e}"))?;
    if out.len() as u64 != size {
        return Err(format!(
            "decompressed to {}{} bytes, the chunk header declares {size}",
            out.len().min(usize::try_from(size).unwrap_or(usize::MAX)),
            if out.len() as u64 > size { "+" } else { "" }
        ));
    }
    Ok(())
}
