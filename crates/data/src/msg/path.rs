//! Field paths (`pose.position.x`, `foot_force[2]`, `motorState[3].q`), parsed once and checked
//! against a [`Schema`] before any message is read, so a mapping file's mistake is one error
//! naming the missing field and the fields there are.

use super::error::MsgError;
use super::schema::{ArrayLen, FieldType, Primitive, Schema, TypeId};
use std::fmt;

/// One step of a field path.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Segment {
    /// A field of a struct.
    Field(String),
    /// An element of an array (0-based).
    Index(usize),
}

/// A parsed field path: fields separated by `.`, each optionally followed by `[i]` indices.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct FieldPath {
    text: String,
    segments: Vec<Segment>,
}

impl FieldPath {
    /// Parses `a.b[3].c`; an empty path is the message itself.
    pub fn parse(text: &str) -> Result<FieldPath, MsgError> {
        let bad = |problem: &str| MsgError::PathSyntax {
            path: text.to_string(),
            problem: problem.to_string(),
        };
        let mut segments = Vec::new();
        if !text.is_empty() {
            for part in text.split('.') {
                let (name, mut rest) = match part.find('[') {
                    Some(i) => part.split_at(i),
                    None => (part, ""),
                };
                if name.is_empty() {
                    return Err(bad("an empty field name (two dots, or a leading or trailing dot, or an index without a field)"));
                }
                if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                    return Err(bad(&format!("{name:?} is not a field name")));
                }
                segments.push(Segment::Field(name.to_string()));
                while !rest.is_empty() {
                    let close = rest
                        .find(']')
                        .filter(|_| rest.starts_with('['))
                        .ok_or_else(|| bad("an index must be written [N]"))?;
                    let index = rest[1..close]
                        .parse()
                        .map_err(|_| bad(&format!("{:?} is not an index", &rest[1..close])))?;
                    segments.push(Segment::Index(index));
                    rest = &rest[close + 1..];
                }
            }
        }
        Ok(FieldPath {
            text: render(&segments),
            segments,
        })
    }

    /// The path's steps.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The path in its canonical form (`a.b[3]`: indices without leading zeros), which is
    /// how errors quote it.
    pub fn as_str(&self) -> &str {
        &self.text
    }
}

/// `a.b[3].c` from its steps.
fn render(segments: &[Segment]) -> String {
    let mut s = String::new();
    for seg in segments {
        match seg {
            Segment::Field(name) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(name);
            }
            Segment::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

/// What a field path ends at.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FieldKind {
    /// A single primitive (a number, bool, string or stamp).
    Primitive(Primitive),
    /// An array, with its element type as written.
    Array {
        /// How many elements.
        len: ArrayLen,
        /// The element type as written (`float64`, `MotorState`).
        element: String,
    },
    /// A nested message.
    Struct {
        /// Its full type name.
        type_name: String,
    },
}

impl FieldKind {
    /// Whether the path ends at one value [`Value::as_f64`](super::Value::as_f64) reads: a number,
    /// a bool or a stamp.
    pub fn is_number(&self) -> bool {
        matches!(self, FieldKind::Primitive(p) if p.is_number())
    }
}

impl Schema {
    /// What `path` ends at in this message type, or an error naming the first step that does not
    /// exist and what exists there. An index into a dynamic array cannot be checked before a
    /// message is read; one past a fixed or bounded array's length is an error here.
    pub fn resolve(&self, path: &FieldPath) -> Result<FieldKind, MsgError> {
        // Where the walk is: a struct, an array of elements, or a primitive.
        enum At {
            Struct(TypeId),
            Array(FieldType, ArrayLen, String),
            Prim(Primitive),
        }
        let mut at = At::Struct(self.top_id());
        let mut done = String::new();
        let kind_err = |problem: String| MsgError::PathKind {
            type_name: self.name().to_string(),
            path: path.to_string(),
            problem,
        };
        let elem = |ty: FieldType| match ty {
            FieldType::Primitive(p) => At::Prim(p),
            FieldType::Nested(id) => At::Struct(id),
        };
        for seg in path.segments() {
            let here = if done.is_empty() {
                self.name().to_string()
            } else {
                done.clone()
            };
            at = match (seg, at) {
                (Segment::Field(name), At::Struct(id)) => {
                    let ty = self.ty(id);
                    let field = ty.fields.iter().find(|f| &f.name == name).ok_or_else(|| {
                        MsgError::NoSuchField {
                            type_name: self.name().to_string(),
                            path: path.to_string(),
                            exists: done.len(),
                            field: name.clone(),
                            known: known_fields(self, id),
                        }
                    })?;
                    match field.array {
                        None => elem(field.ty),
                        Some(len) => At::Array(field.ty, len, element_text(&field.type_text)),
                    }
                }
                (Segment::Index(i), At::Array(ty, len, _)) => {
                    if let ArrayLen::Fixed(n) | ArrayLen::Bounded(n) = len {
                        if *i >= n {
                            return Err(kind_err(format!(
                                "index {i} is past the end of {here}, which holds {} {n}",
                                if matches!(len, ArrayLen::Fixed(_)) {
                                    "exactly"
                                } else {
                                    "at most"
                                }
                            )));
                        }
                    }
                    elem(ty)
                }
                (Segment::Field(name), At::Array(..)) => {
                    return Err(kind_err(format!(
                        "{here} is an array: index it ({here}[0].{name}) before naming a field"
                    )));
                }
                (Segment::Index(i), At::Struct(id)) => {
                    return Err(kind_err(format!(
                        "{here} is a {} message, not an array: [{i}] cannot index it",
                        self.ty(id).name
                    )));
                }
                (seg, At::Prim(p)) => {
                    let what = match seg {
                        Segment::Field(n) => format!("field {n}"),
                        Segment::Index(i) => format!("index [{i}]"),
                    };
                    return Err(kind_err(format!(
                        "{here} is a {} and has no {what}",
                        prim_name(p)
                    )));
                }
            };
            match seg {
                Segment::Field(name) => {
                    if !done.is_empty() {
                        done.push('.');
                    }
                    done.push_str(name);
                }
                Segment::Index(i) => done.push_str(&format!("[{i}]")),
            }
        }
        Ok(match at {
            At::Struct(id) => FieldKind::Struct {
                type_name: self.ty(id).name.clone(),
            },
            At::Array(_, len, element) => FieldKind::Array { len, element },
            At::Prim(p) => FieldKind::Primitive(p),
        })
    }
}

fn known_fields(schema: &Schema, id: TypeId) -> String {
    let fields = &schema.ty(id).fields;
    if fields.is_empty() {
        "no fields".to_string()
    } else {
        fields
            .iter()
            .map(|f| format!("{} ({})", f.name, f.type_text))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// `float32[4]` -> `float32`.
fn element_text(type_text: &str) -> String {
    match type_text.rfind('[') {
        Some(i) => type_text[..i].to_string(),
        None => type_text.to_string(),
    }
}

fn prim_name(p: Primitive) -> &'static str {
    match p {
        Primitive::String | Primitive::WString => "string",
        Primitive::Bool => "bool",
        Primitive::Time(_) => "time (read it whole, as seconds)",
        _ => "number",
    }
}
