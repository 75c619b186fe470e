//! Small file-system helpers: atomic file writes (temporary name beside the target, then rename),
//! used by the store, the `.mat` writer and the trainer's own result files.

use super::error::DataError;
use std::io::Write;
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
/// half-written file. Creates the folder if needed.
///
/// # Errors
/// [`DataError::Io`] naming the folder, the temporary file or `path`; the temporary file is removed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), DataError> {
    let dir = parent_of(path);
    std::fs::create_dir_all(dir).map_err(|e| DataError::io(dir, "cannot create folder", e))?;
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

/// Flushes a folder's entries to disk (best effort; not every platform supports it).
pub(crate) fn sync_dir(dir: &Path) {
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
}
