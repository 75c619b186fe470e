//! Evaluating a trained run: a checkpoint's metrics on its run's test split, pooled per named test
//! group, or on other data sets. `mshgnn eval` prints it; `train` records it for both weights of a
//! finished run (`results.json`), which sweeps and the report read.

use crate::checkpoint::load_checkpoint;
use crate::dataset::Dataset;
use crate::evaluate::{metrics, predict};
use crate::experiment::Experiment;
use crate::metrics::Metrics;
use crate::run_dir::{files, RunDir};
use crate::run_info::RunInfo;
use anyhow::{bail, Context, Result};
use mshgnn_data::store::load_store;
use mshgnn_model::checkpoint::RunManifest;
use mshgnn_model::Backend;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Which weights of a run folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Weights {
    /// The epoch of the best validation loss (`best.bpk`).
    Best,
    /// The last epoch (`last.bpk`): what the paper reports, "those trained the longest".
    Last,
}

/// The weights file `checkpoint` means: in a run folder, its `weights`; a file, itself.
pub fn weights_path(checkpoint: &Path, weights: Weights) -> PathBuf {
    if checkpoint.is_dir() {
        let run = RunDir::new(checkpoint);
        match weights {
            Weights::Best => run.best(),
            Weights::Last => run.last(),
        }
    } else {
        checkpoint.to_path_buf()
    }
}

/// What to evaluate.
#[derive(Debug, Clone)]
pub struct EvalOptions {
    /// A run folder or a weights file inside one.
    pub checkpoint: PathBuf,
    /// With a run folder, which of its weights.
    pub weights: Weights,
    /// Other data sets instead of the run's test split.
    pub data: Vec<PathBuf>,
    /// The backend.
    pub backend: Backend,
    /// Use files changed since training.
    pub force: bool,
}

/// One test group's metrics, its windows pooled.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct GroupMetrics {
    /// Test windows of the group.
    pub windows: usize,
    /// The task's metrics over them.
    #[serde(flatten)]
    pub metrics: Metrics,
}

/// What `mshgnn eval --json` prints: the task's metrics and where they come from.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct EvalReport {
    /// The task's metrics on all test windows.
    #[serde(flatten)]
    pub metrics: Metrics,
    /// Test windows.
    pub test_windows: usize,
    /// Metrics per named test group (`[data.test_groups]`).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub groups: BTreeMap<String, GroupMetrics>,
    /// GRF: the pooled RMSE of each test group.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub rmse_per_group: BTreeMap<String, f64>,
    /// The weights file.
    pub checkpoint: String,
    /// Checksum of the data evaluated on.
    pub data_checksum: String,
    /// The run's record.
    pub run: Option<RunInfo>,
    /// The run's files used although changed since training (`--force`).
    #[serde(default)]
    pub changed: Vec<String>,
}

/// A finished run's test results (`results.json`): both weights, since the paper reports the last
/// epoch's and early stopping keeps the best.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunResults {
    /// With the best validation epoch's weights.
    pub best: EvalReport,
    /// With the last epoch's weights.
    pub last: EvalReport,
}

impl RunResults {
    /// Evaluates both weights of the run in `run` on its own test split.
    pub fn of_run(run: &RunDir, backend: Backend) -> Result<Self> {
        let at = |weights| {
            evaluate(&EvalOptions {
                checkpoint: run.path().to_path_buf(),
                weights,
                data: Vec::new(),
                backend,
                force: false,
            })
        };
        Ok(Self {
            best: at(Weights::Best)?,
            last: at(Weights::Last)?,
        })
    }

    /// The results of the run in `run`, when it has finished and recorded them. Where the run
    /// has a manifest, only results it lists (and that match it) count: a `results.json` it does
    /// not list is of weights since replaced (a resume killed before it finished).
    pub fn read(run: &RunDir) -> Result<Option<Self>> {
        let path = run.results();
        let bytes = match RunManifest::read(run.path())? {
            Some(m) if m.files.contains_key(files::RESULTS) => {
                m.committed(run.path(), files::RESULTS)?
            }
            Some(_) => return Ok(None),
            None => {
                if !path.is_file() {
                    return Ok(None);
                }
                std::fs::read(&path).with_context(|| format!("{}: cannot read", path.display()))?
            }
        };
        Ok(Some(serde_json::from_slice(&bytes).with_context(|| {
            format!("{}: not a results file", path.display())
        })?))
    }
}

