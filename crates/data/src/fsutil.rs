//! Small file-system helpers: atomic file writes (temporary name beside the target, then rename),
//! used by the store, the `.mat` writer and the trainer's own result files; and the one way the
//! data layer reads a user's file ([`read_input_file`]): regular files only, with a size limit.

use super::error::DataError;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// A temporary path beside `path`, unique within this process and across processes.
pub(crate) fn temp_beside(path: &Path) -> PathBuf {
    let dir = parent_of(path);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    dir.join(format!(".{name}.{}-{n}.tmp", std::process::id()))
}

/// The folder holding `path` (`.` for a bare file name).
pub(crate) fn parent_of(path: &Path) -> &Path {
    path.parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Writes `bytes` to `path` atomically: a reader sees the old file or the whole new one, never a
/// half-written file.
///
/// The rename would replace whatever is at `path` by a regular file, so anything there that is
/// not a regular file (a symbolic link, a FIFO, a device, a folder) is refused rather than
/// replaced; and the folder is never created here: a caller writing into a folder of its own
/// creates it first, so a mistyped output folder is an error, not a new folder.
///
/// # Errors
/// [`DataError::Io`] naming `path` and what is there, the missing folder, the temporary file or
/// `path`; the temporary file is removed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), DataError> {
    check_output_path(path)?;
    let tmp = temp_beside(path);
    let result = (|| {
        let mut f =
            std::fs::File::create(&tmp).map_err(|e| DataError::io(&tmp, "cannot create", e))?;
        f.write_all(bytes)
            .map_err(|e| DataError::io(&tmp, "cannot write", e))?;
        f.sync_all()
            .map_err(|e| DataError::io(&tmp, "cannot flush to disk", e))?;
        std::fs::rename(&tmp, path).map_err(|e| DataError::io(path, "cannot rename into place", e))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Refuses an output path that a rename would not simply replace: something there that is not a
/// regular file, or a folder that does not exist.
///
/// # Errors
/// [`DataError::Io`] naming `path` (what is there) or its missing folder.
pub fn check_output_path(path: &Path) -> Result<(), DataError> {
    match std::fs::symlink_metadata(path) {
        Ok(meta) if !meta.file_type().is_file() => {
            return Err(DataError::io(
                path,
                "refusing to replace it",
                std::io::Error::other(format!("{}, not a regular file", kind_of(&meta))),
            ));
        }
        Ok(_) => return Ok(()),
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            return Err(DataError::io(path, "cannot inspect", e));
        }
        Err(_) => {}
    }
    let dir = parent_of(path);
    match std::fs::metadata(dir) {
        Ok(meta) if meta.is_dir() => Ok(()),
        Ok(_) => Err(DataError::io(
            dir,
            "cannot write into it",
            std::io::Error::other("not a folder"),
        )),
        Err(_) => Err(DataError::io(
            path,
            "cannot write",
            std::io::Error::other(format!(
                "folder {} does not exist; create it first",
                dir.display()
            )),
        )),
    }
}

/// What a non-regular file is, for messages.
fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_symlink() {
        return "a symbolic link";
    }
    if t.is_dir() {
        return "a folder";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_block_device() || t.is_char_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// Flushes a folder's entries to disk (best effort; not every platform supports it).
pub(crate) fn sync_dir(dir: &Path) {
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
}

/// The largest raw `.mat` or store `.npz` file read: 4 GiB. A Level 5 MAT file holds variables of
/// under 2 GB each (MathWorks, "MAT-File Versions"), and the data sets' sequences are far smaller;
/// the limit keeps a wrong path (a disk image, a growing log) from filling the memory.
pub const MAX_DATA_FILE_BYTES: u64 = 4 << 30;

/// The largest store `manifest.json` read: 64 MiB (a manifest lists one short entry per sequence).
pub const MAX_MANIFEST_BYTES: u64 = 64 << 20;

/// Opens a user-supplied file for reading, refusing what could hang or exhaust memory: anything
/// that is not a regular file (a folder; a FIFO, whose open blocks until a writer comes; a device
/// such as `/dev/zero`, which never ends) and files over `max_bytes` (from the metadata). The
/// reader returned stops one byte past `max_bytes`, against a file that grows while it is read;
/// [`read_input_file`] and the store's checksum read through it.
///
/// # Errors
/// [`DataError::InputFile`] naming the file and the limit, or [`DataError::Io`] when it cannot be
/// opened.
pub fn open_input_file(
    path: &Path,
    max_bytes: u64,
) -> Result<std::io::Take<std::fs::File>, DataError> {
    let meta = std::fs::metadata(path).map_err(|e| DataError::io(path, "cannot read", e))?;
    check_input_meta(path, &meta, max_bytes)?;
    let file = std::fs::File::open(path).map_err(|e| DataError::io(path, "cannot read", e))?;
    // The path may have been replaced between the two looks; trust the opened file's own.
    let opened = file
        .metadata()
        .map_err(|e| DataError::io(path, "cannot read", e))?;
    check_input_meta(path, &opened, max_bytes)?;
    Ok(file.take(max_bytes.saturating_add(1)))
}

/// Reads a user-supplied file whole through [`open_input_file`].
///
/// # Errors
/// As [`open_input_file`]; also when the file grew past `max_bytes` while it was read.
pub fn read_input_file(path: &Path, max_bytes: u64) -> Result<Vec<u8>, DataError> {
    let mut reader = open_input_file(path, max_bytes)?;
    let size = reader.get_ref().metadata().map(|m| m.len()).unwrap_or(0);
    let mut bytes = Vec::with_capacity(usize::try_from(size.min(max_bytes)).unwrap_or(0));
    reader
        .read_to_end(&mut bytes)
        .map_err(|e| DataError::io(path, "cannot read", e))?;
    check_read_length(path, bytes.len() as u64, max_bytes)?;
    Ok(bytes)
}

/// Fails when `read` bytes came through an [`open_input_file`] reader: more than `max_bytes`.
pub(crate) fn check_read_length(path: &Path, read: u64, max_bytes: u64) -> Result<(), DataError> {
    if read > max_bytes {
        return Err(too_large(
            path,
            &format!("more than {max_bytes}"),
            max_bytes,
        ));
    }
    Ok(())
}

fn check_input_meta(
    path: &Path,
    meta: &std::fs::Metadata,
    max_bytes: u64,
) -> Result<(), DataError> {
    if !meta.is_file() {
        return Err(not_regular_error(path, meta));
    }
    if meta.len() > max_bytes {
        return Err(too_large(path, &meta.len().to_string(), max_bytes));
    }
    Ok(())
}

fn too_large(path: &Path, size: &str, max_bytes: u64) -> DataError {
    DataError::InputFile {
        path: path.to_path_buf(),
        problem: format!(
            "{size} bytes, larger than the limit of {max_bytes} bytes ({}) for this kind of file",
            human_bytes(max_bytes)
        ),
    }
}

/// The error for a path that exists but is not a regular file.
pub(crate) fn not_regular_error(path: &Path, meta: &std::fs::Metadata) -> DataError {
    DataError::InputFile {
        path: path.to_path_buf(),
        problem: not_regular(meta),
    }
}

fn not_regular(meta: &std::fs::Metadata) -> String {
    let kind = if meta.is_dir() {
        "a folder"
    } else {
        "a pipe, socket or device"
    };
    format!("not a regular file ({kind}); give the path of a data file")
}

/// `n` bytes in binary units, for messages.
pub(crate) fn human_bytes(n: u64) -> String {
    const UNITS: [(&str, u64); 3] = [("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)];
    for (unit, size) in UNITS {
        if n >= size && n.is_multiple_of(size) {
            return format!("{} {unit}", n / size);
        }
    }
    format!("{n} bytes")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_over_the_limit_is_refused_naming_the_limit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big.bin");
        std::fs::write(&path, [7u8; 2048]).unwrap();
        let e = read_input_file(&path, 1024).unwrap_err().to_string();
        assert!(
            e.contains("big.bin: 2048 bytes, larger than the limit of 1024 bytes (1 KiB)"),
            "{e}"
        );
        assert_eq!(read_input_file(&path, 2048).unwrap().len(), 2048);
    }

    #[test]
    fn a_folder_is_not_read_as_a_file() {
        let dir = tempfile::tempdir().unwrap();
        let e = read_input_file(dir.path(), 1024).unwrap_err().to_string();
        assert!(e.contains("not a regular file (a folder)"), "{e}");
    }

    #[test]
    fn a_device_is_refused_before_reading() {
        // `/dev/zero` never ends: reading it whole would not return.
        let e = read_input_file(Path::new("/dev/zero"), 1024)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("/dev/zero: not a regular file (a pipe, socket or device)"),
            "{e}"
        );
    }

    #[test]
    fn an_output_onto_a_symlink_or_a_folder_is_refused_and_left_as_it_was() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("target.txt");
        std::fs::write(&target, b"keep").unwrap();
        let link = dir.path().join("link.txt");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        let e = write_atomic(&link, b"new").unwrap_err().to_string();
        assert!(
            e.contains("link.txt") && e.contains("a symbolic link"),
            "{e}"
        );
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read(&target).unwrap(), b"keep");
        let e = write_atomic(dir.path(), b"new").unwrap_err().to_string();
        assert!(e.contains("a folder"), "{e}");
    }

    #[test]
    fn an_output_into_a_missing_folder_is_refused_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("missing");
        let e = write_atomic(&missing.join("out.txt"), b"x")
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing") && e.contains("does not exist"), "{e}");
        assert!(!missing.exists());
        write_atomic(&dir.path().join("out.txt"), b"x").unwrap();
        write_atomic(&dir.path().join("out.txt"), b"y").unwrap();
        assert_eq!(std::fs::read(dir.path().join("out.txt")).unwrap(), b"y");
    }

    #[test]
    fn limits_print_in_binary_units() {
        assert_eq!(human_bytes(MAX_DATA_FILE_BYTES), "4 GiB");
        assert_eq!(human_bytes(MAX_MANIFEST_BYTES), "64 MiB");
        assert_eq!(human_bytes(1000), "1000 bytes");
    }
}
