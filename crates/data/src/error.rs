//! The data layer's error type: every variant names the file and the array (or manifest key) it is
//! about, so the binary can print it as it is.

use std::path::PathBuf;
use thiserror::Error;

/// Everything that can go wrong while reading raw data, converting it, or reading and writing a
/// preprocessed store.
///
/// Rows and columns in messages are 0-based.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum DataError {
    /// A file or folder could not be read, written or renamed.
    #[error("{path}: {action}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What was attempted ("cannot read", "cannot rename into place", ...).
        action: &'static str,
        /// The underlying I/O error.
        source: std::io::Error,
    },
    /// A file is not a readable MAT (Level 5) file: corrupt, truncated, or another format.
    #[error("{path}: not a readable MATLAB Level 5 file: {reason}")]
    Mat {
        /// The file.
        path: PathBuf,
        /// What the reader said.
        reason: String,
    },
    /// An array the format needs is not in the file.
    #[error("{path}: array {key} is missing ({format} files hold {expected})")]
    MissingArray {
        /// The file.
        path: PathBuf,
        /// The array's name.
        key: String,
        /// The format expecting it.
        format: String,
        /// All arrays the format expects, comma-separated.
        expected: String,
    },
    /// An optional array (one the format can do without, such as umich-contact's `tau_est`) is
    /// missing from a file converted on its own, whose sequence must have every channel of the
    /// converter's header.
    #[error("{path}: array {key} is missing; it is optional, but a file converted on its own must have every channel of the store ({channel} among them): convert the files together (MatConverter::convert_files), which leaves the {channel} channel out when no file has {key}")]
    OptionalArrayMissing {
        /// The file.
        path: PathBuf,
        /// The array's name.
        key: String,
        /// The store channel it fills.
        channel: String,
    },
    /// Some files of one store hold an optional array and others do not, so the store's sequences
    /// would not share one channel list.
    #[error("{without}: array {key} is missing, but {with} holds it; the sequences of one store share one channel list, so convert either files that all hold {key} or files that all lack it")]
    MixedArrays {
        /// The array's name.
        key: String,
        /// A file holding it.
        with: PathBuf,
        /// A file lacking it.
        without: PathBuf,
    },
    /// An array has the wrong shape.
    #[error("{path}: array {key} has shape {got:?}, expected {expected}")]
    Shape {
        /// The file.
        path: PathBuf,
        /// The array's name.
        key: String,
        /// Its shape as stored.
        got: Vec<usize>,
        /// The expected shape, e.g. `[N, 12]`.
        expected: String,
    },
    /// An array holds values of a kind the format cannot use (complex numbers).
    #[error("{path}: array {key}: {problem}")]
    ArrayKind {
        /// The file.
        path: PathBuf,
        /// The array's name.
        key: String,
        /// What is wrong.
        problem: String,
    },
    /// A variable exists but is not a numeric array (text, struct, cell, sparse, object, ...).
    #[error("{path}: {key} is {what}, not a numeric array")]
    NotNumeric {
        /// The file.
        path: PathBuf,
        /// The variable's name.
        key: String,
        /// What it is, e.g. `a char array (text)`.
        what: String,
    },
    /// A finite value that the store's `f32` cannot hold (its magnitude exceeds `f32::MAX`).
    #[error("{path}: array {key}: value {value:e} at row {row} column {column} is beyond the store's 32-bit float range (largest magnitude {max:e})")]
    OutOfRange {
        /// The file.
        path: PathBuf,
        /// The array's name.
        key: String,
        /// The value.
        value: f64,
        /// Its row (0-based).
        row: usize,
        /// Its column (0-based).
        column: usize,
        /// `f32::MAX`.
        max: f32,
    },
    /// An input file cannot be read safely: not a regular file (a folder, pipe or device), or
    /// larger than the limit for its kind.
    #[error("{path}: {problem}")]
    InputFile {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        problem: String,
    },
    /// A store folder that exists already but is not a store (it holds other files).
    #[error("{path}: {problem}")]
    NotAStore {
        /// The folder.
        path: PathBuf,
        /// What it holds instead.
        problem: String,
    },
    /// A file holds the arrays of another format than the one asked for.
    #[error("{path}: {problem}")]
    WrongFormat {
        /// The file.
        path: PathBuf,
        /// What was found and which format to use instead.
        problem: String,
    },
    /// An array holds NaN or infinite values.
    #[error("{path}: array {key}: {count} non-finite values, first at row {row} column {column}")]
    NonFinite {
        /// The file.
        path: PathBuf,
        /// The array's name.
        key: String,
        /// How many values are NaN or infinite.
        count: usize,
        /// Row of the first one (0-based).
        row: usize,
        /// Column of the first one (0-based).
        column: usize,
    },
    /// Two arrays of one sequence have different numbers of rows.
    #[error("{path}: array {key} has {rows} rows, but array {reference} has {reference_rows}")]
    RowMismatch {
        /// The file.
        path: PathBuf,
        /// The array whose count differs.
        key: String,
        /// Its rows.
        rows: usize,
        /// The array it was compared with (the format's first).
        reference: String,
        /// That array's rows.
        reference_rows: usize,
    },
    /// A sequence is shorter than the minimum asked for.
    #[error("{path}: array {key} has {rows} rows, fewer than the minimum {min_rows}")]
    TooFewRows {
        /// The file.
        path: PathBuf,
        /// The array counted.
        key: String,
        /// Its rows.
        rows: usize,
        /// The minimum ([`ReadOptions::min_rows`](crate::ReadOptions::min_rows)).
        min_rows: usize,
    },
    /// A value is unusable (e.g. a zero-length orientation quaternion).
    #[error("{path}: array {key}: row {row}: {problem}")]
    BadValue {
        /// The file.
        path: PathBuf,
        /// The array's name.
        key: String,
        /// The row (0-based).
        row: usize,
        /// What is wrong.
        problem: String,
    },
    /// A joint or foot that a format table names is not part of the robot.
    #[error("format table {format}: {entry} is not in robot {robot_file} ({known})")]
    UnknownName {
        /// The format whose table names it.
        format: String,
        /// The table entry, e.g. `joint FR_calf_joint (array q, data leg FR, column 2)`.
        entry: String,
        /// The robot's symmetry file (or URDF).
        robot_file: PathBuf,
        /// What the robot has instead.
        known: String,
    },
    /// The robot does not fit a format (e.g. a different number of joints).
    #[error("format table {format}: robot {robot_file}: {problem}")]
    RobotMismatch {
        /// The format.
        format: String,
        /// The robot's symmetry file (or URDF).
        robot_file: PathBuf,
        /// What does not fit.
        problem: String,
    },
    /// The robot's kinematics failed (forward kinematics, momentum, group generation).
    #[error("robot {robot_file}: {problem}")]
    Robot {
        /// The robot's symmetry file (or URDF).
        robot_file: PathBuf,
        /// What went wrong.
        problem: String,
    },
    /// A `.npz` file of a store (or an array in it) could not be read or written.
    #[error("{path}: array {key}: {problem}")]
    Npz {
        /// The `.npz` file.
        path: PathBuf,
        /// The array's name (`inputs`, `targets`, `X`, `Y`, or `*` for the whole archive).
        key: String,
        /// What went wrong.
        problem: String,
    },
    /// A store's `manifest.json` is missing, malformed or inconsistent with itself.
    #[error("{path}: {key}: {problem}")]
    Manifest {
        /// The manifest file.
        path: PathBuf,
        /// The key, e.g. `sequences[2].file` or `channels`.
        key: String,
        /// What is wrong.
        problem: String,
    },
    /// A store's array does not have the shape its manifest gives.
    #[error("{path}: array {key} has shape {got:?}, the manifest says {expected:?}")]
    StoreShape {
        /// The `.npz` file.
        path: PathBuf,
        /// The array's name.
        key: String,
        /// Its shape.
        got: Vec<usize>,
        /// The manifest's shape.
        expected: Vec<usize>,
    },
    /// The manifest's fields or the sequence files do not hash to the manifest's checksum.
    #[error("{path}: checksum: {changed} changed since the store was written (it hashes to {got}, the manifest says {expected}); the checksum covers the manifest and the sequence files: preprocess again")]
    Checksum {
        /// The manifest file.
        path: PathBuf,
        /// What changed: manifest fields by path (`sequences[0].split`), or the files' bytes.
        changed: String,
        /// The manifest's checksum.
        expected: String,
        /// The checksum of the files on disk.
        got: String,
    },
    /// A store written before its checksum covered its manifest (no `digests`): its splits,
    /// names and channels cannot be checked, so it is not used.
    #[error("{path}: checksum: this store was written by an older mshgnn whose checksum did not cover the manifest (no \"digests\"), so an edited split, name or channel would go unnoticed; run `mshgnn preprocess` (or delete the folder of a generated store) to write it again")]
    LegacyStore {
        /// The manifest file.
        path: PathBuf,
    },
    /// An existing store was made with other settings than the ones asked for.
    #[error("{path}: {key}: the store has {found}, asked for {wanted} (delete the folder or choose another one)")]
    StoreMismatch {
        /// The manifest file.
        path: PathBuf,
        /// The key that differs.
        key: String,
        /// What the store has.
        found: String,
        /// What was asked for.
        wanted: String,
    },
    /// Arguments given to a data function are inconsistent (a programming or usage error).
    #[error("{what}: {problem}")]
    Invalid {
        /// The argument or item.
        what: String,
        /// What is wrong.
        problem: String,
    },
}

impl DataError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, action: &'static str, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            action,
            source,
        }
    }
}
