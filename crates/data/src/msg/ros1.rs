//! ROS 1 serialisation, as the ROS wiki's "roslib/Serialization" page gives it: fields in order,
//! little-endian, no alignment or padding; a string is a `u32` byte length and the bytes (no
//! NUL); a dynamic array is a `u32` count and the elements, a fixed array the elements alone
//! (so `uint8[]` is a length and raw bytes); `time` is `uint32 secs, uint32 nsecs` and
//! `duration` `int32 secs, int32 nsecs`.
//!
//! A message must end where its last field does: bytes left over mean the bytes and the
//! schema do not belong together, which is reported rather than ignored.

use super::error::MsgError;
use super::schema::Schema;
use super::value::Value;
use super::wire::{self, Layout};

const LAYOUT: Layout = Layout {
    cdr: false,
    big_endian: false,
};

/// Decodes one ROS 1 message of `schema`.
pub fn decode(schema: &Schema, bytes: &[u8]) -> Result<Value, MsgError> {
    wire::decode(schema, bytes, 0, LAYOUT, 0)
}

/// Encodes `value` (a [`Value::Struct`] with every field of `schema`) as a ROS 1 message.
pub fn encode(schema: &Schema, value: &Value) -> Result<Vec<u8>, MsgError> {
    let mut out = Vec::new();
    wire::encode(schema, value, &mut out, 0, LAYOUT)?;
    Ok(out)
}
