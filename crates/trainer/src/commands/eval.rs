//! `mshgnn eval`: a checkpoint's metrics on its run's test split (and its named test groups), or
//! on other data sets.

use crate::evaluation::{evaluate, EvalOptions, Weights};
use crate::outln;
use crate::output::print_json;
use anyhow::Result;
use mshgnn_model::Backend;
use std::path::PathBuf;

/// Arguments of `mshgnn eval`.
#[derive(Debug, clap::Args)]
pub struct EvalArgs {
    /// A run folder or a checkpoint file inside one.
    #[arg(long)]
    pub checkpoint: PathBuf,
    /// With a run folder: its best-validation weights (`best`, the default) or the last epoch's
    /// (`last`, what the paper reports).
    #[arg(long, value_enum, default_value_t = Weights::Best)]
    pub weights: Weights,
    /// Preprocessed data sets to evaluate on instead of the run's test split.
    #[arg(long, num_args = 1..)]
    pub data: Vec<PathBuf>,
    /// Backend: ndarray or flex.
    #[arg(long, default_value = "ndarray", value_parser = crate::commands::args::parse_backend)]
    pub backend: Backend,
    /// Use the run's files although they changed since training (each is named on stderr).
    #[arg(long)]
    pub force: bool,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `mshgnn eval`.
pub fn run(args: &EvalArgs) -> Result<()> {
    let report = evaluate(&EvalOptions {
        checkpoint: args.checkpoint.clone(),
        weights: args.weights,
        data: args.data.clone(),
        backend: args.backend,
        force: args.force,
    })?;
    if args.json {
        return print_json(&serde_json::to_value(&report)?);
    }
    if let Some(r) = &report.run {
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
    outln!("checkpoint {}", report.checkpoint);
    outln!(
        "test windows {} (data checksum {})",
        report.test_windows,
        &report.data_checksum[..report.data_checksum.len().min(16)]
    );
    // The task's metrics, as `--json` names them.
    if let serde_json::Value::Object(obj) = serde_json::to_value(&report.metrics)? {
        for (k, v) in obj {
            outln!("{k}: {v}");
        }
    }
    for (group, m) in &report.groups {
        outln!(
            "group {group} ({} windows): {}",
            m.windows,
            serde_json::to_string(&m.metrics)?
        );
    }
    Ok(())
}
