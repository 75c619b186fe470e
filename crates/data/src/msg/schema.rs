//! Message definitions read from the text a log carries.
//!
//! The layout is the one the ROS wiki's "msg" page and `gendeps --cat` give a ROS 1 connection's
//! `message_definition`, which MCAP's `ros1msg` and `ros2msg` schema encodings reuse: the top
//! type's fields, then each type it depends on after a line of `=` and a line `MSG: pkg/Type`.
//! A line is a field `TYPE NAME` (ROS 2 may add a default value, which does not change the wire
//! format and is ignored), a constant `TYPE NAME=VALUE` (kept, never serialised), a comment from
//! `#` or blank. Types are primitives, `time` and `duration` (ROS 1), nested types by bare name
//! (same package first; ROS 1's bare `Header` is `std_msgs/Header`) or by full name (`pkg/Type`
//! or ROS 2's `pkg/msg/Type`), each optionally a fixed array `T[N]`, a dynamic array `T[]` or a
//! ROS 2 bounded sequence `T[<=N]`.
//!
//! Types are resolved once, at parse: a field's type is an index into the schema's type table,
//! a type that contains itself is refused, and nesting is bounded by [`MAX_DEPTH`], so decoding
//! never recurses without bound whatever the bytes say.

use super::builtin;
use super::encoding::SchemaEncoding;
use super::error::MsgError;
use std::collections::HashMap;

/// The deepest nesting of message types a schema may have (the top type is depth 1). Real
/// messages nest a handful of levels (`nav_msgs/Odometry` is four); the bound keeps decoding's
/// recursion small.
pub const MAX_DEPTH: usize = 32;

/// A scalar type of the ROS interface definitions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Primitive {
    /// `bool`: one byte.
    Bool,
    /// `int8` (and ROS 1's `byte`).
    Int8,
    /// `uint8` (and `char`, and ROS 2's `byte`).
    UInt8,
    /// `int16`.
    Int16,
    /// `uint16`.
    UInt16,
    /// `int32`.
    Int32,
    /// `uint32`.
    UInt32,
    /// `int64`.
    Int64,
    /// `uint64`.
    UInt64,
    /// `float32`.
    Float32,
    /// `float64`.
    Float64,
    /// `string` (ROS 2's bounded `string<=N` too; the bound is not checked).
    String,
    /// ROS 2's `wstring`: parsed, but not decoded (middlewares differ on a wide character's
    /// width).
    WString,
    /// A time or duration stamp, decoded as [`Value::Time`](super::Value::Time).
    Time(TimeKind),
}

/// The four stamp layouts: ROS 1's `time` and `duration` primitives and ROS 2's
/// `builtin_interfaces/Time` and `Duration` messages (`int32 sec`, `uint32 nanosec`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TimeKind {
    /// ROS 1 `time`: `uint32 secs`, `uint32 nsecs`.
    Ros1Time,
    /// ROS 1 `duration`: `int32 secs`, `int32 nsecs`.
    Ros1Duration,
    /// ROS 2 `builtin_interfaces/Time`: `int32 sec`, `uint32 nanosec`.
    Ros2Time,
    /// ROS 2 `builtin_interfaces/Duration`: `int32 sec`, `uint32 nanosec`.
    Ros2Duration,
}

impl Primitive {
    /// The primitive a type name denotes in a schema of `encoding`, if it is one.
    pub fn from_name(name: &str, encoding: SchemaEncoding) -> Option<Primitive> {
        Some(match name {
            "bool" => Primitive::Bool,
            // The ROS wiki's "msg" page: `byte` is a deprecated alias of `int8` and `char` of
            // `uint8`; ROS 2's interface docs make `byte` an octet (unsigned) and `char` a uint8.
            "byte" => match encoding {
                SchemaEncoding::Ros1Msg => Primitive::Int8,
                SchemaEncoding::Ros2Msg => Primitive::UInt8,
            },
            "char" | "uint8" => Primitive::UInt8,
            "int8" => Primitive::Int8,
            "int16" => Primitive::Int16,
            "uint16" => Primitive::UInt16,
            "int32" => Primitive::Int32,
            "uint32" => Primitive::UInt32,
            "int64" => Primitive::Int64,
            "uint64" => Primitive::UInt64,
            "float32" => Primitive::Float32,
            "float64" => Primitive::Float64,
            "string" => Primitive::String,
            "wstring" => Primitive::WString,
            "time" => Primitive::Time(TimeKind::Ros1Time),
            "duration" => Primitive::Time(TimeKind::Ros1Duration),
            _ => return None,
        })
    }

