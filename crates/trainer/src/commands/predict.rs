//! `mshgnn predict`: a trained run's predictions over a log (read through an import mapping) or
//! a store, in physical units, one row per window end (docs/predicting.md).

use crate::checkpoint::load_checkpoint;
use crate::evaluation::{weights_path, Weights};
use crate::outln;
use crate::output::print_json;
use crate::prediction::source::Source;
use crate::prediction::table::{Table, TableFormat};
use crate::run_dir::RunDir;
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use mshgnn_data::fsutil::check_output_path;
use mshgnn_model::{ModelError, Predictor};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `mshgnn predict`.
#[derive(Debug, clap::Args)]
pub struct PredictArgs {
    /// A run folder or a weights file inside one.
    #[arg(long)]
    pub checkpoint: PathBuf,
    /// With a run folder: its best-validation weights (`best`, the default) or the last epoch's.
    #[arg(long, value_enum, default_value_t = Weights::Best)]
    pub weights: Weights,
    /// Logs (.bag, .mcap, .csv; with --mapping) or store folders.
    #[arg(long, required = true, num_args = 1..)]
    pub input: Vec<PathBuf>,
    /// The import mapping that reads the logs (configs/imports/); its labels are not needed.
    #[arg(long)]
    pub mapping: Option<PathBuf>,
    /// The output file: `.csv` or `.npz`.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an existing output file.
    #[arg(long)]
    pub force: bool,
    /// Windows per batch.
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(1..=65536))]
    pub batch: u32,
    /// Print one JSON object on stdout instead of the text summary.
    #[arg(long)]
    pub json: bool,
}

/// Runs `mshgnn predict`.
pub fn run(args: &PredictArgs) -> Result<()> {
    let format = TableFormat::of(&args.out)?;
    if args.out.exists() && !args.force {
        bail!("{}: exists; pass --force to replace it", args.out.display());
    }
    check_output_path(&args.out)?;
    let path = weights_path(&args.checkpoint, args.weights);
    let device = mshgnn_model::backend::ndarray();
    let c = load_checkpoint(&path, &device, false)?;
    let mut predictor = Predictor::new(&c)
        .with_context(|| format!("{}: cannot read the weights", c.weights.display()))?;
    let trained_rate = RunDir::new(&c.run_dir)
        .read_run_info()
        .and_then(|r| r.rate_hz);
    let source = Source::read(
        &args.input,
        args.mapping.as_deref(),
        &predictor,
        &c.net,
        &c.robot,
        trained_rate,
    )?;
    let history = predictor.history();
    let per_sequence = source.windows_of(history);
    let total: usize = per_sequence.iter().sum();
    let bar = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template(
            "predicting [{bar:30}] {pos}/{len} windows {per_sec} eta {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    let started = Instant::now();
    let mut table = Table {
        names: source.sequences.iter().map(|s| s.name.clone()).collect(),
        ..Table::default()
    };
    let (batch, window) = (args.batch as usize, predictor.window_len());
    let mut buf: Vec<f32> = Vec::with_capacity(batch * window);
    let mut ends: Vec<(usize, usize)> = Vec::with_capacity(batch);
    let pending = per_sequence
        .iter()
        .enumerate()
        .flat_map(|(s, &n)| (0..n).map(move |k| (s, k + history - 1)));
    let mut flush = |buf: &mut Vec<f32>, ends: &mut Vec<(usize, usize)>| -> Result<()> {
        if ends.is_empty() {
            return Ok(());
        }
        let refs: Vec<&[f32]> = buf.chunks(window).collect();
        let out = predictor.predict(&refs).map_err(|e| match e {
            ModelError::NonFinite { index, column } => {
                let (s, end) = ends[index];
                anyhow::anyhow!(
                    "{}: the prediction at sample {end} of sequence \"{}\" is not finite \
                     (column {column}); is the input finite there?",
                    source.what,
                    source.sequences[s].name
                )
            }
            ModelError::NonFiniteInput {
                index,
                step,
                column,
            } => {
                let (s, end) = ends[index];
                anyhow::anyhow!(
                    "{}: sample {} of sequence \"{}\" is not finite (column {column})",
                    source.what,
                    end + 1 + step - history,
                    source.sequences[s].name
                )
            }
            e => e.into(),
        })?;
        table.values.extend_from_slice(out);
        for &(s, end) in ends.iter() {
            table.sequence.push(u32::try_from(s)?);
            table.sample.push(u32::try_from(end)?);
            table
                .time
                .push(source.rate_hz.map_or(f64::NAN, |r| end as f64 / r));
        }
        bar.inc(ends.len() as u64);
        buf.clear();
        ends.clear();
        Ok(())
    };
    for (s, end) in pending {
        source.window_into(s, end, history, &mut buf);
        ends.push((s, end));
        if ends.len() == batch {
            flush(&mut buf, &mut ends)?;
        }
    }
    flush(&mut buf, &mut ends)?;
    bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();
    table.write(&args.out, format, predictor.columns())?;
    let rate = table.rows() as f64 / seconds.max(1e-9);
    if args.json {
        return print_json(&serde_json::json!({
            "out": args.out.display().to_string(),
            "checkpoint": c.weights.display().to_string(),
            "input": source.what,
            "sequences": table.names,
            "windows": table.rows(),
            "columns": predictor.columns(),
            "seconds": seconds,
            "windows_per_second": rate,
        }));
    }
    outln!(
        "{}: {} windows of {} sequence(s), {} columns ({:.0} windows/s)",
        args.out.display(),
        table.rows(),
        table.names.len(),
        predictor.columns().len(),
        rate
    );
    Ok(())
}
