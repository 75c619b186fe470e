//! `mshgnn simulate`: run the physics simulator (stand, walk, trot, pace, bound, pronk; flat or
//! rough ground; optional sensor noise) and write the recording, in the format the `--out` file's
//! extension picks: `.mat` (the real data sets' table, which the umich-contact and quadsdk-grf
//! readers accept; only robots whose joints and feet match it), or a robot log for any robot:
//! `.bag` (ROS 1, LZ4 chunks), `.mcap` (`ros1msg`/`ros1`, zstd chunks; with `--encoding cdr`
//! `ros2msg`/`cdr`, ROS 2 messages as rosbag2 records them) or `.csv`, in standard ROS messages
//! ([`mshgnn_sim::log`]). Any other extension is refused naming these. The flags
//! become [`SimOptions`]; where the simulator refuses an option, the message names the flag it
//! came from; the output format and whether it fits the robot are checked before the run.

use crate::output::print_json;
use crate::robots::load_robot;
use anyhow::{Context, Result};
use mshgnn_data::msg::MessageEncoding;
use mshgnn_sim::{
    layout_for, simulate, write_output_with, Gait, OutputFormat, SimError, SimOptions, Terrain,
};
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `mshgnn simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Robot NAME|PATH (e.g. mini_cheetah, a1).
    #[arg(long)]
    pub robot: String,
    /// Gait: stand, walk (duty 0.75), trot (0.6), pace (0.6), bound (0.5) or pronk (0.6, short
    /// flight).
    #[arg(long, default_value = "stand")]
    pub gait: String,
    /// Simulated seconds.
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
    /// Forward speed command (m/s), within [-3, 3].
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub speed: f64,
    /// Turn rate command (rad/s, positive = left), within [-3, 3].
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub turn: f64,
    /// Ground friction coefficient.
    #[arg(long, default_value_t = 0.8)]
    pub friction: f64,
    /// Terrain: flat, or rough (seeded heightfield, heights within +-2 cm on a 0.25 m random
    /// lattice, level within 0.6 m of the start).
    #[arg(long, default_value = "flat")]
    pub terrain: String,
    /// Add seeded Gaussian sensor noise: imu_acc 0.05 m/s^2, imu_omega 0.005 rad/s, q 0.001 rad,
    /// qd 0.02 rad/s, tau_est 0.1 N m (p, v from the noisy q, qd); tau, contacts, F, r_p, r_o
    /// stay clean.
    #[arg(long)]
    pub noise: bool,
    /// Seed of the initial-state jitter, the rough terrain and the noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output file; its extension picks the format: `.mat` (the real data sets' table: robots whose
    /// joints match it, e.g. mini_cheetah, a1), or for any robot a log of standard ROS messages:
    /// `.bag` (ROS 1, LZ4), `.mcap` (ros1 messages, zstd) or `.csv` (one row per sample).
    #[arg(long)]
    pub out: PathBuf,
    /// The messages of a `.mcap` log: ros1 (ROS 1 serialisation, the default) or cdr (ROS 2
    /// messages, `ros2msg` schemas and CDR, as rosbag2 records them).
    #[arg(long, default_value = "ros1", value_parser = ["ros1", "cdr"])]
    pub encoding: String,
}

/// Runs `mshgnn simulate`.
pub fn run(args: &SimulateArgs) -> Result<()> {
    let gait: Gait = args
        .gait
        .parse()
        .with_context(|| format!("--gait {}", args.gait))?;
    let terrain: Terrain = args
        .terrain
        .parse()
        .with_context(|| format!("--terrain {}", args.terrain))?;
    let format = OutputFormat::from_path(&args.out).context("--out")?;
    let encoding = match args.encoding.as_str() {
        "cdr" if format == OutputFormat::Mcap => MessageEncoding::Cdr,
        "cdr" => anyhow::bail!(
            "--encoding cdr: ROS 2 CDR messages are written into .mcap files only (--out {})",
            args.out.display()
        ),
        _ => MessageEncoding::Ros1,
    };
    let robot = load_robot(&args.robot, None)?;
    format.check_robot(&robot).with_context(|| {
        format!(
            "--robot {} --out .{}: the .mat layout is the real data sets' table, for robots \
                 whose joint names match it (mini_cheetah, a1); .bag, .mcap and .csv fit any robot",
            args.robot,
            format.extension()
        )
    })?;
    let config = SimOptions {
        gait,
        seconds: args.seconds,
        speed: args.speed,
        turn: args.turn,
        friction: args.friction,
        terrain,
        noise: args.noise,
        seed: args.seed,
        ..SimOptions::default()
    };
    let rec = simulate(&robot, &config).map_err(with_flag)?;
    write_output_with(&args.out, &rec, &robot, encoding)?;
    // The leg order of the `.mat` table; logs keep the robot's own order.
    let leg_order = (format == OutputFormat::Mat).then(|| layout_for(&robot).legs);
    print_json(&json!({
        "out": args.out.display().to_string(),
        "format": format.extension(),
        "robot": args.robot,
        "gait": gait.name(),
        "terrain": terrain.name(),
        "noise": args.noise,
        "samples": rec.len(),
        "rate_hz": rec.rate_hz,
        "leg_order": leg_order,
        "falls": rec.falls,
        "fallen_fraction": rec.fallen_fraction,
        "steps_per_second": rec.steps_per_second,
        "summary": rec.summary(config.seconds.min(2.0) / 2.0),
        "joint_names": robot.tree.joint_names(),
        "foot_names": robot.tree.foot_names(),
    }))
}

/// Names the flag an option came from: `--seconds: seconds = -1: must be positive`.
fn with_flag(e: SimError) -> anyhow::Error {
    let flag = match &e {
        SimError::InvalidOption { field, .. } => match *field {
            "seconds" => Some("--seconds"),
            "speed" => Some("--speed"),
            "turn" => Some("--turn"),
            "friction" => Some("--friction"),
            _ => None,
        },
        _ => None,
    };
    match flag {
        Some(flag) => anyhow::Error::new(e).context(flag),
        None => e.into(),
    }
}
