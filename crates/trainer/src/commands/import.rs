//! `mshgnn import`: a robot's own logs (ROS 1 bags, MCAP files, CSV exports, `.npz` archives) ->
//! the store `preprocess` writes, through a mapping file (docs/importing.md). Every input is read
//! and checked before the store is written, so a bad input leaves no store behind.

use crate::outln;
use crate::output::print_json;
use crate::robots::mapping_robot_reference;
use crate::solo::StderrProgress;
use anyhow::{Context, Result};
use mshgnn_data::import::{expand_inputs, import_into, store_header, Mapping};
use mshgnn_data::store::StoreWriter;
use std::path::PathBuf;

/// Arguments of `mshgnn import`.
#[derive(Debug, clap::Args)]
pub struct ImportArgs {
    /// The mapping file (TOML; see docs/importing.md and configs/imports/).
    #[arg(long)]
    pub mapping: PathBuf,
    /// Log files (.bag, .mcap, .csv, .npz) or folders of them (sorted by name).
    #[arg(long, required = true, num_args = 1..)]
    pub input: Vec<PathBuf>,
    /// Output folder (created; an existing store there is replaced).
    #[arg(long)]
    pub output: PathBuf,
    /// Print one JSON object on stdout instead of the text summary.
    #[arg(long)]
    pub json: bool,
}

/// Runs `mshgnn import`.
pub fn run(args: &ImportArgs) -> Result<()> {
    let mut mapping = Mapping::load(&args.mapping)?;
    let (robot, reference) = mapping_robot_reference(&args.mapping, &mapping.robot)?;
    // The store names the robot so that `train`, run from this folder, finds it again.
    mapping.robot = reference;
    // Rows go to the store as they are made (the old store stays until `finish`; an error drops
    // the writer, which removes what it wrote), so memory stays bounded however long the log.
    let files = expand_inputs(&args.input)?;
    let mut writer = StoreWriter::create(&args.output, store_header(&mapping, &robot, &files))
        .with_context(|| format!("writing the store in {}", args.output.display()))?;
    let imported = import_into(
        &mapping,
        &robot,
        &args.input,
        &mut StderrProgress::default(),
        &mut writer,
    )?;
    let manifest = writer
        .finish()
        .with_context(|| format!("writing the store in {}", args.output.display()))?;
    let output = args.output.display().to_string();
    if args.json {
        print_json(&serde_json::json!({
            "output": output,
            "format": manifest.format,
            "robot": manifest.robot,
            "sequences": manifest.sequences,
            "samples": manifest.total_samples(),
            "channels": manifest.channels,
            "targets": manifest.targets,
            "messages": imported.messages,
            "dropped_segments": imported.dropped_segments,
            "checksum": manifest.checksum,
        }))
    } else {
        for s in &manifest.sequences {
            eprintln!("{}: {} samples", s.name, s.samples);
        }
        outln!("{}", super::preprocess::store_summary(&manifest, &output));
        Ok(())
    }
}
