//! The recording as an MCAP file: one channel per topic, each with its `ros1msg` schema (the
//! same definition text a bag carries) and `ros1` message encoding.

use super::{stamp_ns, LogLayout};
use crate::error::SimError;
use crate::record::Recording;
use mshgnn_data::logs::{McapCompression, McapWriter};
use mshgnn_data::msg::{MessageEncoding, SchemaEncoding};
use mshgnn_morphology::Robot;
use std::path::Path;

/// Writes `rec` as an MCAP file at `path` with `compression` chunks (the command line writes
/// zstd), under a temporary name renamed into place when complete. Every message's log and
/// publish time is its sample's stamp; the header's library string is the `mcap` crate's, so the
/// bytes depend on the recording alone.
///
/// # Errors
/// As [`super::write_bag`].
pub fn write_mcap(
    path: &Path,
    rec: &Recording,
    robot: &Robot,
    compression: McapCompression,
) -> Result<(), SimError> {
    write_mcap_with(path, rec, robot, compression, MessageEncoding::Ros1)
}

/// As [`write_mcap`], the messages in `encoding`: `ros1msg` schemas and `ros1` messages, or
/// (for [`MessageEncoding::Cdr`]) `ros2msg` schemas and `cdr` messages, as MCAP's ROS 2 profile
/// and rosbag2 write them.
///
/// # Errors
/// As [`write_mcap`].
pub fn write_mcap_with(
    path: &Path,
    rec: &Recording,
    robot: &Robot,
    compression: McapCompression,
    encoding: MessageEncoding,
) -> Result<(), SimError> {
    let layout = LogLayout::with_encoding(rec, robot, encoding)?;
    let schema_encoding = match encoding {
        MessageEncoding::Ros1 => SchemaEncoding::Ros1Msg,
        MessageEncoding::Cdr => SchemaEncoding::Ros2Msg,
    };
    let mut mcap = McapWriter::create(path, compression)?;
    let mut channels = Vec::with_capacity(layout.topics().len());
    for t in layout.topics() {
        channels.push(mcap.add_channel(
            &t.topic,
            &t.type_name,
            schema_encoding,
            &t.definition,
            encoding,
        )?);
    }
    for k in 0..rec.len() {
        let t = stamp_ns(rec.time[k]);
        for (ch, bytes) in channels.iter().zip(layout.encoded(rec, k, encoding)?) {
            mcap.write(*ch, t, &bytes)?;
        }
    }
    mcap.finish()?;
    Ok(())
}
