//! `mshgnn detect-symmetry`: a robot's morphological symmetry group from its URDF alone, proved
//! by the momentum defect and written as a `symmetry.toml` the other commands take as it is
//! ([`mshgnn_morphology::detect`] does the work).

use crate::outln;
use crate::output::print_json;
use anyhow::{bail, Context, Result};
use mshgnn_morphology::detect::candidates::IsometryKind;
use mshgnn_morphology::detect::{
    detect, relative_path, CandidateReport, DetectOptions, Detection, DEFAULT_TOLERANCE,
};
use mshgnn_morphology::{Description, Group, SymmetryFile};
use nalgebra::{Matrix3, Vector3};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// Arguments of `mshgnn detect-symmetry`.
#[derive(Debug, clap::Args)]
pub struct DetectArgs {
    /// The robot description.
    #[arg(long)]
    pub urdf: PathBuf,
    /// The base link (default: the URDF's root link).
    #[arg(long)]
    pub base: Option<String>,
    /// Largest momentum defect a generator may have (relative; default 5e-2, see docs/adding-a-robot.md).
    #[arg(long, default_value_t = DEFAULT_TOLERANCE)]
    pub tolerance: f64,
    /// Write the symmetry file here (atomically; its `urdf` relative to it); without it the file
    /// goes to stdout with the URDF's absolute path.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON object: every candidate tried, the group and the file's text.
    #[arg(long)]
    pub json: bool,
}

/// Runs `mshgnn detect-symmetry`.
pub fn run(args: &DetectArgs) -> Result<()> {
    let description = Description::from_file(&args.urdf)?;
    let detection = detect(
        description,
        &DetectOptions {
            base: args.base.clone(),
            tolerance: args.tolerance,
            ..DetectOptions::default()
        },
    )?;
    let (urdf_field, written_at) = match &args.out {
        Some(out) => {
            let dir = match out.parent() {
                Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
                _ => PathBuf::from("."),
            };
            if !dir.is_dir() {
                bail!(
                    "{}: cannot write: folder {} does not exist",
                    out.display(),
                    dir.display()
                );
            }
            (relative_path(&args.urdf, &dir), out.clone())
        }
        // Printed, the file may be saved anywhere: an absolute path finds the URDF from there.
        None => (
            std::fs::canonicalize(&args.urdf).unwrap_or_else(|_| args.urdf.clone()),
            PathBuf::from("symmetry.toml"),
        ),
    };
    let text = detection.render(&urdf_field, &written_at);
    check_round_trip(&text, &written_at, &detection)?;
    if let Some(out) = &args.out {
        mshgnn_data::write_atomic(out, text.as_bytes())
            .with_context(|| format!("writing {}", out.display()))?;
    }
    if args.json {
        print_json(&report(&detection, args, &text))
    } else if args.out.is_some() {
        print_summary(&detection, args)
    } else {
        crate::out!("{text}");
        Ok(())
    }
}

/// The text must read back, through the same reader every other command uses, as the group that
/// was detected: same order and generators.
fn check_round_trip(text: &str, at: &Path, detection: &Detection) -> Result<()> {
    let file = SymmetryFile::from_str_at(text, at)?;
    if detection.group.order() == 1 {
        return Ok(());
    }
    let generators = file.group_generators(&detection.group.key)?;
    let group = Group::generate(&detection.group.key, &generators, &detection.tree, at)?;
    anyhow::ensure!(
        group.order() == detection.group.order(),
        "internal: the written file gives a group of order {} instead of {}",
        group.order(),
        detection.group.order()
    );
    Ok(())
}

fn matrix(r: &Matrix3<f64>) -> Value {
    json!((0..3)
        .map(|i| (0..3).map(|j| r[(i, j)]).collect::<Vec<_>>())
        .collect::<Vec<_>>())
}

fn vector(v: &Vector3<f64>) -> Value {
    json!([v.x, v.y, v.z])
}

fn kind(k: &IsometryKind) -> Value {
    match k {
        IsometryKind::Reflection { normal } => {
            json!({"type": "reflection", "normal": vector(normal)})
        }
        IsometryKind::Rotation { axis, order } => {
            json!({"type": "rotation", "axis": vector(axis), "order": order})
        }
        IsometryKind::RotoReflection { axis, order } => {
            json!({"type": "rotoreflection", "axis": vector(axis), "order": order})
        }
        IsometryKind::Inversion => json!({"type": "inversion"}),
    }
}

