//! `mshgnn export`: a trained network as an ONNX file (docs/export.md), built by
//! [`mshgnn_model::export`] from the run's frozen network (or a baseline's host plan),
//! standardisation and robot.

use crate::checkpoint::load_checkpoint;
use crate::evaluation::Weights;
use crate::outln;
use crate::output::print_json;
use crate::run_dir::RunDir;
use anyhow::{bail, Context, Result};
use mshgnn_model::checkpoint::manifest::sha256_hex;
use mshgnn_model::export::checkpoint_to_onnx;
use std::path::{Path, PathBuf};

/// The file formats `export` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// ONNX (opset 17): the whole path from physical windows to physical predictions.
    Onnx,
}

/// Arguments of `mshgnn export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// A run folder or a weights file inside one.
    #[arg(long)]
    pub checkpoint: PathBuf,
    /// The file format.
    #[arg(long, value_enum, default_value_t = Format::Onnx)]
    pub format: Format,
    /// The file to write (its folder must exist).
    #[arg(long)]
    pub out: PathBuf,
    /// With a run folder: its best-validation weights (`best`, the default) or the last epoch's.
    #[arg(long, value_enum, default_value_t = Weights::Best)]
    pub weights: Weights,
    /// Replace the file at `--out` if there is one.
    #[arg(long)]
    pub force: bool,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `mshgnn export`.
pub fn run(args: &ExportArgs) -> Result<()> {
    let Format::Onnx = args.format;
    check_out(&args.out, args.force)?;
    let path = if args.checkpoint.is_dir() {
        let run = RunDir::new(&args.checkpoint);
        match args.weights {
            Weights::Best => run.best(),
            Weights::Last => run.last(),
        }
    } else {
        args.checkpoint.clone()
    };
    let c = load_checkpoint(&path, &mshgnn_model::backend::ndarray(), false)?;
    let export = checkpoint_to_onnx(&c)?;
    mshgnn_data::write_atomic(&args.out, &export.bytes)
        .with_context(|| format!("writing {}", args.out.display()))?;
    let checksum = sha256_hex(&export.bytes);
    let weights_sha = export.meta("weights_sha256").unwrap_or_default();
    if args.json {
        let metadata: serde_json::Map<String, serde_json::Value> = export
            .metadata
            .iter()
            .map(|(k, v)| (k.clone(), serde_json::Value::from(v.as_str())))
            .collect();
        return print_json(&serde_json::json!({
            "path": args.out.display().to_string(),
            "format": "onnx",
            "bytes": export.bytes.len(),
            "checksum": checksum,
            "weights": c.weights.display().to_string(),
            "weights_sha256": weights_sha,
            "inputs": [export.input],
            "outputs": [export.output],
            "metadata": metadata,
        }));
    }
    outln!(
        "wrote {} ({} bytes, sha256 {})",
        args.out.display(),
        export.bytes.len(),
        &checksum[..16]
    );
    outln!(
        "  from {} (sha256 {})",
        c.weights.display(),
        &weights_sha[..weights_sha.len().min(16)]
    );
    outln!(
        "  input {} {}, output {} {}",
        export.input.name,
        shape(&export.input.shape),
        export.output.name,
        shape(&export.output.shape)
    );
    Ok(())
}

fn shape(dims: &[mshgnn_model::export::Dim]) -> String {
    serde_json::to_string(dims).unwrap_or_default()
}

/// Refuses an existing output (unless `force`) and a missing folder, before the run is loaded.
fn check_out(out: &Path, force: bool) -> Result<()> {
    if out.symlink_metadata().is_ok() && !force {
        bail!(
            "{}: already exists; pass --force to replace it",
            out.display()
        );
    }
    let dir = match out.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        bail!(
            "{}: cannot write: folder {} does not exist",
            out.display(),
            dir.display()
        );
    }
    Ok(())
}
