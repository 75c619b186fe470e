//! `mshgnn report`: `report.md` with the paper's tables, and SVG figures, from finished runs and
//! sweeps.

use crate::evaluation::Weights;
use crate::outln;
use crate::output::print_json;
use crate::report::write_report;
use anyhow::Result;
use std::path::PathBuf;

/// Arguments of `mshgnn report`.
#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// Run folders, sweep folders, or folders holding them.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Folder for `report.md` and the figures.
    #[arg(long)]
    pub out: PathBuf,
    /// Whose test results: the last epoch's weights (the paper's graph networks) or the best
    /// validation epoch's (the reference's baselines).
    #[arg(long, value_enum, default_value_t = Weights::Last)]
    pub weights: Weights,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `mshgnn report`.
pub fn run(args: &ReportArgs) -> Result<()> {
    let s = write_report(&args.dirs, &args.out, args.weights)?;
    if args.json {
        return print_json(&serde_json::to_value(&s)?);
    }
    outln!(
        "{} ({} runs, {} figures)",
        s.report.display(),
        s.runs,
        s.figures.len()
    );
    Ok(())
}
