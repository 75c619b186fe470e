//! `mshgnn eval`: a checkpoint's metrics on its run's test split, or on other data sets.

use crate::checkpoint::load_checkpoint;
use crate::dataset::Dataset;
use crate::evaluate::{metrics, predict};
use crate::experiment::Experiment;
use crate::metrics::Metrics;
use crate::outln;
use crate::output::print_json;
use crate::run_dir::RunDir;
use crate::run_info::RunInfo;
use crate::train::ensure_data;
use anyhow::{bail, Context, Result};
use mshgnn_data::store::load_store;
use mshgnn_model::checkpoint::RunManifest;
use mshgnn_model::Backend;
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `mshgnn eval`.
#[derive(Debug, clap::Args)]
pub struct EvalArgs {
    /// A run folder (its best checkpoint) or a checkpoint file inside one.
    #[arg(long)]
    pub checkpoint: PathBuf,
    /// Preprocessed data sets to evaluate on instead of the run's test split.
    #[arg(long, num_args = 1..)]
    pub data: Vec<PathBuf>,
    /// Backend: ndarray or flex.
    #[arg(long, default_value = "ndarray", value_parser = crate::cli::parse_backend)]
    pub backend: Backend,
    /// Use the run's files although they changed since training (each is named on stderr).
    #[arg(long)]
    pub force: bool,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// What `mshgnn eval --json` prints: the task's metrics and where they come from.
#[derive(Serialize)]
struct EvalReport<'a> {
    #[serde(flatten)]
    metrics: &'a Metrics,
    test_windows: usize,
    checkpoint: String,
    data_checksum: &'a str,
    run: Option<&'a RunInfo>,
    /// The run's files used although changed since training (`--force`).
    changed: &'a [String],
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

/// Runs `mshgnn eval`.
pub fn run(args: &EvalArgs) -> Result<()> {
    let device = args.backend.device();
    let c = load_checkpoint(&args.checkpoint, &device, args.force)?;
    let run_dir = RunDir::new(&c.run_dir);
    let mut experiment = Experiment::from_file(&run_dir.config())?;
    let data = if args.data.is_empty() {
        let dir = ensure_data(&experiment)?;
        let data = Dataset::load(&dir, &experiment, &c.net)?;
        check_data_unchanged(&c.run_dir, &dir, &data.manifest.checksum, args.force)?;
        data
    } else {
        let mut manifest = None;
        let mut sequences = Vec::new();
        for path in &args.data {
            let (m, seqs) =
                load_store(path).with_context(|| format!("loading {}", path.display()))?;
            if let Some(first) = &manifest {
                let first: &mshgnn_data::store::Manifest = first;
                if first.channels != m.channels || first.targets != m.targets {
                    bail!(
                        "{}: channels or targets differ from {}",
                        path.display(),
                        args.data[0].display()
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
        Dataset::from_parts(manifest, sequences, &experiment, &c.net)?
    };
    let mut data = data;
    // Evaluation uses the training statistics, never refits them.
    data.input_std = c.standardization.inputs.clone().or(data.input_std);
    data.target_std = c.standardization.targets.clone().or(data.target_std);
    if data.test.is_empty() {
        bail!("the data set has no test windows");
    }
    let p = predict(&c.net, &c.model, &data, &data.test, 256, &device);
    let metrics = metrics(&c.net, &data, &data.test, &p, &c.robot.tree.foot_names());
    if !metrics.loss().is_finite() {
        bail!(
            "{}: the test loss is not finite (NaN or infinite weights in the checkpoint?)",
            c.weights.display()
        );
    }
    let run = run_dir.read_run_info();
    let report = EvalReport {
        metrics: &metrics,
        test_windows: data.test.len(),
        checkpoint: c.weights.display().to_string(),
        data_checksum: &data.manifest.checksum,
        run: run.as_ref(),
        changed: &c.changed,
    };
    if args.json {
        print_json(&serde_json::to_value(&report)?)
    } else {
        if let Some(r) = &run {
            outln!(
                "run {} (config {}, seed {}, {} parameters)",
                r.experiment,
                r.config_file,
                r.seed,
                r.params
            );
            outln!(
                "  version {} commit {} started {} finished {}",
                r.version,
                r.git_commit.as_deref().unwrap_or("-"),
                r.started,
                r.finished.as_deref().unwrap_or("-")
            );
            outln!(
                "  trained on {} (checksum {}), best epoch {} of {}",
                r.data,
                &r.data_checksum[..r.data_checksum.len().min(16)],
                r.best_epoch.map_or("-".to_string(), |e| e.to_string()),
                r.epochs_run
            );
        }
        outln!("checkpoint {}", c.weights.display());
        outln!(
            "test windows {} (data checksum {})",
            data.test.len(),
            &data.manifest.checksum[..data.manifest.checksum.len().min(16)]
        );
        // The task's metrics, as `--json` names them.
        if let serde_json::Value::Object(obj) = serde_json::to_value(&metrics)? {
            for (k, v) in obj {
                outln!("{k}: {v}");
            }
        }
        Ok(())
    }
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
