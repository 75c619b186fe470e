//! The writers' temporary file beside the target, renamed into place when the log is finished.

use super::error::LogError;
use std::path::{Path, PathBuf};

/// The writers' temporary file beside the target and its rename into place.
pub(crate) struct AtomicFile {
    pub target: PathBuf,
    pub tmp: PathBuf,
}

impl AtomicFile {
    pub fn create(target: &Path) -> Result<(Self, std::fs::File), LogError> {
        // The same rule as every other output: nothing but a regular file is replaced, and a
        // missing folder is the caller's to make.
        crate::fsutil::check_output_path(target).map_err(|e| LogError::Write {
            path: target.to_path_buf(),
            what: e.to_string(),
        })?;
        let tmp = crate::fsutil::temp_beside(target);
        let file =
            std::fs::File::create(&tmp).map_err(|e| LogError::io(&tmp, "cannot create", e))?;
        Ok((
            Self {
                target: target.to_path_buf(),
                tmp,
            },
            file,
        ))
    }

    /// Flushes `file` to disk and renames the temporary file onto the target.
    pub fn commit(&self, file: &std::fs::File) -> Result<(), LogError> {
        file.sync_all()
            .map_err(|e| LogError::io(&self.tmp, "cannot flush to disk", e))?;
        std::fs::rename(&self.tmp, &self.target)
            .map_err(|e| LogError::io(&self.target, "cannot rename into place", e))?;
        crate::fsutil::sync_dir(crate::fsutil::parent_of(&self.target));
        Ok(())
    }

    /// Removes the temporary file (a writer dropped or failed before `finish`).
    pub fn discard(&self) {
        let _ = std::fs::remove_file(&self.tmp);
    }
}
