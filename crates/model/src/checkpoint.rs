//! Loading a trained run folder without the trainer: what a robot controller links to get a
//! [`FrozenNet`](crate::FrozenNet) from a training run (docs/architecture.md: a controller links `model`
//! alone).
//!
//! A run folder holds, among the trainer's other files, the ones this module reads:
//!
//! - `config.toml`: the resolved experiment; only its `[model]` table ([`ModelSpec`]) is read
//!   here, the rest belongs to the trainer;
//! - `best.bpk` (or any `.bpk` weights file given by path): Burn's record of the [`MsHgnn`];
//! - `standardization.json`: the training set's [`SavedStandardization`] (absent: none);
//! - `robot/symmetry.toml` and `robot/robot.urdf`: a copy of the robot the run was trained on
//!   ([`save_robot`] writes it), so the folder is self-contained. Run folders made before the
//!   copy existed need the robot from the caller ([`RobotSource::Given`]).
//!
//! ```no_run
//! use mshgnn_model::checkpoint::{load_checkpoint, RobotSource};
//! use mshgnn_model::Workspace;
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let device = mshgnn_model::backend::ndarray();
//! let c = load_checkpoint("runs/quickstart".as_ref(), RobotSource::RunFolder, &device)?;
//! let frozen = c.frozen()?;
//! let mut window = vec![0.0f32; frozen.window_len()];
//! if let Some(s) = &c.standardization.inputs {
//!     s.apply(&mut window);
//! }
//! let mut ws = Workspace::default();
//! let prediction = frozen.predict(&[&window], &mut ws)?;
//! assert_eq!(prediction.len(), frozen.n_out());
//! # Ok(())
//! # }
//! ```

use crate::error::ModelError;
use crate::frozen::FrozenNet;
use crate::model::MsHgnn;
use crate::network::Network;
use crate::spec::ModelSpec;
use crate::standardize::SavedStandardization;
use burn::module::Module;
use burn::store::{ModuleRecord, RecordError};
use burn::tensor::Device;
use mshgnn_morphology::{MorphologyError, Robot};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The names, inside a run folder, of the files this module reads and writes.
pub mod files {
    /// The resolved experiment (its `[model]` table is the [`ModelSpec`](crate::ModelSpec)).
    pub const CONFIG: &str = "config.toml";
    /// Best weights by validation loss (what a run folder given alone means).
    pub const BEST: &str = "best.bpk";
    /// Data standardisation.
    pub const STANDARDIZATION: &str = "standardization.json";
    /// The folder of the robot's copy.
    pub const ROBOT_DIR: &str = "robot";
    /// The copied symmetry file, inside [`ROBOT_DIR`].
    pub const ROBOT_SYMMETRY: &str = "symmetry.toml";
    /// The copied URDF, inside [`ROBOT_DIR`] (the copied symmetry file names it).
    pub const ROBOT_URDF: &str = "robot.urdf";
}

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
}

/// Where the robot of a run comes from.
#[derive(Debug, Clone, Copy)]
pub enum RobotSource<'a> {
    /// The run folder's copy (`robot/symmetry.toml`); [`CheckpointError::NoRobot`] without one.
    RunFolder,
    /// This robot (for run folders made before they carried a copy).
    Given(&'a Robot),
}

/// A loaded checkpoint.
#[derive(Debug)]
pub struct Checkpoint {
    /// The run folder.
    pub run_dir: PathBuf,
    /// The weights file.
    pub weights: PathBuf,
    /// The model spec of the run (`config.toml`'s `[model]`).
    pub spec: ModelSpec,
    /// The robot it was built on.
    pub robot: Robot,
    /// The assembled network.
    pub net: Network,
    /// The model with the checkpoint's weights (inference).
    pub model: MsHgnn,
    /// The training standardisation (none when the run saved none).
    pub standardization: SavedStandardization,
}

impl Checkpoint {
    /// The frozen inference path of the loaded model.
    ///
    /// # Errors
    ///
    /// As [`FrozenNet::new`].
    pub fn frozen(&self) -> Result<FrozenNet, ModelError> {
        FrozenNet::new(&self.model, &self.net.encoder)
    }
}

/// The part of `config.toml` this crate reads; the trainer's tables are ignored.
#[derive(Deserialize)]
struct RunConfig {
    model: ModelSpec,
}

/// The run folder and weights file of `path` (a run folder, meaning its best weights, or a weights
/// file inside one).
///
/// # Errors
///
/// [`CheckpointError::NotFound`] when `path` is neither.
pub fn locate(path: &Path) -> Result<(PathBuf, PathBuf), CheckpointError> {
    if path.is_dir() {
        Ok((path.to_path_buf(), path.join(files::BEST)))
    } else if path.is_file() {
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Ok((dir, path.to_path_buf()))
    } else {
        Err(CheckpointError::NotFound {
            path: path.to_path_buf(),
        })
    }
}

