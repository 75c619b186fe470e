//! Graph construction on every shipped robot: shapes, classes, orbit completion, automorphisms.

use mshgnn_graph::{Aggregation, GraphError, GraphOptions, HeteroGraph, NodeType};
use mshgnn_morphology::{Group, Robot};
use std::path::PathBuf;

fn robot(name: &str) -> Robot {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    Robot::from_symmetry_file(
        &root.join("configs/robots").join(name).join("symmetry.toml"),
        None,
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

fn ms(name: &str, group: &str) -> HeteroGraph {
    let r = robot(name);
    let g = r.group(group).unwrap_or_else(|e| panic!("{e}"));
    HeteroGraph::ms_hgnn(&r.tree, &g).unwrap_or_else(|e| panic!("{e}"))
}

fn names(g: &HeteroGraph) -> Vec<&str> {
    g.edge_types.iter().map(|e| e.name.as_str()).collect()
}

#[test]
fn mini_cheetah_k4_has_4_base_12_joint_4_foot_nodes_and_7_edge_types() {
    let g = ms("mini_cheetah", "k4");
    assert_eq!(g.counts(), [4, 12, 4]);
    assert_eq!(g.classes.len(), 1);
    assert_eq!(
        names(&g),
        [
            "base->base/gs",
            "base->base/gt",
            "base->joint",
            "joint->base",
            "joint->joint",
            "foot->joint",
            "joint->foot"
        ]
    );
    let cayley = &g.edge_types[0];
    assert_eq!(cayley.aggregation, Aggregation::Mean);
    assert_eq!(cayley.edges.len(), 4);
}

#[test]
fn mini_cheetah_c2_splits_base_joint_edges_into_front_and_hind() {
    let g = ms("mini_cheetah", "c2");
    assert_eq!(g.counts(), [2, 12, 4]);
    assert_eq!(g.edge_types.len(), 8);
    assert_eq!(
        g.classes
            .iter()
            .map(|c| c.name.as_str())
            .collect::<Vec<_>>(),
        ["FL", "RL"]
    );
    assert!(names(&g).contains(&"base->joint/FL") && names(&g).contains(&"joint->base/RL"));
    // Instance (gs, FL) is the physical FR leg.
    let fr = g
        .feet
        .iter()
        .find(|f| f.class == 0 && f.element == 1)
        .unwrap();
    assert_eq!(fr.branch, 1);
}

#[test]
fn mi_hgnn_has_one_base_node_and_5_edge_types() {
    let r = robot("mini_cheetah");
    let g = HeteroGraph::mi_hgnn(&r.tree).unwrap();
    assert_eq!(g.counts(), [1, 12, 4]);
    assert_eq!(
        names(&g),
        [
            "base->joint",
            "joint->base",
            "joint->joint",
            "foot->joint",
            "joint->foot"
        ]
    );
    assert_eq!(g.edge_types[0].edges.len(), 4);
    assert_eq!(g.check_automorphisms().unwrap(), 1);
}

#[test]
fn tripod_c3_has_3_base_nodes_and_one_leg_class() {
    let g = ms("tripod", "c3");
    assert_eq!(g.counts(), [3, 9, 3]);
    assert_eq!(g.classes.len(), 1);
    // A single generator of order 3: one directed Cayley cycle.
    assert_eq!(g.edge_types[0].edges, vec![(0, 1), (1, 2), (2, 0)]);
}

#[test]
fn trivial_group_gives_one_base_node_and_legs_in_separate_classes() {
    let r = robot("solo");
    let g = HeteroGraph::ms_hgnn(&r.tree, &Group::trivial(&r.tree)).unwrap();
    assert_eq!(g.counts(), [1, 12, 4]);
    assert_eq!(g.classes.len(), 4);
    assert_eq!(g.edge_types.len(), 4 * 2 + 3);
}

#[test]
fn every_shipped_robot_and_group_passes_the_automorphism_check() {
    for (name, groups) in [
        ("mini_cheetah", vec!["c2", "k4"]),
        ("a1", vec!["c2"]),
        ("solo", vec!["c2", "k4"]),
        ("tripod", vec!["c3"]),
    ] {
        for key in groups {
            let g = ms(name, key);
            assert_eq!(
                g.check_automorphisms().unwrap(),
                g.group.order(),
                "{name} {key}"
            );
        }
    }
}

#[test]
fn orbit_completion_replicates_a_branch_on_the_symmetry_plane() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/three_leg.toml");
    let r = Robot::from_symmetry_file(&path, None).unwrap();
    let g = HeteroGraph::ms_hgnn(&r.tree, &r.group("c2").unwrap()).unwrap();
    assert_eq!(g.classes.len(), 2);
    assert_eq!(g.classes[1].orbit, vec![2]);
    // The tail's orbit has one branch but |G| = 2 instances, both reading branch T.
    let tail: Vec<_> = g.feet.iter().filter(|f| f.class == 1).collect();
    assert_eq!(tail.len(), 2);
    assert!(tail.iter().all(|f| f.branch == 2));
    // 2 classes x 2 elements x 2 DOFs joints, 2 x 2 feet.
    assert_eq!(g.counts(), [2, 8, 4]);
    g.check_automorphisms().unwrap();
}

#[test]
fn a_broken_cayley_graph_fails_the_automorphism_check() {
    let mut g = ms("mini_cheetah", "k4");
    // Point one gs edge at the wrong base node: left multiplication no longer preserves it.
    g.edge_types[0].edges[0] = (0, 2);
    g.edge_types[0].edges[2] = (2, 1);
    let err = g.check_automorphisms().unwrap_err();
    assert!(matches!(err, GraphError::NotAutomorphism { .. }), "{err}");
    assert!(err.to_string().contains("base->base/gs"), "{err}");
}

#[test]
fn wiring_a_leg_to_the_wrong_base_node_fails_the_automorphism_check() {
    let mut g = ms("solo", "c2");
    let t = g
        .edge_types
        .iter()
        .position(|e| e.name == "base->joint/FL")
        .unwrap();
    g.edge_types[t].edges[0].0 = 1 - g.edge_types[t].edges[0].0;
    let err = g.check_automorphisms().unwrap_err();
    assert!(err.to_string().contains("base->joint/FL"), "{err}");
}

#[test]
fn validation_rejects_out_of_bounds_edges_and_unreached_node_types() {
    let mut g = ms("a1", "c2");
    g.edge_types[1].edges.push((99, 0));
    assert!(g
        .validate()
        .unwrap_err()
        .to_string()
        .contains("out of bounds"));
    let mut g = ms("a1", "c2");
    g.edge_types.retain(|e| e.dst != NodeType::Foot);
    assert!(g.validate().unwrap_err().to_string().contains("foot"));
    let mut g = ms("a1", "c2");
    g.edge_types[0].edges.pop();
    assert!(g.validate().unwrap_err().to_string().contains("Cayley"));
}

#[test]
fn dense_adjacency_normalises_mean_rows() {
    let g = ms("mini_cheetah", "k4");
    let cayley = g.edge_types[0].dense(4, 4);
    for row in cayley.chunks(4) {
        assert!((row.iter().sum::<f64>() - 1.0).abs() < 1e-15);
    }
    let jj = g
        .edge_types
        .iter()
        .find(|e| e.name == "joint->joint")
        .unwrap()
        .dense(12, 12);
    // The thigh joint (row 1) receives from its hip (column 0) and its calf (column 2).
    assert_eq!(jj[12] + jj[14], 2.0);
}

const NO_FEET: GraphOptions = GraphOptions { feet: false };

#[test]
fn a_graph_without_feet_drops_the_foot_nodes_and_relations_and_keeps_the_rest() {
    let r = robot("solo");
    for key in ["c2", "k4"] {
        let group = r.group(key).unwrap();
        let with = HeteroGraph::ms_hgnn(&r.tree, &group).unwrap();
        let without = HeteroGraph::ms_hgnn_with(&r.tree, &group, NO_FEET).unwrap();
        assert_eq!(
            without.counts(),
            [with.base.len(), with.joints.len(), 0],
            "{key}"
        );
        let kept: Vec<&str> = names(&with)
            .into_iter()
            .filter(|n| !n.contains("foot"))
            .collect();
        assert_eq!(names(&without), kept, "{key}");
        assert_eq!(names(&with).len(), kept.len() + 2, "{key}");
        assert_eq!(without.joints, with.joints, "{key}");
        assert_eq!(
            without.check_automorphisms().unwrap(),
            group.order(),
            "{key}"
        );
    }
    let mi = HeteroGraph::mi_hgnn_with(&r.tree, NO_FEET).unwrap();
    assert_eq!(mi.counts(), [1, 12, 0]);
    assert_eq!(names(&mi), ["base->joint", "joint->base", "joint->joint"]);
    mi.check_automorphisms().unwrap();
}

#[test]
fn a_graph_without_feet_still_checks_orbit_completeness_on_its_joints() {
    let mut g = HeteroGraph::ms_hgnn_with(
        &robot("solo").tree,
        &robot("solo").group("k4").unwrap(),
        NO_FEET,
    )
    .unwrap();
    // Every joint of element 3 relabelled as element 0: no instance is left for element 3.
    for j in g.joints.iter_mut().filter(|j| j.element == 3) {
        j.element = 0;
    }
    let err = g.validate().unwrap_err().to_string();
    assert!(err.contains("orbit") && err.contains("incomplete"), "{err}");
}

#[test]
fn the_default_options_build_the_feet() {
    assert!(GraphOptions::default().feet);
    let r = robot("a1");
    let g = HeteroGraph::ms_hgnn_with(&r.tree, &r.group("c2").unwrap(), GraphOptions::default())
        .unwrap();
    assert_eq!(g.counts(), ms("a1", "c2").counts());
}
