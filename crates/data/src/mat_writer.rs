//! A minimal writer of MATLAB Level 5 `.mat` files: uncompressed real double (or single) matrices,
//! which MATLAB, scipy's `loadmat` and this crate's [`mat`](crate::mat) reader read.
//!
//! The 128-byte header carries a fixed text (no creation date), so the same arrays always give the
//! same bytes. Layout per variable: a `miMATRIX` element holding the array flags (`mxDOUBLE_CLASS` or
//! `mxSINGLE_CLASS`), the dimensions `[rows, cols]`, the name and the real part (`miDOUBLE` or
//! `miSINGLE`, column-major), each sub-element padded to 8 bytes.

use super::error::DataError;
use super::fsutil;
use std::path::Path;

/// The fixed header text.
pub const HEADER_TEXT: &str = "MATLAB 5.0 MAT-file, Platform: any, written by mshgnn";

const MI_INT8: u32 = 1;
const MI_INT32: u32 = 5;
const MI_UINT32: u32 = 6;
const MI_SINGLE: u32 = 7;
const MI_DOUBLE: u32 = 9;
const MI_MATRIX: u32 = 14;
const MX_DOUBLE_CLASS: u32 = 6;
const MX_SINGLE_CLASS: u32 = 7;

/// The values of one array, row-major (`data[r * cols + c]`).
#[derive(Debug, Clone, Copy)]
pub enum MatData<'a> {
    /// Written as `mxDOUBLE_CLASS` / `miDOUBLE`.
    Double(&'a [f64]),
    /// Written as `mxSINGLE_CLASS` / `miSINGLE`.
    Single(&'a [f32]),
}

/// One named 2-D array to write.
#[derive(Debug, Clone, Copy)]
pub struct MatArray<'a> {
    /// Variable name: an ASCII letter, then letters, digits or `_`, at most 63 characters.
    pub name: &'a str,
    /// Rows (e.g. time steps).
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Row-major values, `rows * cols` of them.
    pub data: MatData<'a>,
}

impl<'a> MatArray<'a> {
    /// A double matrix from row-major values.
    pub fn double(name: &'a str, rows: usize, cols: usize, data: &'a [f64]) -> Self {
        Self {
            name,
            rows,
            cols,
            data: MatData::Double(data),
        }
    }

    /// A single-precision matrix from row-major values.
    pub fn single(name: &'a str, rows: usize, cols: usize, data: &'a [f32]) -> Self {
        Self {
            name,
            rows,
            cols,
            data: MatData::Single(data),
        }
    }

    fn len(&self) -> usize {
        match self.data {
            MatData::Double(d) => d.len(),
            MatData::Single(d) => d.len(),
        }
    }
}

fn pad8(n: usize) -> usize {
    n.div_ceil(8) * 8
}

fn valid_name(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && name.len() <= 63
}

fn put_u32(out: &mut Vec<u8>, v: u32) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn pad_to_8(out: &mut Vec<u8>) {
    while !out.len().is_multiple_of(8) {
        out.push(0);
    }
}

fn to_u32(n: usize, what: &str) -> Result<u32, DataError> {
    u32::try_from(n).map_err(|_| DataError::Invalid {
        what: what.to_string(),
        problem: "too large for a Level 5 MAT file (4 GiB per variable)".into(),
    })
}

fn check(arrays: &[MatArray]) -> Result<(), DataError> {
    for (i, a) in arrays.iter().enumerate() {
        let what = format!("MAT array {:?}", a.name);
        if !valid_name(a.name) {
            return Err(DataError::Invalid {
                what,
                problem: "a MATLAB variable name is an ASCII letter followed by letters, digits or _, at most 63 characters".into(),
            });
        }
        if arrays[..i].iter().any(|b| b.name == a.name) {
            return Err(DataError::Invalid {
                what,
                problem: "given twice".into(),
            });
        }
        let expected = a.rows.checked_mul(a.cols);
        if expected != Some(a.len()) {
            return Err(DataError::Invalid {
                what,
                problem: format!("{} values for shape [{}, {}]", a.len(), a.rows, a.cols),
            });
        }
        if i32::try_from(a.rows).is_err() || i32::try_from(a.cols).is_err() {
            return Err(DataError::Invalid {
                what,
                problem: "a dimension does not fit a 32-bit integer".into(),
            });
        }
    }
    Ok(())
}

/// The bytes of a `.mat` file holding `arrays`, in order.
pub fn mat_bytes(arrays: &[MatArray]) -> Result<Vec<u8>, DataError> {
    check(arrays)?;
    let mut out = Vec::with_capacity(
        128 + arrays
            .iter()
            .map(|a| 64 + pad8(a.name.len()) + 8 * a.len())
            .sum::<usize>(),
    );
    let mut text = HEADER_TEXT.as_bytes().to_vec();
    text.resize(116, b' ');
    out.extend_from_slice(&text);
    out.extend_from_slice(&[0u8; 8]); // subsystem data offset: none
    out.extend_from_slice(&0x0100u16.to_le_bytes());
    out.extend_from_slice(b"IM");
    for a in arrays {
        let (class, mi_type, payload_len) = match a.data {
            MatData::Double(d) => (MX_DOUBLE_CLASS, MI_DOUBLE, 8 * d.len()),
            MatData::Single(d) => (MX_SINGLE_CLASS, MI_SINGLE, 4 * d.len()),
        };
        let name_len = a.name.len();
        let name_bytes = if name_len <= 4 { 8 } else { 8 + pad8(name_len) };
        let body = 16 + 16 + name_bytes + 8 + pad8(payload_len);
        put_u32(&mut out, MI_MATRIX);
        put_u32(&mut out, to_u32(body, &format!("MAT array {:?}", a.name))?);
        // Array flags: class in the low byte, no complex/global/logical bits; nzmax 0.
        put_u32(&mut out, MI_UINT32);
        put_u32(&mut out, 8);
        put_u32(&mut out, class);
        put_u32(&mut out, 0);
        // Dimensions.
        put_u32(&mut out, MI_INT32);
        put_u32(&mut out, 8);
        put_u32(&mut out, a.rows as u32);
        put_u32(&mut out, a.cols as u32);
        // Name: the small element format when it fits in 4 bytes.
        if name_len <= 4 {
            put_u32(&mut out, MI_INT8 | ((name_len as u32) << 16));
            let mut b = a.name.as_bytes().to_vec();
            b.resize(4, 0);
            out.extend_from_slice(&b);
        } else {
            put_u32(&mut out, MI_INT8);
            put_u32(&mut out, name_len as u32);
            out.extend_from_slice(a.name.as_bytes());
            pad_to_8(&mut out);
        }
        // Real part, column-major.
        put_u32(&mut out, mi_type);
        put_u32(&mut out, payload_len as u32);
        match a.data {
            MatData::Double(d) => {
                for c in 0..a.cols {
                    for r in 0..a.rows {
                        out.extend_from_slice(&d[r * a.cols + c].to_le_bytes());
                    }
                }
            }
            MatData::Single(d) => {
                for c in 0..a.cols {
                    for r in 0..a.rows {
                        out.extend_from_slice(&d[r * a.cols + c].to_le_bytes());
                    }
                }
            }
        }
        pad_to_8(&mut out);
    }
    Ok(out)
}

/// Writes `arrays` to a `.mat` file at `path`, atomically (temporary file, then rename).
pub fn write_mat(path: &Path, arrays: &[MatArray]) -> Result<(), DataError> {
    let bytes = mat_bytes(arrays)?;
    fsutil::write_atomic(path, &bytes)
}
