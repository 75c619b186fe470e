//! Contact and GRF training end to end on small fixtures in the real layouts: preprocess, train
//! on history windows, evaluate per leg and per test sequence.

use crate::fixtures_data::{quadsdk_arrays, umich_arrays, write};
use assert_cmd::Command;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn mshgnn() -> Command {
    let mut c = Command::cargo_bin("mshgnn").unwrap();
    c.current_dir(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../.."));
    c
}

fn ok(c: &mut Command) -> Vec<u8> {
    let o = c.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o.stdout
}

fn config(dir: &Path, body: &str) -> PathBuf {
    let p = dir.join("exp.toml");
    std::fs::write(&p, body).unwrap();
    p
}

#[test]
fn contact_model_trains_on_windows_and_reports_f1_per_leg() {
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("raw");
    std::fs::create_dir(&raw).unwrap();
    for (name, rows) in [("grass", 60), ("rock", 50), ("forest", 40)] {
        write(&raw.join(format!("{name}.mat")), &umich_arrays(rows));
    }
    let store = dir.path().join("store");
    ok(mshgnn().args([
        "preprocess",
        "--format",
        "umich-contact",
        "--input",
        raw.to_str().unwrap(),
        "--output",
        store.to_str().unwrap(),
    ]));
    let cfg = config(
        dir.path(),
        &format!(
            r#"[model]
task = "contact"
robot = "mini_cheetah"
kind = "ms-hgnn"
group = "k4"
inputs = ["imu_acc", "imu_omega", "q", "dq", "p", "v"]
history = 10
hidden = 8
layers = 2
window_norm = "per-channel"
[data]
store = {store:?}
test_sequences = ["forest"]
[train]
batch_size = 16
lr = 1e-3
epochs = 1
"#
        ),
    );
    let run = dir.path().join("run");
    ok(mshgnn().args([
        "train",
        "--quiet",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        run.to_str().unwrap(),
    ]));
    let v: Value = serde_json::from_slice(&ok(mshgnn().args([
        "eval",
        "--json",
        "--checkpoint",
        run.to_str().unwrap(),
    ])))
    .unwrap();
    let legs = v["f1_per_leg"].as_object().unwrap();
    assert_eq!(legs.len(), 4);
    assert!(legs.contains_key("FL_foot") && legs.contains_key("RR_foot"));
    assert!((0.0..=1.0).contains(&v["f1_avg"].as_f64().unwrap()));
    assert!((0.0..=1.0).contains(&v["state_acc"].as_f64().unwrap()));
    // forest: 40 rows, windows of 10 -> 31 test windows.
    assert_eq!(v["test_windows"], 31);
    // A trained checkpoint stays equivariant.
    let c: Value = serde_json::from_slice(&ok(mshgnn().args([
        "check-equivariance",
        "--json",
        "--checkpoint",
        run.to_str().unwrap(),
    ])))
    .unwrap();
    assert_eq!(c["ok"], true);
}

#[test]
fn grf_models_train_and_report_rmse_per_test_sequence() {
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("raw");
    std::fs::create_dir(&raw).unwrap();
    let yaw = [0.0, 0.0, (0.3f64).sin(), (0.3f64).cos()];
    for (name, rows) in [("train_a", 50), ("unseen_speed", 30), ("unseen_all", 30)] {
        write(&raw.join(format!("{name}.mat")), &quadsdk_arrays(rows, yaw));
    }
    let store = dir.path().join("store");
    ok(mshgnn().args([
        "preprocess",
        "--format",
        "quadsdk-grf",
        "--input",
        raw.to_str().unwrap(),
        "--output",
        store.to_str().unwrap(),
    ]));
    for (kind, dims) in [("ms-hgnn", 3), ("mi-hgnn", 1)] {
        let cfg = config(
            dir.path(),
            &format!(
                r#"[model]
task = "grf"
robot = "a1"
kind = "{kind}"
group = "c2"
inputs = ["imu_acc", "imu_omega", "q", "dq", "tau"]
history = 8
hidden = 8
layers = 2
grf_dims = {dims}
window_norm = "per-channel"
[data]
store = {store:?}
test_sequences = ["unseen_speed", "unseen_all"]
[train]
batch_size = 16
lr = 1e-3
epochs = 1
"#
            ),
        );
        let run = dir.path().join(format!("run-{kind}"));
        ok(mshgnn().args([
            "train",
            "--quiet",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            run.to_str().unwrap(),
        ]));
        let v: Value = serde_json::from_slice(&ok(mshgnn().args([
            "eval",
            "--json",
            "--checkpoint",
            run.to_str().unwrap(),
        ])))
        .unwrap();
        assert!(v["rmse"].as_f64().unwrap().is_finite());
        let per = v["rmse_per_sequence"].as_object().unwrap();
        assert_eq!(per.len(), 2, "{kind}");
        assert!(per.contains_key("unseen_speed") && per.contains_key("unseen_all"));
        // --data evaluates another store with the run's own statistics.
        let v: Value = serde_json::from_slice(&ok(mshgnn().args([
            "eval",
            "--json",
            "--checkpoint",
            run.to_str().unwrap(),
            "--data",
            store.to_str().unwrap(),
        ])))
        .unwrap();
        assert_eq!(v["rmse_per_sequence"].as_object().unwrap().len(), 3);
        // The same store twice would count its windows twice: refused.
        let o = mshgnn()
            .args(["eval", "--checkpoint", run.to_str().unwrap(), "--data"])
            .args([store.to_str().unwrap(), store.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains("twice"), "{err}");
    }
}

#[test]
fn sequences_shorter_than_a_window_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("raw");
    std::fs::create_dir(&raw).unwrap();
    write(&raw.join("short.mat"), &umich_arrays(5));
    let store = dir.path().join("store");
    ok(mshgnn().args([
        "preprocess",
        "--format",
        "umich-contact",
        "--input",
        raw.to_str().unwrap(),
        "--output",
        store.to_str().unwrap(),
    ]));
    let cfg = config(
        dir.path(),
        &format!(
            "[model]\ntask = \"contact\"\nrobot = \"mini_cheetah\"\nkind = \"ms-hgnn\"\ngroup = \"c2\"\ninputs = [\"q\"]\nhistory = 10\nhidden = 8\nlayers = 1\n[data]\nstore = {store:?}\n"
        ),
    );
    let o = mshgnn()
        .args([
            "train",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            dir.path().join("run").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("short") && err.contains("fewer than one window"),
        "{err}"
    );
    // The message names the store the sequence is in.
    assert!(err.contains(store.to_str().unwrap()), "{err}");
}

#[test]
fn shipped_simulated_samples_train_contact_and_grf_models() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = tempfile::tempdir().unwrap();
    for (format, file, task, robot, group, inputs, metric) in [
        (
            "umich-contact",
            "mini_cheetah-trot.mat",
            "contact",
            "mini_cheetah",
            "k4",
            r#"["imu_acc", "imu_omega", "q", "dq", "p", "v"]"#,
            "f1_avg",
        ),
        (
            "quadsdk-grf",
            "a1-trot.mat",
            "grf",
            "a1",
            "c2",
            r#"["imu_acc", "imu_omega", "q", "dq", "tau"]"#,
            "rmse",
        ),
    ] {
        let store = dir.path().join(format!("store-{task}"));
        let input = root.join("datasets/sim").join(file);
        ok(mshgnn().args([
            "preprocess",
            "--format",
            format,
            "--input",
            input.to_str().unwrap(),
            "--output",
            store.to_str().unwrap(),
        ]));
        let cfg = config(
            dir.path(),
            &format!(
                "[model]\ntask = \"{task}\"\nrobot = \"{robot}\"\nkind = \"ms-hgnn\"\ngroup = \"{group}\"\ninputs = {inputs}\nhistory = 20\nhidden = 8\nlayers = 2\nwindow_norm = \"per-channel\"\n[data]\nstore = {store:?}\nstride = 10\n[train]\nbatch_size = 32\nlr = 1e-3\nepochs = 1\n"
            ),
        );
        let run = dir.path().join(format!("run-{task}"));
        ok(mshgnn().args([
            "train",
            "--quiet",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            run.to_str().unwrap(),
        ]));
        let v: Value = serde_json::from_slice(&ok(mshgnn().args([
            "eval",
            "--json",
            "--checkpoint",
            run.to_str().unwrap(),
            "--data",
            store.to_str().unwrap(),
        ])))
        .unwrap();
        assert!(v[metric].as_f64().unwrap().is_finite(), "{task}: {v}");
    }
}