    /// The fixed size on the wire in bytes (strings: their length prefix).
    pub fn size(self) -> usize {
        match self {
            Primitive::Bool | Primitive::Int8 | Primitive::UInt8 => 1,
            Primitive::Int16 | Primitive::UInt16 => 2,
            Primitive::Int32 | Primitive::UInt32 | Primitive::Float32 => 4,
            Primitive::String | Primitive::WString => 4,
            Primitive::Int64 | Primitive::UInt64 | Primitive::Float64 => 8,
            Primitive::Time(_) => 8,
        }
    }

    /// Whether a value of this type reads as a number ([`Value::as_f64`](super::Value::as_f64)):
    /// every primitive but the strings.
    pub fn is_number(self) -> bool {
        !matches!(self, Primitive::String | Primitive::WString)
    }
}

/// How many elements a field holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ArrayLen {
    /// `T[N]`: exactly N, no count on the wire.
    Fixed(usize),
    /// `T[]`: a `u32` count, then the elements.
    Dynamic,
    /// ROS 2's `T[<=N]`: a `u32` count (at most N), then the elements.
    Bounded(usize),
}

/// An index into a schema's type table ([`Schema::types`]), made by the schema (so every id
/// names one of its types).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TypeId(pub(crate) usize);

/// What a field's elements are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FieldType {
    /// A primitive.
    Primitive(Primitive),
    /// A message type of the schema.
    Nested(TypeId),
}

/// One serialised field of a message type.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Field {
    /// Its name.
    pub name: String,
    /// Its element type.
    pub ty: FieldType,
    /// `None` for a single element, else how many.
    pub array: Option<ArrayLen>,
    /// The type as written in the schema (`float32[4]`, `MotorState[20]`).
    pub type_text: String,
}

/// A constant of a message type (`uint8 FIXED=1`): part of the definition, not of the bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Constant {
    /// Its type.
    pub ty: Primitive,
    /// Its name.
    pub name: String,
    /// Its value as written (for a string, the rest of the line).
    pub value: String,
}

/// One message type: its full name, fields in wire order and constants.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MsgType {
    /// Its full name, `pkg/Type`.
    pub name: String,
    /// Its fields, in the order they are serialised.
    pub fields: Vec<Field>,
    /// Its constants.
    pub constants: Vec<Constant>,
    /// A lower bound on its size on the wire in bytes (without alignment), with which a count
    /// read from the bytes is checked against the bytes left before anything is allocated.
    pub min_size: usize,
}

/// A message type with every type it depends on, resolved.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Schema {
    encoding: SchemaEncoding,
    types: Vec<MsgType>,
}

/// A type's definition as read from the text, before names are resolved.
struct RawType {
    name: String,
    fields: Vec<RawField>,
    constants: Vec<Constant>,
}

struct RawField {
    name: String,
    base: String,
    array: Option<ArrayLen>,
    type_text: String,
}

impl Schema {
    /// Reads the definition of `type_name` (`pkg/Type` or `pkg/msg/Type`) from `text`, written
    /// in `encoding`'s layout, and resolves every type it uses.
    pub fn parse(
        type_name: &str,
        text: &str,
        encoding: SchemaEncoding,
    ) -> Result<Schema, MsgError> {
        let top = normalise(type_name);
        let raw = sections(&top, text, encoding)?;
        Resolver::new(top, encoding, raw).run()
    }

