//! `mshgnn detect-symmetry` as a user runs it: the JSON report, the file it writes and what the
//! other commands make of it, and the errors it refuses bad input with.

use crate::train_eval::{eval, mshgnn, root, train};
use serde_json::Value;
use std::path::Path;

fn urdf(name: &str) -> String {
    root()
        .join("configs/robots")
        .join(name)
        .join("robot.urdf")
        .to_string_lossy()
        .into_owned()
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

/// Runs, expects failure, and returns stderr; stdout must be empty.
fn refused(args: &[&str]) -> String {
    let out = mshgnn().args(args).output().unwrap();
    assert!(!out.status.success(), "{args:?} succeeded");
    assert!(
        out.stdout.is_empty(),
        "{args:?}: stdout {:?}",
        String::from_utf8_lossy(&out.stdout)
    );
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn detect_symmetry_json_lists_every_candidate_with_its_verdict_defect_and_reason() {
    let v = json(&["detect-symmetry", "--urdf", &urdf("solo"), "--json"]);
    assert_eq!(v["group"]["name"], "K4");
    assert_eq!(v["group"]["order"], 4);
    assert_eq!(v["base"], "base_link");
    assert!(v["frame"].as_str().unwrap().contains("base_link"));
    assert_eq!(v["group"]["generators"], serde_json::json!(["gs", "gt"]));
    let candidates = v["candidates"].as_array().unwrap();
    assert!(candidates.len() > 10, "{}", candidates.len());
    let mut verdicts = std::collections::BTreeMap::<String, usize>::new();
    for c in candidates {
        let verdict = c["verdict"].as_str().unwrap().to_string();
        assert!(!c["reason"].as_str().unwrap().is_empty());
        if c["permutation"].is_array() {
            assert!(c["defect"].as_f64().unwrap().is_finite());
        }
        *verdicts.entry(verdict).or_default() += 1;
    }
    assert_eq!(verdicts.get("exact"), Some(&3), "{verdicts:?}");
    assert!(verdicts.get("rejected").copied().unwrap_or(0) > 5);
    for (element, d) in v["element_defects"].as_object().unwrap() {
        assert!(d.as_f64().unwrap() < 1e-9, "{element}");
    }
    assert!(v["symmetry_toml"]
        .as_str()
        .unwrap()
        .contains("[[generators]]"));
}

#[test]
fn detect_symmetry_writes_a_file_that_robot_and_graph_read_as_it_is() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("hexapod.toml");
    let o = mshgnn()
        .args([
            "detect-symmetry",
            "--urdf",
            &urdf("hexapod"),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = String::from_utf8_lossy(&o.stdout);
    assert!(
        summary.contains("group K4") && summary.contains("swaps left and right"),
        "{summary}"
    );
    // Only the file: the temporary it was written to is gone.
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["hexapod.toml"]);
    let path = out.to_str().unwrap();
    let robot = json(&["robot", "--robot", path, "--group", "k4", "--json"]);
    assert_eq!(robot["group"]["name"], "K4");
    assert_eq!(robot["branches"].as_array().unwrap().len(), 6);
    assert!(robot["symmetry_defect"]["gt"].as_f64().unwrap() < 1e-9);
    let graph = json(&["graph", "--robot", path, "--group", "k4", "--json"]);
    assert_eq!(graph["automorphism_ok"], true);
    assert_eq!(graph["nodes"]["base"], 4);
    // Two classes (corner legs, middle legs), |G| = 4 instances each, 3 joints a leg: gt keeps
    // the middle legs, so their orbit has 2 legs and orbit completion repeats each one twice.
    assert_eq!(graph["nodes"]["joint"], 2 * 4 * 3);
}

#[test]
fn detect_symmetry_without_out_prints_the_file() {
    let out = mshgnn()
        .args(["detect-symmetry", "--urdf", &urdf("tripod")])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.starts_with("# Symmetry of \"tripod\""), "{text}");
    assert!(text.contains("c3 = [\"r3z\"]"), "{text}");
    // Saved anywhere, it still finds its URDF.
    let dir = tempfile::tempdir().unwrap();
    let saved = dir.path().join("tripod.toml");
    std::fs::write(&saved, text.as_bytes()).unwrap();
    let robot = json(&[
        "robot",
        "--robot",
        saved.to_str().unwrap(),
        "--group",
        "c3",
        "--json",
    ]);
    assert_eq!(robot["group"]["name"], "C3");
}

#[test]
fn detect_symmetry_refuses_bad_input_with_one_clear_message() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.urdf");
    let e = refused(&[
        "detect-symmetry",
        "--urdf",
        missing.to_str().unwrap(),
        "--json",
    ]);
    assert!(e.contains("missing.urdf"), "{e}");

    let broken = dir.path().join("broken.urdf");
    std::fs::write(&broken, "<robot name=\"x\"><link name=\"a\"></robot>").unwrap();
    let e = refused(&[
        "detect-symmetry",
        "--urdf",
        broken.to_str().unwrap(),
        "--json",
    ]);
    assert!(
        e.contains("broken.urdf") && e.contains("malformed URDF"),
        "{e}"
    );

    let arm = dir.path().join("arm.urdf");
    std::fs::write(
        &arm,
        r#"<robot name="arm">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="a"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"#,
    )
    .unwrap();
    let e = refused(&["detect-symmetry", "--urdf", arm.to_str().unwrap()]);
    assert!(
        e.contains("arm.urdf") && e.contains("no detectable base") && e.contains("shoulder"),
        "{e}"
    );

    let rock = dir.path().join("rock.urdf");
    std::fs::write(&rock, r#"<robot name="rock"><link name="base"/></robot>"#).unwrap();
    let e = refused(&["detect-symmetry", "--urdf", rock.to_str().unwrap()]);
    assert!(e.contains("rock.urdf") && e.contains("no branches"), "{e}");

    let e = refused(&[
        "detect-symmetry",
        "--urdf",
        &urdf("solo"),
        "--base",
        "nowhere",
    ]);
    assert!(e.contains("nowhere") && e.contains("does not exist"), "{e}");
    let e = refused(&[
        "detect-symmetry",
        "--urdf",
        &urdf("solo"),
        "--tolerance",
        "0",
    ]);
    assert!(e.contains("tolerance"), "{e}");
    let out = dir.path().join("no/such/folder/s.toml");
    let e = refused(&[
        "detect-symmetry",
        "--urdf",
        &urdf("solo"),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(e.contains("does not exist"), "{e}");
}

/// A config that trains a tiny momentum model on a detected robot.
fn detected_config(dir: &Path, symmetry: &Path, group: &str) -> std::path::PathBuf {
    let text = format!(
        r#"name = "tiny-detected"
[model]
task = "com"
robot = {robot:?}
kind = "ms-hgnn"
group = "{group}"
inputs = ["q", "dq"]
history = 1
hidden = 8
layers = 2
window_norm = "none"
[data]
store = {store:?}
generate = {{ samples = 300, seed = 3 }}
[train]
batch_size = 64
lr = 3e-3
epochs = 1
seed = 1
"#,
        robot = symmetry,
        store = dir.join("store")
    );
    let path = dir.join("tiny-detected.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_robot_known_only_by_its_urdf_checks_and_trains_from_the_detected_file() {
    let dir = tempfile::tempdir().unwrap();
    let symmetry = dir.path().join("tripod.toml");
    let o = mshgnn()
        .args([
            "detect-symmetry",
            "--urdf",
            &urdf("tripod"),
            "--out",
            symmetry.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let config = detected_config(dir.path(), &symmetry, "c3");
    let check = json(&[
        "check-equivariance",
        "--config",
        config.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(check["ok"], true, "{check}");
    assert_eq!(check["group"], "C3");
    let run = dir.path().join("run");
    train(&config, &run, &[]);
    let v = eval(&run);
    assert!(v["mse"].as_f64().unwrap().is_finite());
}

#[test]
fn the_shipped_experiments_on_detected_files_pass_the_equivariance_check() {
    for (config, group, params) in [
        ("com-hexapod-k4", "K4", 46_310),
        ("com-tripod-detected-c3", "C3", 27_590),
    ] {
        let path = format!("configs/experiments/{config}.toml");
        let check = json(&["check-equivariance", "--config", &path, "--json"]);
        assert_eq!(check["ok"], true, "{config}: {check}");
        assert_eq!(check["group"], group, "{config}");
        let p = json(&["params", "--config", &path, "--json"]);
        assert_eq!(p["params"], params, "{config}: the documented count");
    }
}
