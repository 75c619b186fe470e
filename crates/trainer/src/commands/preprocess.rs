//! `mshgnn preprocess`: raw data (or a generated set) -> a preprocessed store (`manifest.json` +
//! one `.npz` per sequence) that `train` and `eval` read.

use crate::outln;
use crate::output::print_json;
use crate::robots::load_robot;
use crate::solo::{warn_defect, StderrProgress};
use anyhow::{bail, Context, Result};
use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use mshgnn_data::convert::{expand_inputs, MatConverter, ReadOptions};
use mshgnn_data::formats::Format;
use mshgnn_data::solo::write_solo_store_with;
use mshgnn_data::store::{write_store, Manifest};
use std::path::PathBuf;

/// Default number of generated samples for `generated-com` (the size of the paper's Solo set).
pub const DEFAULT_SOLO_SAMPLES: usize = 100_000;

/// Arguments of `mshgnn preprocess`.
#[derive(Debug, clap::Args)]
pub struct PreprocessArgs {
    /// Raw data format.
    #[arg(long, value_parser = format_parser())]
    pub format: Format,
    /// `.mat` files or folders (all `*.mat` inside, sorted); for `generated-com` the robot (NAME|PATH).
    #[arg(long, required = true, num_args = 1..)]
    pub input: Vec<PathBuf>,
    /// Output folder (created; an existing store there is replaced).
    #[arg(long)]
    pub output: PathBuf,
    /// Samples to generate (`generated-com` only; default 100000).
    #[arg(long)]
    pub samples: Option<usize>,
    /// RNG seed (`generated-com` only; default 0).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Robot NAME|PATH (default: mini_cheetah for umich-contact, a1 for quadsdk-grf, the --input
    /// value for generated-com).
    #[arg(long)]
    pub robot: Option<String>,
    /// Compute foot positions and velocities by forward kinematics (`quadsdk-grf`, which has none).
    #[arg(long)]
    pub fk: bool,
    /// Fewer rows than this in a sequence is an error.
    #[arg(long, default_value_t = 1)]
    pub min_rows: usize,
    /// Print one JSON object on stdout instead of the text summary.
    #[arg(long)]
    pub json: bool,
}

/// `--format`'s parser: the names of [`Format::ALL`], each with its description in `--help`
/// (`solo-com`, the generated format's earlier name, is accepted and hidden).
fn format_parser() -> impl TypedValueParser<Value = Format> {
    PossibleValuesParser::new(Format::ALL.map(|f| {
        let value = PossibleValue::new(f.name()).help(f.description());
        if f == Format::GeneratedCom {
            value.alias(mshgnn_data::formats::OLD_GENERATED_COM)
        } else {
            value
        }
    }))
    .try_map(|name| name.parse::<Format>())
}

/// Runs `mshgnn preprocess`.
pub fn run(args: &PreprocessArgs) -> Result<()> {
    let manifest = match args.format {
        Format::GeneratedCom => run_solo(args)?,
        format => run_mat(args, format)?,
    };
    report(args, &manifest)
}

fn run_mat(args: &PreprocessArgs, format: Format) -> Result<Manifest> {
    let Some(layout) = format.layout() else {
        bail!("--format {format}: not a .mat format");
    };
    if args.samples.is_some() || args.seed.is_some() {
        bail!("--samples and --seed apply only to --format generated-com");
    }
    if args.fk && format != Format::QuadsdkGrf {
        bail!("--fk applies only to --format quadsdk-grf ({format} files hold p and v)");
    }
    let label = args
        .robot
        .clone()
        .unwrap_or_else(|| layout.default_robot.to_string());
    let robot = load_robot(&label, None)?;
    let converter = MatConverter::new(
        layout,
        &robot,
        &label,
        ReadOptions {
            min_rows: args.min_rows,
            fk: args.fk,
        },
    )?;
    let files = expand_inputs(&args.input)?;
    let (header, sequences) = converter.convert_files(&files, |file, sequence| {
        eprintln!(
            "{}: {} samples from {}",
            sequence.name,
            sequence.samples,
            file.display()
        );
    })?;
    write_store(&args.output, &header, &sequences)
        .with_context(|| format!("writing the store in {}", args.output.display()))
}

fn run_solo(args: &PreprocessArgs) -> Result<Manifest> {
    if args.fk {
        bail!("--fk does not apply to --format generated-com");
    }
    if args.input.len() != 1 {
        bail!("--format generated-com takes one --input: the robot (e.g. --input solo)");
    }
    let from_input = args.input[0].to_string_lossy().into_owned();
    let label = match &args.robot {
        Some(r) if *r != from_input => bail!(
            "--format generated-com: --input {from_input} names the robot, and --robot {r} disagrees"
        ),
        Some(r) => r.clone(),
        None => from_input,
    };
    let samples = args.samples.unwrap_or(DEFAULT_SOLO_SAMPLES);
    crate::solo::check_samples(samples).context("--samples")?;
    let seed = args.seed.unwrap_or(0);
    let robot = load_robot(&label, None)?;
    let started = std::time::Instant::now();
    let (manifest, store) = write_solo_store_with(
        &args.output,
        &robot,
        &label,
        samples,
        seed,
        &mut StderrProgress::default(),
    )
    .with_context(|| format!("writing the store in {}", args.output.display()))?;
    warn_defect(&store);
    for s in &manifest.sequences {
        eprintln!("{}: {} samples", s.name, s.samples);
    }
    eprintln!(
        "generated {samples} samples (seed {seed}, test set x{} by {}) in {:.2} s",
        store.group.order(),
        store.group.key,
        started.elapsed().as_secs_f64()
    );
    Ok(manifest)
}

fn report(args: &PreprocessArgs, manifest: &Manifest) -> Result<()> {
    let output = args.output.display().to_string();
    if args.json {
        let value = serde_json::json!({
            "format": manifest.format,
            "robot": manifest.robot,
            "output": output,
            "sequences": manifest.sequences,
            "samples": manifest.total_samples(),
            "inputs_width": manifest.inputs_width,
            "targets": manifest.targets,
            "checksum": manifest.checksum,
        });
        print_json(&value)
    } else {
        outln!("{}", store_summary(manifest, &output));
        Ok(())
    }
}

/// The one line `preprocess` and `import` print for the store they wrote.
pub(crate) fn store_summary(
    manifest: &mshgnn_data::Manifest,
    output: &impl std::fmt::Display,
) -> String {
    format!(
        "{} sequences, {} samples ({}, robot {}) in {}",
        manifest.sequences.len(),
        manifest.total_samples(),
        manifest.format,
        manifest.robot,
        output
    )
}
