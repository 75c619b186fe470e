//! A run folder: the name of every file in it and where it lies. Training writes these files
//! ([`crate::checkpointer`] the per-epoch ones), `eval`, `check-equivariance` and `--resume` read
//! them. The files the model crate's loader reads are named there
//! ([`mshgnn_model::checkpoint::files`]) and only re-exported here.

use crate::run_info::RunInfo;
use anyhow::{bail, Context, Result};
use mshgnn_model::checkpoint;
use std::fs::{File, TryLockError};
use std::path::{Path, PathBuf};

/// File names inside a run folder.
pub mod files {
    pub use mshgnn_model::checkpoint::files::{
        BEST, CONFIG, MANIFEST, ROBOT_DIR, ROBOT_SYMMETRY, ROBOT_SYMMETRY_PATH, ROBOT_URDF,
        ROBOT_URDF_PATH, STANDARDIZATION,
    };
    /// Traceability record ([`RunInfo`](crate::run_info::RunInfo)).
    pub const RUN: &str = "run.json";
    /// Per-epoch metrics.
    pub const METRICS: &str = "metrics.csv";
    /// Last weights.
    pub const LAST: &str = "last.bpk";
    /// Optimiser state of the last epoch.
    pub const LAST_OPTIM: &str = "last-optim.bpk";
    /// Progress of the last epoch ([`Progress`](crate::checkpointer::Progress)).
    pub const PROGRESS: &str = "last.json";
    /// Test results of both weights of a finished run.
    pub const RESULTS: &str = "results.json";
    /// Held locked by the `train` writing the folder.
    pub const LOCK: &str = ".lock";
}

/// A run folder.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunDir {
    root: PathBuf,
}

impl RunDir {
    /// The run folder at `root`.
    pub fn new(root: impl Into<PathBuf>) -> Self {
        Self { root: root.into() }
    }

    /// The run folder `out`, or `runs/NAME` by default; `name` is the `name` setting of
    /// `config`, checked as a folder name there.
    ///
    /// # Errors
    /// Without `out`, a name that is not one plain folder name (empty, `.`, `..`, with `/` or
    /// `\\`, absolute): joined to `runs/`, it would put the run elsewhere.
    pub fn for_experiment(out: Option<&Path>, name: &str, config: &Path) -> Result<Self> {
        if let Some(out) = out {
            return Ok(Self::new(out));
        }
        let problem = if name.is_empty() {
            Some("it is empty")
        } else if name == "." || name == ".." {
            Some("it is not a folder name")
        } else if name.contains('/') || name.contains('\\') {
            Some("it holds a / or \\")
        } else if Path::new(name).is_absolute() {
            Some("it is an absolute path")
        } else {
            None
        };
        if let Some(problem) = problem {
            bail!(
                "{}: name = {name:?} cannot name the run folder runs/NAME: {problem}; give a plain \
                 name such as \"my-run\" (or train --out DIR)",
                config.display()
            );
        }
        Ok(Self::new(PathBuf::from("runs").join(name)))
    }

    /// Refuses to train into a folder that holds something other than a run: a data store (its
    /// `manifest.json` is not a run's), or files of the user's with no run beside them. Checked
    /// before the folder is locked, so a refused folder gets no `.lock` either.
    pub fn check_target(&self) -> Result<()> {
        let Ok(meta) = std::fs::symlink_metadata(&self.root) else {
            return Ok(());
        };
        if !meta.is_dir() {
            bail!(
                "{}: not a folder; give --out a new or run folder",
                self.display()
            );
        }
        let manifest = self.manifest();
        if std::fs::symlink_metadata(&manifest).is_ok()
            && serde_json::from_slice::<checkpoint::RunManifest>(
                &std::fs::read(&manifest).unwrap_or_default(),
            )
            .is_err()
        {
            bail!(
                "{}: holds a {} that is not a run's (a data store?); give --out a new folder",
                self.display(),
                files::MANIFEST
            );
        }
        if self.config().exists() || self.has_run() {
            return Ok(());
        }
        let mut foreign: Vec<String> = std::fs::read_dir(&self.root)
            .with_context(|| format!("{}: cannot read the folder", self.display()))?
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| !is_run_file(n))
            .collect();
        if foreign.is_empty() {
            return Ok(());
        }
        foreign.sort();
        let more = foreign.len().saturating_sub(5);
        foreign.truncate(5);
        bail!(
            "{}: not empty and not a run folder (it holds {}{}); training would replace files \
             there: give --out a new or empty folder",
            self.display(),
            foreign.join(", "),
            if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            }
        )
    }

    /// The run folder of a checkpoint path (a run folder, or a weights file inside one), with the
    /// weights file it means.
    pub fn of_checkpoint(path: &Path) -> Result<(Self, PathBuf)> {
        let (root, weights) = checkpoint::locate(path)?;
        Ok((Self::new(root), weights))
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.root
    }

    /// The folder, for messages.
    pub fn display(&self) -> std::path::Display<'_> {
        self.root.display()
    }

    /// `config.toml`: the resolved experiment.
    pub fn config(&self) -> PathBuf {
        self.root.join(files::CONFIG)
    }

    /// `run.json`: the traceability record.
    pub fn run_info(&self) -> PathBuf {
        self.root.join(files::RUN)
    }

    /// `metrics.csv`: one row per epoch.
    pub fn metrics(&self) -> PathBuf {
        self.root.join(files::METRICS)
    }

    /// `best.bpk`: the weights of the best validation loss.
    pub fn best(&self) -> PathBuf {
        self.root.join(files::BEST)
    }

    /// `last.bpk`: the last epoch's weights.
    pub fn last(&self) -> PathBuf {
        self.root.join(files::LAST)
    }

    /// `last-optim.bpk`: the last epoch's optimiser state.
    pub fn last_optim(&self) -> PathBuf {
        self.root.join(files::LAST_OPTIM)
    }

    /// `last.json`: the last epoch's progress.
    pub fn progress(&self) -> PathBuf {
        self.root.join(files::PROGRESS)
    }

    /// `standardization.json`: the training set's standardisation.
    pub fn standardization(&self) -> PathBuf {
        self.root.join(files::STANDARDIZATION)
    }

    /// `robot/symmetry.toml`: the copy of the run's robot (absent in older runs).
    pub fn robot_copy(&self) -> PathBuf {
        checkpoint::robot_copy(&self.root)
    }

    /// `results.json`: the finished run's test results (best and last weights).
    pub fn results(&self) -> PathBuf {
        self.root.join(files::RESULTS)
    }

    /// `manifest.json`: the committed epoch and the checksum of each of its files.
    pub fn manifest(&self) -> PathBuf {
        self.root.join(files::MANIFEST)
    }

    /// Whether a run already lives here (it has a manifest, or last weights from before runs
    /// had one).
    pub fn has_run(&self) -> bool {
        self.manifest().exists() || self.last().exists()
    }

    /// Creates the folder and locks it for writing, for as long as the lock lives: a second
    /// `train` into it is refused instead of both writing one folder. The lock is the operating
    /// system's (`flock`), so a killed process leaves none behind.
    pub fn lock(&self) -> Result<RunLock> {
        std::fs::create_dir_all(&self.root)
            .with_context(|| format!("{}: cannot create the run folder", self.display()))?;
        let path = self.root.join(files::LOCK);
        let file = File::options()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&path)
            .with_context(|| format!("{}: cannot open the lock file", path.display()))?;
        match file.try_lock() {
            Ok(()) => Ok(RunLock { _file: file }),
            Err(TryLockError::WouldBlock) => bail!(
                "{}: another mshgnn train is writing this run folder; wait for it or give --out another folder",
                self.display()
            ),
            Err(TryLockError::Error(e)) => {
                Err(e).with_context(|| format!("{}: cannot lock", path.display()))
            }
        }
    }

    /// The traceability record, when there is a readable one.
    pub fn read_run_info(&self) -> Option<RunInfo> {
        std::fs::read_to_string(self.run_info())
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
    }
}

