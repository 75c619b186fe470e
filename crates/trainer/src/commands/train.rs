//! `mshgnn train`.

use crate::train::{train, TrainOptions};
use anyhow::Result;
use std::path::PathBuf;

/// Arguments of `mshgnn train`.
#[derive(Debug, clap::Args)]
pub struct TrainArgs {
    /// Experiment file.
    #[arg(long)]
    pub config: PathBuf,
    /// Run folder (default runs/NAME).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Maximum epochs (overrides the config).
    #[arg(long)]
    pub epochs: Option<usize>,
    /// Keep this fraction of the training windows.
    #[arg(long)]
    pub train_fraction: Option<f64>,
    /// Seed of weights and batch order.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Continue the run folder's last checkpoint.
    #[arg(long)]
    pub resume: bool,
    /// Backend: ndarray or flex.
    #[arg(long, default_value = "ndarray")]
    pub backend: String,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `mshgnn train`; prints the run folder on stdout.
pub fn run(args: &TrainArgs) -> Result<()> {
    mshgnn_model::backend::device(&args.backend)?;
    let dir = train(
        &args.config,
        &TrainOptions {
            out: args.out.clone(),
            epochs: args.epochs,
            train_fraction: args.train_fraction,
            seed: args.seed,
            resume: args.resume,
            quiet: args.quiet,
            backend: args.backend.clone(),
        },
    )?;
    println!("{}", dir.display());
    Ok(())
}
