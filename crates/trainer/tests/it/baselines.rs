//! The baselines through the same commands as the graph networks: an MLP (augmented) trains,
//! evaluates, resumes to the bytes of an uninterrupted run and fails the equivariance check
//! honestly; a CNN trains on contact windows and reports per-leg metrics from its predicted
//! state; the equivariant EMLP and ECNN train and pass the check.

use crate::fixtures_data::{umich_arrays, write};
use crate::train_eval::{eval, mshgnn, tiny_config, train};
use serde_json::Value;
use std::path::Path;

fn json_of(args: &[&str]) -> (bool, Value) {
    let o = mshgnn().args(args).output().unwrap();
    let v = serde_json::from_slice(&o.stdout).unwrap_or(Value::Null);
    (o.status.success(), v)
}

/// Trains `config` one epoch into `dir/resumed`, resumes it to two, and checks its `last.bpk`
/// is the bytes of `whole`, the same config trained two epochs at once.
fn assert_resume_gives_the_bytes_of(config: &Path, dir: &Path, whole: &Path) {
    let resumed = dir.join("resumed");
    train(config, &resumed, &["--epochs", "1"]);
    train(config, &resumed, &["--resume", "--epochs", "2"]);
    assert_eq!(
        std::fs::read(resumed.join("last.bpk")).unwrap(),
        std::fs::read(whole.join("last.bpk")).unwrap()
    );
}

/// The tiny momentum config as an augmented MLP (hidden 8, 2 hidden layers).
fn tiny_mlp(dir: &Path, epochs: usize) -> std::path::PathBuf {
    let config = tiny_config(dir, "mlp", "k4", epochs);
    let mut text = std::fs::read_to_string(&config).unwrap();
    text.push_str("augment = true\n");
    std::fs::write(&config, text).unwrap();
    config
}

#[test]
fn an_augmented_mlp_trains_evaluates_resumes_and_fails_the_equivariance_check() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_mlp(dir.path(), 2);
    let (ok, params) = json_of(&["params", "--json", "--config", config.to_str().unwrap()]);
    assert!(ok);
    // 24 -> 8 -> 8 -> 6 with biases.
    assert_eq!(params["params"], 24 * 8 + 8 + 8 * 8 + 8 + 8 * 6 + 6);
    assert_eq!(params["model"], "MLP-Aug (K4)");

    let whole = dir.path().join("whole");
    train(&config, &whole, &[]);
    let info: Value =
        serde_json::from_str(&std::fs::read_to_string(whole.join("run.json")).unwrap()).unwrap();
    assert_eq!(info["params"], params["params"]);
    // The baselines train on the fused engine too (their host pass), and the run says so.
    assert_eq!(info["engine"], "fused");
    let v = eval(&whole);
    for key in ["lin_cos", "ang_cos", "mse", "loss"] {
        assert!(v[key].as_f64().is_some_and(f64::is_finite), "{key}: {v}");
    }
    let o = mshgnn()
        .args(["eval", "--json", "--weights", "last", "--checkpoint"])
        .arg(&whole)
        .output()
        .unwrap();
    assert!(o.status.success());

    // One epoch, then resumed to two: the same bytes as two at once (augmentation included).
    assert_resume_gives_the_bytes_of(&config, dir.path(), &whole);

    // bench trains it on the fused engine and infers on Burn and on the host path.
    let (ok, bench) = json_of(&[
        "bench",
        "--json",
        "--steps",
        "2",
        "--calls",
        "5",
        "--config",
        config.to_str().unwrap(),
    ]);
    assert!(ok, "{bench}");
    assert_eq!(
        (&bench["kind"], &bench["engine"]),
        (&"mlp".into(), &"fused".into())
    );
    assert!(bench["train_samples_per_s"].as_f64().unwrap() > 0.0);
    assert!(bench["backend_infer_samples_per_s"].as_f64().unwrap() > 0.0);
    assert_eq!(bench["host_path"], "host");
    assert!(bench["infer_samples_per_s"].as_f64().unwrap() > 0.0);
    assert!(bench["latency_ms_p50"].as_f64().unwrap() > 0.0);

    let (ok, check) = json_of(&[
        "check-equivariance",
        "--json",
        "--checkpoint",
        whole.to_str().unwrap(),
    ]);
    assert!(!ok, "an MLP passed the equivariance check: {check}");
    assert_eq!(check["ok"], false);
    assert_eq!(check["kind"], "mlp");
    assert!(check["max_rel_error"].as_f64().unwrap() > 1e-2, "{check}");
}