    /// The message type's full name, `pkg/Type`.
    pub fn name(&self) -> &str {
        &self.types[0].name
    }

    /// The layout the schema text was written in.
    pub fn encoding(&self) -> SchemaEncoding {
        self.encoding
    }

    /// The top type (the message itself).
    pub fn top(&self) -> &MsgType {
        &self.types[0]
    }

    /// The top type's id.
    pub fn top_id(&self) -> TypeId {
        TypeId(0)
    }

    /// Every type the message uses, the top type first.
    pub fn types(&self) -> &[MsgType] {
        &self.types
    }

    /// One type of the table.
    pub fn ty(&self, id: TypeId) -> &MsgType {
        &self.types[id.0]
    }
}

/// `pkg/msg/Type` -> `pkg/Type`; anything else as it is.
pub(crate) fn normalise(name: &str) -> String {
    let name = name.trim();
    let parts: Vec<&str> = name.split('/').collect();
    match parts.as_slice() {
        [pkg, "msg", ty] => format!("{pkg}/{ty}"),
        _ => name.to_string(),
    }
}

fn package(name: &str) -> Option<&str> {
    name.rsplit_once('/').map(|(p, _)| p)
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn is_separator(line: &str) -> bool {
    line.len() >= 3 && line.bytes().all(|b| b == b'=')
}

/// Splits the text into the top type and its dependencies, and reads each line.
fn sections(top: &str, text: &str, encoding: SchemaEncoding) -> Result<Vec<RawType>, MsgError> {
    let mut types = vec![RawType {
        name: top.to_string(),
        fields: Vec::new(),
        constants: Vec::new(),
    }];
    let mut expect_header = false;
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim();
        let syntax = |in_type: &str, problem: &str| MsgError::Syntax {
            type_name: top.to_string(),
            in_type: in_type.to_string(),
            line: i + 1,
            text: line.to_string(),
            problem: problem.to_string(),
        };
        if is_separator(trimmed) {
            expect_header = true;
            continue;
        }
        if expect_header {
            if trimmed.is_empty() {
                continue;
            }
            if let Some(name) = trimmed.strip_prefix("MSG:") {
                let name = normalise(name);
                if name.is_empty() {
                    return Err(syntax(top, "a MSG: line without a type name"));
                }
                types.push(RawType {
                    name,
                    fields: Vec::new(),
                    constants: Vec::new(),
                });
                expect_header = false;
                continue;
            }
            if trimmed.starts_with("IDL:") {
                return Err(syntax(
                    top,
                    "an IDL section: ros2idl schemas are not read, only ros1msg and ros2msg",
                ));
            }
            return Err(syntax(
                top,
                "a line of '=' must be followed by 'MSG: pkg/Type'",
            ));
        }
        let current = types.last_mut().ok_or_else(|| syntax(top, "no type"))?;
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let in_type = current.name.clone();
        let (ty, rest) = match trimmed.split_once(char::is_whitespace) {
            Some((t, r)) => (t, r.trim_start()),
            None => return Err(syntax(&in_type, "a type without a field name")),
        };
        let (base, array) = split_array(ty).map_err(|p| syntax(&in_type, &p))?;
        // A constant: `TYPE NAME=VALUE`, the name alone before the `=` (a ROS 2 default value
        // such as `string s "a=b"` has a space before it).
        if let Some((name, value)) = rest.split_once('=') {
            let name = name.trim();
            if is_identifier(name) {
                let prim = Primitive::from_name(base, encoding)
                    .filter(|p| !matches!(p, Primitive::Time(_) | Primitive::WString))
                    .ok_or_else(|| {
                        syntax(
                            &in_type,
                            "a constant must be of a numeric, bool or string type",
                        )
                    })?;
                if array.is_some() {
                    return Err(syntax(&in_type, "a constant cannot be an array"));
                }
                // The "msg" page: a string constant's value is the rest of the line, `#`
                // included; other values end at a comment.
                let value = if prim == Primitive::String {
                    value.trim().to_string()
                } else {
                    value.split('#').next().unwrap_or("").trim().to_string()
                };
                current.constants.push(Constant {
                    ty: prim,
                    name: name.to_string(),
                    value,
                });
                continue;
            }
        }
        let rest = rest.split('#').next().unwrap_or("");
        let name = rest.split_whitespace().next().unwrap_or("");
        if !is_identifier(name) {
            return Err(syntax(
                &in_type,
                "a field name must be letters, digits and '_', not starting with a digit",
            ));
        }
        if current.fields.iter().any(|f| f.name == name) {
            return Err(MsgError::Definition {
                type_name: top.to_string(),
                field: format!("{in_type}.{name}"),
                problem: "two fields of this name".to_string(),
            });
        }
        current.fields.push(RawField {
            name: name.to_string(),
            base: base.to_string(),
            array,
            type_text: ty.to_string(),
        });
    }
    if expect_header {
        return Err(MsgError::Syntax {
            type_name: top.to_string(),
            in_type: top.to_string(),
            line: text.lines().count(),
            text: String::new(),
            problem: "the text ends after a line of '=' without 'MSG: pkg/Type'".to_string(),
        });
    }
    Ok(types)
}

