//! Shared helpers of the data tests (and, through `#[path]`, the trainer's preprocess and
//! training tests): raw `.mat` fixtures in the real layouts, written with the
//! project's own MAT writer, where each value encodes (array, row, column).

#![allow(dead_code)]

use mshgnn_data::mat_writer::{write_mat, MatArray};
use std::path::Path;

/// One array of a fixture: name, rows, columns, row-major values.
pub type Arr = (String, usize, usize, Vec<f64>);

/// Value at (row, column) of the array with base `base`: `base + 1000 row + column`.
pub fn code(base: f64, r: usize, c: usize) -> f64 {
    base + 1000.0 * r as f64 + c as f64
}

/// An encoded `[rows, cols]` array.
pub fn encoded(name: &str, rows: usize, cols: usize, base: f64) -> Arr {
    let mut v = Vec::with_capacity(rows * cols);
    for r in 0..rows {
        for c in 0..cols {
            v.push(code(base, r, c));
        }
    }
    (name.to_string(), rows, cols, v)
}

/// Per-array bases of the umich-contact fixture (contacts excluded).
pub const UMICH_BASES: [(&str, usize, f64); 7] = [
    ("imu_acc", 3, 1.0e6),
    ("imu_omega", 3, 2.0e6),
    ("q", 12, 3.0e6),
    ("qd", 12, 4.0e6),
    ("tau_est", 12, 5.0e6),
    ("p", 12, 6.0e6),
    ("v", 12, 7.0e6),
];

/// Contact of data leg `l` at row `r`: bit `l` of `r`.
pub fn contact(r: usize, l: usize) -> f64 {
    ((r >> l) & 1) as f64
}

/// The arrays of a umich-contact file with `rows` rows.
pub fn umich_arrays(rows: usize) -> Vec<Arr> {
    let mut arrays: Vec<Arr> = UMICH_BASES
        .iter()
        .map(|&(n, c, b)| encoded(n, rows, c, b))
        .collect();
    let mut contacts = Vec::new();
    for r in 0..rows {
        for l in 0..4 {
            contacts.push(contact(r, l));
        }
    }
    arrays.push(("contacts".into(), rows, 4, contacts));
    arrays
}

/// Per-array bases of the quadsdk-grf fixture (F, r_o separately).
pub const QUADSDK_BASES: [(&str, usize, f64); 7] = [
    ("imu_acc", 3, 1.0e6),
    ("imu_omega", 3, 2.0e6),
    ("q", 12, 3.0e6),
    ("qd", 12, 4.0e6),
    ("tau", 12, 5.0e6),
    ("r_p", 3, 6.0e6),
    ("timestamps", 3, 7.0e6),
];

/// The arrays of a quadsdk-grf file: `F` encoded with base 8e6 (small values so the rotation is
/// checked in f32 comfortably: `F = 8 + r + c / 100`), `r_o` the given quaternion (x, y, z, w) on
/// every row.
pub fn quadsdk_arrays(rows: usize, r_o: [f64; 4]) -> Vec<Arr> {
    let mut arrays: Vec<Arr> = QUADSDK_BASES
        .iter()
        .map(|&(n, c, b)| encoded(n, rows, c, b))
        .collect();
    let mut f = Vec::new();
    for r in 0..rows {
        for c in 0..12 {
            f.push(force(r, c));
        }
    }
    arrays.push(("F".into(), rows, 12, f));
    arrays.push(("r_o".into(), rows, 4, r_o.repeat(rows)));
    arrays
}

/// `F` at (row, column) in the quadsdk fixture.
pub fn force(r: usize, c: usize) -> f64 {
    8.0 + r as f64 + c as f64 / 100.0
}

/// Replaces (or adds) an array.
pub fn set(arrays: &mut Vec<Arr>, a: Arr) {
    arrays.retain(|b| b.0 != a.0);
    arrays.push(a);
}

/// Writes arrays as a `.mat` file.
pub fn write(path: &Path, arrays: &[Arr]) {
    let list: Vec<MatArray> = arrays
        .iter()
        .map(|(n, r, c, v)| MatArray::double(n, *r, *c, v))
        .collect();
    write_mat(path, &list).expect("writing a fixture");
}
