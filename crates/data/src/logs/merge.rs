//! Log-time order across chunks, one chunk decompressed at a time where chunks do not overlap.
//!
//! Both formats store messages in chunks, each with the time range of its messages in the index
//! (a ROS 1 bag's chunk info records, ROS wiki Bags/Format/2.0; an MCAP's chunk index records,
//! the MCAP specification). The chunks are visited by start time; a chunk is loaded only when its
//! start time is not after the earliest message still pending, so messages come out in log-time
//! order (ties in file order) and, for the usual file whose chunks do not overlap in time, only one
//! chunk's messages are held at once. Chunks that overlap in time are held together while they do.

use super::channel::LogMessage;
use super::error::LogError;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logs::channel::LogChannel;
    use crate::msg::{MessageEncoding, SchemaEncoding};
    use std::sync::Arc;

    /// Chunks given as lists of times; records which chunks were loaded, in order.
    struct Fake {
        chunks: Vec<Vec<u64>>,
        loaded: Arc<std::sync::Mutex<Vec<usize>>>,
    }

    impl ChunkLoader for Fake {
        fn load(&mut self, chunk: usize, out: &mut Vec<LogMessage>) -> Result<(), LogError> {
            self.loaded.lock().unwrap().push(chunk);
            let channel = Arc::new(LogChannel {
                id: 0,
                topic: "/t".into(),
                type_name: "std_msgs/Float64".into(),
                schema: "float64 data\n".into(),
                schema_encoding: SchemaEncoding::Ros1Msg,
                message_encoding: MessageEncoding::Ros1,
                message_count: None,
            });
            out.extend(self.chunks[chunk].iter().map(|&t| LogMessage {
                channel: channel.clone(),
                log_time_ns: t,
                data: vec![chunk as u8],
            }));
            Ok(())
        }
    }

    fn merge(chunks: Vec<Vec<u64>>) -> (Vec<(u64, u8)>, Vec<usize>) {
        let spans: Vec<ChunkSpan> = chunks
            .iter()
            .enumerate()
            .map(|(i, c)| ChunkSpan {
                start_ns: c.iter().copied().min().unwrap_or(0),
                offset: i as u64,
            })
            .collect();
        let loaded = Arc::new(std::sync::Mutex::new(Vec::new()));
        let fake = Fake {
            chunks,
            loaded: loaded.clone(),
        };
        let refs: Vec<(usize, &ChunkSpan)> = spans.iter().enumerate().collect();
        let out = Merger::new(fake, &refs)
            .map(|m| m.map(|m| (m.log_time_ns, m.data[0])).unwrap())
            .collect();
        let loaded = loaded.lock().unwrap().clone();
        (out, loaded)
    }

    #[test]
    fn overlapping_chunks_merge_into_log_time_order_with_ties_in_file_order() {
        let (out, _) = merge(vec![vec![5, 1, 9], vec![2, 5, 7], vec![20, 10]]);
        assert_eq!(
            out,
            [
                (1, 0),
                (2, 1),
                (5, 0),
                (5, 1),
                (7, 1),
                (9, 0),
                (10, 2),
                (20, 2)
            ]
        );
    }

    #[test]
    fn a_chunk_is_loaded_only_once_the_messages_before_its_start_are_out() {
        let spans = [
            ChunkSpan {
                start_ns: 0,
                offset: 0,
            },
            ChunkSpan {
                start_ns: 10,
                offset: 1,
            },
        ];
        let loaded = Arc::new(std::sync::Mutex::new(Vec::new()));
        let fake = Fake {
            chunks: vec![vec![0, 1, 2], vec![10, 11]],
            loaded: loaded.clone(),
        };
        let refs: Vec<(usize, &ChunkSpan)> = spans.iter().enumerate().collect();
        let mut m = Merger::new(fake, &refs);
        for _ in 0..3 {
            m.next().unwrap().unwrap();
        }
        assert_eq!(*loaded.lock().unwrap(), [0]);
        assert_eq!(m.next().unwrap().unwrap().log_time_ns, 10);
        assert_eq!(*loaded.lock().unwrap(), [0, 1]);
    }
}
