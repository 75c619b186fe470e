//! One `miMATRIX` element (MathWorks, "MAT-File Format", Level 5, "Numeric and character arrays"
//! and the sections on cells, structures, objects and sparse arrays): the array flags (class,
//! complex and logical bits), the dimensions, the name, then the class's data.
//!
//! Numeric classes keep their stored bytes (converted to `f64` only when asked for); every other
//! class keeps only its name and what it is, so that asking for it names its kind.

use super::element::{Element, Elements, Endian};
use super::numeric::{type_name, type_size};

const MI_INT8: u32 = 1;
const MI_UINT8: u32 = 2;
const MI_INT32: u32 = 5;
const MI_UINT32: u32 = 6;
const MI_UTF8: u32 = 16;
/// The complex bit of the array flags.
const COMPLEX: u32 = 0x0800;
/// `mxOPAQUE_CLASS`: no dimensions before the name.
const MX_OPAQUE_CLASS: u32 = 17;

/// What a variable holds.
#[derive(Debug, Clone)]
pub(crate) enum Content {
    /// A numeric (or logical) array: its real part as stored, column-major.
    Numeric {
        /// The `mi*` storage type of the real part.
        storage: u32,
        /// The real part's bytes.
        real: Vec<u8>,
        /// Whether an imaginary part is present (the complex flag).
        complex: bool,
    },
    /// Anything else, described for messages ("a char array (text)").
    Other(String),
}

/// One variable of a file.
#[derive(Debug, Clone)]
pub(crate) struct Variable {
    /// Its name (empty for MATLAB's subsystem data).
    pub name: String,
    /// Its dimensions as stored (empty for an opaque object).
    pub dims: Vec<usize>,
    /// What it holds.
    pub content: Content,
    /// The file's byte order.
    pub endian: Endian,
}

/// What an array of non-numeric class `class` is, for messages; `None` for the numeric classes
/// `mxDOUBLE_CLASS` (6) .. `mxUINT64_CLASS` (15).
fn class_kind(class: u32) -> Option<String> {
    Some(match class {
        6..=15 => return None,
        1 => "a cell array".into(),
        2 => "a struct".into(),
        3 => "an object".into(),
        4 => "a char array (text)".into(),
        5 => "a sparse array".into(),
        16 => "a function handle".into(),
        MX_OPAQUE_CLASS => {
            "an opaque object (e.g. a MATLAB class instance, table or string)".into()
        }
        other => format!("an array of unknown class {other}"),
    })
}

/// Parses the data of the `miMATRIX` element `element` (from a stream read with `elements`'
/// byte order and place). An empty element (MATLAB writes them for empty cells) is `None`.
pub(crate) fn parse_matrix(
    element: &Element<'_>,
    outer: &Elements<'_>,
) -> Result<Option<Variable>, String> {
    if element.data.is_empty() {
        return Ok(None);
    }
    let place = outer.place();
    let endian = outer.endian();
    let here = place.at(element.offset);
    let mut subs = Elements::new(element.data, element.offset + 8, endian, place, "its array");
    let mut next = |what: &str| {
        subs.next_element()?
            .ok_or_else(|| format!("array at {here} ends before its {what}"))
    };

    let flags = next("array flags")?;
    let word = match (flags.ty, super::element::four(flags.data, 0)) {
        (MI_UINT32, Some(w)) => endian.u32(w),
        _ => {
            return Err(format!(
                "array at {here}: its first part is {} of {} bytes, not the array flags (miUINT32, 8 bytes)",
                type_name(flags.ty),
                flags.data.len()
            ))
        }
    };
    let class = word & 0xff;
    let complex = word & COMPLEX != 0;

    let dims = if class == MX_OPAQUE_CLASS {
        Vec::new()
    } else {
        let d = next("dimensions")?;
        if d.ty != MI_INT32 || d.data.len() % 4 != 0 || d.data.len() < 8 {
            return Err(format!(
                "array at {here}: its dimensions are {} of {} bytes, not miINT32 with two or more values",
                type_name(d.ty),
                d.data.len()
            ));
        }
        let mut dims = Vec::with_capacity(d.data.len() / 4);
        for c in d.data.chunks_exact(4) {
            let v = endian.u32([c[0], c[1], c[2], c[3]]) as i32;
            let v = usize::try_from(v)
                .map_err(|_| format!("array at {here}: negative dimension {v}"))?;
            dims.push(v);
        }
        dims
    };

    let n = next("name")?;
    if ![MI_INT8, MI_UINT8, MI_UTF8].contains(&n.ty) {
        return Err(format!(
            "array at {here}: its name is {}, not miINT8 text",
            type_name(n.ty)
        ));
    }
    let name = String::from_utf8_lossy(n.data)
        .trim_end_matches('\0')
        .to_string();

    if let Some(what) = class_kind(class) {
        return Ok(Some(Variable {
            name,
            dims,
            content: Content::Other(what),
            endian,
        }));
    }

    let count = dims
        .iter()
        .try_fold(1usize, |acc, &d| acc.checked_mul(d))
        .ok_or_else(|| format!("array {name} at {here}: dimensions {dims:?} overflow"))?;
    let (storage, real) = match subs.next_element()? {
        Some(r) => (r.ty, r.data),
        None if count == 0 => (MI_UINT8, &[][..]),
        None => return Err(format!("array {name} at {here} has no data")),
    };
    let size = type_size(storage).ok_or_else(|| {
        format!(
            "array {name} at {here}: its data are {}, not a numeric type",
            type_name(storage)
        )
    })?;
    let expected = count.checked_mul(size).ok_or_else(|| {
        format!("array {name} at {here}: {count} values of {size} bytes overflow")
    })?;
    if real.len() != expected {
        return Err(format!(
            "array {name} at {here}: dimensions {dims:?} need {count} values ({expected} bytes of {}), its data have {} bytes",
            type_name(storage),
            real.len()
        ));
    }
    Ok(Some(Variable {
        name,
        dims,
        content: Content::Numeric {
            storage,
            real: real.to_vec(),
            complex,
        },
        endian,
    }))
}