#[test]
fn a_baseline_trains_alike_on_both_engines_and_resumes_across_them() {
    // No dropout in an MLP: same seed, same batches, the same gradients to rounding, so the
    // curves of the host pass and Burn's autodiff agree; a fused run resumes under autodiff.
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_mlp(dir.path(), 2);
    let (fused, autodiff) = (dir.path().join("fused"), dir.path().join("autodiff"));
    train(&config, &fused, &["--engine", "fused", "--threads", "2"]);
    train(&config, &autodiff, &["--engine", "autodiff"]);
    let (a, b) = (
        crate::train_eval::losses(&fused),
        crate::train_eval::losses(&autodiff),
    );
    assert_eq!(a.len(), 2);
    for ((ta, va), (tb, vb)) in a.iter().zip(&b) {
        assert!(
            (ta - tb).abs() <= 1e-4 * tb.abs(),
            "train loss {ta} vs {tb}"
        );
        assert!((va - vb).abs() <= 1e-4 * vb.abs(), "val loss {va} vs {vb}");
    }
    train(
        &config,
        &fused,
        &["--engine", "autodiff", "--resume", "--epochs", "3"],
    );
    assert_eq!(crate::train_eval::losses(&fused).len(), 3);
}

#[test]
fn augment_without_a_group_or_on_a_graph_network_is_refused_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_mlp(dir.path(), 1);
    let text = std::fs::read_to_string(&config).unwrap();
    std::fs::write(&config, text.replace("group = \"k4\"\n", "")).unwrap();
    let o = mshgnn()
        .args(["params", "--config"])
        .arg(&config)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("train.augment"),
        "{err}"
    );
    std::fs::write(
        &config,
        text.replace("kind = \"mlp\"", "kind = \"ms-hgnn\""),
    )
    .unwrap();
    let o = mshgnn()
        .args(["params", "--config"])
        .arg(&config)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("train.augment"),
        "{err}"
    );
}

#[test]
fn a_cnn_trains_on_contact_windows_and_reports_per_leg_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let config = contact_config(dir.path(), "cnn", "c2", "augment = true\n");
    let run = dir.path().join("run");
    train(&config, &run, &[]);
    let v = eval(&run);
    let legs = v["f1_per_leg"].as_object().unwrap();
    assert_eq!(legs.len(), 4);
    assert!((0.0..=1.0).contains(&v["state_acc"].as_f64().unwrap()));
    assert!(v["loss"].as_f64().is_some_and(|l| l.is_finite() && l > 0.0));
    // forest: 40 rows, windows of 8 -> 33 test windows.
    assert_eq!(v["test_windows"], 33);
    // 54 channels, 8 steps -> 128 x 2 after the pools; 16 states.
    let info: Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("run.json")).unwrap()).unwrap();
    let conv = 54 * 64 * 3 + 64 + 64 * 64 * 3 + 64 + 64 * 128 * 3 + 128 + 128 * 128 * 3 + 128;
    let fc = 256 * 2048 + 2048 + 2048 * 512 + 512 + 512 * 16 + 16;
    assert_eq!(info["params"], conv + fc);
    // Dropout and augmentation draws are seeded per epoch: one epoch resumed to two gives the
    // bytes of two at once.
    assert_resume_gives_the_bytes_of(&config, dir.path(), &run);
    let (ok, check) = json_of(&[
        "check-equivariance",
        "--json",
        "--samples",
        "2",
        "--checkpoint",
        run.to_str().unwrap(),
    ]);
    assert!(!ok && check["ok"] == false, "{check}");
}

