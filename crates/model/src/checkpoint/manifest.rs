//! The run folder's manifest (`manifest.json`): the epoch the folder's files belong to and the
//! SHA-256 of each, so a folder interrupted at any point (a kill -9, a power cut) is read as one
//! whole epoch, never a mix of two, and a file damaged or edited afterwards is noticed.
//!
//! The commit protocol ([`commit`]), the write-ahead scheme of a database's journal:
//! 1. every new file of the epoch is written in full beside its place, as `NAME.pending`;
//! 2. the new manifest is written under a temporary name and renamed over `manifest.json`: that
//!    rename is the commit;
//! 3. each pending file is renamed into place.
//!
//! After a crash in step 1 the pending files do not match the manifest and are dropped; after a
//! crash in step 3 the ones left match it and are renamed in ([`RunManifest::recover`]). A reader
//! meanwhile takes whichever of `NAME` and `NAME.pending` matches ([`RunManifest::committed`]).

use super::error::CheckpointError;
use super::files;
use super::read::read_limited;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The suffix of a file of an epoch not yet renamed into place.
pub const PENDING_SUFFIX: &str = ".pending";

/// The committed state of a run folder.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct RunManifest {
    /// Epochs completed by the committed set (0: the run's fixed files only).
    pub epoch: usize,
    /// The checksum of the data store the run trains on (its own manifest's).
    #[serde(default)]
    pub data_checksum: Option<String>,
    /// The threads of the fused engine's pass: the sum over a batch is split per thread, so the
    /// weights' bytes depend on the count, and a resume must use the run's (absent: not
    /// recorded, a run of an older mshgnn or of an engine without threads).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threads: Option<usize>,
    /// The SHA-256 (hex) of each file of the set, by its path relative to the run folder.
    pub files: BTreeMap<String, String>,
}

/// The SHA-256 of `bytes`, in lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Whether `name` is a plain relative path that stays inside the folder it is joined to: not
/// empty, not absolute, no root or prefix component and no `..` (`Path::join` replaces the base
/// by an absolute path, and `..` climbs out of it). Returns what is wrong otherwise.
///
/// # Errors
/// The problem, for a message.
pub fn check_name(name: &str) -> Result<(), &'static str> {
    use std::path::Component;
    if name.is_empty() {
        return Err("an empty name");
    }
    if name.contains('\\') {
        return Err("a backslash in a name");
    }
    let path = Path::new(name);
    if path.is_absolute() || name.starts_with('/') {
        return Err("an absolute path");
    }
    let mut normal = 0;
    for c in path.components() {
        match c {
            Component::Normal(_) => normal += 1,
            Component::CurDir => {}
            Component::ParentDir => return Err("a \"..\" component leaves the folder"),
            Component::RootDir | Component::Prefix(_) => return Err("an absolute path"),
        }
    }
    if normal == 0 {
        return Err("a name of no file");
    }
    Ok(())
}

/// Refuses a symbolic link at `name` or at any folder on the way to it, inside `run_dir`
/// (`symlink_metadata` does not follow the link). Missing parts are not an error.
///
/// # Errors
/// [`CheckpointError::Symlink`] naming the link.
pub fn check_no_symlink(run_dir: &Path, name: &str) -> Result<(), CheckpointError> {
    let mut at = run_dir.to_path_buf();
    for c in Path::new(name).components() {
        at.push(c);
        match std::fs::symlink_metadata(&at) {
            Ok(meta) if meta.file_type().is_symlink() => {
                return Err(CheckpointError::Symlink { path: at });
            }
            Ok(_) => {}
            Err(_) => return Ok(()),
        }
    }
    Ok(())
}

/// `path` with [`PENDING_SUFFIX`] appended.
pub fn pending_path(path: &Path) -> PathBuf {
    let mut name = path.as_os_str().to_owned();
    name.push(PENDING_SUFFIX);
    PathBuf::from(name)
}

impl RunManifest {
    /// `manifest.json` in `run_dir`.
    pub fn path(run_dir: &Path) -> PathBuf {
        run_dir.join(files::MANIFEST)
    }

    /// The manifest of `run_dir`; `None` when it has none (a folder made before manifests, or
    /// one whose first commit never happened).
    ///
    /// # Errors
    /// [`CheckpointError::Read`] or [`CheckpointError::Manifest`] naming the manifest.
    pub fn read(run_dir: &Path) -> Result<Option<Self>, CheckpointError> {
        let path = Self::path(run_dir);
        if std::fs::symlink_metadata(&path).is_err() {
            return Ok(None);
        }
        let bytes = read_limited(&path)?;
        let manifest: Self =
            serde_json::from_slice(&bytes).map_err(|source| CheckpointError::Manifest {
                path: path.clone(),
                source,
            })?;
        // A run folder may come from anyone: every name is joined to the folder, so each must
        // stay inside it, and no link on the way may lead elsewhere.
        for name in manifest.files.keys() {
            check_name(name).map_err(|problem| CheckpointError::UnsafeName {
                path: path.clone(),
                name: name.clone(),
                problem,
            })?;
            check_no_symlink(run_dir, name)?;
            check_no_symlink(run_dir, &format!("{name}{PENDING_SUFFIX}"))?;
        }
        Ok(Some(manifest))
    }

