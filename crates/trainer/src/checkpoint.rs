//! Loading a trained model back for the trainer's commands: the model crate's loader
//! ([`mshgnn_model::checkpoint`]), with the robot resolved by name for run folders made before
//! they carried a copy of it.

use crate::robots::load_robot;
use crate::run_dir::RunDir;
use anyhow::Result;
use burn::tensor::Device;
use mshgnn_model::checkpoint::{self, RobotSource, Verify};
use std::path::Path;

pub use mshgnn_model::checkpoint::Checkpoint;

/// Loads `path` (run folder or `.bpk` inside one) onto `device`. Files changed since training
/// are refused unless `force`, and then named on stderr.
pub fn load_checkpoint(path: &Path, device: &Device, force: bool) -> Result<Checkpoint> {
    let (run, _) = RunDir::of_checkpoint(path)?;
    let fallback = if run.robot_copy().is_file() {
        None
    } else {
        Some(load_robot(&checkpoint::read_spec(run.path())?.robot, None)?)
    };
    let robot = fallback
        .as_ref()
        .map_or(RobotSource::RunFolder, RobotSource::Given);
    let verify = if force {
        Verify::AllowChanged
    } else {
        Verify::Strict
    };
    let c = checkpoint::load_checkpoint_with(path, robot, device, verify).map_err(|e| {
        let changed = matches!(e, checkpoint::CheckpointError::Changed { .. });
        let e = anyhow::Error::from(e);
        if changed {
            e.context(
                "the results would not be the run's; pass --force to use the files as they are now",
            )
        } else {
            e
        }
    })?;
    for name in &c.changed {
        eprintln!(
            "warning: {}: {name} changed since training",
            c.run_dir.display()
        );
    }
    Ok(c)
}
