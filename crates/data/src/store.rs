//! The preprocessed store: a folder with `manifest.json` and one `.npz` per sequence holding
//! `inputs` (f32 `[N, W]`) and `targets` (f32 `[N, T]`). This is the contract with the training
//! code; see the manifest fields below.
//!
//! Writing is crash-safe: the old `manifest.json` is removed first, every `.npz` is written under a
//! temporary name and renamed into place, and the new manifest is written (atomically) last, so a
//! folder with a manifest always holds a complete store. Loading checks every shape against the
//! manifest, every value for NaN/inf, and the checksum.

use super::error::DataError;
use super::formats::{Format, TargetKind};
use super::fsutil::{self, MAX_DATA_FILE_BYTES, MAX_MANIFEST_BYTES};
use ndarray::{Array2, ArrayView2};
use ndarray_npy::{NpzWriter, ReadNpyExt};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::{BTreeMap, HashSet};
use std::io::{Cursor, Read};
use std::path::{Path, PathBuf};

/// The manifest file's name inside a store.
pub const MANIFEST: &str = "manifest.json";

/// One input channel: a run of columns of `inputs`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Channel {
    /// `imu_acc`, `imu_omega`, `q`, `dq`, `tau`, `p` or `v`.
    pub name: String,
    /// First column.
    pub offset: usize,
    /// Number of columns.
    pub columns: usize,
}

/// What the target columns are.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Targets {
    /// The task.
    pub kind: TargetKind,
    /// Number of columns `T`.
    pub columns: usize,
    /// One name per column.
    pub names: Vec<String>,
    /// Names of the columns of each sequence file's `vertical` array, empty when the files have
    /// none. For `quadsdk-grf` it is one column per foot (robot foot order): the z component of the
    /// force as recorded, in the world frame and not rotated, which is the reference's 1-D label
    /// (it takes `F[..., [2, 5, 8, 11]]`), while the 3-D `targets` are in the base frame
    /// (`docs/reference.md#data-formats`). A store written before this field existed reads as
    /// empty.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub vertical: Vec<String>,
}

/// One sequence's entry in the manifest.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SequenceEntry {
    /// Sequence name (file stem of the raw file, or `train`/`val`/`test`).
    pub name: String,
    /// `NAME.npz`, inside the store folder.
    pub file: String,
    /// Rows `N`.
    pub samples: usize,
    /// The raw file it came from (or `generated`).
    pub source: String,
    /// `train`, `val`, `test`, or `null` when the training configuration decides.
    pub split: Option<String>,
}

/// How a generated store was made (recorded so a later use can check it).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Generator {
    /// Samples drawn (before the test set's orbit extension).
    pub samples: usize,
    /// RNG seed.
    pub seed: u64,
    /// Group whose orbit extends the test set.
    pub group: String,
}

/// `manifest.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The raw format.
    pub format: Format,
    /// The robot, by name or path as given.
    pub robot: String,
    /// Sample rate; `null` for `generated-com`.
    pub rate_hz: Option<f64>,
    /// Input channels, in column order.
    pub channels: Vec<Channel>,
    /// `W`, the sum of the channels' columns.
    pub inputs_width: usize,
    /// The targets.
    pub targets: Targets,
    /// The sequences, in order.
    pub sequences: Vec<SequenceEntry>,
    /// Hex SHA-256 over every other field of the manifest (a canonical serialisation, see
    /// [`manifest_digests`]) and the sequence files' bytes in `sequences` order: editing a split,
    /// a name or a channel changes it as much as editing an array does.
    pub checksum: String,
    /// For generated stores: how.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generator: Option<Generator>,
    /// A short digest of each field of the manifest (`sequences[0].split`, `channels[2].name`,
    /// ...) and of the sequence files (`files`), so that a store whose checksum no longer
    /// matches can say what changed. Empty in a store written before the checksum covered the
    /// manifest; such a store is refused ([`load_store`]).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub digests: BTreeMap<String, String>,
}

impl Manifest {
    /// The channel named `name`.
    pub fn channel(&self, name: &str) -> Option<&Channel> {
        self.channels.iter().find(|c| c.name == name)
    }

    /// Total rows over all sequences.
    pub fn total_samples(&self) -> usize {
        self.sequences.iter().map(|s| s.samples).sum()
    }
}

/// Everything in a manifest that is not per sequence (what [`write_store`] is given).
#[derive(Debug, Clone, PartialEq)]
pub struct StoreHeader {
    /// The raw format.
    pub format: Format,
    /// The robot, by name or path as given.
    pub robot: String,
    /// Sample rate, `None` for generated data.
    pub rate_hz: Option<f64>,
    /// Input channels, in column order (offsets contiguous from 0).
    pub channels: Vec<Channel>,
    /// The targets.
    pub targets: Targets,
    /// For generated stores.
    pub generator: Option<Generator>,
    /// The raw file of each sequence, in the same order as the sequences; empty means all
    /// `generated`.
    pub sources: Vec<String>,
}

impl StoreHeader {
    /// `W`.
    pub fn inputs_width(&self) -> usize {
        self.channels.iter().map(|c| c.columns).sum()
    }
}

/// One sequence's data, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Sequence {
    /// Sequence name.
    pub name: String,
    /// `[samples, W]`.
    pub inputs: Vec<f32>,
    /// `[samples, T]`.
    pub targets: Vec<f32>,
    /// Rows.
    pub samples: usize,
    /// `train`, `val`, `test` or `None`.
    pub split: Option<String>,
    /// `[samples, V]` where `V` is the number of [`Targets::vertical`] names (empty when none).
    pub vertical: Vec<f32>,
}