/// `float32[4]` -> (`float32`, Fixed(4)); `string<=8[<=3]` -> (`string`, Bounded(3)).
fn split_array(ty: &str) -> Result<(&str, Option<ArrayLen>), String> {
    let (base, array) = match ty.strip_suffix(']') {
        Some(inner) => {
            let open = inner
                .rfind('[')
                .ok_or_else(|| format!("{ty}: a ']' without '['"))?;
            let len = &inner[open + 1..];
            let array = if len.is_empty() {
                ArrayLen::Dynamic
            } else if let Some(n) = len.strip_prefix("<=") {
                ArrayLen::Bounded(n.parse().map_err(|_| format!("{ty}: bad bound {n:?}"))?)
            } else {
                ArrayLen::Fixed(
                    len.parse()
                        .map_err(|_| format!("{ty}: bad length {len:?}"))?,
                )
            };
            (&inner[..open], Some(array))
        }
        None => (ty, None),
    };
    if base.contains('[') || base.contains(']') {
        return Err(format!("{ty}: arrays of arrays are not ROS types"));
    }
    // ROS 2 bounded strings, `string<=N`: the bound is not part of the wire format.
    let base = match base.split_once("<=") {
        Some((b @ ("string" | "wstring"), n)) if n.parse::<usize>().is_ok() => b,
        Some(_) => return Err(format!("{ty}: only strings take a '<=' bound")),
        None => base,
    };
    if base.is_empty() {
        return Err(format!("{ty}: no type name"));
    }
    Ok((base, array))
}

/// Turns names into type ids, from the top type down, adding the built-in types used.
struct Resolver {
    top: String,
    encoding: SchemaEncoding,
    raw: Vec<RawType>,
    by_name: HashMap<String, usize>,
    /// raw index -> resolved id.
    ids: HashMap<usize, usize>,
    types: Vec<MsgType>,
}

impl Resolver {
    fn new(top: String, encoding: SchemaEncoding, raw: Vec<RawType>) -> Self {
        let mut by_name = HashMap::new();
        for (i, t) in raw.iter().enumerate() {
            // A type defined twice: the first definition counts.
            by_name.entry(t.name.clone()).or_insert(i);
        }
        Resolver {
            top,
            encoding,
            raw,
            by_name,
            ids: HashMap::new(),
            types: Vec::new(),
        }
    }

