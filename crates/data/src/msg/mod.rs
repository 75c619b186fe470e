//! ROS messages decoded from the schema the file carries: a ROS 1 connection's message
//! definition or an MCAP channel's `ros1msg` / `ros2msg` schema, read into a [`Schema`] and used to
//! decode each message's bytes (ROS 1 serialisation or CDR) into a [`Value`], with no
//! hand-written struct per message type (Python `rosbags` and Foxglove's MCAP readers work the
//! same way).
//!
//! - [`schema`]: [`Schema::parse`] reads the text a log carries, laid out as the ROS wiki's "msg"
//!   page and `gendeps --cat` write a ROS 1 `message_definition` (the layout MCAP's `ros1msg` and
//!   `ros2msg` schemas reuse), and resolves every nested type once, refusing unknown types and
//!   types that contain themselves;
//! - [`value`] / [`path`]: the decoded [`Value`] tree and the [`FieldPath`]s a mapping file
//!   names, checked against a schema with [`Schema::resolve`] before any data is read;
//! - [`ros1`]: ROS 1 serialisation (the ROS wiki's "roslib/Serialization" page);
//! - [`cdr`]: CDR as ROS 2's rmw implementations write it (the OMG CDR of DDS-XTYPES, XCDR1,
//!   with its encapsulation header);
//! - [`MsgError`]: every error names the message type and the field (path) where reading
//!   stopped.
//!
//! Decoding is bounded on hostile bytes: each length is checked against the bytes left before
//! anything is allocated, and nesting is bounded by the schema ([`MAX_DEPTH`]).

mod builtin;
pub mod cdr;
mod encoding;
mod error;
pub mod path;
pub mod ros1;
pub mod schema;
pub mod value;
mod wire;

pub use encoding::{MessageEncoding, SchemaEncoding};
pub use error::MsgError;
pub use path::{FieldKind, FieldPath, Segment};
pub use schema::{
    ArrayLen, Constant, Field, FieldType, MsgType, Primitive, Schema, TimeKind, TypeId, MAX_DEPTH,
};
pub use value::Value;

/// Decodes one message's bytes, in `encoding`, as a message of `schema`.
pub fn decode(schema: &Schema, encoding: MessageEncoding, bytes: &[u8]) -> Result<Value, MsgError> {
    match encoding {
        MessageEncoding::Ros1 => ros1::decode(schema, bytes),
        MessageEncoding::Cdr => cdr::decode(schema, bytes),
    }
}

/// Encodes `value` as a message of `schema` in `encoding` (CDR little-endian, header included).
pub fn encode(
    schema: &Schema,
    encoding: MessageEncoding,
    value: &Value,
) -> Result<Vec<u8>, MsgError> {
    match encoding {
        MessageEncoding::Ros1 => ros1::encode(schema, value),
        MessageEncoding::Cdr => cdr::encode(schema, value),
    }
}