/// A contact store of three short UMich-layout sequences (forest held out) and a config of
/// `kind` on it: history 8, two epochs, `extra` appended to `[train]`.
fn contact_config(dir: &Path, kind: &str, group: &str, extra: &str) -> std::path::PathBuf {
    let raw = dir.join("raw");
    std::fs::create_dir(&raw).unwrap();
    for (name, rows) in [("grass", 60), ("rock", 50), ("forest", 40)] {
        write(&raw.join(format!("{name}.mat")), &umich_arrays(rows));
    }
    let store = dir.join("store");
    let o = mshgnn()
        .args(["preprocess", "--format", "umich-contact", "--input"])
        .arg(&raw)
        .arg("--output")
        .arg(&store)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let config = dir.join(format!("{kind}.toml"));
    std::fs::write(
        &config,
        format!(
            r#"[model]
task = "contact"
robot = "mini_cheetah"
kind = "{kind}"
group = "{group}"
inputs = ["imu_acc", "imu_omega", "q", "dq", "p", "v"]
history = 8
window_norm = "per-channel"
[data]
store = {store:?}
test_sequences = ["forest"]
[train]
batch_size = 16
lr = 1e-4
epochs = 2
{extra}"#
        ),
    )
    .unwrap();
    config
}

#[test]
fn a_trained_emlp_passes_the_equivariance_check_and_resumes_to_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "emlp", "k4", 2);
    let (ok, params) = json_of(&["params", "--json", "--config", config.to_str().unwrap()]);
    assert!(ok, "{params}");
    assert_eq!(params["model"], "EMLP K4");
    // Fewer free parameters than the dense 24 -> 8 -> 8 -> 6 MLP: the layers are constrained.
    let dense = 24 * 8 + 8 + 8 * 8 + 8 + 8 * 6 + 6;
    assert!(
        params["params"].as_u64().unwrap() < dense as u64,
        "{params}"
    );
    let whole = dir.path().join("whole");
    train(&config, &whole, &[]);
    let v = eval(&whole);
    assert!(v["lin_cos"].as_f64().is_some_and(f64::is_finite), "{v}");
    assert_resume_gives_the_bytes_of(&config, dir.path(), &whole);
    let (ok, check) = json_of(&[
        "check-equivariance",
        "--json",
        "--checkpoint",
        whole.to_str().unwrap(),
    ]);
    assert!(ok, "a trained EMLP failed the equivariance check: {check}");
    assert!(check["max_rel_error"].as_f64().unwrap() < 1e-4, "{check}");
}

#[test]
fn a_trained_ecnn_predicts_contact_states_and_passes_the_equivariance_check() {
    let dir = tempfile::tempdir().unwrap();
    let config = contact_config(dir.path(), "ecnn", "k4", "");
    let run = dir.path().join("run");
    train(&config, &run, &["--epochs", "1"]);
    let v = eval(&run);
    assert_eq!(v["f1_per_leg"].as_object().unwrap().len(), 4);
    assert_eq!(v["test_windows"], 33);
    let (ok, check) = json_of(&[
        "check-equivariance",
        "--json",
        "--samples",
        "2",
        "--checkpoint",
        run.to_str().unwrap(),
    ]);
    assert!(ok, "a trained ECNN failed the equivariance check: {check}");
    assert_eq!(check["kind"], "ecnn");
}

#[test]
fn patience_on_the_command_line_overrides_the_config_and_zero_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_mlp(dir.path(), 1);
    let run = dir.path().join("run");
    train(&config, &run, &["--patience", "3"]);
    let saved = std::fs::read_to_string(run.join("config.toml")).unwrap();
    assert!(saved.contains("patience = 3"), "{saved}");
    let o = mshgnn()
        .args(["train", "--patience", "0", "--config"])
        .arg(&config)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