    fn run(mut self) -> Result<Schema, MsgError> {
        let mut queue = vec![0usize];
        self.ids.insert(0, 0);
        self.types.push(MsgType {
            name: self.raw[0].name.clone(),
            fields: Vec::new(),
            constants: Vec::new(),
            min_size: 0,
        });
        while let Some(r) = queue.pop() {
            let id = self.ids[&r];
            let mut fields = Vec::with_capacity(self.raw[r].fields.len());
            for f in 0..self.raw[r].fields.len() {
                let ty = self.resolve_field(r, f, &mut queue)?;
                let raw = &self.raw[r].fields[f];
                fields.push(Field {
                    name: raw.name.clone(),
                    ty,
                    array: raw.array,
                    type_text: raw.type_text.clone(),
                });
            }
            self.types[id].fields = fields;
            self.types[id].constants = std::mem::take(&mut self.raw[r].constants);
        }
        let mut schema = Schema {
            encoding: self.encoding,
            types: self.types,
        };
        check_acyclic(&mut schema, &self.top)?;
        Ok(schema)
    }

    fn resolve_field(
        &mut self,
        r: usize,
        f: usize,
        queue: &mut Vec<usize>,
    ) -> Result<FieldType, MsgError> {
        let in_type = self.raw[r].name.clone();
        let base = self.raw[r].fields[f].base.clone();
        if let Some(p) = Primitive::from_name(&base, self.encoding) {
            return Ok(FieldType::Primitive(p));
        }
        let mut candidates = Vec::new();
        if base.contains('/') {
            candidates.push(normalise(&base));
        } else {
            if let Some(pkg) = package(&in_type) {
                candidates.push(format!("{pkg}/{base}"));
            }
            if base == "Header" {
                candidates.push("std_msgs/Header".to_string());
            }
            candidates.push(base.clone());
        }
        for name in &candidates {
            if let Some(time) = self.stamp(name) {
                return Ok(FieldType::Primitive(Primitive::Time(time)));
            }
            if let Some(&raw) = self.by_name.get(name) {
                return Ok(FieldType::Nested(TypeId(self.id_of(raw, queue))));
            }
        }
        for name in &candidates {
            if let Some(text) = builtin::definition(name, self.encoding) {
                let raw = sections(name, text, self.encoding)?
                    .into_iter()
                    .next()
                    .ok_or_else(|| MsgError::Definition {
                        type_name: self.top.clone(),
                        field: format!("{in_type}.{}", self.raw[r].fields[f].name),
                        problem: format!("the built-in definition of {name} is empty"),
                    })?;
                self.by_name.insert(name.clone(), self.raw.len());
                self.raw.push(raw);
                let raw = self.raw.len() - 1;
                return Ok(FieldType::Nested(TypeId(self.id_of(raw, queue))));
            }
        }
        // A bare name in a type without a package (a top type named without one): the one
        // definition of that name in any package.
        if !base.contains('/') && package(&in_type).is_none() {
            let suffix = format!("/{base}");
            let mut found = self
                .raw
                .iter()
                .enumerate()
                .filter(|(_, t)| t.name.ends_with(&suffix));
            if let (Some((raw, _)), None) = (found.next(), found.next()) {
                return Ok(FieldType::Nested(TypeId(self.id_of(raw, queue))));
            }
        }
        let mut known: Vec<&str> = self.raw.iter().map(|t| t.name.as_str()).collect();
        known.sort_unstable();
        known.dedup();
        Err(MsgError::UnknownType {
            type_name: self.top.clone(),
            in_type,
            field: self.raw[r].fields[f].name.clone(),
            field_type: self.raw[r].fields[f].type_text.clone(),
            known: known.join(", "),
        })
    }

    /// ROS 2's `builtin_interfaces/Time` and `Duration`, given in the text with their standard
    /// fields or not given at all, are stamps.
    fn stamp(&self, name: &str) -> Option<TimeKind> {
        let kind = match name {
            "builtin_interfaces/Time" => TimeKind::Ros2Time,
            "builtin_interfaces/Duration" => TimeKind::Ros2Duration,
            _ => return None,
        };
        match self.by_name.get(name) {
            None => Some(kind),
            Some(&r) => {
                let f = &self.raw[r].fields;
                let standard = f.len() == 2
                    && f[0].name == "sec"
                    && f[0].base == "int32"
                    && f[0].array.is_none()
                    && f[1].name == "nanosec"
                    && f[1].base == "uint32"
                    && f[1].array.is_none();
                standard.then_some(kind)
            }
        }
    }

