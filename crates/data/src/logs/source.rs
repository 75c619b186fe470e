//! Reads byte ranges of a log file, each checked against the file's length before any buffer is
//! allocated, so a length field that points past the end is an error and never an allocation.

use super::error::LogError;
use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

/// An open log file and its length.
pub(crate) struct Source {
    pub path: PathBuf,
    pub file: File,
    pub len: u64,
}

impl Source {
    /// Opens `path`, refusing what is not a regular file (a folder, a pipe, a device).
    pub fn open(path: &Path) -> Result<Self, LogError> {
        let file = File::open(path).map_err(|e| LogError::io(path, "cannot open", e))?;
        let meta = file
            .metadata()
            .map_err(|e| LogError::io(path, "cannot read", e))?;
        if !meta.is_file() {
            return Err(LogError::io(
                path,
                "cannot read",
                std::io::Error::other("not a regular file; give the path of a bag or MCAP file"),
            ));
        }
        Ok(Self {
            path: path.to_path_buf(),
            file,
            len: meta.len(),
        })
    }

    /// Another handle on the same file, for an independent pass over it.
    pub fn reopen(&self) -> Result<Self, LogError> {
        Self::open(&self.path)
    }

    /// The bytes left after `offset`.
    pub fn remaining(&self, offset: u64) -> u64 {
        self.len.saturating_sub(offset)
    }

    /// Fails unless `len` bytes are in the file from `offset`, naming `what`.
    pub fn check_range(&self, offset: u64, len: u64, what: &str) -> Result<(), LogError> {
        if len > self.remaining(offset) {
            return Err(LogError::corrupt(
                &self.path,
                offset,
                format!(
                    "{what} of {len} bytes runs past the end of the file ({} bytes left): the file is truncated or the length is corrupt",
                    self.remaining(offset)
                ),
            ));
        }
        Ok(())
    }

    /// Reads exactly `buf.len()` bytes from `offset`, after [`Self::check_range`].
    pub fn read_into(&mut self, offset: u64, buf: &mut [u8], what: &str) -> Result<(), LogError> {
        self.check_range(offset, buf.len() as u64, what)?;
        self.file
            .seek(SeekFrom::Start(offset))
            .and_then(|_| self.file.read_exact(buf))
            .map_err(|e| LogError::io(&self.path, "cannot read", e))
    }

    /// Reads `len` bytes from `offset` into a new buffer, after checking the range and `limit`.
    pub fn read_vec(
        &mut self,
        offset: u64,
        len: u64,
        limit: u64,
        what: &str,
    ) -> Result<Vec<u8>, LogError> {
        check_limit(&self.path, offset, len, limit, what)?;
        self.check_range(offset, len, what)?;
        let mut buf = vec![0; usize::try_from(len).unwrap_or(usize::MAX)];
        self.read_into(offset, &mut buf, what)?;
        Ok(buf)
    }
}

/// Fails when `len` is over `limit`.
pub(crate) fn check_limit(
    path: &Path,
    offset: u64,
    len: u64,
    limit: u64,
    what: &str,
) -> Result<(), LogError> {
    if len > limit {
        return Err(LogError::TooLarge {
            path: path.to_path_buf(),
            offset,
            what: what.to_string(),
            len,
            limit,
        });
    }
    Ok(())
}
