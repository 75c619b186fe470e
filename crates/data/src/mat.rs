//! Reading numeric arrays from MATLAB Level 5 `.mat` files (MathWorks, "MAT-File Format", Level 5),
//! with the checks every raw-data reader needs: present, 2-D with the expected number of columns,
//! real, finite, and within the store's `f32` range.
//!
//! The reader is the project's own: it prints nothing (the tool's `--json` output must be one
//! JSON object on stdout), checks every size a file claims against the bytes there before
//! allocating, and bounds what compressed elements may expand to ([`MAX_DECOMPRESSED_BYTES`]).
//! Parts, one job each: `mat/header.rs` (the 128-byte header), `mat/element.rs` (data element
//! tags), `mat/array.rs` (`miMATRIX`), `mat/inflate.rs` (`miCOMPRESSED`), `mat/numeric.rs`
//! (storage types to `f64`).

mod array;
mod element;
mod header;
mod inflate;
mod numeric;

use super::error::DataError;
use super::fsutil::{self, MAX_DATA_FILE_BYTES};
use array::{Content, Variable};
use element::{Elements, Place, MI_COMPRESSED};
use std::path::{Path, PathBuf};

const MI_MATRIX: u32 = 14;

/// The most bytes all compressed elements of one file may decompress to together: 2 GiB, the
/// size limit of one variable in a version 7 MAT file (MathWorks, "MAT-File Versions"). A few
/// megabytes of zlib data can claim gigabytes; past this the file is refused, naming the limit.
pub const MAX_DECOMPRESSED_BYTES: u64 = 2 << 30;

/// Limits of [`parse_mat_with`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MatLimits {
    /// The most bytes the file's compressed elements may decompress to, all together.
    pub max_decompressed_bytes: u64,
}

impl Default for MatLimits {
    fn default() -> Self {
        Self {
            max_decompressed_bytes: MAX_DECOMPRESSED_BYTES,
        }
    }
}

/// A 2-D array read from a file, converted to `f64`, row-major (`data[r * cols + c]`).
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    /// Rows (time steps).
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Row-major values.
    pub data: Vec<f64>,
}

impl Matrix {
    /// Row `r`.
    pub fn row(&self, r: usize) -> &[f64] {
        &self.data[r * self.cols..(r + 1) * self.cols]
    }
}

/// The variables of one `.mat` file.
#[derive(Debug)]
pub struct MatContents {
    path: PathBuf,
    variables: Vec<Variable>,
}

/// Reads a `.mat` file. A file that is not a Level 5 MAT file (random bytes, truncated, HDF5-based
/// v7.3) is an error naming it, never a panic; so is a path that is not a regular file or a file
/// over [`MAX_DATA_FILE_BYTES`] (see [`fsutil::read_input_file`]).
pub fn read_mat(path: &Path) -> Result<MatContents, DataError> {
    let bytes = fsutil::read_input_file(path, MAX_DATA_FILE_BYTES)?;
    parse_mat(path, &bytes)
}

/// Parses the bytes of a `.mat` file with the default [`MatLimits`]; `path` is only used in
/// messages.
pub fn parse_mat(path: &Path, bytes: &[u8]) -> Result<MatContents, DataError> {
    parse_mat_with(path, bytes, &MatLimits::default())
}

/// Parses the bytes of a `.mat` file under `limits`; `path` is only used in messages.
pub fn parse_mat_with(
    path: &Path,
    bytes: &[u8],
    limits: &MatLimits,
) -> Result<MatContents, DataError> {
    let mat_error = |reason: String| DataError::Mat {
        path: path.to_path_buf(),
        reason,
    };
    let endian = header::parse_header(bytes).map_err(mat_error)?;
    let body = &bytes[header::HEADER_LEN..];
    let mut top = Elements::new(
        body,
        header::HEADER_LEN,
        endian,
        Place {
            compressed_at: None,
        },
        "file",
    );
    let mut budget = limits.max_decompressed_bytes;
    let mut variables = Vec::new();
    while let Some(e) = top.next_element().map_err(mat_error)? {
        match e.ty {
            MI_MATRIX => variables.extend(array::parse_matrix(&e, &top).map_err(mat_error)?),
            MI_COMPRESSED => {
                let inner = inflate::inflate(
                    e.data,
                    e.offset,
                    endian,
                    &mut budget,
                    limits.max_decompressed_bytes,
                )
                .map_err(mat_error)?;
                let mut elements = Elements::new(
                    &inner,
                    0,
                    endian,
                    Place {
                        compressed_at: Some(e.offset),
                    },
                    "decompressed data",
                );
                while let Some(x) = elements.next_element().map_err(mat_error)? {
                    match x.ty {
                        MI_MATRIX => {
                            variables.extend(array::parse_matrix(&x, &elements).map_err(mat_error)?)
                        }
                        MI_COMPRESSED => {
                            return Err(mat_error(format!(
                                "compressed element at byte {} holds another compressed element",
                                e.offset
                            )))
                        }
                        _ => {}
                    }
                }
            }
            // Other top-level elements carry no variables.
            _ => {}
        }
    }
    Ok(MatContents {
        path: path.to_path_buf(),
        variables,
    })
}

