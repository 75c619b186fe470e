//! Log-time order across chunks, one chunk decompressed at a time where chunks do not overlap.
//!
//! Both formats store messages in chunks, each with the time range of its messages in the index
//! (a ROS 1 bag's chunk info records, ROS wiki Bags/Format/2.0; an MCAP's chunk index records,
//! the MCAP specification). The chunks are visited by start time; a chunk is loaded only when its
//! start time is not after the earliest message still pending, so messages come out in log-time
//! order (ties in file order) and, for the usual file whose chunks do not overlap in time, only one
//! chunk's messages are held at once. Chunks that overlap in time are held together while they do.

use super::{LogError, LogMessage};
use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

/// A chunk as the index describes it.
#[derive(Debug, Clone)]
pub(crate) struct ChunkSpan {
    /// The earliest message time in the chunk, in nanoseconds.
    pub start_ns: u64,
    /// The file offset of the chunk record, for ties and messages.
    pub offset: u64,
}

/// Loads the messages of one chunk (already filtered by topic), in any order.
pub(crate) trait ChunkLoader {
    fn load(&mut self, chunk: usize, out: &mut Vec<LogMessage>) -> Result<(), LogError>;
}

struct Pending {
    time: u64,
    seq: u64,
    message: LogMessage,
}

impl PartialEq for Pending {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Pending {}
impl PartialOrd for Pending {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Pending {
    fn cmp(&self, other: &Self) -> Ordering {
        (self.time, self.seq).cmp(&(other.time, other.seq))
    }
}

/// Yields the messages of the chunks `order` lists (indices into the loader's chunks, sorted by
/// start time) in log-time order.
pub(crate) struct Merger<L> {
    loader: L,
    chunks: Vec<(usize, u64)>,
    next_chunk: usize,
    heap: BinaryHeap<Reverse<Pending>>,
    seq: u64,
    buf: Vec<LogMessage>,
    failed: bool,
}

impl<L: ChunkLoader> Merger<L> {
    /// `spans` are the chunks to visit (those holding a wanted topic), by their index in the loader.
    pub(crate) fn new(loader: L, spans: &[(usize, &ChunkSpan)]) -> Self {
        let mut chunks: Vec<(usize, u64, u64)> = spans
            .iter()
            .map(|(i, s)| (*i, s.start_ns, s.offset))
            .collect();
        chunks.sort_by_key(|&(_, start, offset)| (start, offset));
        Self {
            loader,
            chunks: chunks.into_iter().map(|(i, s, _)| (i, s)).collect(),
            next_chunk: 0,
            heap: BinaryHeap::new(),
            seq: 0,
            buf: Vec::new(),
            failed: false,
        }
    }
}

impl<L: ChunkLoader> Iterator for Merger<L> {
    type Item = Result<LogMessage, LogError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed {
            return None;
        }
        loop {
            let load_next = match (self.chunks.get(self.next_chunk), self.heap.peek()) {
                (None, _) => false,
                (Some(_), None) => true,
                (Some(&(_, start)), Some(Reverse(p))) => start <= p.time,
            };
            if !load_next {
                return self.heap.pop().map(|Reverse(p)| Ok(p.message));
            }
            let (chunk, _) = self.chunks[self.next_chunk];
            self.next_chunk += 1;
            self.buf.clear();
            if let Err(e) = self.loader.load(chunk, &mut self.buf) {
                self.failed = true;
                self.heap.clear();
                return Some(Err(e));
            }
            for message in self.buf.drain(..) {
                self.heap.push(Reverse(Pending {
                    time: message.log_time_ns,
                    seq: self.seq,
                    message,
                }));
                self.seq += 1;
            }
        }
    }
}
