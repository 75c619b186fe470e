//! `mshgnn sweep`: an experiment at every combination of seeds, training ratios and model sizes,
//! one run folder per point under `--out`, resumable, splittable over machines with `--shard`.

use crate::commands::args::ComputeArgs;
use crate::evaluation::RunResults;
use crate::outln;
use crate::output::print_json;
use crate::run_dir::RunDir;
use crate::sweep::{run_sweep, Shard, Size, SweepAxes};
use crate::train::TrainOptions;
use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `mshgnn sweep`.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// Experiment file.
    #[arg(long)]
    pub config: PathBuf,
    /// The sweep folder: one run folder per point, and `sweep.json`.
    #[arg(long)]
    pub out: PathBuf,
    /// Seeds, comma-separated (the paper's: contact 0,5,42,3407; GRF 0,10,42,3407).
    #[arg(long, value_delimiter = ',', value_parser = crate::commands::args::parse_seed)]
    pub seeds: Vec<u64>,
    /// Training ratios, comma-separated: train on the first R of each training sequence (the
    /// paper's sample efficiency: 0.025,0.05,0.1,0.15,0.2125,0.425,0.6375,0.85).
    #[arg(long, value_delimiter = ',')]
    pub train_ratios: Vec<f64>,
    /// Model sizes HIDDEN:LAYERS, comma-separated (e.g. 16:4,64:4,128:8).
    #[arg(long, value_delimiter = ',')]
    pub sizes: Vec<Size>,
    /// Run the K-th of N disjoint parts of the sweep (e.g. 2/8; one per machine).
    #[arg(long, default_value = "1/1")]
    pub shard: Shard,
    /// Maximum epochs of every point (overrides the config).
    #[arg(long)]
    pub epochs: Option<usize>,
    /// Early-stopping patience of every point, in epochs (overrides the config).
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
    pub patience: Option<usize>,
    /// Backend, engine and threads of every point.
    #[command(flatten)]
    pub compute: ComputeArgs,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `mshgnn sweep`.
pub fn run(args: &SweepArgs) -> Result<()> {
    let axes = SweepAxes {
        seeds: args.seeds.clone(),
        train_ratios: args.train_ratios.clone(),
        sizes: args.sizes.clone(),
    };
    let opts = TrainOptions {
        epochs: args.epochs,
        patience: args.patience,
        quiet: true,
        backend: args.compute.backend,
        engine: args.compute.engine,
        threads: args.compute.threads,
        ..TrainOptions::default()
    };
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template("sweep [{bar:30}] {pos}/{len} points, eta {eta}: {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let done = run_sweep(
        &args.config,
        &args.out,
        &axes,
        args.shard,
        &opts,
        |n, of, p| {
            bar.set_length(of as u64);
            bar.set_position(n as u64);
            bar.set_message(p.name.clone());
        },
    )?;
    bar.finish_and_clear();
    let mut rows = Vec::new();
    for (point, dir, outcome) in &done {
        let results = RunResults::read(&RunDir::new(dir))?;
        rows.push(json!({
            "name": point.name,
            "run": dir.display().to_string(),
            "outcome": outcome,
            "seed": point.seed,
            "train_ratio": point.train_ratio,
            "size": point.size,
            "last": results.as_ref().map(|r| r.last.metrics.primary()),
            "best": results.as_ref().map(|r| r.best.metrics.primary()),
        }));
    }
    if args.json {
        return print_json(&json!({
            "sweep": args.out.display().to_string(),
            "shard": format!("{}/{}", args.shard.k, args.shard.n),
            "points": rows,
        }));
    }
    for r in &rows {
        outln!(
            "{:<28} {:<8} primary metric last {} best {}",
            r["name"].as_str().unwrap_or(""),
            r["outcome"].as_str().unwrap_or(""),
            r["last"],
            r["best"]
        );
    }
    Ok(())
}