/// Whether `name` is one a run folder's own: its files, or what an earlier start killed before
/// its first commit leaves (the lock, pending and temporary copies, the robot folder).
fn is_run_file(name: &str) -> bool {
    use files::*;
    [
        CONFIG,
        RUN,
        METRICS,
        BEST,
        LAST,
        LAST_OPTIM,
        PROGRESS,
        RESULTS,
        LOCK,
        MANIFEST,
        STANDARDIZATION,
        ROBOT_DIR,
    ]
    .contains(&name)
        || name.ends_with(checkpoint::manifest::PENDING_SUFFIX)
        || (name.starts_with('.') && name.ends_with(".tmp"))
}

/// The lock of a run folder being written ([`RunDir::lock`]); released when dropped.
#[derive(Debug)]
pub struct RunLock {
    _file: File,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_file_has_its_name_in_the_folder() {
        let run = RunDir::new("r");
        let names: Vec<PathBuf> = vec![
            run.config(),
            run.run_info(),
            run.metrics(),
            run.best(),
            run.last(),
            run.last_optim(),
            run.progress(),
            run.standardization(),
            run.robot_copy(),
        ];
        let expected = [
            "r/config.toml",
            "r/run.json",
            "r/metrics.csv",
            "r/best.bpk",
            "r/last.bpk",
            "r/last-optim.bpk",
            "r/last.json",
            "r/standardization.json",
            "r/robot/symmetry.toml",
        ];
        for (p, e) in names.iter().zip(expected) {
            assert_eq!(p, Path::new(e));
        }
        assert_eq!(
            RunDir::for_experiment(None, "x", Path::new("e.toml"))
                .unwrap()
                .path(),
            Path::new("runs/x")
        );
    }

    #[test]
    fn an_experiment_name_that_is_not_a_folder_name_is_refused_naming_the_config() {
        for name in ["", ".", "..", "../escaped", "a/b", "a\\b", "/abs"] {
            let e = RunDir::for_experiment(None, name, Path::new("exp.toml"))
                .unwrap_err()
                .to_string();
            assert!(
                e.contains("exp.toml") && e.contains("name = "),
                "{name}: {e}"
            );
        }
    }

    #[test]
    fn a_non_empty_folder_that_is_not_a_run_is_refused_naming_what_is_there() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("notes.txt"), b"mine").unwrap();
        let e = RunDir::new(dir.path())
            .check_target()
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("notes.txt") && e.contains("not a run folder"),
            "{e}"
        );
        let store = tempfile::tempdir().unwrap();
        std::fs::write(store.path().join("manifest.json"), b"{\"sequences\": []}").unwrap();
        let e = RunDir::new(store.path())
            .check_target()
            .unwrap_err()
            .to_string();
        assert!(e.contains("data store"), "{e}");
        assert!(!store.path().join(".lock").exists());
        let empty = tempfile::tempdir().unwrap();
        assert!(RunDir::new(empty.path()).check_target().is_ok());
        assert!(RunDir::new(empty.path().join("new")).check_target().is_ok());
    }

    #[test]
    fn a_locked_run_folder_refuses_a_second_writer_until_released() {
        let dir = tempfile::tempdir().unwrap();
        let run = RunDir::new(dir.path().join("run"));
        let held = run.lock().unwrap();
        let e = run.lock().unwrap_err().to_string();
        assert!(e.contains("another mshgnn train"), "{e}");
        drop(held);
        assert!(run.lock().is_ok());
    }
}
