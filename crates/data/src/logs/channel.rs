//! What a log holds, whatever its container: its format, channels and messages, and the limits a
//! reader keeps to.

use crate::msg::{MessageEncoding, SchemaEncoding};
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

/// Whether a channel on `topic` passes the filter.
pub(crate) fn wanted(topics: Option<&[&str]>, topic: &str) -> bool {
    topics.is_none_or(|t| t.contains(&topic))
}
