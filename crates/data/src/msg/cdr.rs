//! CDR as ROS 2 writes it: the OMG CDR of the DDS-XTYPES specification's XCDR version 1 (the
//! "plain CDR" rmw implementations such as rmw_fastrtps and rmw_cyclonedds put on the wire and
//! rosbag2 and MCAP store).
//!
//! A message starts with a 4-byte encapsulation header: `0x00 0x01` (CDR, little-endian) or
//! `0x00 0x00` (CDR, big-endian), then two option bytes. Each primitive is aligned to its own
//! size (1, 2, 4 or 8 bytes) counted from the end of that header, with zero padding; a string is
//! a `u32` length that counts a terminating NUL, the bytes and the NUL; a sequence (`T[]`,
//! `T[<=N]`) is a `u32` count and the elements, a fixed array the elements alone; `bool` is one
//! byte; a nested message is its members inline, aligned as they are; an empty message is
//! one `uint8`, the member rosidl adds to it. Stamps (`builtin_interfaces/Time`) are two 4-byte
//! members.
//!
//! Both byte orders are read; messages are written little-endian, as ROS 2 does on every
//! common machine. Up to three bytes may follow the last field (writers pad a message to a
//! multiple of four); more is an error.

use super::error::MsgError;
use super::schema::Schema;
use super::value::Value;
use super::wire::{self, Layout};

/// The header of a little-endian plain CDR message.
pub const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// Decodes one CDR message of `schema`, header included.
pub fn decode(schema: &Schema, bytes: &[u8]) -> Result<Value, MsgError> {
    let fail = |problem: String| MsgError::Decode {
        type_name: schema.name().to_string(),
        path: String::new(),
        offset: 0,
        len: bytes.len(),
        problem,
    };
    let big_endian = match bytes {
        [0x00, 0x01, _, _, ..] => false,
        [0x00, 0x00, _, _, ..] => true,
        [a, b, _, _, ..] => {
            return Err(fail(format!(
                "encapsulation header {a:#04x} {b:#04x} is not plain CDR (0x00 0x01 little-endian or 0x00 0x00 big-endian); parameter-list and XCDR2 encodings are not read"
            )))
        }
        _ => {
            return Err(fail(format!(
                "{} bytes, shorter than the 4-byte CDR encapsulation header",
                bytes.len()
            )))
        }
    };
    wire::decode(
        schema,
        bytes,
        4,
        Layout {
            cdr: true,
            big_endian,
        },
        3,
    )
}

/// Encodes `value` (a [`Value::Struct`] with every field of `schema`) as a little-endian CDR
/// message, header included.
pub fn encode(schema: &Schema, value: &Value) -> Result<Vec<u8>, MsgError> {
    let mut out = CDR_LE_HEADER.to_vec();
    wire::encode(
        schema,
        value,
        &mut out,
        4,
        Layout {
            cdr: true,
            big_endian: false,
        },
    )?;
    Ok(out)
}
