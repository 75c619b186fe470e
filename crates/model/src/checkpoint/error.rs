//! Why a run folder cannot be loaded, verified or written.

use super::files;
use crate::error::ModelError;
use burn::store::RecordError;
use mshgnn_morphology::MorphologyError;
use std::path::PathBuf;
use thiserror::Error;

/// Why a run folder cannot be loaded, or its robot copy written.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum CheckpointError {
    /// The path is neither a run folder nor a weights file.
    #[error("{}: no such checkpoint (give a run folder or a .bpk file)", path.display())]
    NotFound {
        /// The path given.
        path: PathBuf,
    },
    /// The folder has no `config.toml`.
    #[error("{}: not a run folder (no {})", dir.display(), files::CONFIG)]
    NotRunFolder {
        /// The folder.
        dir: PathBuf,
    },
    /// A file could not be read.
    #[error("{}: cannot read", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A file could not be written (the robot copy).
    #[error("{}: cannot write", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// `config.toml` has no valid `[model]` table.
    #[error("{}: no valid [model] table", path.display())]
    Config {
        /// The config file.
        path: PathBuf,
        /// The TOML error.
        #[source]
        source: toml::de::Error,
    },
    /// The run folder has no robot copy and no robot was given.
    #[error(
        "{}: no robot copy in the run folder (no {}/{}); the robot must be given",
        dir.display(),
        files::ROBOT_DIR,
        files::ROBOT_SYMMETRY
    )]
    NoRobot {
        /// The run folder.
        dir: PathBuf,
    },
    /// The robot (copy or original) could not be loaded, or its symmetry file could not be
    /// copied.
    #[error("{}: cannot load the robot", path.display())]
    Robot {
        /// Its symmetry file.
        path: PathBuf,
        /// Why.
        #[source]
        source: MorphologyError,
    },
    /// A symmetry file to copy is not valid TOML.
    #[error("{}: not a valid symmetry file", path.display())]
    SymmetrySyntax {
        /// The symmetry file.
        path: PathBuf,
        /// The TOML error.
        #[source]
        source: toml::de::Error,
    },
    /// A robot to copy was not loaded from a symmetry file.
    #[error("robot \"{name}\" has no symmetry file to copy")]
    NoSymmetryFile {
        /// The robot's name.
        name: String,
    },
    /// The model of `config.toml` does not fit the robot.
    #[error("{}: the model does not fit the robot", path.display())]
    Model {
        /// The config file.
        path: PathBuf,
        /// Why.
        #[source]
        source: ModelError,
    },
    /// The weights file is not a Burn record.
    #[error("{}: corrupt checkpoint", path.display())]
    CorruptWeights {
        /// The weights file.
        path: PathBuf,
        /// Burn's error.
        #[source]
        source: RecordError,
    },
    /// The weights do not fit the model the config describes.
    #[error("{}: the checkpoint does not fit the model in {}", path.display(), config.display())]
    WeightsMismatch {
        /// The weights file.
        path: PathBuf,
        /// The config file.
        config: PathBuf,
        /// Burn's error.
        #[source]
        source: RecordError,
    },
    /// `standardization.json` is not valid.
    #[error("{}: corrupt {}", path.display(), files::STANDARDIZATION)]
    Standardization {
        /// The file.
        path: PathBuf,
        /// The JSON error.
        #[source]
        source: serde_json::Error,
    },
    /// `manifest.json` is not a valid manifest.
    #[error("{}: corrupt run manifest", path.display())]
    Manifest {
        /// The manifest.
        path: PathBuf,
        /// The JSON error.
        #[source]
        source: serde_json::Error,
    },
    /// A file of the committed set matches neither the manifest nor a committed pending copy.
    #[error(
        "{}: does not match {} (epoch {epoch}) and no committed copy of it is left; the run folder \
         is damaged (a file edited, truncated or flipped after it was written)",
        path.display(),
        files::MANIFEST
    )]
    Damaged {
        /// The file.
        path: PathBuf,
        /// The epoch of the manifest.
        epoch: usize,
    },
    /// Files the run was trained with (its config, standardisation or robot copy) were edited
    /// after training: results computed with them would not be the run's.
    #[error(
        "{}: changed since training (checksums differ from {}): {}",
        dir.display(),
        files::MANIFEST,
        changed.join(", ")
    )]
    Changed {
        /// The run folder.
        dir: PathBuf,
        /// The changed files, relative to the run folder.
        changed: Vec<String>,
    },
    /// A file name in `manifest.json` that is not a plain relative path inside the run folder.
    #[error(
        "{}: the entry \"{name}\" is refused: {problem} (a run's manifest names files inside its \
         folder only)",
        path.display()
    )]
    UnsafeName {
        /// The manifest.
        path: PathBuf,
        /// The entry as written.
        name: String,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// A file or folder of the run folder is a symbolic link: it could point anywhere.
    #[error(
        "{}: a symbolic link inside a run folder is refused (it could lead outside the folder)",
        path.display()
    )]
    Symlink {
        /// The link.
        path: PathBuf,
    },
    /// The robot copy's symmetry file names a URDF outside `robot/`.
    #[error(
        "{}: urdf = \"{urdf}\" is refused: {problem} (the robot copy of a run folder is read \
         from its robot/ folder only)",
        path.display()
    )]
    UnsafeRobotCopy {
        /// The copy's symmetry file.
        path: PathBuf,
        /// Its `urdf` setting.
        urdf: String,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// The weights file is not one the run's manifest lists: weights from elsewhere, which the
    /// run's config and record do not describe.
    #[error(
        "{}: not one of this run's weights (no checksum for it in {}); weights copied from \
         another run are not this run's",
        path.display(),
        files::MANIFEST
    )]
    UnlistedWeights {
        /// The weights file.
        path: PathBuf,
    },
    /// The weights hold NaN or infinite values (a diverged training).
    #[error("{}: the weights hold NaN or infinite values", path.display())]
    NonFiniteWeights {
        /// The weights file.
        path: PathBuf,
    },
    /// A file is larger than any file of a run folder can be.
    #[error("{}: {size} bytes, more than the {max} a run folder's file may have", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size.
        size: u64,
        /// The limit ([`super::files::MAX_FILE_BYTES`]).
        max: u64,
    },
}