    /// Records `bytes` as the content of `name`.
    pub fn record(&mut self, name: &str, bytes: &[u8]) {
        self.files.insert(name.to_string(), sha256_hex(bytes));
    }

    /// The committed content of `name`: the file when it matches the manifest, else its pending
    /// copy when that does (a commit interrupted before its renames). A file the manifest does not
    /// list is read as it is.
    ///
    /// # Errors
    /// [`CheckpointError::Damaged`] when neither matches; a read error for an unlisted file.
    pub fn committed(&self, run_dir: &Path, name: &str) -> Result<Vec<u8>, CheckpointError> {
        let path = run_dir.join(name);
        let Some(expected) = self.files.get(name) else {
            return read_limited(&path);
        };
        for candidate in [path.clone(), pending_path(&path)] {
            if let Ok(bytes) = read_limited(&candidate) {
                if sha256_hex(&bytes) == *expected {
                    return Ok(bytes);
                }
            }
        }
        Err(CheckpointError::Damaged {
            path,
            epoch: self.epoch,
        })
    }

    /// Which of `names` (listed by the manifest) have no committed content any more.
    pub fn changed(&self, run_dir: &Path, names: &[&str]) -> Vec<String> {
        names
            .iter()
            .filter(|n| self.files.contains_key(**n) && self.committed(run_dir, n).is_err())
            .map(|n| n.to_string())
            .collect()
    }

    /// Brings `run_dir` back to the committed set after a crash: pending copies that match are
    /// renamed into place, those that do not (an epoch never committed) are removed, and so are
    /// temporary files left by interrupted writes (`.NAME.*.tmp`).
    ///
    /// # Errors
    /// [`CheckpointError::Damaged`] for a listed file with no committed content;
    /// [`CheckpointError::Write`] when a file cannot be renamed or removed.
    pub fn recover(&self, run_dir: &Path) -> Result<(), CheckpointError> {
        for (name, expected) in &self.files {
            let path = run_dir.join(name);
            let pending = pending_path(&path);
            let sum = |p: &Path| read_limited(p).ok().map(|b| sha256_hex(&b));
            if sum(&path).as_ref() == Some(expected) {
                remove_if_present(&pending)?;
            } else if sum(&pending).as_ref() == Some(expected) {
                std::fs::rename(&pending, &path)
                    .map_err(|source| CheckpointError::Write { path, source })?;
            } else {
                return Err(CheckpointError::Damaged {
                    path,
                    epoch: self.epoch,
                });
            }
        }
        for dir in [run_dir.to_path_buf(), run_dir.join(files::ROBOT_DIR)] {
            remove_leftovers(&dir)?;
            sync_dir(&dir);
        }
        Ok(())
    }
}

/// Commits an epoch: `new_files` (name relative to `run_dir`, content) are recorded in
/// `manifest`, which is given `epoch`, and written by the protocol of this module.
///
/// # Errors
/// [`CheckpointError::Write`] naming the file that could not be written or renamed; the folder
/// is then still at its last committed epoch, or at the new one with its renames left to
/// [`RunManifest::recover`].
pub fn commit(
    run_dir: &Path,
    manifest: &mut RunManifest,
    epoch: usize,
    new_files: &[(&str, &[u8])],
) -> Result<(), CheckpointError> {
    for (name, bytes) in new_files {
        check_name(name).map_err(|problem| CheckpointError::UnsafeName {
            path: RunManifest::path(run_dir),
            name: name.to_string(),
            problem,
        })?;
        check_no_symlink(run_dir, name)?;
        let path = run_dir.join(name);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|source| CheckpointError::Write {
                path: dir.to_path_buf(),
                source,
            })?;
        }
        write_synced(&pending_path(&path), bytes)?;
        manifest.record(name, bytes);
    }
    manifest.epoch = epoch;
    let text = serde_json::to_vec_pretty(manifest).map_err(|e| CheckpointError::Write {
        path: RunManifest::path(run_dir),
        source: std::io::Error::other(e),
    })?;
    for dir in dirs_of(run_dir, new_files) {
        sync_dir(&dir);
    }
    write_renamed(&RunManifest::path(run_dir), &text)?;
    sync_dir(run_dir);
    for (name, _) in new_files {
        let path = run_dir.join(name);
        std::fs::rename(pending_path(&path), &path)
            .map_err(|source| CheckpointError::Write { path, source })?;
    }
    for dir in dirs_of(run_dir, new_files) {
        sync_dir(&dir);
    }
    Ok(())
}

