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
    let layout = LogLayout::new(rec, robot)?;
    let mut mcap = McapWriter::create(path, compression)?;
    let mut channels = Vec::with_capacity(layout.topics().len());
    for t in layout.topics() {
        channels.push(mcap.add_channel(
            &t.topic,
            t.type_name,
            SchemaEncoding::Ros1Msg,
            &t.definition,
            MessageEncoding::Ros1,
        )?);
    }
    for k in 0..rec.len() {
        let t = stamp_ns(rec.time[k]);
        for (ch, bytes) in channels
            .iter()
            .zip(layout.encoded(rec, k, MessageEncoding::Ros1)?)
        {
            mcap.write(*ch, t, &bytes)?;
        }
    }
    mcap.finish()?;
    Ok(())
}
