//! The message layer's error: every variant names the message type it is about and, where there is
//! one, the field (or field path) where reading stopped, so an importer can add the file and topic
//! and print it as it is.

use thiserror::Error;

/// A schema that cannot be read, a field path that does not exist, or message bytes that do not
/// fit their schema.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum MsgError {
    /// A line of the schema text is not a field, a constant, a comment or a section separator.
    #[error("message type {type_name}: schema line {line} ({text:?}) in the definition of {in_type}: {problem}")]
    Syntax {
        /// The message type the schema describes (the top type).
        type_name: String,
        /// The type being defined on that line (the top type or one of its dependencies).
        in_type: String,
        /// The line, 1-based, in the schema text.
        line: usize,
        /// The line as written.
        text: String,
        /// What is wrong.
        problem: String,
    },
    /// A field's type is neither a primitive nor a type the schema defines (or one built in).
    #[error("message type {type_name}: field {in_type}.{field} has type {field_type}, which is neither a primitive nor defined in the schema (it defines {known})")]
    UnknownType {
        /// The message type the schema describes.
        type_name: String,
        /// The type holding the field.
        in_type: String,
        /// The field's name.
        field: String,
        /// The type as written.
        field_type: String,
        /// The types the schema defines, comma-separated.
        known: String,
    },
    /// The types are well formed but cannot be decoded: a type that contains itself, nesting
    /// deeper than the decoder allows, two fields of one name.
    #[error("message type {type_name}: field {field}: {problem}")]
    Definition {
        /// The message type the schema describes.
        type_name: String,
        /// The field, as `pkg/Type.field` (a chain of them for a recursive definition).
        field: String,
        /// What is wrong.
        problem: String,
    },
    /// A field path that is not well formed (`a..b`, `a[x]`).
    #[error("field path {path:?}: {problem}")]
    PathSyntax {
        /// The path as written.
        path: String,
        /// What is wrong.
        problem: String,
    },
    /// A field path names a field the message does not have.
    #[error("message type {type_name}: field path {path}: {} has no field {field} (it has {known})", existing(.type_name, .path, *.exists))]
    NoSuchField {
        /// The message type.
        type_name: String,
        /// The whole path.
        path: String,
        /// How many bytes of `path` lead to where the field is missing (0: the message itself).
        exists: usize,
        /// The missing field.
        field: String,
        /// The fields there are, comma-separated.
        known: String,
    },
    /// A field path that exists in part but goes on past a number or a string, indexes what is
    /// not an array, or indexes past a fixed array's length.
    #[error("message type {type_name}: field path {path}: {problem}")]
    PathKind {
        /// The message type.
        type_name: String,
        /// The whole path.
        path: String,
        /// What is wrong.
        problem: String,
    },
    /// The message bytes do not fit the schema (truncated, a length beyond the bytes left, an
    /// unknown encapsulation, bytes left over).
    #[error("message type {type_name}: {}: {problem} (at byte {offset} of {len})", where_(.path))]
    Decode {
        /// The message type.
        type_name: String,
        /// The field path where decoding stopped (empty: the message as a whole).
        path: String,
        /// The byte offset where it stopped.
        offset: usize,
        /// The message's length in bytes.
        len: usize,
        /// What is wrong.
        problem: String,
    },
    /// A [`Value`](super::Value) does not fit the schema it is to be written with.
    #[error("message type {type_name}: {}: {problem}", where_(.path))]
    Encode {
        /// The message type.
        type_name: String,
        /// The field path of the value that does not fit (empty: the message as a whole).
        path: String,
        /// What is wrong.
        problem: String,
    },
}

fn where_(path: &str) -> String {
    if path.is_empty() {
        "the message".to_string()
    } else {
        format!("field {path}")
    }
}

fn existing<'a>(type_name: &'a str, path: &'a str, exists: usize) -> &'a str {
    match path.get(..exists) {
        Some(p) if !p.is_empty() => p,
        _ => type_name,
    }
}
