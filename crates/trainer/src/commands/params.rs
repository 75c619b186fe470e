//! `mshgnn params`: the parameter count of an experiment's model.

use crate::experiment::Experiment;
use crate::outln;
use crate::output::print_json;
use crate::robots::load_robot;
use anyhow::Result;
use mshgnn_model::Network;
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `mshgnn params`.
#[derive(Debug, clap::Args)]
pub struct ParamsArgs {
    /// Experiment file.
    #[arg(long)]
    pub config: PathBuf,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `mshgnn params`.
pub fn run(args: &ParamsArgs) -> Result<()> {
    let e = Experiment::from_file(&args.config)?;
    let robot = load_robot(&e.model.robot, None)?;
    let net = Network::new(&e.model, &robot)?;
    let params = net.num_params_any()?;
    let [nb, nj, nf] = net.graph.counts();
    if args.json {
        print_json(&json!({
            "params": params,
            "experiment": e.name(),
            "kind": net.spec.kind.name(),
            "model": e.model_name(),
            "graph": net.graph.kind.name(),
            "group": net.graph.group.name,
            "nodes": {"base": nb, "joint": nj, "foot": nf},
            "edge_types": net.graph.edge_types.len(),
            "in_widths": net.encoder.in_widths(),
            "hidden": e.model.hidden,
            "layers": e.model.layers,
        }))
    } else if !net.spec.kind.is_graph() {
        outln!(
            "{}: {params} parameters ({} on {}, {} inputs x {} steps)",
            e.name(),
            e.model_name(),
            robot.name(),
            net.encoder.layout.width,
            net.spec.history
        );
        Ok(())
    } else {
        outln!(
            "{}: {params} parameters ({} on {}, group {}, {} edge types)",
            e.name(),
            net.graph.kind.name(),
            robot.name(),
            net.graph.group.name,
            net.graph.edge_types.len()
        );
        Ok(())
    }
}
