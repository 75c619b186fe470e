//! The recording as a ROS 1 bag (v2.0): one connection per topic, each carrying its full
//! `message_definition` and its real ROS 1 MD5 sum, messages in ROS 1 serialisation.

use super::{stamp_ns, LogLayout};
use crate::error::SimError;
use crate::record::Recording;
use mshgnn_data::logs::{BagCompression, BagWriter};
use mshgnn_data::msg::MessageEncoding;
use mshgnn_morphology::Robot;
use std::path::Path;

/// Writes `rec` as a bag at `path` with `compression` chunks (the command line writes LZ4),
/// under a temporary name renamed into place when complete.
///
/// # Errors
/// [`SimError::RecordingShape`] for an inconsistent recording, [`SimError::Message`] or
/// [`SimError::Log`] when a message cannot be encoded or the file written (nothing is left at
/// `path`).
pub fn write_bag(
    path: &Path,
    rec: &Recording,
    robot: &Robot,
    compression: BagCompression,
) -> Result<(), SimError> {
    let layout = LogLayout::new(rec, robot)?;
    let mut bag = BagWriter::create(path, compression)?;
    let conns: Vec<_> = layout
        .topics()
        .iter()
        .map(|t| bag.add_connection(&t.topic, &t.type_name, &t.md5sum, &t.definition))
        .collect();
    for k in 0..rec.len() {
        let t = stamp_ns(rec.time[k]);
        for (conn, bytes) in conns
            .iter()
            .zip(layout.encoded(rec, k, MessageEncoding::Ros1)?)
        {
            bag.write(*conn, t, &bytes)?;
        }
    }
    bag.finish()?;
    Ok(())
}
