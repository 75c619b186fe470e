//! Reading a user-named file as text, within [`MAX_FILE_BYTES`].
//!
//! Both readers (URDF and symmetry file) come through here, so a FIFO (which blocks a reader
//! forever), a device such as `/dev/zero` (which never ends) or a directory is refused before it is
//! opened for reading, and a regular file is read no further than one byte past the limit.

use crate::error::{MorphologyError, Result};
use crate::limits::MAX_FILE_BYTES;
use std::fs::FileType;
use std::io::Read;
use std::path::Path;

/// The text of the regular file at `path`, refused when it is not a regular file, is larger than
/// [`MAX_FILE_BYTES`] or is not UTF-8.
pub(crate) fn read_text(path: &Path) -> Result<String> {
    let io = |source: std::io::Error| MorphologyError::Io {
        path: path.to_path_buf(),
        source,
    };
    // Symbolic links are followed: a link to a regular file is a regular file.
    let metadata = std::fs::metadata(path).map_err(io)?;
    check(path, metadata.file_type(), metadata.len())?;
    let file = std::fs::File::open(path).map_err(io)?;
    // The path may have been replaced between the two looks; the open file is what is read.
    let metadata = file.metadata().map_err(io)?;
    check(path, metadata.file_type(), metadata.len())?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(too_large(path));
    }
    String::from_utf8(bytes).map_err(|e| {
        io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        ))
    })
}

fn check(path: &Path, file_type: FileType, len: u64) -> Result<()> {
    if !file_type.is_file() {
        return Err(MorphologyError::NotAFile {
            path: path.to_path_buf(),
            kind: kind_name(file_type),
        });
    }
    if len > MAX_FILE_BYTES {
        return Err(too_large(path));
    }
    Ok(())
}

fn too_large(path: &Path) -> MorphologyError {
    MorphologyError::TooLarge {
        path: path.to_path_buf(),
        limit: MAX_FILE_BYTES,
    }
}

/// What a file that is not a regular file is, for the message.
fn kind_name(file_type: FileType) -> &'static str {
    if file_type.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_fifo() {
            return "a named pipe (FIFO)";
        }
        if file_type.is_char_device() {
            return "a character device";
        }
        if file_type.is_block_device() {
            return "a block device";
        }
        if file_type.is_socket() {
            return "a socket";
        }
    }
    "another kind of file"
}
