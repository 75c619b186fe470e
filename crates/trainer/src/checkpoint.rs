//! Loading a trained model back: a run folder (meaning its best checkpoint) or a checkpoint file
//! inside one. The model config is stored beside the weights, so no experiment file is needed.

use crate::experiment::Experiment;
use crate::robots::load_robot;
use crate::train::{files, SavedStandardization};
use anyhow::{bail, Context, Result};
use burn::module::Module;
use burn::store::ModuleRecord;
use burn::tensor::Device;
use mshgnn_model::{MsHgnn, Network};
use std::path::{Path, PathBuf};

/// A loaded checkpoint.
pub struct Checkpoint {
    /// The run folder.
    pub run_dir: PathBuf,
    /// The weights file.
    pub weights: PathBuf,
    /// The resolved experiment of the run.
    pub experiment: Experiment,
    /// The assembled network.
    pub net: Network,
    /// The model with the checkpoint's weights (inference).
    pub model: MsHgnn,
    /// The training standardisation.
    pub standardization: SavedStandardization,
}

/// Loads `path` (run folder or `.bpk` inside one) onto `device`.
pub fn load_checkpoint(path: &Path, device: &Device) -> Result<Checkpoint> {
    let (run_dir, weights) = if path.is_dir() {
        (path.to_path_buf(), path.join(files::BEST))
    } else if path.is_file() {
        (
            path.parent().map(Path::to_path_buf).unwrap_or_default(),
            path.to_path_buf(),
        )
    } else {
        bail!(
            "{}: no such checkpoint (give a run folder or a .bpk file)",
            path.display()
        );
    };
    let config = run_dir.join(files::CONFIG);
    if !config.is_file() {
        bail!(
            "{}: not a run folder (no {})",
            run_dir.display(),
            files::CONFIG
        );
    }
    let experiment = Experiment::from_file(&config)?;
    let robot = load_robot(&experiment.model.robot, None)?;
    let net = Network::new(&experiment.model, &robot)?;
    let bytes = std::fs::read(&weights)
        .with_context(|| format!("{}: cannot read the checkpoint", weights.display()))?;
    let record = ModuleRecord::from_bytes(burn::tensor::Bytes::from_bytes_vec(bytes))
        .map_err(|e| anyhow::anyhow!("{}: corrupt checkpoint: {e:?}", weights.display()))?;
    let model = net.init(device)?.try_load_record(record).map_err(|e| {
        anyhow::anyhow!(
            "{}: the checkpoint does not fit the model in {}: {e:?}",
            weights.display(),
            config.display()
        )
    })?;
    let standardization = match std::fs::read_to_string(run_dir.join(files::STANDARDIZATION)) {
        Ok(text) => serde_json::from_str(&text).with_context(|| {
            format!("{}: corrupt {}", run_dir.display(), files::STANDARDIZATION)
        })?,
        Err(_) => SavedStandardization::default(),
    };
    Ok(Checkpoint {
        run_dir,
        weights,
        experiment,
        net,
        model,
        standardization,
    })
}