/// Evaluates a checkpoint.
pub fn evaluate(opts: &EvalOptions) -> Result<EvalReport> {
    let device = opts.backend.device();
    let path = weights_path(&opts.checkpoint, opts.weights);
    let c = load_checkpoint(&path, &device, opts.force)?;
    let run_dir = RunDir::new(&c.run_dir);
    let mut experiment = Experiment::from_file(&run_dir.config())?;
    let data = if opts.data.is_empty() {
        let dir = existing_store(&experiment, &run_dir.config())?;
        let data = Dataset::load(&dir, &experiment, &c.net)?;
        check_data_unchanged(&c.run_dir, &dir, &data.manifest.checksum, opts.force)?;
        data
    } else {
        let mut manifest = None;
        let mut sequences = Vec::new();
        // A store given twice would count its windows twice in every metric.
        let mut seen = Vec::new();
        for path in &opts.data {
            let key = std::fs::canonicalize(path).unwrap_or_else(|_| path.clone());
            if seen.contains(&key) {
                bail!("--data names {} twice", path.display());
            }
            seen.push(key);
        }
        for path in &opts.data {
            let (m, seqs) =
                load_store(path).with_context(|| format!("loading {}", path.display()))?;
            if let Some(first) = &manifest {
                let first: &mshgnn_data::store::Manifest = first;
                if first.channels != m.channels || first.targets != m.targets {
                    bail!(
                        "{}: channels or targets differ from {}",
                        path.display(),
                        opts.data[0].display()
                    );
                }
            }
            sequences.extend(seqs);
            manifest.get_or_insert(m);
        }
        let Some(manifest) = manifest else {
            bail!("no data set given")
        };
        // Everything given is test data, except stores that carry their own split.
        experiment.data.test_sequences = sequences
            .iter()
            .filter(|s| s.split.is_none())
            .map(|s| s.name.clone())
            .collect();
        Dataset::from_parts(manifest, sequences, &experiment, &c.net).with_context(|| {
            let names: Vec<String> = opts.data.iter().map(|p| p.display().to_string()).collect();
            format!("data sets {}", names.join(", "))
        })?
    };
    let mut data = data;
    // Evaluation uses the training statistics, never refits them.
    data.input_std = c.standardization.inputs.clone().or(data.input_std);
    data.target_std = c.standardization.targets.clone().or(data.target_std);
    if data.test.is_empty() {
        bail!("the data set has no test windows");
    }
    let feet = c.robot.tree.foot_names();
    let p = predict(&c.net, &c.model, &data, &data.test, 256, &device);
    let all = metrics(&c.net, &data, &data.test, &p, &feet);
    if !all.loss().is_finite() {
        bail!(
            "{}: the test loss is not finite (NaN or infinite weights in the checkpoint?)",
            c.weights.display()
        );
    }
    let mut groups = BTreeMap::new();
    for (name, seqs) in &experiment.data.test_groups {
        // A group whose sequences are not all here (other data sets) is left out.
        let Some(windows) = data.test_windows_of(seqs) else {
            continue;
        };
        if windows.is_empty() {
            continue;
        }
        let p = predict(&c.net, &c.model, &data, &windows, 256, &device);
        groups.insert(
            name.clone(),
            GroupMetrics {
                windows: windows.len(),
                metrics: metrics(&c.net, &data, &windows, &p, &feet),
            },
        );
    }
    let rmse_per_group = groups
        .iter()
        .filter_map(|(n, g)| match &g.metrics {
            Metrics::Grf(m) => Some((n.clone(), m.rmse)),
            _ => None,
        })
        .collect();
    Ok(EvalReport {
        metrics: all,
        test_windows: data.test.len(),
        groups,
        rmse_per_group,
        checkpoint: c.weights.display().to_string(),
        data_checksum: data.manifest.checksum.clone(),
        run: run_dir.read_run_info(),
        changed: c.changed.clone(),
    })
}

/// The experiment's data store, which must exist: evaluation reads data, it never makes any (a
/// run folder's config may name any `store`, relative to wherever eval runs).
fn existing_store(experiment: &Experiment, config: &Path) -> Result<PathBuf> {
    let dir = experiment.data.store.clone();
    if dir.join(files::MANIFEST).is_file() {
        return Ok(dir);
    }
    let how = if experiment.data.generate.is_some() {
        format!(
            "`mshgnn train --config {}` generates it; eval never does",
            config.display()
        )
    } else {
        format!(
            "make it with `mshgnn preprocess ... --output {}`",
            dir.display()
        )
    };
    bail!(
        "{}: no data store here (the `store` of {}); {how}, or give the data with --data",
        dir.display(),
        config.display()
    )
}

/// The run's own test split is only its test split when its data store is the one it was trained
/// on: a regenerated or re-preprocessed store (another checksum) is refused unless `force`.
fn check_data_unchanged(
    run_dir: &std::path::Path,
    store: &std::path::Path,
    checksum: &str,
    force: bool,
) -> Result<()> {
    let Some(trained_on) = RunManifest::read(run_dir)?.and_then(|m| m.data_checksum) else {
        return Ok(());
    };
    if trained_on != checksum {
        let message = format!(
            "{}: the data set changed since training (checksum {} then, {} now)",
            store.display(),
            &trained_on[..trained_on.len().min(12)],
            &checksum[..checksum.len().min(12)]
        );
        if !force {
            bail!("{message}; pass --force to evaluate on it anyway");
        }
        eprintln!("warning: {message}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use mshgnn_model::checkpoint::manifest;

    #[test]
    fn a_data_set_changed_since_training_is_refused_unless_forced() {
        let dir = tempfile::tempdir().unwrap();
        let mut m = RunManifest {
            data_checksum: Some("aaaa".into()),
            ..RunManifest::default()
        };
        manifest::commit(dir.path(), &mut m, 1, &[]).unwrap();
        let store = std::path::Path::new("store");
        assert!(check_data_unchanged(dir.path(), store, "aaaa", false).is_ok());
        let e = check_data_unchanged(dir.path(), store, "bbbb", false).unwrap_err();
        let e = e.to_string();
        assert!(
            e.contains("store") && e.contains("changed since training"),
            "{e}"
        );
        assert!(check_data_unchanged(dir.path(), store, "bbbb", true).is_ok());
    }
}
