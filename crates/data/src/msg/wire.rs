//! The walk over a schema that both wire formats share: ROS 1 serialisation and CDR differ only
//! in alignment, byte order, how a string ends and how an empty message is written, which a
//! [`Layout`] says. [`ros1`](super::ros1) and [`cdr`](super::cdr) choose the layout and add
//! their framing.
//!
//! Every length read from the bytes is checked against the bytes left before anything is
//! allocated: `count * min_size(element)` must fit (an element is counted as at least one
//! byte), so a count of four billion in a twenty-byte message is an error, not an allocation.
//! Recursion follows the schema's nesting, which [`Schema::parse`] bounds.

use super::error::MsgError;
use super::schema::{ArrayLen, Field, FieldType, Primitive, Schema, TimeKind, TypeId};
use super::value::Value;

/// How one wire format lays values out.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Layout {
    /// CDR: primitives aligned to their size (at most 8) from `origin`, strings end in a NUL
    /// counted in their length, an empty message is one `uint8`.
    pub cdr: bool,
    /// Big-endian (CDR only; ROS 1 is little-endian).
    pub big_endian: bool,
}

/// A step of the path where decoding stopped, collected while the error unwinds.
enum Seg {
    Field(String),
    Index(usize),
}

struct Fail {
    path: Vec<Seg>,
    offset: usize,
    problem: String,
}

impl Fail {
    fn at(offset: usize, problem: String) -> Fail {
        Fail {
            path: Vec::new(),
            offset,
            problem,
        }
    }
    fn within(mut self, seg: Seg) -> Fail {
        self.path.push(seg);
        self
    }
}