/// Builds the channel list from `(name, columns)` in order.
pub fn channels(list: &[(&str, usize)]) -> Vec<Channel> {
    let mut offset = 0;
    list.iter()
        .map(|&(name, columns)| {
            let c = Channel {
                name: name.to_string(),
                offset,
                columns,
            };
            offset += columns;
            c
        })
        .collect()
}

/// Whether `name` is a plain file name (no folder, not hidden, no odd characters).
fn plain_file_name(name: &str) -> bool {
    !name.is_empty()
        && !name.starts_with('.')
        && !name.contains(['/', '\\', '\0'])
        && name != MANIFEST
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The bytes of an uncompressed `.npz` holding 2-D arrays `(key, rows, cols, row-major data)` of
/// one element type (f32 for stores, f64 for `solo-com.npz`). Deterministic: fixed zip timestamps.
pub fn npz_bytes<T: ndarray_npy::WritableElement>(
    path: &Path,
    arrays: &[(&str, usize, usize, &[T])],
) -> Result<Vec<u8>, DataError> {
    let mut npz = npz_writer(
        arrays
            .iter()
            .map(|a| a.1 * a.2 * std::mem::size_of::<T>())
            .sum(),
    );
    for &(key, rows, cols, data) in arrays {
        let npz_error = |problem: String| DataError::Npz {
            path: path.to_path_buf(),
            key: key.to_string(),
            problem,
        };
        let view =
            ArrayView2::from_shape((rows, cols), data).map_err(|e| npz_error(e.to_string()))?;
        npz.add_array(key, &view)
            .map_err(|e| npz_error(e.to_string()))?;
    }
    finish_npz(path, npz)
}

fn npz_writer(payload: usize) -> NpzWriter<Cursor<Vec<u8>>> {
    let options = npz_options(payload);
    NpzWriter::new_with_options(Cursor::new(Vec::with_capacity(payload + 1024)), options)
}

fn finish_npz(path: &Path, npz: NpzWriter<Cursor<Vec<u8>>>) -> Result<Vec<u8>, DataError> {
    npz.finish()
        .map(Cursor::into_inner)
        .map_err(|e| DataError::Npz {
            path: path.to_path_buf(),
            key: "*".into(),
            problem: e.to_string(),
        })
}

/// Reads a 2-D array `key` of one element type (f32 or f64) from npz `bytes`.
///
/// The `.npy` header's shape is checked against the bytes stored before anything is allocated:
/// `ndarray-npy` allocates the shape's length first, so a header claiming a huge shape would
/// otherwise end the process on a failed allocation instead of giving an error.
pub fn read_npz<T: ndarray_npy::ReadableElement>(
    path: &Path,
    bytes: &[u8],
    key: &str,
) -> Result<Array2<T>, DataError> {
    let npy = npz_entry(path, bytes, key)?;
    decode_npy::<T, ndarray::Ix2>(path, key, &npy)
}

/// The names of the arrays in npz `bytes` (their entries' names without `.npy`), in archive
/// order.
///
/// # Errors
/// [`DataError::Npz`] (key `*`) when `bytes` is not a zip archive.
pub fn npz_keys(path: &Path, bytes: &[u8]) -> Result<Vec<String>, DataError> {
    let zip = zip::ZipArchive::new(Cursor::new(bytes)).map_err(|e| DataError::Npz {
        path: path.to_path_buf(),
        key: "*".into(),
        problem: format!("not a readable .npz file: {e}"),
    })?;
    Ok(zip
        .file_names()
        .filter_map(|n| n.strip_suffix(".npy"))
        .map(String::from)
        .collect())
}

/// The `.npy` bytes of array `key` in npz `bytes` (stored or deflated), the entry's claimed size
/// checked against the archive's before reading.
///
/// # Errors
/// [`DataError::Npz`] naming the key: not an archive, no such entry, an entry that claims more
/// bytes than the archive holds or cannot be inflated.
pub fn npz_entry(path: &Path, bytes: &[u8], key: &str) -> Result<Vec<u8>, DataError> {
    let npz_error = |key: &str, problem: String| DataError::Npz {
        path: path.to_path_buf(),
        key: key.to_string(),
        problem,
    };
    let mut zip = zip::ZipArchive::new(Cursor::new(bytes))
        .map_err(|e| npz_error("*", format!("not a readable .npz file: {e}")))?;
    let mut entry = zip
        .by_name(&format!("{key}.npy"))
        .map_err(|e| npz_error(key, e.to_string()))?;
    let size = entry.size();
    // A deflated entry (`numpy.savez_compressed`) inflates past its own size, but deflate's
    // ratio is at most about 1032:1 (zlib.net, "zlib Technical Details").
    if size > (bytes.len() as u64).saturating_mul(1032) {
        return Err(npz_error(
            key,
            format!(
                "its entry claims {size} bytes, more than the {} of the whole archive can hold",
                bytes.len()
            ),
        ));
    }
    let mut npy = Vec::new();
    (&mut entry)
        .take(size)
        .read_to_end(&mut npy)
        .map_err(|e| npz_error(key, e.to_string()))?;
    Ok(npy)
}

/// Decodes `.npy` bytes as an array of element type `T` and dimension `D` (`IxDyn` for any).
///
/// The header's shape is checked against the bytes stored before anything is allocated:
/// `ndarray-npy` allocates the shape's length first, so a header claiming a huge shape would
/// otherwise end the process on a failed allocation instead of giving an error.
///
/// # Errors
/// [`DataError::Npz`] naming the key: a bad header, a shape beyond the data, another element
/// type or dimension.
pub fn decode_npy<T: ndarray_npy::ReadableElement, D: ndarray::Dimension>(
    path: &Path,
    key: &str,
    npy: &[u8],
) -> Result<ndarray::Array<T, D>, DataError> {
    let npz_error = |problem: String| DataError::Npz {
        path: path.to_path_buf(),
        key: key.to_string(),
        problem,
    };
    let mut cursor = Cursor::new(npy);
    let header = ndarray_npy::npy::header::Header::from_reader(&mut cursor)
        .map_err(|e| npz_error(e.to_string()))?;
    let stored = npy.len() as u64 - cursor.position();
    let needed = header
        .shape
        .iter()
        .try_fold(1u64, |acc, &d| acc.checked_mul(d as u64))
        .and_then(|n| n.checked_mul(std::mem::size_of::<T>() as u64));
    if needed.is_none_or(|n| n > stored) {
        return Err(npz_error(format!(
            "its header claims shape {:?}, more values than the {stored} data bytes stored",
            header.shape
        )));
    }
    ndarray::Array::<T, D>::read_npy(Cursor::new(npy)).map_err(|e| npz_error(e.to_string()))
}

fn invalid(what: impl Into<String>, problem: impl Into<String>) -> DataError {
    DataError::Invalid {
        what: what.into(),
        problem: problem.into(),
    }
}

/// Checks a header on its own: contiguous channels, one name per target column; returns `W`.
fn check_header(header: &StoreHeader) -> Result<usize, DataError> {
    let width = header.inputs_width();
    let mut offset = 0;
    for c in &header.channels {
        if c.offset != offset {
            return Err(invalid(
                format!("channel {}", c.name),
                format!(
                    "offset {} where {offset} was expected (channels are contiguous)",
                    c.offset
                ),
            ));
        }
        offset += c.columns;
    }
    if header.targets.names.len() != header.targets.columns {
        return Err(invalid(
            "targets",
            format!(
                "{} names for {} columns",
                header.targets.names.len(),
                header.targets.columns
            ),
        ));
    }
    Ok(width)
}

/// Writes the manifest of a store whose sequence files are in place (`entries`, their bytes fed
/// to `hasher` in order), then removes the files of the old store (`old_files`) that neither the
/// new manifest nor `keep` names.
fn commit_manifest(
    dir: &Path,
    header: &StoreHeader,
    width: usize,
    entries: Vec<SequenceEntry>,
    hasher: Sha256,
    keep: &[&str],
    old_files: Vec<String>,
) -> Result<Manifest, DataError> {
    let manifest_path = dir.join(MANIFEST);
    let mut manifest = Manifest {
        format: header.format,
        robot: header.robot.clone(),
        rate_hz: header.rate_hz,
        channels: header.channels.clone(),
        inputs_width: width,
        targets: header.targets.clone(),
        sequences: entries,
        checksum: String::new(),
        generator: header.generator.clone(),
        digests: BTreeMap::new(),
    };
    manifest.digests = manifest_digests(&manifest, &hex(&hasher.finalize()))?;
    manifest.checksum = checksum_of(&manifest.digests);
    let mut json =
        serde_json::to_vec_pretty(&manifest).map_err(|e| invalid("manifest", e.to_string()))?;
    json.push(b'\n');
    fsutil::sync_dir(dir);
    fsutil::write_atomic(&manifest_path, &json)?;
    fsutil::sync_dir(dir);
    for file in old_files {
        let kept =
            manifest.sequences.iter().any(|s| s.file == file) || keep.contains(&file.as_str());
        if !kept && plain_file_name(&file) {
            let _ = std::fs::remove_file(dir.join(&file));
        }
    }
    Ok(manifest)
}

/// The sequence files the store in `dir` names (none when it has no readable manifest).
fn old_store_files(dir: &Path) -> Vec<String> {
    fsutil::read_input_file(&dir.join(MANIFEST), MAX_MANIFEST_BYTES)
        .ok()
        .and_then(|b| serde_json::from_slice::<Manifest>(&b).ok())
        .map(|m| m.sequences.into_iter().map(|s| s.file).collect())
        .unwrap_or_default()
}

/// Removes `dir`'s manifest, so that the folder is no store until the new manifest is written.
fn remove_manifest(dir: &Path) -> Result<(), DataError> {
    let manifest_path = dir.join(MANIFEST);
    match std::fs::remove_file(&manifest_path) {
        Ok(()) => {
            fsutil::sync_dir(dir);
            Ok(())
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(DataError::io(
            &manifest_path,
            "cannot remove the old manifest",
            e,
        )),
    }
}

/// Writes a store into `dir` (created if needed); see [`write_store_with`].
pub fn write_store(
    dir: &Path,
    header: &StoreHeader,
    sequences: &[Sequence],
) -> Result<Manifest, DataError> {
    write_store_with(dir, header, sequences, &[])
}

/// Writes a store into `dir`, plus `extra` files (name, bytes) that are not sequences (e.g. the
/// Solo set's `solo-com.npz`), and returns its manifest.
///
/// Order: the old manifest is removed, the `.npz` files are written (each atomically), the new
/// manifest last; sequence files of the old manifest that the new one does not list are removed
/// afterwards. Files in `dir` that no manifest names are left alone.
pub fn write_store_with(
    dir: &Path,
    header: &StoreHeader,
    sequences: &[Sequence],
    extra: &[(String, Vec<u8>)],
) -> Result<Manifest, DataError> {
    let width = check_header(header)?;
    if !header.sources.is_empty() && header.sources.len() != sequences.len() {
        return Err(invalid(
            "sources",
            format!(
                "{} sources for {} sequences",
                header.sources.len(),
                sequences.len()
            ),
        ));
    }
    let mut names = HashSet::new();
    for s in sequences {
        let file = format!("{}.npz", s.name);
        if !plain_file_name(&file) {
            return Err(invalid(
                format!("sequence \"{}\"", s.name),
                "its name must make a plain file name (no folders, not starting with '.')",
            ));
        }
        if !names.insert(file) {
            return Err(invalid(
                format!("sequence \"{}\"", s.name),
                "two sequences have this name (rename one of the raw files)",
            ));
        }
        let n_vertical = header.targets.vertical.len();
        if s.vertical.len() != s.samples * n_vertical {
            return Err(invalid(
                format!("sequence \"{}\"", s.name),
                format!(
                    "{} vertical-label values for {} samples of {n_vertical} columns",
                    s.vertical.len(),
                    s.samples
                ),
            ));
        }
        if s.inputs.len() != s.samples * width
            || s.targets.len() != s.samples * header.targets.columns
        {
            return Err(invalid(
                format!("sequence \"{}\"", s.name),
                format!(
                    "{} input and {} target values for {} samples of width {width} and {}",
                    s.inputs.len(),
                    s.targets.len(),
                    s.samples,
                    header.targets.columns
                ),
            ));
        }
    }
    for (name, _) in extra {
        if !plain_file_name(name) || names.contains(name) {
            return Err(invalid(
                format!("extra file \"{name}\""),
                "not a plain file name, or the name of a sequence file",
            ));
        }
    }

    check_store_folder(dir)?;
    std::fs::create_dir_all(dir).map_err(|e| DataError::io(dir, "cannot create folder", e))?;
    // The old store's files, to tidy up afterwards; then invalidate it before touching anything.
    let old_files = old_store_files(dir);
    remove_manifest(dir)?;

    let mut hasher = Sha256::new();
    let mut entries = Vec::with_capacity(sequences.len());
    for (i, s) in sequences.iter().enumerate() {
        let file = format!("{}.npz", s.name);
        let path = dir.join(&file);
        let mut arrays = vec![
            ("inputs", s.samples, width, &s.inputs[..]),
            ("targets", s.samples, header.targets.columns, &s.targets[..]),
        ];
        if !header.targets.vertical.is_empty() {
            arrays.push((
                "vertical",
                s.samples,
                header.targets.vertical.len(),
                &s.vertical[..],
            ));
        }
        let bytes = npz_bytes(&path, &arrays)?;
        hasher.update(&bytes);
        fsutil::write_atomic(&path, &bytes)?;
        entries.push(SequenceEntry {
            name: s.name.clone(),
            file,
            samples: s.samples,
            source: header
                .sources
                .get(i)
                .cloned()
                .unwrap_or_else(|| "generated".into()),
            split: s.split.clone(),
        });
    }
    for (name, bytes) in extra {
        fsutil::write_atomic(&dir.join(name), bytes)?;
    }
    let keep: Vec<&str> = extra.iter().map(|(n, _)| n.as_str()).collect();
    commit_manifest(dir, header, width, entries, hasher, &keep, old_files)
}

/// Whether a file in a store folder without a manifest can be a leftover of an interrupted
/// [`write_store_with`] (which removes the manifest first): a sequence file or a temporary file.
fn store_leftover(name: &str) -> bool {
    name.ends_with(".npz") || (name.starts_with('.') && name.ends_with(".tmp"))
}

/// Refuses to write a store into a folder that exists and is something else: a file, or a folder
/// holding files but no store manifest (e.g. `/etc`, or a home folder given by mistake), whose
/// files a rewrite would mix with or replace. A new folder, an empty one, one with a store's
/// `manifest.json`, and one holding only an interrupted write's `.npz` and temporary files are
/// written into.
///
/// # Errors
/// [`DataError::NotAStore`] naming the folder and what it holds.
pub fn check_store_folder(dir: &Path) -> Result<(), DataError> {
    let refuse = |problem: String| DataError::NotAStore {
        path: dir.to_path_buf(),
        problem,
    };
    let meta = match std::fs::metadata(dir) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(DataError::io(dir, "cannot inspect folder", e)),
    };
    if !meta.is_dir() {
        return Err(refuse(
            "exists and is not a folder; a store is written into a folder".into(),
        ));
    }
    let manifest_path = dir.join(MANIFEST);
    if manifest_path.exists() {
        let bytes = fsutil::read_input_file(&manifest_path, MAX_MANIFEST_BYTES)?;
        return match serde_json::from_slice::<Manifest>(&bytes) {
            Ok(_) => Ok(()),
            Err(e) => Err(refuse(format!(
                "holds a {MANIFEST} that is not a store manifest ({e}); refusing to write a store into it (choose a new or empty folder)"
            ))),
        };
    }
    let entries =
        std::fs::read_dir(dir).map_err(|e| DataError::io(dir, "cannot list folder", e))?;
    for entry in entries {
        let entry = entry.map_err(|e| DataError::io(dir, "cannot list folder", e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let is_file = entry.file_type().map(|t| t.is_file()).unwrap_or(false);
        if !(is_file && store_leftover(&name)) {
            return Err(refuse(format!(
                "exists and holds {name:?} but no store {MANIFEST}: it is not a store this tool made; refusing to write into it (choose a new or empty folder)"
            )));
        }
    }
    Ok(())
}

/// Reads and checks `dir/manifest.json` only (no sequence files).
pub fn read_manifest(dir: &Path) -> Result<Manifest, DataError> {
    let path = dir.join(MANIFEST);
    let bytes = match fsutil::read_input_file(&path, MAX_MANIFEST_BYTES) {
        Ok(b) => b,
        Err(DataError::Io { source, .. }) if source.kind() == std::io::ErrorKind::NotFound => {
            return Err(DataError::Manifest {
                path,
                key: "manifest.json".into(),
                problem:
                    "missing: this folder is not a preprocessed store (run `mshgnn preprocess`)"
                        .into(),
            })
        }
        Err(e) => return Err(e),
    };
    parse_manifest(&path, &bytes)
}

/// Parses and checks the bytes of a `manifest.json`; `path` is only used in messages.
pub fn parse_manifest(path: &Path, bytes: &[u8]) -> Result<Manifest, DataError> {
    let path = path.to_path_buf();
    let manifest: Manifest = serde_json::from_slice(bytes).map_err(|e| DataError::Manifest {
        path: path.clone(),
        key: "json".into(),
        problem: e.to_string(),
    })?;
    validate_manifest(&path, &manifest)?;
    Ok(manifest)
}

fn validate_manifest(path: &Path, m: &Manifest) -> Result<(), DataError> {
    let err = |key: String, problem: String| DataError::Manifest {
        path: path.to_path_buf(),
        key,
        problem,
    };
    let mut offset = 0;
    for (i, c) in m.channels.iter().enumerate() {
        if c.offset != offset {
            return Err(err(
                format!("channels[{i}].offset"),
                format!(
                    "{} where {offset} was expected (channels are contiguous)",
                    c.offset
                ),
            ));
        }
        offset += c.columns;
    }
    if offset != m.inputs_width {
        return Err(err(
            "inputs_width".into(),
            format!("{} but the channels have {offset} columns", m.inputs_width),
        ));
    }
    if m.targets.names.len() != m.targets.columns {
        return Err(err(
            "targets.names".into(),
            format!(
                "{} names for {} columns",
                m.targets.names.len(),
                m.targets.columns
            ),
        ));
    }
    let mut files = HashSet::new();
    for (i, s) in m.sequences.iter().enumerate() {
        if !plain_file_name(&s.file) {
            return Err(err(
                format!("sequences[{i}].file"),
                format!("\"{}\" is not a plain file name inside the store", s.file),
            ));
        }
        if !files.insert(s.file.as_str()) {
            return Err(err(
                format!("sequences[{i}].file"),
                format!("\"{}\" is listed twice", s.file),
            ));
        }
        if let Some(split) = &s.split {
            if !["train", "val", "test"].contains(&split.as_str()) {
                return Err(err(
                    format!("sequences[{i}].split"),
                    format!("\"{split}\" (expected train, val, test or null)"),
                ));
            }
        }
    }
    Ok(())
}

fn read_file(path: &Path) -> Result<Vec<u8>, DataError> {
    fsutil::read_input_file(path, MAX_DATA_FILE_BYTES)
}

/// The digest key of the sequence files' bytes in [`Manifest::digests`].
const FILES_DIGEST: &str = "files";

/// Hex SHA-256 of the store's sequence files' bytes as they are on disk, in `sequences` order.
pub fn files_checksum(dir: &Path, manifest: &Manifest) -> Result<String, DataError> {
    let mut hasher = Sha256::new();
    let mut buf = vec![0u8; 1 << 20];
    for s in &manifest.sequences {
        let path = dir.join(&s.file);
        let mut f = fsutil::open_input_file(&path, MAX_DATA_FILE_BYTES)?;
        let mut read = 0u64;
        loop {
            let n = f
                .read(&mut buf)
                .map_err(|e| DataError::io(&path, "cannot read", e))?;
            if n == 0 {
                break;
            }
            read += n as u64;
            fsutil::check_read_length(&path, read, MAX_DATA_FILE_BYTES)?;
            hasher.update(&buf[..n]);
        }
    }
    Ok(hex(&hasher.finalize()))
}

/// The digests a manifest with these fields and sequence files hashing to `files` has: one per
/// leaf of the manifest's JSON form (without `checksum` and `digests`), keyed by its path
/// (`sequences[1].split`), each the first 16 hex digits of SHA-256 over the path and the leaf's
/// JSON text; plus `files`. serde_json writes a value the same way each time (fields in
/// declaration order, floats in their shortest round-trip form), so the digests are canonical.
pub fn manifest_digests(
    manifest: &Manifest,
    files: &str,
) -> Result<BTreeMap<String, String>, DataError> {
    let mut value =
        serde_json::to_value(manifest).map_err(|e| invalid("manifest", e.to_string()))?;
    if let serde_json::Value::Object(map) = &mut value {
        map.remove("checksum");
        map.remove("digests");
    }
    let mut out = BTreeMap::new();
    flatten_digests(String::new(), &value, &mut out);
    out.insert(FILES_DIGEST.to_string(), files.to_string());
    Ok(out)
}

fn flatten_digests(path: String, value: &serde_json::Value, out: &mut BTreeMap<String, String>) {
    use serde_json::Value;
    match value {
        Value::Object(map) if !map.is_empty() => {
            for (k, v) in map {
                let key = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                flatten_digests(key, v, out);
            }
        }
        Value::Array(items) if !items.is_empty() => {
            for (i, v) in items.iter().enumerate() {
                flatten_digests(format!("{path}[{i}]"), v, out);
            }
        }
        leaf => {
            let mut h = Sha256::new();
            h.update(path.as_bytes());
            h.update([0u8]);
            h.update(leaf.to_string().as_bytes());
            out.insert(path, hex(&h.finalize()[..8]));
        }
    }
}

/// The checksum over a manifest's digests: SHA-256 of each `key=digest` line in key order.
fn checksum_of(digests: &BTreeMap<String, String>) -> String {
    let mut h = Sha256::new();
    h.update(b"mshgnn-store-checksum-2\n");
    for (k, v) in digests {
        h.update(k.as_bytes());
        h.update(b"=");
        h.update(v.as_bytes());
        h.update(b"\n");
    }
    hex(&h.finalize())
}

/// The checksum and digests `manifest` must have for the files in `dir` as they are; writing
/// them into the manifest re-signs it (what a deliberate edit of a store takes).
pub fn sign_manifest(dir: &Path, manifest: &mut Manifest) -> Result<(), DataError> {
    let files = files_checksum(dir, manifest)?;
    manifest.digests = manifest_digests(manifest, &files)?;
    manifest.checksum = checksum_of(&manifest.digests);
    Ok(())
}

/// Checks that the manifest and the sequence files are those the store was written with: the
/// checksum covers every field of the manifest and the files' bytes.
///
/// # Errors
/// [`DataError::LegacyStore`] for a store written before the checksum covered the manifest,
/// [`DataError::Checksum`] naming the fields (or `files`) that changed.
pub fn verify_store(dir: &Path, manifest: &Manifest) -> Result<(), DataError> {
    let path = dir.join(MANIFEST);
    if manifest.digests.is_empty() {
        return Err(DataError::LegacyStore { path });
    }
    let files = files_checksum(dir, manifest)?;
    let now = manifest_digests(manifest, &files)?;
    let got = checksum_of(&now);
    if got == manifest.checksum && now == manifest.digests {
        return Ok(());
    }
    let keys: std::collections::BTreeSet<&String> =
        now.keys().chain(manifest.digests.keys()).collect();
    let changed: Vec<String> = keys
        .into_iter()
        .filter(|k| now.get(*k) != manifest.digests.get(*k))
        .map(|k| match k.as_str() {
            FILES_DIGEST => "the sequence files' bytes".to_string(),
            _ if !now.contains_key(k) => format!("{k} (removed)"),
            _ => k.clone(),
        })
        .collect();
    let changed = if changed.is_empty() {
        "the checksum or the digests themselves".to_string()
    } else {
        changed.join(", ")
    };
    Err(DataError::Checksum {
        path,
        changed,
        expected: manifest.checksum.clone(),
        got,
    })
}

/// Loads a store: the manifest, then the checksum of the manifest and the sequence files
/// ([`verify_store`]), then every sequence with its shapes checked against the manifest and its
/// values checked for NaN/inf.
pub fn load_store(dir: &Path) -> Result<(Manifest, Vec<Sequence>), DataError> {
    let manifest = read_manifest(dir)?;
    verify_store(dir, &manifest)?;
    let mut sequences = Vec::with_capacity(manifest.sequences.len());
    for entry in &manifest.sequences {
        let path = dir.join(&entry.file);
        let bytes = read_file(&path)?;
        let inputs = read_checked(
            &path,
            &bytes,
            "inputs",
            [entry.samples, manifest.inputs_width],
        )?;
        let targets = read_checked(
            &path,
            &bytes,
            "targets",
            [entry.samples, manifest.targets.columns],
        )?;
        let vertical = if manifest.targets.vertical.is_empty() {
            Vec::new()
        } else {
            read_checked(
                &path,
                &bytes,
                "vertical",
                [entry.samples, manifest.targets.vertical.len()],
            )?
        };
        sequences.push(Sequence {
            name: entry.name.clone(),
            inputs,
            targets,
            samples: entry.samples,
            split: entry.split.clone(),
            vertical,
        });
    }
    Ok((manifest, sequences))
}

fn read_checked(
    path: &Path,
    bytes: &[u8],
    key: &str,
    expected: [usize; 2],
) -> Result<Vec<f32>, DataError> {
    let a = read_npz::<f32>(path, bytes, key)?;
    let shape = a.shape().to_vec();
    if shape != expected {
        return Err(DataError::StoreShape {
            path: path.to_path_buf(),
            key: key.to_string(),
            got: shape,
            expected: expected.to_vec(),
        });
    }
    let values: Vec<f32> = if a.is_standard_layout() {
        a.into_raw_vec_and_offset().0
    } else {
        a.iter().copied().collect()
    };
    super::mat::check_finite_values(path, key, expected[1], values.iter().map(|&v| f64::from(v)))?;
    Ok(values)
}

/// Where a store's manifest is.
pub fn manifest_path(dir: &Path) -> PathBuf {
    dir.join(MANIFEST)
}

/// One array of a sequence being written: its rows as raw little-endian f32 in a temporary file.
struct Part {
    key: &'static str,
    cols: usize,
    path: PathBuf,
    file: std::io::BufWriter<std::fs::File>,
}

/// A sequence being written by a [`StoreWriter`].
struct Pending {
    name: String,
    source: String,
    samples: usize,
    parts: Vec<Part>,
}

/// A store written a sequence at a time, each sequence a row block at a time, holding none of
/// the rows in memory: the rows of each array go to a temporary file, which becomes the
/// sequence's `.npz` (the same bytes [`write_store`] writes) when the sequence ends; nothing of the
/// old store in the folder is touched until [`StoreWriter::finish`], which removes the old
/// manifest, renames the new files into place and writes the new manifest last. Dropped without
/// `finish` (an error on the way), it removes its temporary files and leaves the folder as it was.
pub struct StoreWriter {
    dir: PathBuf,
    header: StoreHeader,
    width: usize,
    names: HashSet<String>,
    current: Option<Pending>,
    /// Finished sequences: their entries and their `.npz` under a temporary name.
    done: Vec<(SequenceEntry, PathBuf)>,
    hasher: Sha256,
    /// Whether this writer made the folder (removed again, if empty, when dropped unfinished).
    made_dir: bool,
    finished: bool,
}

impl StoreWriter {
    /// Starts a store in `dir` (created at the first sequence) with `header` (its `sources`
    /// unused: each sequence names its own).
    ///
    /// # Errors
    /// [`DataError::Invalid`] for an inconsistent header, [`DataError::NotAStore`] for a folder
    /// that holds something else.
    pub fn create(dir: &Path, header: StoreHeader) -> Result<Self, DataError> {
        let width = check_header(&header)?;
        check_store_folder(dir)?;
        Ok(Self {
            dir: dir.to_path_buf(),
            header,
            width,
            names: HashSet::new(),
            current: None,
            done: Vec::new(),
            hasher: Sha256::new(),
            made_dir: false,
            finished: false,
        })
    }

    fn make_dir(&mut self) -> Result<(), DataError> {
        if !self.dir.is_dir() {
            std::fs::create_dir_all(&self.dir)
                .map_err(|e| DataError::io(&self.dir, "cannot create folder", e))?;
            self.made_dir = true;
        }
        Ok(())
    }

    /// Starts sequence `name`, read from `source` (ending the one before, if any).
    ///
    /// # Errors
    /// [`DataError::Invalid`] for a name that is not a plain file name or is taken;
    /// [`DataError::Io`] when its temporary files cannot be created.
    pub fn begin(&mut self, name: &str, source: &str) -> Result<(), DataError> {
        self.end()?;
        let file = format!("{name}.npz");
        if !plain_file_name(&file) {
            return Err(invalid(
                format!("sequence \"{name}\""),
                "its name must make a plain file name (no folders, not starting with '.')",
            ));
        }
        if !self.names.insert(file) {
            return Err(invalid(
                format!("sequence \"{name}\""),
                "two sequences have this name (rename one of the raw files)",
            ));
        }
        self.make_dir()?;
        let mut arrays = vec![
            ("inputs", self.width),
            ("targets", self.header.targets.columns),
        ];
        if !self.header.targets.vertical.is_empty() {
            arrays.push(("vertical", self.header.targets.vertical.len()));
        }
        let mut parts = Vec::with_capacity(arrays.len());
        for (key, cols) in arrays {
            let path = fsutil::temp_beside(&self.dir.join(format!("{name}.{key}")));
            let file = std::fs::File::create(&path)
                .map_err(|e| DataError::io(&path, "cannot create", e))?;
            parts.push(Part {
                key,
                cols,
                path,
                file: std::io::BufWriter::with_capacity(1 << 20, file),
            });
        }
        self.current = Some(Pending {
            name: name.to_string(),
            source: source.to_string(),
            samples: 0,
            parts,
        });
        Ok(())
    }

    /// Appends rows to the current sequence: `inputs` `[n, W]`, `targets` `[n, T]`, `vertical`
    /// `[n, V]` (empty without vertical labels), row-major.
    ///
    /// # Errors
    /// [`DataError::Invalid`] with no sequence begun or for lengths that are not `n` rows of the
    /// header's widths; [`DataError::Io`] when the rows cannot be written.
    pub fn append(
        &mut self,
        inputs: &[f32],
        targets: &[f32],
        vertical: &[f32],
    ) -> Result<(), DataError> {
        let Some(seq) = self.current.as_mut() else {
            return Err(invalid(
                "store writer",
                "rows appended before a sequence began",
            ));
        };
        let n = inputs.len() / self.width.max(1);
        let blocks = [inputs, targets, vertical];
        for (part, rows) in seq.parts.iter().zip(blocks) {
            if rows.len() != n * part.cols {
                return Err(invalid(
                    format!("sequence \"{}\"", seq.name),
                    format!(
                        "{} {} values for {n} rows of {} columns",
                        rows.len(),
                        part.key,
                        part.cols
                    ),
                ));
            }
        }
        let mut bytes = Vec::new();
        for (part, rows) in seq.parts.iter_mut().zip(blocks) {
            bytes.clear();
            bytes.extend(rows.iter().flat_map(|x| x.to_le_bytes()));
            std::io::Write::write_all(&mut part.file, &bytes)
                .map_err(|e| DataError::io(&part.path, "cannot write", e))?;
        }
        seq.samples += n;
        Ok(())
    }

    /// The rows appended to the current sequence so far.
    pub fn samples(&self) -> usize {
        self.current.as_ref().map_or(0, |s| s.samples)
    }

    /// Drops the current sequence (e.g. a piece found too short after all), freeing its name.
    pub fn discard(&mut self) {
        if let Some(seq) = self.current.take() {
            self.names.remove(&format!("{}.npz", seq.name));
            for part in seq.parts {
                drop(part.file);
                let _ = std::fs::remove_file(&part.path);
            }
        }
    }

    /// Ends the current sequence (if any): its `.npz` is written under a temporary name from its
    /// rows' files, which are removed.
    ///
    /// # Errors
    /// [`DataError::Io`] or [`DataError::Npz`] when the archive cannot be written.
    pub fn end(&mut self) -> Result<(), DataError> {
        let Some(mut seq) = self.current.take() else {
            return Ok(());
        };
        for part in &mut seq.parts {
            if let Err(e) = std::io::Write::flush(&mut part.file) {
                let err = DataError::io(&part.path, "cannot write", e);
                self.current = Some(seq);
                self.discard();
                return Err(err);
            }
        }
        let file = format!("{}.npz", seq.name);
        let target = self.dir.join(&file);
        let tmp = fsutil::temp_beside(&target);
        let result = self.write_npz(&seq, &target, &tmp);
        for part in &seq.parts {
            let _ = std::fs::remove_file(&part.path);
        }
        if let Err(e) = result {
            let _ = std::fs::remove_file(&tmp);
            return Err(e);
        }
        self.done.push((
            SequenceEntry {
                name: seq.name.clone(),
                file,
                samples: seq.samples,
                source: seq.source.clone(),
                split: None,
            },
            tmp,
        ));
        Ok(())
    }

    /// Writes `seq`'s archive at `tmp` as [`npz_bytes`] lays it out (the same zip options, the
    /// same `.npy` headers), then hashes it.
    fn write_npz(&mut self, seq: &Pending, target: &Path, tmp: &Path) -> Result<(), DataError> {
        use ndarray_npy::npy::header::{Header, Layout};
        use ndarray_npy::WritableElement;
        use std::io::Write;
        let npz_error = |key: &str, problem: String| DataError::Npz {
            path: target.to_path_buf(),
            key: key.to_string(),
            problem,
        };
        let payload: usize = seq.parts.iter().map(|p| seq.samples * p.cols * 4).sum();
        let file =
            std::fs::File::create(tmp).map_err(|e| DataError::io(tmp, "cannot create", e))?;
        let mut zip = zip::ZipWriter::new(std::io::BufWriter::with_capacity(1 << 20, file));
        for part in &seq.parts {
            let mut raw = std::fs::File::open(&part.path)
                .map_err(|e| DataError::io(&part.path, "cannot reopen", e))?;
            zip.start_file(format!("{}.npy", part.key), npz_options(payload))
                .map_err(|e| npz_error(part.key, e.to_string()))?;
            Header {
                type_descriptor: f32::type_descriptor(),
                layout: Layout::Standard,
                shape: vec![seq.samples, part.cols],
            }
            .write(&mut zip)
            .map_err(|e| npz_error(part.key, e.to_string()))?;
            std::io::copy(&mut raw, &mut zip)
                .map_err(|e| DataError::io(&part.path, "cannot copy into the archive", e))?;
        }
        let mut out = zip.finish().map_err(|e| npz_error("*", e.to_string()))?;
        out.flush()
            .map_err(|e| DataError::io(tmp, "cannot write", e))?;
        let file = out
            .into_inner()
            .map_err(|e| DataError::io(tmp, "cannot write", e.into_error()))?;
        file.sync_all()
            .map_err(|e| DataError::io(tmp, "cannot flush to disk", e))?;
        let mut f = std::fs::File::open(tmp).map_err(|e| DataError::io(tmp, "cannot reopen", e))?;
        std::io::copy(&mut f, &mut self.hasher)
            .map_err(|e| DataError::io(tmp, "cannot read back", e))?;
        Ok(())
    }

    /// Ends the current sequence and commits the store: the old manifest is removed, the new
    /// `.npz` files renamed into place, the manifest written last, and the old store's files that
    /// the new one does not name removed.
    ///
    /// # Errors
    /// As [`write_store`].
    pub fn finish(mut self) -> Result<Manifest, DataError> {
        self.end()?;
        self.make_dir()?;
        self.finished = true;
        let old_files = old_store_files(&self.dir);
        remove_manifest(&self.dir)?;
        let done = std::mem::take(&mut self.done);
        let mut entries = Vec::with_capacity(done.len());
        let mut pending = done.into_iter();
        for (entry, tmp) in pending.by_ref() {
            let path = self.dir.join(&entry.file);
            if let Err(e) = std::fs::rename(&tmp, &path) {
                let _ = std::fs::remove_file(&tmp);
                for (_, rest) in pending {
                    let _ = std::fs::remove_file(rest);
                }
                return Err(DataError::io(&path, "cannot rename into place", e));
            }
            entries.push(entry);
        }
        let hasher = std::mem::take(&mut self.hasher);
        commit_manifest(
            &self.dir,
            &self.header,
            self.width,
            entries,
            hasher,
            &[],
            old_files,
        )
    }
}

impl Drop for StoreWriter {
    fn drop(&mut self) {
        self.discard();
        for (_, tmp) in self.done.drain(..) {
            let _ = std::fs::remove_file(tmp);
        }
        if self.made_dir && !self.finished {
            let _ = std::fs::remove_dir(&self.dir); // only if empty
        }
    }
}

/// The zip options of a store's `.npz` with `payload` data bytes.
fn npz_options(payload: usize) -> zip::write::SimpleFileOptions {
    zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Stored)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644)
        .large_file(payload as u64 >= u64::from(u32::MAX) / 2)
}
