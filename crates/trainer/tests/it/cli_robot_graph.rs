//! `mshgnn robot`, `graph`, `params` and `check-equivariance` as a user runs them.

use assert_cmd::Command;
use serde_json::Value;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn mshgnn() -> Command {
    let mut c = Command::cargo_bin("mshgnn").unwrap();
    c.current_dir(root());
    c
}

fn json(args: &[&str]) -> Value {
    let out = mshgnn().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("stdout is not one JSON object: {e}"))
}

#[test]
fn robot_json_lists_joints_feet_branches_and_the_cayley_table() {
    let v = json(&[
        "robot",
        "--robot",
        "mini_cheetah",
        "--group",
        "k4",
        "--json",
    ]);
    assert_eq!(v["robot"], "mini_cheetah");
    assert_eq!(v["base"], "trunk");
    assert_eq!(v["joints"].as_array().unwrap().len(), 12);
    assert_eq!(v["feet"][0], "FL_foot");
    assert_eq!(v["branches"][1]["name"], "FR");
    assert_eq!(v["branches"][1]["joints"][2], "FR_calf_joint");
    assert_eq!(v["group"]["name"], "K4");
    assert_eq!(v["group"]["order"], 4);
    let cayley = v["group"]["cayley"].as_array().unwrap();
    assert_eq!(cayley[1][2], 3, "gs * gt = gs*gt");
    assert!(v["symmetry_defect"]["gs"].as_f64().unwrap() < 1e-9);
    assert!((v["total_mass"].as_f64().unwrap() - 8.972).abs() < 1e-6);
}

#[test]
fn robot_with_a_bare_urdf_gives_tree_and_branches_only() {
    let urdf = root().join("configs/robots/solo/robot.urdf");
    let v = json(&["robot", "--urdf", urdf.to_str().unwrap(), "--json"]);
    assert_eq!(v["branches"].as_array().unwrap().len(), 4);
    assert!(v.get("group").is_none());
}

#[test]
fn robot_reports_the_symmetry_defect_of_the_real_solo_description() {
    let real = root().join("../shared/robots/solo12.urdf");
    if !real.exists() {
        return;
    }
    let v = json(&[
        "robot",
        "--robot",
        "solo",
        "--group",
        "k4",
        "--urdf",
        real.to_str().unwrap(),
        "--json",
    ]);
    let gt = v["symmetry_defect"]["gt"].as_f64().unwrap();
    assert!(gt > 1e-3 && gt < 0.1, "{gt}");
}

#[test]
fn a_broken_urdf_fails_with_the_file_named_and_no_panic() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.urdf");
    std::fs::write(&bad, "<robot name=\"x\"><link name=\"a\"/><joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"ghost\"/></joint></robot>").unwrap();
    let out = mshgnn()
        .args(["robot", "--urdf", bad.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.urdf") && err.contains("ghost") && !err.contains("panicked"),
        "{err}"
    );
}

#[test]
fn unknown_robot_and_group_are_clear_errors() {
    let out = mshgnn()
        .args(["robot", "--robot", "no_such_robot"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("mini_cheetah"));
    let out = mshgnn()
        .args(["graph", "--robot", "a1", "--group", "k4"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("group \"k4\""));
}

#[test]
fn graph_json_has_counts_edge_types_and_automorphisms() {
    let v = json(&[
        "graph",
        "--robot",
        "mini_cheetah",
        "--group",
        "c2",
        "--json",
    ]);
    assert_eq!(v["group"], "C2");
    assert_eq!(v["order"], 2);
    assert_eq!(v["nodes"]["base"], 2);
    assert_eq!(v["nodes"]["joint"], 12);
    assert_eq!(v["edge_types"].as_array().unwrap().len(), 8);
    assert_eq!(v["automorphisms_checked"], 2);
    assert_eq!(v["automorphism_ok"], true);
    let mi = json(&[
        "graph",
        "--robot",
        "mini_cheetah",
        "--group",
        "mi-hgnn",
        "--json",
    ]);
    assert_eq!(mi["nodes"]["base"], 1);
    assert_eq!(mi["edge_types"].as_array().unwrap().len(), 5);
    let c3 = json(&["graph", "--robot", "tripod", "--group", "c3", "--json"]);
    assert_eq!(c3["nodes"]["base"], 3);
    assert_eq!(c3["edge_types"][0]["aggregation"], "mean");
}

#[test]
fn graph_writes_dot_and_svg_files() {
    let dir = tempfile::tempdir().unwrap();
    let dot = dir.path().join("g.dot");
    let svg = dir.path().join("g.svg");
    mshgnn()
        .args([
            "graph",
            "--robot",
            "solo",
            "--group",
            "k4",
            "--dot",
            dot.to_str().unwrap(),
            "--svg",
            svg.to_str().unwrap(),
        ])
        .assert()
        .success();
    assert!(std::fs::read_to_string(&dot)
        .unwrap()
        .starts_with("digraph"));
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
}

#[test]
fn params_match_the_reference_counts_exactly() {
    for (config, expected) in [("mi-hgnn", 1_585_282), ("c2", 2_407_810), ("k4", 2_144_642)] {
        let path = format!("configs/experiments/contact-mini_cheetah-{config}.toml");
        let v = json(&["params", "--config", &path, "--json"]);
        assert_eq!(v["params"], expected, "{config}");
    }
}

#[test]
fn check_equivariance_passes_on_the_tripod_and_fails_with_the_literal_encoder() {
    let v = json(&[
        "check-equivariance",
        "--config",
        "configs/experiments/check-tripod-c3.toml",
        "--json",
    ]);
    assert_eq!(v["ok"], true);
    assert!(v["max_rel_error"].as_f64().unwrap() < 1e-4);
    assert_eq!(v["per_element"].as_object().unwrap().len(), 3);

    let dir = tempfile::tempdir().unwrap();
    let text =
        std::fs::read_to_string(root().join("configs/experiments/check-tripod-c3.toml")).unwrap();
    let literal = text.replace("[data]", "paper_literal_encoder = true\n\n[data]");
    let path = dir.path().join("literal.toml");
    std::fs::write(&path, literal).unwrap();
    let out = mshgnn()
        .args([
            "check-equivariance",
            "--config",
            path.to_str().unwrap(),
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        !out.status.success(),
        "the paper's literal encoder must fail on C3"
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["ok"], false);
    assert!(v["max_rel_error"].as_f64().unwrap() > 1e-2);
}
