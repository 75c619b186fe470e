//! Pictures of graphs with more branch classes than the colour palettes hold still end, and still
//! draw and name every edge type.

use mshgnn_graph::render::{to_dot, to_svg};
use mshgnn_graph::HeteroGraph;
use mshgnn_morphology::{Description, Group, KinematicTree, TreeOptions};
use std::path::Path;

/// A base with `legs` one-joint legs whose feet lie at different angles; under the trivial group
/// each leg is its own orbit, hence its own branch class.
fn many_legs(legs: usize) -> KinematicTree {
    let mut text = String::from(
        r#"<robot name="centipede"><link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>"#,
    );
    for k in 0..legs {
        let a = k as f64 * std::f64::consts::TAU / legs as f64;
        let (x, y) = (a.cos(), a.sin());
        text.push_str(&format!(
            r#"<link name="l{k}"><inertial><mass value="0.1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link><link name="f{k}"/>
<joint name="j{k}" type="revolute"><parent link="base"/><child link="l{k}"/><origin xyz="{x} {y} 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="ff{k}" type="fixed"><parent link="l{k}"/><child link="f{k}"/><origin xyz="0 0 -0.3"/></joint>"#
        ));
    }
    text.push_str("</robot>");
    let d = Description::from_str_at(&text, Path::new("centipede.urdf")).expect("loads");
    KinematicTree::new(d, &TreeOptions::default()).expect("tree")
}

#[test]
fn graph_with_1000_branch_classes_renders_to_svg_and_dot() {
    let tree = many_legs(1000);
    let graph = HeteroGraph::ms_hgnn(&tree, &Group::trivial(&tree)).expect("graph");
    assert_eq!(graph.classes.len(), 1000);
    // Cayley edges of the trivial group, two per class, three kinematic.
    let types = graph.edge_types.len();
    assert!(types >= 2003, "{types} edge types");

    let svg = to_svg(&graph, &tree);
    assert!(
        svg.starts_with("<svg") || svg.starts_with("<?xml"),
        "{}",
        &svg[..80]
    );
    assert!(svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("class=\"legend-edge\"").count(), types);
    assert!(svg.contains("data-edge-type=\"joint-&gt;base/f999\""));

    let dot = to_dot(&graph, &tree);
    assert!(dot.trim_end().ends_with('}'));
    // Every joint node and foot node is drawn.
    for id in ["j999 [", "f999 ["] {
        assert!(dot.contains(id), "{id} missing");
    }
}
