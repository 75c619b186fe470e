//! Loading a trained run folder without the trainer: what a robot controller links to get a
//! [`FrozenNet`](crate::FrozenNet) from a training run (docs/architecture.md: a controller links `model`
//! alone).
//!
//! A run folder holds, among the trainer's other files, the ones this module reads:
//!
//! - `config.toml`: the resolved experiment; only its `[model]` table ([`ModelSpec`]) is read
//!   here, the rest belongs to the trainer;
//! - `best.bpk` (or any `.bpk` weights file given by path): Burn's record of the model
//!   ([`AnyModel::record_bytes`]: a graph network's bare [`MsHgnn`](crate::MsHgnn) record);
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

mod error;
pub mod files;
pub mod manifest;
mod read;

pub use error::CheckpointError;
pub use files::MAX_FILE_BYTES;
pub use manifest::RunManifest;
pub(crate) use read::read_limited;

use crate::error::ModelError;
use crate::frozen::FrozenNet;
use crate::hgnn::network::Network;
use crate::kinds::any_model::AnyModel;
use crate::spec::ModelSpec;
use crate::standardize::SavedStandardization;
use burn::module::{Module, ModuleVisitor, Param};
use burn::store::ModuleRecord;
use burn::tensor::{Device, Tensor};
use mshgnn_morphology::Robot;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// What loading does with files the run was trained with (config, standardisation, robot copy)
/// that were edited after training.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Verify {
    /// Refuse them ([`CheckpointError::Changed`]).
    #[default]
    Strict,
    /// Load them as they are now, listing them in [`Checkpoint::changed`]. Damaged weights are
    /// refused either way.
    AllowChanged,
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
    pub model: AnyModel,
    /// The training standardisation (none when the run saved none).
    pub standardization: SavedStandardization,
    /// Files edited since training ([`Verify::AllowChanged`]), relative to the run folder.
    pub changed: Vec<String>,
}