/// The model spec of the run in `run_dir` (`config.toml`'s `[model]`).
///
/// # Errors
///
/// [`CheckpointError::NotRunFolder`] without `config.toml`, [`CheckpointError::Read`] or
/// [`CheckpointError::Config`] when it cannot be read or has no valid `[model]`.
pub fn read_spec(run_dir: &Path) -> Result<ModelSpec, CheckpointError> {
    let path = run_dir.join(files::CONFIG);
    if !path.is_file() {
        return Err(CheckpointError::NotRunFolder {
            dir: run_dir.to_path_buf(),
        });
    }
    let text = read_text(&path)?;
    let config: RunConfig =
        toml::from_str(&text).map_err(|source| CheckpointError::Config { path, source })?;
    Ok(config.model)
}

/// The robot copy's symmetry file in `run_dir` (it may not exist).
pub fn robot_copy(run_dir: &Path) -> PathBuf {
    run_dir.join(files::ROBOT_DIR).join(files::ROBOT_SYMMETRY)
}

/// Loads `path` (a run folder, meaning its best weights, or a weights file inside one) onto
/// `device`, with the robot from `robot`.
///
/// # Errors
///
/// A [`CheckpointError`] naming the file that is missing, unreadable or does not fit.
pub fn load_checkpoint(
    path: &Path,
    robot: RobotSource<'_>,
    device: &Device,
) -> Result<Checkpoint, CheckpointError> {
    let (run_dir, weights) = locate(path)?;
    let spec = read_spec(&run_dir)?;
    let config = run_dir.join(files::CONFIG);
    let robot = match robot {
        RobotSource::Given(r) => r.clone(),
        RobotSource::RunFolder => {
            let copy = robot_copy(&run_dir);
            if !copy.is_file() {
                return Err(CheckpointError::NoRobot { dir: run_dir });
            }
            Robot::from_symmetry_file(&copy, None)
                .map_err(|source| CheckpointError::Robot { path: copy, source })?
        }
    };
    let model_error = |source| CheckpointError::Model {
        path: config.clone(),
        source,
    };
    let net = Network::new(&spec, &robot).map_err(model_error)?;
    // Read into memory: a lazily file-backed record is not accepted by every backend.
    let bytes = std::fs::read(&weights).map_err(|source| CheckpointError::Read {
        path: weights.clone(),
        source,
    })?;
    let record =
        ModuleRecord::from_bytes(burn::tensor::Bytes::from_bytes_vec(bytes)).map_err(|source| {
            CheckpointError::CorruptWeights {
                path: weights.clone(),
                source,
            }
        })?;
    let model = net
        .init(device)
        .map_err(model_error)?
        .try_load_record(record)
        .map_err(|source| CheckpointError::WeightsMismatch {
            path: weights.clone(),
            config: config.clone(),
            source,
        })?;
    let std_path = run_dir.join(files::STANDARDIZATION);
    let standardization = if std_path.is_file() {
        serde_json::from_str(&read_text(&std_path)?).map_err(|source| {
            CheckpointError::Standardization {
                path: std_path,
                source,
            }
        })?
    } else {
        SavedStandardization::default()
    };
    Ok(Checkpoint {
        run_dir,
        weights,
        spec,
        robot,
        net,
        model,
        standardization,
    })
}

/// Copies `robot`'s symmetry file and the URDF it names into `run_dir`'s robot folder, the copy's
/// `urdf` pointing at the copied URDF, so [`RobotSource::RunFolder`] finds them. Each file is
/// written under a temporary name, then renamed.
///
/// # Errors
///
/// [`CheckpointError::NoSymmetryFile`] for a robot not loaded from a symmetry file; a read, parse
/// or write error naming the file.
pub fn save_robot(robot: &Robot, run_dir: &Path) -> Result<(), CheckpointError> {
    let symmetry = robot
        .symmetry
        .as_ref()
        .ok_or_else(|| CheckpointError::NoSymmetryFile {
            name: robot.name().to_string(),
        })?;
    let urdf = read_text(&symmetry.urdf_path())?;
    let text = read_text(&symmetry.path)?;
    let mut table: toml::Table =
        toml::from_str(&text).map_err(|source| CheckpointError::SymmetrySyntax {
            path: symmetry.path.clone(),
            source,
        })?;
    table.insert("urdf".into(), toml::Value::String(files::ROBOT_URDF.into()));
    let dir = run_dir.join(files::ROBOT_DIR);
    std::fs::create_dir_all(&dir).map_err(|source| CheckpointError::Write {
        path: dir.clone(),
        source,
    })?;
    write_renamed(&dir.join(files::ROBOT_URDF), urdf.as_bytes())?;
    write_renamed(
        &dir.join(files::ROBOT_SYMMETRY),
        table.to_string().as_bytes(),
    )
}

fn read_text(path: &Path) -> Result<String, CheckpointError> {
    std::fs::read_to_string(path).map_err(|source| CheckpointError::Read {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes `bytes` beside `path` under a temporary name, then renames it into place.
fn write_renamed(path: &Path, bytes: &[u8]) -> Result<(), CheckpointError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    std::fs::write(&tmp, bytes)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|source| {
            let _ = std::fs::remove_file(&tmp);
            CheckpointError::Write {
                path: path.to_path_buf(),
                source,
            }
        })
}
