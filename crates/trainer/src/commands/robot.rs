//! `mshgnn robot`: the kinematic tree, branches, classes and (with a group) the group table and
//! how symmetric the description is.

use crate::output::print_json;
use crate::robots::load_robot;
use crate::{out, outln};
use anyhow::{bail, Result};
use mshgnn_morphology::{symmetry_defect, Group, Robot};
use serde_json::{json, Value};
use std::path::PathBuf;

/// Arguments of `mshgnn robot`.
#[derive(Debug, clap::Args)]
pub struct RobotArgs {
    /// Robot: a folder under configs/robots/ or a path to a symmetry.toml.
    #[arg(long)]
    pub robot: Option<String>,
    /// Group key of the symmetry file (e.g. k4).
    #[arg(long)]
    pub group: Option<String>,
    /// A URDF: alone, its tree and branches; with --robot, replaces the robot's own description.
    #[arg(long)]
    pub urdf: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `mshgnn robot`.
pub fn run(args: &RobotArgs) -> Result<()> {
    let robot = match (&args.robot, &args.urdf) {
        (Some(name), urdf) => load_robot(name, urdf.as_deref())?,
        (None, Some(urdf)) => {
            if args.group.is_some() {
                bail!("--group needs --robot (a symmetry file); a bare --urdf has no group");
            }
            Robot::from_urdf(urdf)?
        }
        (None, None) => bail!("give --robot NAME|PATH or --urdf FILE"),
    };
    let group = args.group.as_deref().map(|g| robot.group(g)).transpose()?;
    let report = describe(&robot, group.as_ref())?;
    if args.json {
        print_json(&report)
    } else {
        print_text(&robot, group.as_ref(), &report)?;
        Ok(())
    }
}

/// The JSON description of a robot (and group).
pub fn describe(robot: &Robot, group: Option<&Group>) -> Result<Value> {
    let t = &robot.tree;
    let joints = t.joint_names();
    let feet = t.foot_names();
    let branches: Vec<Value> = t
        .branches
        .iter()
        .map(|b| {
            json!({
                "name": b.name,
                "joints": b.joints.iter().map(|&j| joints[j]).collect::<Vec<_>>(),
                "foot": feet[b.foot],
                "class": b.class,
            })
        })
        .collect();
    let mut v = json!({
        "robot": robot.name(),
        "urdf": t.description.path.display().to_string(),
        "base": t.description.links[t.bodies[0].frame_link].name,
        "joints": joints,
        "feet": feet,
        "branches": branches,
        "total_mass": t.total_mass(),
        "dropped_frames": t.dropped_frames,
        "warnings": t.description.warnings,
        "groups": robot.group_keys(),
    });
    if let Some(g) = group {
        v["group"] = json!({
            "key": g.key,
            "name": g.name,
            "order": g.order(),
            "elements": g.elements.iter().map(|e| e.name.as_str()).collect::<Vec<_>>(),
            "generators": g.generator_names,
            "cayley": g.cayley,
            "branch_orbits": g.branch_orbits().iter().map(|o| o.iter().map(|&b| t.branches[b].name.as_str()).collect::<Vec<_>>()).collect::<Vec<_>>(),
        });
        let defect = symmetry_defect(robot, g, 200, 0)?;
        v["symmetry_defect"] = defect
            .into_iter()
            .map(|(k, e)| (k, json!(e)))
            .collect::<serde_json::Map<_, _>>()
            .into();
    }
    Ok(v)
}

fn print_text(robot: &Robot, group: Option<&Group>, report: &Value) -> Result<()> {
    let t = &robot.tree;
    outln!("robot {} ({})", robot.name(), t.description.path.display());
    outln!(
        "base  {}   total mass {:.4} kg",
        report["base"].as_str().unwrap_or(""),
        t.total_mass()
    );
    outln!("branches:");
    for b in &t.branches {
        let names: Vec<&str> = b
            .joints
            .iter()
            .map(|&j| t.joints[j].name.as_str())
            .collect();
        outln!(
            "  {:<6} class {}  {} -> {}",
            b.name,
            b.class,
            names.join(" -> "),
            t.foot_names()[b.foot]
        );
    }
    if !t.dropped_frames.is_empty() {
        outln!(
            "dropped frames (merged for dynamics): {}",
            t.dropped_frames.join(", ")
        );
    }
    for w in &t.description.warnings {
        outln!("warning: {w}");
    }
    if let Some(g) = group {
        outln!(
            "group {} = {} (order {}), generators {}",
            g.key,
            g.name,
            g.order(),
            g.generator_names.join(", ")
        );
        let width = g
            .elements
            .iter()
            .map(|e| e.name.len())
            .max()
            .unwrap_or(1)
            .max(1);
        out!("{:>width$} |", "*");
        for e in &g.elements {
            out!(" {:>width$}", e.name);
        }
        outln!();
        for (a, row) in g.cayley.iter().enumerate() {
            out!("{:>width$} |", g.elements[a].name);
            for &c in row {
                out!(" {:>width$}", g.elements[c].name);
            }
            outln!();
        }
        if let Some(d) = report["symmetry_defect"].as_object() {
            for (k, e) in d {
                outln!(
                    "symmetry defect {k}: {:.3e} (relative momentum equivariance error)",
                    e.as_f64().unwrap_or(f64::NAN)
                );
            }
        }
    } else if !robot.group_keys().is_empty() {
        outln!(
            "groups: {} (pick one with --group)",
            robot.group_keys().join(", ")
        );
    }
    Ok(())
}
