//! Paths that are not regular files, and files over the size limit, are refused by both readers
//! before they are read: neither blocks on a FIFO nor reads `/dev/zero` until memory runs out.

use mshgnn_morphology::limits::MAX_FILE_BYTES;
use mshgnn_morphology::{Description, MorphologyError, SymmetryFile};
use std::path::{Path, PathBuf};

/// A fresh folder for one test (tests run in parallel).
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mshgnn-limits-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Both readers' messages for `path`.
fn both_errors(path: &Path) -> [MorphologyError; 2] {
    [
        Description::from_file(path).unwrap_err(),
        SymmetryFile::from_file(path).unwrap_err(),
    ]
}

#[cfg(unix)]
#[test]
fn fifo_is_refused_by_both_readers_without_blocking() {
    let path = scratch("fifo").join("robot.urdf");
    let made = std::process::Command::new("mkfifo").arg(&path).status();
    if !matches!(made, Ok(s) if s.success()) {
        eprintln!("mkfifo not available; skipping");
        return;
    }
    for e in both_errors(&path) {
        let m = e.to_string();
        assert!(matches!(e, MorphologyError::NotAFile { .. }), "{m}");
        assert!(
            m.contains(path.to_str().unwrap()) && m.contains("named pipe (FIFO)"),
            "{m}"
        );
    }
}

#[cfg(unix)]
#[test]
fn dev_zero_is_refused_as_a_character_device() {
    let path = Path::new("/dev/zero");
    if !path.exists() {
        return;
    }
    for e in both_errors(path) {
        let m = e.to_string();
        assert!(
            m.contains("/dev/zero") && m.contains("a character device, not a regular file"),
            "{m}"
        );
    }
}

#[test]
fn directory_is_refused() {
    let dir = scratch("dir");
    for e in both_errors(&dir) {
        let m = e.to_string();
        assert!(m.contains("a directory, not a regular file"), "{m}");
    }
}

#[test]
fn file_one_byte_over_the_size_limit_is_refused() {
    let path = scratch("large").join("robot.urdf");
    // Sparse: no disk is written for the zeros.
    let file = std::fs::File::create(&path).unwrap();
    file.set_len(MAX_FILE_BYTES + 1).unwrap();
    for e in both_errors(&path) {
        let m = e.to_string();
        assert!(matches!(e, MorphologyError::TooLarge { .. }), "{m}");
        assert!(
            m.contains(&format!("larger than the {MAX_FILE_BYTES}-byte maximum")),
            "{m}"
        );
    }
}

#[test]
fn text_that_is_not_utf8_is_refused_with_the_offset() {
    let path = scratch("utf8").join("robot.urdf");
    std::fs::write(&path, b"<robot name=\"\xff\"/>").unwrap();
    for e in both_errors(&path) {
        let m = e.to_string();
        assert!(
            m.contains("not UTF-8 text (invalid byte at offset 13)"),
            "{m}"
        );
    }
}

#[test]
fn a_symbolic_link_to_a_regular_file_is_read() {
    let fixture = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/two_leg.urdf");
    let link = scratch("link").join("robot.urdf");
    #[cfg(unix)]
    std::os::unix::fs::symlink(&fixture, &link).unwrap();
    #[cfg(not(unix))]
    std::fs::copy(&fixture, &link).unwrap();
    let d = Description::from_file(&link).expect("a link to a regular file loads");
    assert_eq!(d.name, "two_leg");
}
