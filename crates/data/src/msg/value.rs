//! A decoded message: a tree of [`Value`]s, read by field path.

use super::path::{FieldPath, Segment};

/// One decoded field (or a whole message).
///
/// Integers keep their sign class (`I64` for `int8`..`int64`, `U64` for `uint8`..`uint64`),
/// floats widen to `F64`, every stamp (ROS 1 `time`/`duration`, ROS 2
/// `builtin_interfaces/Time`/`Duration`) is a `Time`, so a mapping reads the same paths from
/// a bag and from an MCAP file.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// `bool`.
    Bool(bool),
    /// A signed integer.
    I64(i64),
    /// An unsigned integer.
    U64(u64),
    /// `float32` or `float64`.
    F64(f64),
    /// `string` (bytes that are not UTF-8 are replaced by U+FFFD).
    String(String),
    /// A time or duration: `sec` seconds plus `nsec` (< 1e9 once normalised) nanoseconds.
    Time {
        /// Whole seconds (negative for a negative duration).
        sec: i64,
        /// Nanoseconds added to `sec`.
        nsec: u32,
    },
    /// A fixed or dynamic array.
    Array(Vec<Value>),
    /// A nested message: its fields in wire order.
    Struct(Vec<(String, Value)>),
}

impl Value {
    /// The value at a field path such as `pose.position.x`, `position[3]` or `header.stamp`;
    /// `None` where the path is not well formed or does not exist in this value (a path checked
    /// with [`Schema::resolve`](super::Schema::resolve) fails here only for an index past a
    /// dynamic array's end).
    pub fn get(&self, path: &str) -> Option<&Value> {
        FieldPath::parse(path).ok().and_then(|p| self.get_path(&p))
    }

    /// The value at a parsed field path (parse it once, use it for every message).
    pub fn get_path(&self, path: &FieldPath) -> Option<&Value> {
        let mut v = self;
        for seg in path.segments() {
            v = match (seg, v) {
                (Segment::Field(name), Value::Struct(fields)) => {
                    &fields.iter().find(|(n, _)| n == name)?.1
                }
                (Segment::Index(i), Value::Array(items)) => items.get(*i)?,
                _ => return None,
            };
        }
        Some(v)
    }

    /// A field of a struct by name.
    pub fn field(&self, name: &str) -> Option<&Value> {
        match self {
            Value::Struct(fields) => fields.iter().find(|(n, _)| n == name).map(|(_, v)| v),
            _ => None,
        }
    }

    /// The value as a number: numbers as they are (64-bit integers beyond 2^53 rounded), a bool
    /// as 0 or 1, a time as seconds; `None` for strings, arrays and structs.
    pub fn as_f64(&self) -> Option<f64> {
        match *self {
            Value::Bool(b) => Some(if b { 1.0 } else { 0.0 }),
            Value::I64(x) => Some(x as f64),
            Value::U64(x) => Some(x as f64),
            Value::F64(x) => Some(x),
            Value::Time { sec, nsec } => Some(sec as f64 + f64::from(nsec) * 1e-9),
            _ => None,
        }
    }

    /// A time as nanoseconds (`None` for anything else, or beyond `i64`).
    pub fn as_nanos(&self) -> Option<i64> {
        match *self {
            Value::Time { sec, nsec } => {
                sec.checked_mul(1_000_000_000)?.checked_add(i64::from(nsec))
            }
            _ => None,
        }
    }

    /// A string's text.
    pub fn as_str(&self) -> Option<&str> {
        match self {
            Value::String(s) => Some(s),
            _ => None,
        }
    }

    /// An array's elements.
    pub fn as_array(&self) -> Option<&[Value]> {
        match self {
            Value::Array(items) => Some(items),
            _ => None,
        }
    }

    /// A bool, or an integer read as "nonzero" (contact flags are often `uint8`).
    pub fn as_bool(&self) -> Option<bool> {
        match *self {
            Value::Bool(b) => Some(b),
            Value::I64(x) => Some(x != 0),
            Value::U64(x) => Some(x != 0),
            _ => None,
        }
    }

    /// What kind of value this is, in words (for error messages).
    pub fn kind(&self) -> &'static str {
        match self {
            Value::Bool(_) => "a bool",
            Value::I64(_) => "a signed integer",
            Value::U64(_) => "an unsigned integer",
            Value::F64(_) => "a float",
            Value::String(_) => "a string",
            Value::Time { .. } => "a time",
            Value::Array(_) => "an array",
            Value::Struct(_) => "a struct",
        }
    }
}
