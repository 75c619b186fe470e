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
    /// The field path, CSV column pattern or `.npz` array pattern.
    pub field: String,
    /// What kind of file it was read from.
    pub origin: Origin,
}

/// The kind of file a [`Read`] comes from, for its messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Origin {
    /// A ROS 1 bag or an MCAP file: a topic and a field.
    Log,
    /// A CSV file: a column.
    Csv,
    /// An `.npz` archive: an array.
    Npz,
}