    fn id_of(&mut self, raw: usize, queue: &mut Vec<usize>) -> usize {
        if let Some(&id) = self.ids.get(&raw) {
            return id;
        }
        let id = self.types.len();
        self.ids.insert(raw, id);
        self.types.push(MsgType {
            name: self.raw[raw].name.clone(),
            fields: Vec::new(),
            constants: Vec::new(),
            min_size: 0,
        });
        queue.push(raw);
        id
    }
}

/// Refuses a type that contains itself and nesting deeper than [`MAX_DEPTH`], and fills in
/// each type's `min_size`.
fn check_acyclic(schema: &mut Schema, top: &str) -> Result<(), MsgError> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        New,
        Open,
        Done,
    }
    let n = schema.types.len();
    let mut mark = vec![Mark::New; n];
    let mut min = vec![0usize; n];
    let mut depth = vec![1usize; n];
    // An explicit stack of (type, next field), the chain of fields kept for the message.
    let mut stack: Vec<(usize, usize)> = vec![(0, 0)];
    mark[0] = Mark::Open;
    while let Some(&(t, next)) = stack.last() {
        let fields = &schema.types[t].fields;
        if next == fields.len() {
            let mut size = 0usize;
            let mut d = 1usize;
            for f in fields {
                let (elem, sub) = match f.ty {
                    FieldType::Primitive(p) => (p.size(), 0),
                    FieldType::Nested(TypeId(c)) => (min[c], depth[c]),
                };
                let count = match f.array {
                    None => elem,
                    Some(ArrayLen::Fixed(k)) => elem.saturating_mul(k),
                    Some(_) => 4,
                };
                size = size.saturating_add(count);
                d = d.max(sub + 1);
            }
            min[t] = size;
            depth[t] = d;
            mark[t] = Mark::Done;
            stack.pop();
            continue;
        }
        let field = &fields[next];
        if let Some(last) = stack.last_mut() {
            last.1 += 1;
        }
        if let FieldType::Nested(TypeId(c)) = field.ty {
            match mark[c] {
                Mark::Done => {}
                Mark::New => {
                    mark[c] = Mark::Open;
                    stack.push((c, 0));
                    if stack.len() > MAX_DEPTH {
                        return Err(MsgError::Definition {
                            type_name: top.to_string(),
                            field: chain(schema, &stack),
                            problem: format!("types nest deeper than {MAX_DEPTH} levels"),
                        });
                    }
                }
                Mark::Open => {
                    let mut field = chain(schema, &stack);
                    field.push_str(&format!(" -> {}", schema.types[c].name));
                    return Err(MsgError::Definition {
                        type_name: top.to_string(),
                        field,
                        problem: format!(
                            "{} contains itself, so its messages would have no end",
                            schema.types[c].name
                        ),
                    });
                }
            }
        }
    }
    if depth[0] > MAX_DEPTH {
        return Err(MsgError::Definition {
            type_name: top.to_string(),
            field: top.to_string(),
            problem: format!("types nest deeper than {MAX_DEPTH} levels"),
        });
    }
    for (t, m) in schema.types.iter_mut().zip(min) {
        t.min_size = m;
    }
    Ok(())
}

/// `pkg/A.b -> pkg/B.c`: the fields the stack went through.
fn chain(schema: &Schema, stack: &[(usize, usize)]) -> String {
    stack
        .iter()
        .filter(|(_, next)| *next > 0)
        .map(|&(t, next)| {
            let ty = &schema.types[t];
            format!("{}.{}", ty.name, ty.fields[next - 1].name)
        })
        .collect::<Vec<_>>()
        .join(" -> ")
}