impl MatContents {
    /// The file read.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn numeric(&self) -> impl Iterator<Item = &Variable> {
        self.variables
            .iter()
            .filter(|v| !v.name.is_empty() && matches!(v.content, Content::Numeric { .. }))
    }

    /// Names of the numeric arrays in the file, in file order (text, structs, cells, sparse
    /// arrays and objects are left out).
    pub fn names(&self) -> Vec<&str> {
        self.numeric().map(|v| v.name.as_str()).collect()
    }

    /// Whether the file holds a variable named `key` of any kind (an optional array that is
    /// present but not numeric is an error, not an absence).
    pub fn has_variable(&self, key: &str) -> bool {
        self.variables.iter().any(|v| v.name == key)
    }

    /// Whether the file holds a numeric array `key`.
    pub fn contains(&self, key: &str) -> bool {
        self.numeric().any(|v| v.name == key)
    }

    /// Array `key` as `[N, cols]`, row-major. `format` and `expected` (the format's array list) only
    /// go into the message when the array is missing.
    ///
    /// Accepted shapes: `[N, cols]`, trailing singleton dimensions (`[N, cols, 1]`), a column vector
    /// `[cols, 1]` read as one row (writers that store a 1-row array as a vector), and the empty
    /// `[0, 0]` read as zero rows. A variable of that name that is not a numeric array (text, a
    /// struct, ...) is an error saying what it is.
    pub fn matrix(
        &self,
        key: &str,
        cols: usize,
        format: &str,
        expected: &str,
    ) -> Result<Matrix, DataError> {
        let variable = self
            .variables
            .iter()
            .find(|v| v.name == key)
            .ok_or_else(|| DataError::MissingArray {
                path: self.path.clone(),
                key: key.to_string(),
                format: format.to_string(),
                expected: expected.to_string(),
            })?;
        let (storage, real) = match &variable.content {
            Content::Other(what) => {
                return Err(DataError::NotNumeric {
                    path: self.path.clone(),
                    key: key.to_string(),
                    what: what.clone(),
                })
            }
            Content::Numeric { complex: true, .. } => {
                return Err(DataError::ArrayKind {
                    path: self.path.clone(),
                    key: key.to_string(),
                    problem: "complex values; a real numeric array is expected".into(),
                })
            }
            Content::Numeric { storage, real, .. } => (*storage, real),
        };
        let size = variable.dims.clone();
        let shape_error = || DataError::Shape {
            path: self.path.clone(),
            key: key.to_string(),
            got: size.clone(),
            expected: format!("[N, {cols}]"),
        };
        let mut dims = size.clone();
        while dims.len() > 2 && dims.last() == Some(&1) {
            dims.pop();
        }
        if dims.len() > 2 {
            return Err(DataError::ArrayKind {
                path: self.path.clone(),
                key: key.to_string(),
                problem: format!(
                    "a {}-D array of shape {size:?}; a 2-D array [N, {cols}] is expected",
                    dims.len()
                ),
            });
        }
        let (rows, stored_rows_first) = match dims.as_slice() {
            [n, c] if *c == cols => (*n, true),
            [c, 1] if *c == cols => (1, false),
            [0, 0] => (0, true),
            _ => return Err(shape_error()),
        };
        let values = numeric::to_f64(storage, variable.endian, real);
        if Some(values.len()) != rows.checked_mul(cols) {
            return Err(shape_error());
        }
        // MAT data are column-major: value (r, c) of an [rows, cols] array sits at c * rows + r.
        let data = if stored_rows_first && rows > 1 && cols > 1 {
            let mut out = vec![0.0; values.len()];
            for c in 0..cols {
                for r in 0..rows {
                    out[r * cols + c] = values[c * rows + r];
                }
            }
            out
        } else {
            values
        };
        Ok(Matrix { rows, cols, data })
    }
}

/// Fails when `m` holds NaN or infinite values, naming the count and the first one.
pub fn check_finite(path: &Path, key: &str, m: &Matrix) -> Result<(), DataError> {
    check_finite_values(path, key, m.cols, m.data.iter().copied())
}

/// Fails when `m` holds a finite value whose magnitude exceeds `f32::MAX`: the store keeps `f32`,
/// where it would become infinite, and the trainer would refuse it only later, naming the store
/// file instead of this one.
pub fn check_f32_range(path: &Path, key: &str, m: &Matrix) -> Result<(), DataError> {
    let limit = f64::from(f32::MAX);
    match m.data.iter().position(|v| v.abs() > limit) {
        None => Ok(()),
        Some(i) => {
            let cols = m.cols.max(1);
            Err(DataError::OutOfRange {
                path: path.to_path_buf(),
                key: key.to_string(),
                value: m.data[i],
                row: i / cols,
                column: i % cols,
                max: f32::MAX,
            })
        }
    }
}

/// The same check on any row-major values with `cols` columns.
pub fn check_finite_values(
    path: &Path,
    key: &str,
    cols: usize,
    values: impl Iterator<Item = f64>,
) -> Result<(), DataError> {
    let mut count = 0usize;
    let mut first = None;
    for (i, v) in values.enumerate() {
        if !v.is_finite() {
            count += 1;
            if first.is_none() {
                first = Some(i);
            }
        }
    }
    match first {
        None => Ok(()),
        Some(i) => {
            let cols = cols.max(1);
            Err(DataError::NonFinite {
                path: path.to_path_buf(),
                key: key.to_string(),
                count,
                row: i / cols,
                column: i % cols,
            })
        }
    }
}