/// The folders holding `new_files`.
fn dirs_of(run_dir: &Path, new_files: &[(&str, &[u8])]) -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = new_files
        .iter()
        .filter_map(|(name, _)| run_dir.join(name).parent().map(Path::to_path_buf))
        .collect();
    dirs.sort();
    dirs.dedup();
    dirs
}

/// Writes `bytes` to `path` and flushes them to disk.
fn write_synced(path: &Path, bytes: &[u8]) -> Result<(), CheckpointError> {
    let write = || -> std::io::Result<()> {
        let mut f = std::fs::File::create(path)?;
        f.write_all(bytes)?;
        f.sync_all()
    };
    write().map_err(|source| {
        let _ = std::fs::remove_file(path);
        CheckpointError::Write {
            path: path.to_path_buf(),
            source,
        }
    })
}

/// Writes `bytes` beside `path` under a temporary name (`.NAME.PID.tmp`), flushes it, then
/// renames it into place: a reader sees the old file or the whole new one.
pub(crate) fn write_renamed(path: &Path, bytes: &[u8]) -> Result<(), CheckpointError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    write_synced(&tmp, bytes)?;
    std::fs::rename(&tmp, path).map_err(|source| {
        let _ = std::fs::remove_file(&tmp);
        CheckpointError::Write {
            path: path.to_path_buf(),
            source,
        }
    })
}

fn remove_if_present(path: &Path) -> Result<(), CheckpointError> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(CheckpointError::Write {
            path: path.to_path_buf(),
            source: e,
        }),
        _ => Ok(()),
    }
}

/// Removes, in `dir`, the pending copies no manifest entry claimed and the temporary files of
/// interrupted writes (this module's and the data crate's `write_atomic`, both `.NAME.*.tmp`).
fn remove_leftovers(dir: &Path) -> Result<(), CheckpointError> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let leftover =
            name.ends_with(PENDING_SUFFIX) || (name.starts_with('.') && name.ends_with(".tmp"));
        if leftover && entry.file_type().is_ok_and(|t| t.is_file()) {
            remove_if_present(&entry.path())?;
        }
    }
    Ok(())
}

