//! `mshgnn train`.

use crate::commands::args::ComputeArgs;
use crate::outln;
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
    /// Early-stopping patience in epochs (overrides the config).
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
    pub patience: Option<usize>,
    /// Keep this fraction of the training windows.
    #[arg(long)]
    pub train_fraction: Option<f64>,
    /// Seed of weights and batch order.
    #[arg(long, value_parser = crate::commands::args::parse_seed)]
    pub seed: Option<u64>,
    /// Continue the run folder's last checkpoint.
    #[arg(long)]
    pub resume: bool,
    /// With --resume: go on although the settings, the data or the robot changed (each change is
    /// listed on stderr).
    #[arg(long, requires = "resume")]
    pub force: bool,
    /// Backend, engine and threads.
    #[command(flatten)]
    pub compute: ComputeArgs,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `mshgnn train`; prints the run folder on stdout.
pub fn run(args: &TrainArgs) -> Result<()> {
    let dir = train(
        &args.config,
        &TrainOptions {
            out: args.out.clone(),
            epochs: args.epochs,
            patience: args.patience,
            train_fraction: args.train_fraction,
            seed: args.seed,
            resume: args.resume,
            force: args.force,
            quiet: args.quiet,
            backend: args.compute.backend,
            engine: args.compute.engine,
            threads: args.compute.threads,
        },
    )?;
    outln!("{}", dir.display());
    Ok(())
}
