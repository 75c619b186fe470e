//! [`Read`]: one source's samples as a reader hands them to the importer.

use super::resample::Series;

/// One source's samples, read from one file: which signal, which of its columns, from where.
#[derive(Debug, Clone)]
pub struct Read {
    /// Index into the plan's signals.
    pub signal: usize,
    /// The samples.
    pub series: Series,
    /// The signal columns its values fill.
    pub dest: Vec<usize>,
    /// The topic (empty for CSV).
    pub topic: String,
    /// The field path or CSV column pattern.
    pub field: String,
}
