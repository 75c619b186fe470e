//! The rows `mshgnn predict` writes: one per window end, the sequence, the sample, its time and
//! the physical prediction; as CSV or `.npz`, written whole under a temporary name and renamed.

use anyhow::{bail, Result};
use mshgnn_data::fsutil::write_atomic;
use mshgnn_data::store::npz_bytes;
use mshgnn_model::{OutputColumn, Unit};
use std::fmt::Write as _;
use std::path::Path;

/// The output file's format, from its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableFormat {
    /// Comma-separated, a header line with names and units.
    Csv,
    /// NumPy's `.npz`: one `[n, 1]` float64 array per column.
    Npz,
}

impl TableFormat {
    /// The format of `path`.
    ///
    /// # Errors
    /// For an extension other than `.csv` and `.npz`.
    pub fn of(path: &Path) -> Result<Self> {
        match path.extension().and_then(|e| e.to_str()) {
            Some("csv") => Ok(Self::Csv),
            Some("npz") => Ok(Self::Npz),
            _ => bail!(
                "{}: --out must end in .csv or .npz (the extension picks the format)",
                path.display()
            ),
        }
    }
}

/// Predictions, one row per window.
#[derive(Debug, Clone, Default)]
pub struct Table {
    /// Sequence names, indexed by `sequence`.
    pub names: Vec<String>,
    /// Per row: the sequence.
    pub sequence: Vec<u32>,
    /// Per row: the sample the window ends at (0-based in its sequence).
    pub sample: Vec<u32>,
    /// Per row: that sample's time from the sequence's first sample, in seconds (NaN for a
    /// generated store, which has no clock).
    pub time: Vec<f64>,
    /// `[rows, columns]` physical predictions.
    pub values: Vec<f32>,
}

impl Table {
    /// Rows so far.
    pub fn rows(&self) -> usize {
        self.sequence.len()
    }

    /// Writes the table to `path` in `format`.
    ///
    /// # Errors
    /// When the file cannot be written (nothing is left at `path` then).
    pub fn write(&self, path: &Path, format: TableFormat, columns: &[OutputColumn]) -> Result<()> {
        let bytes = match format {
            TableFormat::Csv => self.csv(columns).into_bytes(),
            TableFormat::Npz => self.npz(path, columns)?,
        };
        write_atomic(path, &bytes)?;
        Ok(())
    }

    fn csv(&self, columns: &[OutputColumn]) -> String {
        let mut s = String::from("sequence,sample,t [s]");
        for c in columns {
            s.push(',');
            s.push_str(&header(c));
        }
        s.push('\n');
        let n = columns.len();
        for (r, row) in self.values.chunks(n.max(1)).enumerate().take(self.rows()) {
            let _ = write!(
                s,
                "{},{},{}",
                self.names[self.sequence[r] as usize], self.sample[r], self.time[r]
            );
            for v in row {
                let _ = write!(s, ",{v}");
            }
            s.push('\n');
        }
        s
    }

    fn npz(&self, path: &Path, columns: &[OutputColumn]) -> Result<Vec<u8>> {
        let n = self.rows();
        let k = columns.len();
        let mut arrays: Vec<(String, Vec<f64>)> = vec![
            (
                "sequence".into(),
                self.sequence.iter().map(|&v| f64::from(v)).collect(),
            ),
            (
                "sample".into(),
                self.sample.iter().map(|&v| f64::from(v)).collect(),
            ),
            ("t".into(), self.time.clone()),
        ];
        for (j, c) in columns.iter().enumerate() {
            let v = (0..n).map(|r| f64::from(self.values[r * k + j])).collect();
            arrays.push((c.name.clone(), v));
        }
        let refs: Vec<(&str, usize, usize, &[f64])> = arrays
            .iter()
            .map(|(name, v)| (name.as_str(), n, 1, v.as_slice()))
            .collect();
        Ok(npz_bytes(path, &refs)?)
    }
}

/// A column's CSV header: its name, then its unit and frame in brackets where it has them.
pub fn header(c: &OutputColumn) -> String {
    match (c.unit, c.frame) {
        (Unit::Probability | Unit::State, _) => c.name.clone(),
        (u, Some(frame)) => format!("{} [{}; {frame} frame]", c.name, u.symbol()),
        (u, None) => format!("{} [{}]", c.name, u.symbol()),
    }
}
