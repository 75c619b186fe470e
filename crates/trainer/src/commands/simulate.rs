//! `mshgnn simulate`: run the physics simulator (stand or trot on flat ground) and write a `.mat`
//! recording that the umich-contact and quadsdk-grf readers accept.

use crate::output::print_json;
use crate::robots::load_robot;
use crate::sim::{layout_for, simulate, write_recording, Gait, SimConfig};
use anyhow::{bail, Result};
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `mshgnn simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Robot NAME|PATH (e.g. mini_cheetah, a1).
    #[arg(long)]
    pub robot: String,
    /// Gait: stand or trot.
    #[arg(long, default_value = "stand")]
    pub gait: String,
    /// Simulated seconds.
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
    /// Forward speed command (m/s, trot).
    #[arg(long, default_value_t = 0.0)]
    pub speed: f64,
    /// Turn rate command (rad/s, trot).
    #[arg(long, default_value_t = 0.0)]
    pub turn: f64,
    /// Ground friction coefficient.
    #[arg(long, default_value_t = 0.8)]
    pub friction: f64,
    /// Terrain: flat (rough terrain is not implemented yet).
    #[arg(long, default_value = "flat")]
    pub terrain: String,
    /// Sensor noise (not implemented yet).
    #[arg(long)]
    pub noise: bool,
    /// Seed of the initial-state jitter.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output `.mat` file.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `mshgnn simulate`.
pub fn run(args: &SimulateArgs) -> Result<()> {
    let gait = Gait::parse(&args.gait)?;
    match args.terrain.as_str() {
        "flat" => {}
        "rough" => bail!("--terrain rough: not yet (terrains so far: flat)"),
        other => bail!("--terrain {other}: unknown (terrains: flat)"),
    }
    if args.noise {
        bail!("--noise: not yet");
    }
    let robot = load_robot(&args.robot, None)?;
    let config = SimConfig {
        gait,
        seconds: args.seconds,
        speed: args.speed,
        turn: args.turn,
        friction: args.friction,
        seed: args.seed,
    };
    let rec = simulate(&robot, &config)?;
    write_recording(&args.out, &rec, &robot)?;
    let layout = layout_for(&robot);
    print_json(&json!({
        "out": args.out.display().to_string(),
        "robot": args.robot,
        "gait": gait.name(),
        "samples": rec.len(),
        "rate_hz": rec.rate_hz,
        "leg_order": layout.legs,
        "falls": rec.falls,
        "fallen_fraction": rec.fallen_fraction,
        "steps_per_second": rec.steps_per_second,
    }))
}
