//! `mshgnn graph`: the heterogeneous graph of a robot and group, as JSON, DOT or SVG.

use crate::outln;
use crate::output::print_json;
use crate::robots::load_robot;
use anyhow::Result;
use mshgnn_data::write_atomic;
use mshgnn_graph::HeteroGraph;
use mshgnn_morphology::Robot;
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `mshgnn graph`.
#[derive(Debug, clap::Args)]
pub struct GraphArgs {
    /// Robot: a folder under configs/robots/ or a path to a symmetry.toml.
    #[arg(long)]
    pub robot: String,
    /// Group key (e.g. k4), `trivial`, or `mi-hgnn` for the MI-HGNN graph.
    #[arg(long)]
    pub group: String,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Write Graphviz DOT here.
    #[arg(long)]
    pub dot: Option<PathBuf>,
    /// Write an SVG picture here.
    #[arg(long)]
    pub svg: Option<PathBuf>,
}

/// Builds the graph a `--group` value names.
pub fn build(robot: &Robot, group: &str) -> Result<HeteroGraph> {
    Ok(if group == "mi-hgnn" {
        HeteroGraph::mi_hgnn(&robot.tree)?
    } else {
        HeteroGraph::ms_hgnn(&robot.tree, &robot.group(group)?)?
    })
}

/// Runs `mshgnn graph`.
pub fn run(args: &GraphArgs) -> Result<()> {
    let robot = load_robot(&args.robot, None)?;
    let graph = build(&robot, &args.group)?;
    let check = graph.check_automorphisms();
    let [nb, nj, nf] = graph.counts();
    let summary = json!({
        "robot": robot.name(),
        "kind": graph.kind.name(),
        "group": graph.group.name,
        "order": graph.group.order(),
        "nodes": { "base": nb, "joint": nj, "foot": nf },
        "classes": graph.classes.iter().map(|c| json!({"name": c.name, "orbit": c.orbit.iter().map(|&b| robot.tree.branches[b].name.as_str()).collect::<Vec<_>>()})).collect::<Vec<_>>(),
        "edge_types": graph.edge_types.iter().map(|e| json!({
            "name": e.name, "src": e.src.name(), "dst": e.dst.name(), "edges": e.edges.len(), "aggregation": e.aggregation.name(),
        })).collect::<Vec<_>>(),
        "automorphisms_checked": check.as_ref().map(|n| *n).unwrap_or(0),
        "automorphism_ok": check.is_ok(),
        "automorphism_error": check.as_ref().err().map(|e| e.to_string()),
    });
    if let Some(path) = &args.dot {
        write_atomic(
            path,
            mshgnn_graph::render::to_dot(&graph, &robot.tree).as_bytes(),
        )?;
    }
    if let Some(path) = &args.svg {
        write_atomic(
            path,
            mshgnn_graph::render::to_svg(&graph, &robot.tree).as_bytes(),
        )?;
    }
    if args.json {
        print_json(&summary)?;
    } else {
        outln!(
            "{} graph of {} under {} (order {})",
            graph.kind.name(),
            robot.name(),
            graph.group.name,
            graph.group.order()
        );
        outln!("nodes: {nb} base, {nj} joint, {nf} foot");
        for e in &graph.edge_types {
            outln!(
                "  {:<20} {:>5} -> {:<5} {:>3} edges  {}",
                e.name,
                e.src.name(),
                e.dst.name(),
                e.edges.len(),
                e.aggregation.name()
            );
        }
        match &check {
            Ok(n) => outln!("automorphisms: all {n} group elements preserve every edge type"),
            Err(e) => outln!("automorphism check FAILED: {e}"),
        }
    }
    check?;
    Ok(())
}