fn path_text(segs: &[Seg]) -> String {
    let mut s = String::new();
    for seg in segs.iter().rev() {
        match seg {
            Seg::Field(n) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(n);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// Decodes `bytes[origin..]` as one message of `schema`; `origin` is where CDR's alignment is
/// measured from. At most `slack` bytes may be left over (CDR's final padding).
pub(crate) fn decode(
    schema: &Schema,
    bytes: &[u8],
    origin: usize,
    layout: Layout,
    slack: usize,
) -> Result<Value, MsgError> {
    let mut d = Decoder {
        schema,
        bytes,
        pos: origin,
        origin,
        layout,
    };
    let result = d.structure(schema.top_id()).and_then(|v| {
        let left = bytes.len() - d.pos;
        if left > slack {
            Err(Fail::at(
                d.pos,
                format!("{left} bytes are left after the last field (the bytes are not of this type, or the schema is not the one they were written with)"),
            ))
        } else {
            Ok(v)
        }
    });
    result.map_err(|f| MsgError::Decode {
        type_name: schema.name().to_string(),
        path: path_text(&f.path),
        offset: f.offset,
        len: bytes.len(),
        problem: f.problem,
    })
}

struct Decoder<'a> {
    schema: &'a Schema,
    bytes: &'a [u8],
    pos: usize,
    origin: usize,
    layout: Layout,
}

impl<'a> Decoder<'a> {
    fn left(&self) -> usize {
        self.bytes.len() - self.pos
    }

    fn align(&mut self, size: usize) -> Result<(), Fail> {
        if self.layout.cdr && size > 1 {
            let pad = (size - (self.pos - self.origin) % size) % size;
            if pad > self.left() {
                return Err(Fail::at(
                    self.pos,
                    format!("the message ends in the padding before a {size}-byte value"),
                ));
            }
            self.pos += pad;
        }
        Ok(())
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], Fail> {
        if n > self.left() {
            return Err(Fail::at(
                self.pos,
                format!(
                    "needs {n} bytes, {} left (the message is truncated)",
                    self.left()
                ),
            ));
        }
        let s = &self.bytes[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], Fail> {
        self.align(N)?;
        let s = self.take(N)?;
        let mut a = [0u8; N];
        a.copy_from_slice(s);
        if self.layout.big_endian {
            a.reverse();
        }
        // Now little-endian.
        Ok(a)
    }

    fn u32(&mut self) -> Result<u32, Fail> {
        self.array::<4>().map(u32::from_le_bytes)
    }

    /// A count read from the bytes, checked against what is left: each element takes at least
    /// `min` bytes (counted as 1 when it could be empty).
    fn count(&mut self, min: usize) -> Result<usize, Fail> {
        let at = self.pos;
        let n = self.u32()? as usize;
        self.check_count(n, min, at, "a corrupt count or a truncated message")?;
        Ok(n)
    }

    fn check_count(&self, n: usize, min: usize, at: usize, why: &str) -> Result<(), Fail> {
        let need = n.saturating_mul(min.max(1));
        if need > self.left() {
            return Err(Fail::at(
                at,
                format!(
                    "{n} elements need at least {need} bytes, {} left ({why})",
                    self.left()
                ),
            ));
        }
        Ok(())
    }

    fn structure(&mut self, id: TypeId) -> Result<Value, Fail> {
        let schema = self.schema;
        let ty = schema.ty(id);
        if ty.fields.is_empty() && self.layout.cdr {
            // rosidl gives an empty message one `uint8 structure_needs_at_least_one_member`.
            self.take(1)?;
        }
        let mut out = Vec::with_capacity(ty.fields.len());
        for f in &ty.fields {
            let v = self
                .field(f)
                .map_err(|e| e.within(Seg::Field(f.name.clone())))?;
            out.push((f.name.clone(), v));
        }
        Ok(Value::Struct(out))
    }

    fn min_size(&self, ty: FieldType) -> usize {
        match ty {
            FieldType::Primitive(p) => p.size(),
            FieldType::Nested(id) => self.schema.ty(id).min_size,
        }
    }

    fn field(&mut self, f: &Field) -> Result<Value, Fail> {
        let n = match f.array {
            None => return self.element(f.ty),
            Some(ArrayLen::Fixed(n)) => {
                let why =
                    "a truncated message, or a schema that is not the one it was written with";
                self.check_count(n, self.min_size(f.ty), self.pos, why)?;
                n
            }
            Some(ArrayLen::Dynamic | ArrayLen::Bounded(_)) => self.count(self.min_size(f.ty))?,
        };
        let mut items = Vec::with_capacity(n);
        for i in 0..n {
            items.push(self.element(f.ty).map_err(|e| e.within(Seg::Index(i)))?);
        }
        Ok(Value::Array(items))
    }

    fn element(&mut self, ty: FieldType) -> Result<Value, Fail> {
        match ty {
            FieldType::Nested(id) => self.structure(id),
            FieldType::Primitive(p) => self.primitive(p),
        }
    }

    fn primitive(&mut self, p: Primitive) -> Result<Value, Fail> {
        Ok(match p {
            Primitive::Bool => Value::Bool(self.take(1)?[0] != 0),
            Primitive::Int8 => Value::I64(i64::from(self.take(1)?[0] as i8)),
            Primitive::UInt8 => Value::U64(u64::from(self.take(1)?[0])),
            Primitive::Int16 => Value::I64(i64::from(i16::from_le_bytes(self.array()?))),
            Primitive::UInt16 => Value::U64(u64::from(u16::from_le_bytes(self.array()?))),
            Primitive::Int32 => Value::I64(i64::from(i32::from_le_bytes(self.array()?))),
            Primitive::UInt32 => Value::U64(u64::from(u32::from_le_bytes(self.array()?))),
            Primitive::Int64 => Value::I64(i64::from_le_bytes(self.array()?)),
            Primitive::UInt64 => Value::U64(u64::from_le_bytes(self.array()?)),
            Primitive::Float32 => Value::F64(f64::from(f32::from_le_bytes(self.array()?))),
            Primitive::Float64 => Value::F64(f64::from_le_bytes(self.array()?)),
            Primitive::String => {
                let at = self.pos;
                let n = self.u32()? as usize;
                if n > self.left() {
                    return Err(Fail::at(
                        at,
                        format!("a string of {n} bytes, {} left (a corrupt length or a truncated message)", self.left()),
                    ));
                }
                let mut s = self.take(n)?;
                if self.layout.cdr {
                    // CDR counts the terminating NUL in the length.
                    if let [head @ .., 0] = s {
                        s = head;
                    }
                }
                Value::String(String::from_utf8_lossy(s).into_owned())
            }
            Primitive::WString => {
                return Err(Fail::at(
                    self.pos,
                    "wstring fields are not decoded (ROS 2 middlewares differ on a wide character's width)".to_string(),
                ))
            }
            Primitive::Time(kind) => {
                let sec = self.array::<4>()?;
                let nsec = self.array::<4>()?;
                stamp(kind, sec, nsec)
            }
        })
    }
}

/// A stamp from its two little-endian words.
fn stamp(kind: TimeKind, sec: [u8; 4], nsec: [u8; 4]) -> Value {
    match kind {
        TimeKind::Ros1Time => Value::Time {
            sec: i64::from(u32::from_le_bytes(sec)),
            nsec: u32::from_le_bytes(nsec),
        },
        TimeKind::Ros1Duration => {
            // ROS 1 durations keep a signed nanosecond part; normalise it into [0, 1e9).
            let total = i64::from(i32::from_le_bytes(sec)) * 1_000_000_000
                + i64::from(i32::from_le_bytes(nsec));
            Value::Time {
                sec: total.div_euclid(1_000_000_000),
                nsec: total.rem_euclid(1_000_000_000) as u32,
            }
        }
        TimeKind::Ros2Time | TimeKind::Ros2Duration => Value::Time {
            sec: i64::from(i32::from_le_bytes(sec)),
            nsec: u32::from_le_bytes(nsec),
        },
    }
}

/// Appends one message of `schema` to `out` (little-endian); `origin` is where CDR's
/// alignment is measured from.
pub(crate) fn encode(
    schema: &Schema,
    value: &Value,
    out: &mut Vec<u8>,
    origin: usize,
    layout: Layout,
) -> Result<(), MsgError> {
    let mut e = Encoder {
        schema,
        out,
        origin,
        layout,
    };
    e.structure(schema.top_id(), value)
        .map_err(|f| MsgError::Encode {
            type_name: schema.name().to_string(),
            path: path_text(&f.path),
            problem: f.problem,
        })
}

struct Encoder<'a> {
    schema: &'a Schema,
    out: &'a mut Vec<u8>,
    origin: usize,
    layout: Layout,
}

fn mismatch(want: &str, got: &Value) -> Fail {
    Fail::at(0, format!("expected {want}, got {}", got.kind()))
}

impl Encoder<'_> {
    fn align(&mut self, size: usize) {
        if self.layout.cdr && size > 1 {
            let pad = (size - (self.out.len() - self.origin) % size) % size;
            self.out.resize(self.out.len() + pad, 0);
        }
    }

    fn put(&mut self, bytes: &[u8]) {
        self.align(bytes.len());
        self.out.extend_from_slice(bytes);
    }

    fn count(&mut self, n: usize) -> Result<(), Fail> {
        let n = u32::try_from(n)
            .map_err(|_| Fail::at(0, format!("{n} elements do not fit a u32 count")))?;
        self.put(&n.to_le_bytes());
        Ok(())
    }

    fn structure(&mut self, id: TypeId, value: &Value) -> Result<(), Fail> {
        let schema = self.schema;
        let ty = schema.ty(id);
        let Value::Struct(fields) = value else {
            return Err(mismatch(&format!("a {} struct", ty.name), value));
        };
        if let Some((extra, _)) = fields
            .iter()
            .find(|(n, _)| !ty.fields.iter().any(|f| f.name == *n))
        {
            return Err(Fail::at(
                0,
                format!("the value has a field {extra} that {} does not", ty.name),
            ));
        }
        if ty.fields.is_empty() && self.layout.cdr {
            self.out.push(0);
        }
        for f in &ty.fields {
            fields
                .iter()
                .find(|(n, _)| *n == f.name)
                .map(|(_, v)| v)
                .ok_or_else(|| Fail::at(0, "missing from the value".to_string()))
                .and_then(|v| self.field(f, v))
                .map_err(|e| e.within(Seg::Field(f.name.clone())))?;
        }
        Ok(())
    }

    fn field(&mut self, f: &Field, value: &Value) -> Result<(), Fail> {
        let Some(len) = f.array else {
            return self.element(f.ty, value);
        };
        let Value::Array(items) = value else {
            return Err(mismatch(&format!("an array ({})", f.type_text), value));
        };
        match len {
            ArrayLen::Fixed(n) if items.len() != n => {
                return Err(Fail::at(
                    0,
                    format!(
                        "{} holds exactly {n} elements, the value has {}",
                        f.type_text,
                        items.len()
                    ),
                ));
            }
            ArrayLen::Bounded(n) if items.len() > n => {
                return Err(Fail::at(
                    0,
                    format!(
                        "{} holds at most {n} elements, the value has {}",
                        f.type_text,
                        items.len()
                    ),
                ));
            }
            ArrayLen::Fixed(_) => {}
            ArrayLen::Dynamic | ArrayLen::Bounded(_) => self.count(items.len())?,
        }
        for (i, item) in items.iter().enumerate() {
            self.element(f.ty, item)
                .map_err(|e| e.within(Seg::Index(i)))?;
        }
        Ok(())
    }

    fn element(&mut self, ty: FieldType, value: &Value) -> Result<(), Fail> {
        match ty {
            FieldType::Nested(id) => self.structure(id, value),
            FieldType::Primitive(p) => self.primitive(p, value),
        }
    }

    fn primitive(&mut self, p: Primitive, value: &Value) -> Result<(), Fail> {
        match p {
            Primitive::Bool => match value {
                Value::Bool(b) => self.out.push(u8::from(*b)),
                _ => return Err(mismatch("a bool", value)),
            },
            Primitive::Int8 => self.put(&int::<i8>(value)?.to_le_bytes()),
            Primitive::UInt8 => self.put(&int::<u8>(value)?.to_le_bytes()),
            Primitive::Int16 => self.put(&int::<i16>(value)?.to_le_bytes()),
            Primitive::UInt16 => self.put(&int::<u16>(value)?.to_le_bytes()),
            Primitive::Int32 => self.put(&int::<i32>(value)?.to_le_bytes()),
            Primitive::UInt32 => self.put(&int::<u32>(value)?.to_le_bytes()),
            Primitive::Int64 => self.put(&int::<i64>(value)?.to_le_bytes()),
            Primitive::UInt64 => self.put(&int::<u64>(value)?.to_le_bytes()),
            Primitive::Float32 => self.put(&(float(value)? as f32).to_le_bytes()),
            Primitive::Float64 => self.put(&float(value)?.to_le_bytes()),
            Primitive::String => {
                let Value::String(s) = value else {
                    return Err(mismatch("a string", value));
                };
                let nul = usize::from(self.layout.cdr);
                self.count(s.len() + nul)?;
                self.out.extend_from_slice(s.as_bytes());
                if self.layout.cdr {
                    self.out.push(0);
                }
            }
            Primitive::WString => {
                return Err(Fail::at(0, "wstring fields are not encoded".to_string()));
            }
            Primitive::Time(kind) => {
                let Value::Time { sec, nsec } = *value else {
                    return Err(mismatch("a time", value));
                };
                let range = || Fail::at(0, format!("time {sec} s {nsec} ns does not fit {kind:?}"));
                let (s, n): ([u8; 4], [u8; 4]) = match kind {
                    TimeKind::Ros1Time => (
                        u32::try_from(sec).map_err(|_| range())?.to_le_bytes(),
                        nsec.to_le_bytes(),
                    ),
                    TimeKind::Ros1Duration => (
                        i32::try_from(sec).map_err(|_| range())?.to_le_bytes(),
                        i32::try_from(nsec).map_err(|_| range())?.to_le_bytes(),
                    ),
                    TimeKind::Ros2Time | TimeKind::Ros2Duration => (
                        i32::try_from(sec).map_err(|_| range())?.to_le_bytes(),
                        nsec.to_le_bytes(),
                    ),
                };
                self.put(&s);
                self.put(&n);
            }
        }
        Ok(())
    }
}

/// An integer value in the range of `T`.
fn int<T: TryFrom<i64> + TryFrom<u64>>(value: &Value) -> Result<T, Fail> {
    let out = match *value {
        Value::I64(x) => T::try_from(x).ok(),
        Value::U64(x) => T::try_from(x).ok(),
        _ => return Err(mismatch("an integer", value)),
    };
    out.ok_or_else(|| Fail::at(0, format!("{value:?} is out of the field's range")))
}

fn float(value: &Value) -> Result<f64, Fail> {
    match *value {
        Value::F64(x) => Ok(x),
        Value::I64(x) => Ok(x as f64),
        Value::U64(x) => Ok(x as f64),
        _ => Err(mismatch("a number", value)),
    }
}