fn candidate(c: &CandidateReport, names: &[&str]) -> Value {
    json!({
        "isometry": kind(&c.candidate.kind),
        "words": c.words,
        "sources": c.candidate.sources,
        "rotation": matrix(&c.candidate.rotation),
        "verdict": c.verdict.name(),
        "defect": c.defect,
        "reason": c.reason,
        "permutation": c.action.as_ref().map(|a| a.perm.iter().map(|&j| names[j]).collect::<Vec<_>>()),
        "joint_signs": c.action.as_ref().map(|a| a.signs.clone()),
        "mismatches": c.mismatches.iter().map(|m| json!({
            "branch": m.branch.map(|b| names[b]),
            "image": m.image.map(|b| names[b]),
            "what": m.what,
            "relative": m.relative,
        })).collect::<Vec<_>>(),
    })
}

/// The JSON report.
fn report(d: &Detection, args: &DetectArgs, text: &str) -> Value {
    let t = &d.tree;
    let names: Vec<&str> = t.branches.iter().map(|b| b.name.as_str()).collect();
    let feet = t.foot_names();
    json!({
        "urdf": args.urdf.display().to_string(),
        "robot": t.description.name,
        "base": d.base,
        "frame": format!("the frame of the base link \"{}\" (the URDF's axes at that link)", d.base),
        "tolerance": d.tolerance,
        "samples": d.samples,
        "seed": d.seed,
        "branches": t.branches.iter().map(|b| json!({
            "name": b.name,
            "foot": feet[b.foot],
            "joints": b.joints.iter().map(|&j| t.joints[j].name.as_str()).collect::<Vec<_>>(),
            "class": b.class,
        })).collect::<Vec<_>>(),
        "group": {
            "key": d.group.key,
            "name": d.group.name,
            "order": d.group.order(),
            "elements": d.group.elements.iter().map(|e| e.name.as_str()).collect::<Vec<_>>(),
            "generators": d.generators[..d.group_generators].iter().map(|g| g.entry.name.as_str()).collect::<Vec<_>>(),
            "branch_orbits": d.group.branch_orbits().iter().map(|o| o.iter().map(|&b| names[b]).collect::<Vec<_>>()).collect::<Vec<_>>(),
        },
        "groups": d.groups.iter().map(|(k, g, c)| json!({"key": k, "generators": g, "comment": c})).collect::<Vec<_>>(),
        "generators": d.generators.iter().map(|g| json!({
            "name": g.entry.name,
            "words": g.words,
            "defect": g.defect,
            "permutation": g.entry.permutation,
            "rotation": g.entry.rotation,
            "joint_signs": g.entry.joint_signs,
        })).collect::<Vec<_>>(),
        "element_defects": d.element_defects.iter().map(|(n, v)| (n.clone(), json!(v))).collect::<serde_json::Map<_, _>>(),
        "candidates": d.candidates.iter().map(|c| candidate(c, &names)).collect::<Vec<_>>(),
        "out": args.out.as_ref().map(|p| p.display().to_string()),
        "symmetry_toml": text,
    })
}

fn print_summary(d: &Detection, args: &DetectArgs) -> Result<()> {
    outln!(
        "{}: group {} (order {}), R_g in the frame of base link \"{}\"",
        args.urdf.display(),
        d.group.name,
        d.group.order(),
        d.base
    );
    for g in &d.generators {
        outln!(
            "  {:<6} {} (defect {:.3e})",
            g.entry.name,
            g.words,
            g.defect
        );
    }
    for (k, g, _) in &d.groups {
        outln!("  group {k} = [{}]", g.join(", "));
    }
    let accepted = d.candidates.iter().filter(|c| c.verdict.accepted()).count();
    outln!(
        "{} candidates tried, {accepted} accepted at tolerance {:e} (--json lists each with its reason):",
        d.candidates.len(),
        d.tolerance
    );
    for c in d.candidates.iter().filter(|c| c.action.is_some()) {
        outln!("  {:<21} {}: {}", c.verdict.name(), c.words, c.reason);
    }
    if let Some(out) = &args.out {
        outln!("wrote {}", out.display());
    }
    Ok(())
}