impl Checkpoint {
    /// The frozen inference path of the loaded model.
    ///
    /// # Errors
    ///
    /// As [`FrozenNet::new`]; [`ModelError::Spec`] for a baseline (the frozen path knows the
    /// graph networks only).
    pub fn frozen(&self) -> Result<FrozenNet, ModelError> {
        let graph = self.model.graph().ok_or_else(|| {
            ModelError::Spec(format!(
                "the frozen inference path is for the graph networks; this run is an {} model",
                self.spec.kind.name()
            ))
        })?;
        FrozenNet::new(graph, &self.net.encoder)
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
/// `device`, with the robot from `robot`, refusing files changed since training.
///
/// # Errors
///
/// A [`CheckpointError`] naming the file that is missing, unreadable, damaged, changed or does
/// not fit.
pub fn load_checkpoint(
    path: &Path,
    robot: RobotSource<'_>,
    device: &Device,
) -> Result<Checkpoint, CheckpointError> {
    load_checkpoint_with(path, robot, device, Verify::Strict)
}

/// [`load_checkpoint`], with what to do with files changed since training.
///
/// Where the run folder has a manifest, the weights must match it (or its committed pending copy)
/// whatever `verify` says: a flipped bit is never loaded.
///
/// # Errors
///
/// As [`load_checkpoint`]; [`CheckpointError::Changed`] only under [`Verify::Strict`].
pub fn load_checkpoint_with(
    path: &Path,
    robot: RobotSource<'_>,
    device: &Device,
    verify: Verify,
) -> Result<Checkpoint, CheckpointError> {
    let (run_dir, weights) = locate(path)?;
    let manifest = RunManifest::read(&run_dir)?;
    let changed = match &manifest {
        Some(m) => {
            let mut fixed = vec![files::CONFIG, files::STANDARDIZATION];
            if matches!(robot, RobotSource::RunFolder) {
                fixed.extend([files::ROBOT_SYMMETRY_PATH, files::ROBOT_URDF_PATH]);
            }
            m.changed(&run_dir, &fixed)
        }
        None => Vec::new(),
    };
    if verify == Verify::Strict && !changed.is_empty() {
        return Err(CheckpointError::Changed {
            dir: run_dir,
            changed,
        });
    }
    let spec = read_spec(&run_dir)?;
    let config = run_dir.join(files::CONFIG);
    let robot = match robot {
        RobotSource::Given(r) => r.clone(),
        RobotSource::RunFolder => {
            let copy = robot_copy(&run_dir);
            manifest::check_no_symlink(&run_dir, files::ROBOT_SYMMETRY_PATH)?;
            if !copy.is_file() {
                return Err(CheckpointError::NoRobot { dir: run_dir });
            }
            check_robot_copy(&run_dir, &copy)?;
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
    let listed = weights
        .strip_prefix(&run_dir)
        .ok()
        .and_then(Path::to_str)
        .filter(|name| {
            manifest
                .as_ref()
                .is_some_and(|m| m.files.contains_key(*name))
        });
    let mut changed = changed;
    let bytes = match (&manifest, listed) {
        (Some(m), Some(name)) => m.committed(&run_dir, name)?,
        (Some(_), None) => {
            // The manifest checksums every weights file the run wrote: one it does not list was
            // not trained by this run, and this run's config and record would describe it
            // falsely.
            if verify == Verify::Strict {
                return Err(CheckpointError::UnlistedWeights { path: weights });
            }
            changed.push(
                weights
                    .strip_prefix(&run_dir)
                    .unwrap_or(&weights)
                    .display()
                    .to_string(),
            );
            read_limited(&weights)?
        }
        (None, _) => read_limited(&weights)?,
    };
    let record =
        ModuleRecord::from_bytes(burn::tensor::Bytes::from_bytes_vec(bytes)).map_err(|source| {
            CheckpointError::CorruptWeights {
                path: weights.clone(),
                source,
            }
        })?;
    let mismatch = |source| CheckpointError::WeightsMismatch {
        path: weights.clone(),
        config: config.clone(),
        source,
    };
    // A graph network's record is its bare MsHgnn's (AnyModel::record_bytes).
    let model = match net.init_any(device).map_err(model_error)? {
        AnyModel::Graph(m) => AnyModel::Graph(m.try_load_record(record).map_err(mismatch)?),
        other => other.try_load_record(record).map_err(mismatch)?,
    };
    let mut finite = AllFinite(true);
    model.visit(&mut finite);
    if !finite.0 {
        return Err(CheckpointError::NonFiniteWeights { path: weights });
    }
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
        changed,
    })
}

/// Refuses a robot copy whose `urdf` leads outside the run folder's `robot/` (an absolute path,
/// a `..`, a symbolic link): the copy is checksummed with the run, a file elsewhere is not.
fn check_robot_copy(run_dir: &Path, copy: &Path) -> Result<(), CheckpointError> {
    let text = read_text(copy)?;
    let table: toml::Table =
        toml::from_str(&text).map_err(|source| CheckpointError::SymmetrySyntax {
            path: copy.to_path_buf(),
            source,
        })?;
    let Some(urdf) = table.get("urdf").and_then(toml::Value::as_str) else {
        return Ok(());
    };
    let refuse = |problem| CheckpointError::UnsafeRobotCopy {
        path: copy.to_path_buf(),
        urdf: urdf.to_string(),
        problem,
    };
    manifest::check_name(urdf).map_err(refuse)?;
    manifest::check_no_symlink(run_dir, &format!("{}/{urdf}", files::ROBOT_DIR))
}

/// Whether every float parameter of a module is finite: a record holds whatever was trained,
/// and weights that diverged would load and predict NaN.
struct AllFinite(bool);

impl ModuleVisitor for AllFinite {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        if self.0 {
            self.0 = crate::hgnn::host::read_param(param.val())
                .is_ok_and(|values| values.iter().all(|v| v.is_finite()));
        }
    }
}

/// The files of `robot`'s copy in a run folder (path relative to it, content): its symmetry
/// file, whose `urdf` points at the copied URDF, and the URDF it names, so
/// [`RobotSource::RunFolder`] finds them.
///
/// # Errors
///
/// [`CheckpointError::NoSymmetryFile`] for a robot not loaded from a symmetry file; a read or
/// parse error naming the file.
pub fn robot_copy_files(robot: &Robot) -> Result<[(&'static str, Vec<u8>); 2], CheckpointError> {
    let symmetry = robot
        .symmetry
        .as_ref()
        .ok_or_else(|| CheckpointError::NoSymmetryFile {
            name: robot.name().to_string(),
        })?;
    let urdf = read_limited(&symmetry.urdf_path())?;
    let text = read_text(&symmetry.path)?;
    let mut table: toml::Table =
        toml::from_str(&text).map_err(|source| CheckpointError::SymmetrySyntax {
            path: symmetry.path.clone(),
            source,
        })?;
    table.insert("urdf".into(), toml::Value::String(files::ROBOT_URDF.into()));
    Ok([
        (files::ROBOT_URDF_PATH, urdf),
        (files::ROBOT_SYMMETRY_PATH, table.to_string().into_bytes()),
    ])
}

/// Writes `robot`'s copy ([`robot_copy_files`]) into `run_dir`, each file under a temporary name,
/// then renamed.
///
/// # Errors
///
/// As [`robot_copy_files`]; a write error naming the file.
pub fn save_robot(robot: &Robot, run_dir: &Path) -> Result<(), CheckpointError> {
    let dir = run_dir.join(files::ROBOT_DIR);
    std::fs::create_dir_all(&dir).map_err(|source| CheckpointError::Write {
        path: dir.clone(),
        source,
    })?;
    for (name, bytes) in robot_copy_files(robot)? {
        manifest::write_renamed(&run_dir.join(name), &bytes)?;
    }
    Ok(())
}

fn read_text(path: &Path) -> Result<String, CheckpointError> {
    let bytes = read_limited(path)?;
    String::from_utf8(bytes).map_err(|e| CheckpointError::Read {
        path: path.to_path_buf(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidData, e),
    })
}
