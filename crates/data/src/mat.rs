//! Reading numeric arrays from MATLAB Level 5 `.mat` files (through the `matfile` crate), with the
//! checks every raw-data reader needs: present, 2-D with the expected number of columns, real, finite.

use super::error::DataError;
use std::path::{Path, PathBuf};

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

/// The arrays of one `.mat` file.
#[derive(Debug)]
pub struct MatContents {
    path: PathBuf,
    file: matfile::MatFile,
}

/// Reads a `.mat` file. A file that is not a Level 5 MAT file (random bytes, truncated, HDF5-based
/// v7.3) is an error naming it, never a panic.
pub fn read_mat(path: &Path) -> Result<MatContents, DataError> {
    let bytes = std::fs::read(path).map_err(|e| DataError::io(path, "cannot read", e))?;
    parse_mat(path, &bytes)
}

/// Parses the bytes of a `.mat` file; `path` is only used in messages.
pub fn parse_mat(path: &Path, bytes: &[u8]) -> Result<MatContents, DataError> {
    let mat_error = |reason: String| DataError::Mat {
        path: path.to_path_buf(),
        reason,
    };
    if bytes.len() < 128 {
        return Err(mat_error(format!(
            "{} bytes, shorter than the 128-byte header",
            bytes.len()
        )));
    }
    if bytes.starts_with(b"MATLAB 7.3") {
        return Err(mat_error(
            "a v7.3 (HDF5) file; save it with `save -v7` (or scipy.io.savemat)".into(),
        ));
    }
    // `matfile` is young; guard against a panic inside it on malformed input.
    let parsed = std::panic::catch_unwind(|| matfile::MatFile::parse(bytes));
    match parsed {
        Ok(Ok(file)) => Ok(MatContents {
            path: path.to_path_buf(),
            file,
        }),
        Ok(Err(e)) => Err(mat_error(e.to_string())),
        Err(_) => Err(mat_error(
            "the MAT reader failed on malformed content".into(),
        )),
    }
}

fn to_f64(data: &matfile::NumericData) -> Option<Vec<f64>> {
    use matfile::NumericData as N;
    Some(match data {
        N::Double { real, imag: None } => real.clone(),
        N::Single { real, imag: None } => real.iter().map(|&v| f64::from(v)).collect(),
        N::Int8 { real, imag: None } => real.iter().map(|&v| f64::from(v)).collect(),
        N::UInt8 { real, imag: None } => real.iter().map(|&v| f64::from(v)).collect(),
        N::Int16 { real, imag: None } => real.iter().map(|&v| f64::from(v)).collect(),
        N::UInt16 { real, imag: None } => real.iter().map(|&v| f64::from(v)).collect(),
        N::Int32 { real, imag: None } => real.iter().map(|&v| f64::from(v)).collect(),
        N::UInt32 { real, imag: None } => real.iter().map(|&v| f64::from(v)).collect(),
        N::Int64 { real, imag: None } => real.iter().map(|&v| v as f64).collect(),
        N::UInt64 { real, imag: None } => real.iter().map(|&v| v as f64).collect(),
        _ => return None,
    })
}

impl MatContents {
    /// The file read.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Names of the numeric arrays in the file, in file order.
    pub fn names(&self) -> Vec<&str> {
        self.file.arrays().iter().map(|a| a.name()).collect()
    }

    /// Whether the file holds a numeric array `key`.
    pub fn contains(&self, key: &str) -> bool {
        self.file.find_by_name(key).is_some()
    }

    /// Array `key` as `[N, cols]`, row-major. `format` and `expected` (the format's array list) only
    /// go into the message when the array is missing.
    ///
    /// Accepted shapes: `[N, cols]`, trailing singleton dimensions (`[N, cols, 1]`), a column vector
    /// `[cols, 1]` read as one row (writers that store a 1-row array as a vector), and the empty
    /// `[0, 0]` read as zero rows.
    pub fn matrix(
        &self,
        key: &str,
        cols: usize,
        format: &str,
        expected: &str,
    ) -> Result<Matrix, DataError> {
        let array = self
            .file
            .find_by_name(key)
            .ok_or_else(|| DataError::MissingArray {
                path: self.path.clone(),
                key: key.to_string(),
                format: format.to_string(),
                expected: expected.to_string(),
            })?;
        let size = array.size().clone();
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
        let (rows, stored_rows_first) = match dims.as_slice() {
            [n, c] if *c == cols => (*n, true),
            [c, 1] if *c == cols => (1, false),
            [0, 0] => (0, true),
            [n] if cols == 1 => (*n, true),
            _ => return Err(shape_error()),
        };
        let values = to_f64(array.data()).ok_or_else(|| DataError::ArrayKind {
            path: self.path.clone(),
            key: key.to_string(),
            problem: "complex values; a real numeric array is expected".into(),
        })?;
        if values.len() != rows * cols {
            return Err(shape_error());
        }
        // MAT data are column-major: value (r, c) of an [rows, cols] array sits at c * rows + r.
        let data = if stored_rows_first && rows > 1 && cols > 1 {
            let mut out = vec![0.0; rows * cols];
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
