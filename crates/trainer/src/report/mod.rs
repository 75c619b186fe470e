//! `mshgnn report`: the paper's tables and figures from finished runs and sweeps. Every number is
//! of the last epoch's weights, as the paper reports ("those trained the longest"), read from the
//! runs' own `results.json`; rows are mean ± standard deviation over seeds.

pub mod collect;
pub mod figures;
pub mod stats;
pub mod tables;

use crate::evaluation::Weights;
use anyhow::{bail, Context, Result};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// What a report was made of.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ReportSummary {
    /// `report.md`.
    pub report: PathBuf,
    /// The figures written, relative to the report folder.
    pub figures: Vec<String>,
    /// Finished runs read.
    pub runs: usize,
    /// Run folders left out because they have not finished.
    pub unfinished: Vec<PathBuf>,
}

/// Writes `report.md` and the figures for the runs under `dirs` into `out`.
pub fn write_report(dirs: &[PathBuf], out: &Path, weights: Weights) -> Result<ReportSummary> {
    let (runs, unfinished) = collect::collect(dirs, weights)?;
    if runs.is_empty() {
        bail!(
            "no finished run under {} (a finished run has a results.json)",
            dirs.iter()
                .map(|d| d.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    stats::check_rows(&runs)?;
    let figures = figures::figures(&runs)?;
    let mut names: Vec<&str> = figures.iter().map(|(n, _)| n.as_str()).collect();
    names.sort_unstable();
    if let Some(twice) = names.windows(2).find(|w| w[0] == w[1]) {
        bail!(
            "two runs would write the same figure {}: give their folders different names",
            twice[0]
        );
    }
    let mut md = String::from("# Results\n\n");
    let which = match weights {
        Weights::Last => "the last epoch's weights (as the paper reports)",
        Weights::Best => {
            "the best validation epoch's weights (as the reference tests its baselines)"
        }
    };
    let _ = writeln!(
        md,
        "{} finished runs; every figure is of {which}, mean ± sample standard deviation over the \
         runs of a row (its seeds).\n",
        runs.len()
    );
    md.push_str(&tables::tables(&runs));
    md.push_str("## Figures\n\n");
    for (name, _) in figures.iter().filter(|(n, _)| !n.starts_with("curves/")) {
        let _ = writeln!(md, "![{name}]({name})\n");
    }
    md.push_str(
        "## Runs\n\n| run | model | seed | params | curves |\n| --- | --- | --- | --- | --- |\n",
    );
    for r in &runs {
        let _ = writeln!(
            md,
            "| `{}` | {} | {} | {} | [curves](curves/{}.svg) |",
            r.dir.display(),
            r.model(),
            r.experiment.train.seed,
            tables::group_thousands(r.params),
            r.name()
        );
    }
    if !unfinished.is_empty() {
        md.push_str("\nNot finished (left out):\n\n");
        for d in &unfinished {
            let _ = writeln!(md, "- `{}`", d.display());
        }
    }
    std::fs::create_dir_all(out)
        .with_context(|| format!("{}: cannot create the report folder", out.display()))?;
    figures::write_figures(out, &figures)?;
    let report = out.join("report.md");
    mshgnn_data::write_atomic(&report, md.as_bytes())?;
    Ok(ReportSummary {
        report,
        figures: figures.into_iter().map(|(n, _)| n).collect(),
        runs: runs.len(),
        unfinished,
    })
}
