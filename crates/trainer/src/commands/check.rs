//! `mshgnn check-equivariance`: `f(g . x) = g . f(x)` for every group element, on random inputs,
//! with random weights or a checkpoint's.

use crate::checkpoint::load_checkpoint;
use crate::experiment::Experiment;
use crate::outln;
use crate::output::print_json;
use crate::robots::load_robot;
use anyhow::{bail, Result};
use mshgnn_model::Backend;
use mshgnn_model::{check_equivariance_any, EquivarianceReport, Network};
use serde_json::{json, Value};
use std::path::PathBuf;

/// The largest relative error that still passes.
pub const TOLERANCE: f64 = 1e-4;

/// The most random windows one check takes (each is transformed by every group element).
pub const MAX_SAMPLES: usize = 100_000;

/// Arguments of `mshgnn check-equivariance`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// Experiment file (ignored with --checkpoint, which carries its own).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// A run folder or checkpoint file: check trained weights instead of random ones.
    #[arg(long)]
    pub checkpoint: Option<PathBuf>,
    /// Random input windows.
    #[arg(long, default_value_t = 8)]
    pub samples: usize,
    /// Seed of the random weights and inputs.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Backend: ndarray or flex.
    #[arg(long, default_value = "ndarray", value_parser = crate::commands::args::parse_backend)]
    pub backend: Backend,
    /// Use the run's files although they changed since training (each is named on stderr).
    #[arg(long)]
    pub force: bool,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// What one check found: the report and what `--json` prints of it.
pub struct Checked {
    /// The per-element errors.
    pub report: EquivarianceReport,
    /// Every output finite and the largest error within [`TOLERANCE`].
    pub ok: bool,
    /// Whether the kind is equivariant by construction (a baseline MLP or CNN is not).
    pub by_construction: bool,
    /// The JSON object `--json` prints (and the Python module returns).
    pub json: Value,
}

/// Checks a config's random weights or a checkpoint's; the result says whether it passed
/// ([`run`] turns a failure into an error, the Python module returns it).
pub fn check(args: &CheckArgs) -> Result<Checked> {
    if !(1..=MAX_SAMPLES).contains(&args.samples) {
        bail!(
            "--samples {}: the check takes from 1 to {MAX_SAMPLES} input windows",
            args.samples
        );
    }
    let device = args.backend.device();
    device.seed(args.seed);
    let (net, model) = match (&args.checkpoint, &args.config) {
        (Some(dir), _) => {
            let c = load_checkpoint(dir, &device, args.force)?;
            (c.net, c.model)
        }
        (None, Some(config)) => {
            let e = Experiment::from_file(config)?;
            let robot = load_robot(&e.model.robot, None)?;
            let net = Network::new(&e.model, &robot)?;
            let model = net.init_any(&device)?;
            (net, model)
        }
        (None, None) => bail!("give --config FILE or --checkpoint DIR"),
    };
    // Every kind is checked the same way; a baseline that is not equivariant by construction
    // (MLP, CNN, augmented or not) reports its true errors and fails the tolerance.
    let report = check_equivariance_any(&net, &model, args.samples, args.seed, &device);
    let ok = report.finite && report.max_rel_error <= TOLERANCE;
    let json = json!({
        "max_rel_error": report.max_rel_error,
        "per_element": report.per_element.iter().map(|(n, e)| (n.clone(), json!(e))).collect::<serde_json::Map<_, _>>(),
        "ok": ok,
        "finite": report.finite,
        "tolerance": TOLERANCE,
        "group": net.graph.group.name,
        "kind": net.spec.kind.name(),
        "task": net.spec.task.name(),
    });
    Ok(Checked {
        report,
        ok,
        by_construction: net.spec.kind.needs_group(),
        json,
    })
}

/// Runs `mshgnn check-equivariance`; fails when the error exceeds [`TOLERANCE`].
pub fn run(args: &CheckArgs) -> Result<()> {
    let Checked {
        report,
        ok,
        by_construction,
        json,
    } = check(args)?;
    if args.json {
        print_json(&json)?;
    } else {
        for (name, e) in &report.per_element {
            outln!("{name:>12}: max relative error {e:.3e}");
        }
        outln!(
            "{}: max relative error {:.3e} (tolerance {TOLERANCE:e}){}",
            if ok { "equivariant" } else { "NOT equivariant" },
            report.max_rel_error,
            if by_construction {
                ""
            } else {
                " (this kind is not equivariant by construction)"
            }
        );
    }
    if !report.finite {
        bail!(
            "equivariance check failed: the network's outputs are not finite (NaN or infinite \
             weights, or a failed prediction)"
        );
    }
    if !ok {
        bail!(
            "equivariance check failed: max relative error {:.3e} > {TOLERANCE:e}",
            report.max_rel_error
        );
    }
    Ok(())
}