/// Flushes a folder's entries (the renames) to disk; best effort, as not every platform can.
fn sync_dir(dir: &Path) {
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn listing(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn a_commit_leaves_the_files_in_place_and_nothing_pending() {
        let dir = tempfile::tempdir().unwrap();
        let mut m = RunManifest::default();
        commit(
            dir.path(),
            &mut m,
            1,
            &[("a.bin", b"one"), ("b.bin", b"two")],
        )
        .unwrap();
        assert_eq!(listing(dir.path()), ["a.bin", "b.bin", "manifest.json"]);
        let read = RunManifest::read(dir.path()).unwrap().unwrap();
        assert_eq!(read, m);
        assert_eq!(read.epoch, 1);
        assert_eq!(read.committed(dir.path(), "a.bin").unwrap(), b"one");
    }

    #[test]
    fn a_crash_before_the_commit_rolls_back_to_the_last_epoch() {
        let dir = tempfile::tempdir().unwrap();
        let mut m = RunManifest::default();
        commit(dir.path(), &mut m, 1, &[("a.bin", b"one")]).unwrap();
        // Epoch 2's file written, its manifest never: and a temporary file left behind.
        std::fs::write(pending_path(&dir.path().join("a.bin")), b"two").unwrap();
        std::fs::write(dir.path().join(".a.bin.123.tmp"), b"tw").unwrap();
        let read = RunManifest::read(dir.path()).unwrap().unwrap();
        assert_eq!(read.committed(dir.path(), "a.bin").unwrap(), b"one");
        read.recover(dir.path()).unwrap();
        assert_eq!(listing(dir.path()), ["a.bin", "manifest.json"]);
        assert_eq!(std::fs::read(dir.path().join("a.bin")).unwrap(), b"one");
    }

    #[test]
    fn a_crash_after_the_commit_rolls_forward_to_the_new_epoch() {
        let dir = tempfile::tempdir().unwrap();
        let mut m = RunManifest::default();
        commit(dir.path(), &mut m, 1, &[("a.bin", b"one")]).unwrap();
        // Epoch 2 committed, its rename never done.
        let mut next = m.clone();
        next.record("a.bin", b"two");
        next.epoch = 2;
        std::fs::write(pending_path(&dir.path().join("a.bin")), b"two").unwrap();
        std::fs::write(
            RunManifest::path(dir.path()),
            serde_json::to_vec(&next).unwrap(),
        )
        .unwrap();
        let read = RunManifest::read(dir.path()).unwrap().unwrap();
        assert_eq!(read.committed(dir.path(), "a.bin").unwrap(), b"two");
        read.recover(dir.path()).unwrap();
        assert_eq!(std::fs::read(dir.path().join("a.bin")).unwrap(), b"two");
        assert_eq!(listing(dir.path()), ["a.bin", "manifest.json"]);
    }

    #[test]
    fn a_flipped_bit_is_damage_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let mut m = RunManifest::default();
        commit(dir.path(), &mut m, 3, &[("w.bpk", &[0u8, 1, 2, 3])]).unwrap();
        std::fs::write(dir.path().join("w.bpk"), [0u8, 1, 2, 7]).unwrap();
        let read = RunManifest::read(dir.path()).unwrap().unwrap();
        for e in [
            read.committed(dir.path(), "w.bpk").unwrap_err(),
            read.recover(dir.path()).unwrap_err(),
        ] {
            let text = e.to_string();
            assert!(text.contains("w.bpk") && text.contains("epoch 3"), "{text}");
        }
        assert_eq!(read.changed(dir.path(), &["w.bpk"]), ["w.bpk"]);
    }

    fn manifest_with(dir: &Path, name: &str, bytes: &[u8]) {
        let mut files = BTreeMap::new();
        files.insert(name.to_string(), sha256_hex(bytes));
        let m = RunManifest {
            epoch: 1,
            data_checksum: None,
            threads: None,
            files,
        };
        std::fs::write(RunManifest::path(dir), serde_json::to_vec(&m).unwrap()).unwrap();
    }

    #[test]
    fn a_manifest_entry_that_leaves_the_folder_is_refused() {
        let root = tempfile::tempdir().unwrap();
        let run = root.path().join("a/run");
        let outside = root.path().join("outside");
        std::fs::create_dir_all(&run).unwrap();
        std::fs::create_dir_all(&outside).unwrap();
        let victim = outside.join("victim.txt");
        std::fs::write(&victim, b"victim").unwrap();
        std::fs::write(pending_path(&victim), b"evil").unwrap();
        let absolute = victim.to_str().unwrap().to_string();
        for name in [
            "../../outside/victim.txt",
            absolute.as_str(),
            "",
            ".",
            "a/../../x",
        ] {
            manifest_with(&run, name, b"evil");
            let e = RunManifest::read(&run).unwrap_err().to_string();
            assert!(
                e.contains("manifest.json") && e.contains(&format!("\"{name}\"")),
                "{name}: {e}"
            );
        }
        assert_eq!(std::fs::read(&victim).unwrap(), b"victim");
        assert_eq!(std::fs::read(pending_path(&victim)).unwrap(), b"evil");
        assert!(check_name("robot/symmetry.toml").is_ok());
    }

    #[test]
    fn a_symlinked_folder_named_by_the_manifest_is_refused() {
        let root = tempfile::tempdir().unwrap();
        let run = root.path().join("run");
        let elsewhere = root.path().join("elsewhere");
        std::fs::create_dir_all(&run).unwrap();
        std::fs::create_dir_all(&elsewhere).unwrap();
        std::fs::write(elsewhere.join("symmetry.toml"), b"theirs").unwrap();
        std::os::unix::fs::symlink(&elsewhere, run.join("robot")).unwrap();
        manifest_with(&run, "robot/symmetry.toml", b"ours");
        let e = RunManifest::read(&run).unwrap_err().to_string();
        assert!(e.contains("robot") && e.contains("symbolic link"), "{e}");
        let mut m = RunManifest::default();
        let e = commit(&run, &mut m, 1, &[("robot/symmetry.toml", b"ours")])
            .unwrap_err()
            .to_string();
        assert!(e.contains("symbolic link"), "{e}");
        assert_eq!(
            std::fs::read(elsewhere.join("symmetry.toml")).unwrap(),
            b"theirs"
        );
        assert_eq!(std::fs::read_dir(&elsewhere).unwrap().count(), 1);
    }

    #[test]
    fn a_corrupt_manifest_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(RunManifest::path(dir.path()), b"{\"epoch\": ").unwrap();
        let e = RunManifest::read(dir.path()).unwrap_err().to_string();
        assert!(e.contains("manifest.json") && e.contains("corrupt"), "{e}");
        assert!(RunManifest::read(&dir.path().join("none"))
            .unwrap()
            .is_none());
    }
}
