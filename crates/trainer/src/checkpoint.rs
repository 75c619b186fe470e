//! Loading a trained model back for the trainer's commands: the model crate's loader
//! ([`mshgnn_model::checkpoint`]), with the robot resolved by name for run folders made before
//! they carried a copy of it.

use crate::robots::load_robot;
use crate::run_dir::RunDir;
use anyhow::Result;
use burn::tensor::Device;
use mshgnn_model::checkpoint::{self, RobotSource};
use std::path::Path;

pub use mshgnn_model::checkpoint::Checkpoint;

/// Loads `path` (run folder or `.bpk` inside one) onto `device`.
pub fn load_checkpoint(path: &Path, device: &Device) -> Result<Checkpoint> {
    let (run, _) = RunDir::of_checkpoint(path)?;
    let fallback = if run.robot_copy().is_file() {
        None
    } else {
        Some(load_robot(&checkpoint::read_spec(run.path())?.robot, None)?)
    };
    let robot = fallback
        .as_ref()
        .map_or(RobotSource::RunFolder, RobotSource::Given);
    Ok(checkpoint::load_checkpoint(path, robot, device)?)
}
