//! `train`, `eval` and `--resume` end to end on a tiny generated Solo set, plus bad input.

use assert_cmd::Command;
use serde_json::Value;
use std::path::{Path, PathBuf};

pub(crate) fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

pub(crate) fn mshgnn() -> Command {
    let mut c = Command::cargo_bin("mshgnn").unwrap();
    c.current_dir(root());
    c
}

pub(crate) fn tiny_config(dir: &Path, kind: &str, group: &str, epochs: usize) -> PathBuf {
    let text = format!(
        r#"name = "tiny"
[model]
task = "com"
robot = "solo"
kind = "{kind}"
group = "{group}"
inputs = ["q", "dq"]
history = 1
hidden = 8
layers = 2
window_norm = "none"
[data]
store = {store:?}
generate = {{ samples = 400, seed = 3 }}
[train]
batch_size = 64
lr = 3e-3
epochs = {epochs}
seed = 1
"#,
        store = dir.join("store")
    );
    let path = dir.join(format!("tiny-{kind}-{group}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

pub(crate) fn train(config: &Path, out: &Path, extra: &[&str]) {
    let o = mshgnn()
        .args([
            "train",
            "--quiet",
            "--config",
            config.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .args(extra)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

pub(crate) fn eval(run: &Path) -> Value {
    let o = mshgnn()
        .args(["eval", "--json", "--checkpoint", run.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn train_then_eval_gives_the_momentum_metrics_and_a_traceable_run() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 2);
    let run = dir.path().join("run");
    train(&config, &run, &[]);
    for f in [
        "config.toml",
        "run.json",
        "metrics.csv",
        "best.bpk",
        "last.bpk",
        "last-optim.bpk",
        "standardization.json",
    ] {
        assert!(run.join(f).is_file(), "{f} missing");
    }
    let csv = std::fs::read_to_string(run.join("metrics.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    let v = eval(&run);
    for k in ["lin_cos", "ang_cos", "mse"] {
        assert!(v[k].as_f64().unwrap().is_finite(), "{k}");
    }
    // The test split is extended by its K4 orbit: 15 % of 400 = 60 samples x 4.
    assert_eq!(v["test_windows"], 240);
    assert_eq!(v["run"]["seed"], 1);
    assert!(v["run"]["data_checksum"].as_str().unwrap().len() >= 32);
    assert!(v["run"]["finished"].is_string());
    assert!(dir.path().join("store/solo-com.npz").is_file());
}

#[test]
fn the_same_seed_gives_the_same_weights() {
    // Burn gives every parameter a random id in the record, so compare what the weights compute:
    // the training curve and the test predictions' metrics, to the last bit.
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "k4", 1);
    let runs: Vec<(String, Value)> = [("a", None), ("b", None), ("c", Some("9"))]
        .iter()
        .map(|(name, seed)| {
            let run = dir.path().join(name);
            let extra: Vec<&str> = seed.map(|s| vec!["--seed", s]).unwrap_or_default();
            train(&config, &run, &extra);
            let csv = std::fs::read_to_string(run.join("metrics.csv")).unwrap();
            // Drop the wall-clock column.
            let losses = csv
                .lines()
                .map(|l| l.rsplit_once(',').map(|(a, _)| a).unwrap_or(l).to_string())
                .collect::<Vec<_>>()
                .join("\n");
            let mut v = eval(&run);
            v.as_object_mut()
                .unwrap()
                .retain(|k, _| ["lin_cos", "ang_cos", "mse"].contains(&k.as_str()));
            (losses, v)
        })
        .collect();
    assert_eq!(runs[0], runs[1], "same seed, different results");
    assert_ne!(runs[0].1, runs[2].1, "different seeds, same results");
}

#[test]
fn resume_continues_from_the_last_epoch() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "mi-hgnn", "k4", 1);
    let run = dir.path().join("run");
    train(&config, &run, &[]);
    // A second train into the same folder without --resume is refused.
    let o = mshgnn()
        .args([
            "train",
            "--quiet",
            "--config",
            config.to_str().unwrap(),
            "--out",
            run.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--resume"));
    train(&config, &run, &["--resume", "--epochs", "3"]);
    let csv = std::fs::read_to_string(run.join("metrics.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4, "{csv}");
    assert!(csv.lines().nth(3).unwrap().starts_with("3,"));
}

#[test]
fn a_corrupt_checkpoint_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
    let run = dir.path().join("run");
    train(&config, &run, &[]);
    std::fs::write(run.join("best.bpk"), b"not a checkpoint").unwrap();
    let o = mshgnn()
        .args(["eval", "--checkpoint", run.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("best.bpk") && !err.contains("panicked"),
        "{err}"
    );
}

#[test]
fn a_missing_data_set_is_a_clear_error() {
    let o = mshgnn()
        .args([
            "train",
            "--config",
            "configs/experiments/contact-mini_cheetah-k4.toml",
            "--out",
            "/tmp/mshgnn-should-not-exist",
        ])
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("mini_cheetah-contact") && err.contains("preprocess"),
        "{err}"
    );
}

#[test]
fn flex_backend_trains_resumes_and_evaluates() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "k4", 1);
    let run = dir.path().join("run");
    train(&config, &run, &["--backend", "flex"]);
    train(
        &config,
        &run,
        &["--backend", "flex", "--resume", "--epochs", "2"],
    );
    let csv = std::fs::read_to_string(run.join("metrics.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    let info: Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("run.json")).unwrap()).unwrap();
    assert_eq!(info["backend"], "flex");
    let o = mshgnn()
        .args(["eval", "--json", "--backend", "flex", "--checkpoint"])
        .arg(&run)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["lin_cos"].as_f64().unwrap().is_finite());
    // The checkpoint is backend-independent: NdArray evaluates it too.
    assert!(eval(&run)["lin_cos"].as_f64().unwrap().is_finite());
}

#[test]
fn an_unknown_backend_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
    let o = mshgnn()
        .args(["train", "--quiet", "--backend", "cuda", "--config"])
        .arg(&config)
        .arg("--out")
        .arg(dir.path().join("run"))
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("cuda") && err.contains("ndarray, flex") && !err.contains("panicked"),
        "{err}"
    );
    assert!(!dir.path().join("run").exists());
}

/// `(train_loss, val_loss)` per epoch of a run's `metrics.csv`.
pub fn losses(run: &Path) -> Vec<(f64, f64)> {
    std::fs::read_to_string(run.join("metrics.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (f[1], f[2])
        })
        .collect()
}

#[test]
fn the_fused_and_autodiff_engines_train_alike_and_share_checkpoints() {
    // Same seed, same batches: the two engines compute the same gradients (to rounding), so the
    // curves agree closely; a fused run resumes under autodiff from the same files.
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "k4", 2);
    let (fused, autodiff) = (dir.path().join("fused"), dir.path().join("autodiff"));
    train(&config, &fused, &["--engine", "fused", "--threads", "2"]);
    train(&config, &autodiff, &["--engine", "autodiff"]);
    let (a, b) = (losses(&fused), losses(&autodiff));
    assert_eq!(a.len(), 2);
    for ((ta, va), (tb, vb)) in a.iter().zip(&b) {
        assert!(
            (ta - tb).abs() <= 1e-4 * tb.abs(),
            "train loss {ta} vs {tb}"
        );
        assert!((va - vb).abs() <= 1e-4 * vb.abs(), "val loss {va} vs {vb}");
    }
    let info: Value =
        serde_json::from_str(&std::fs::read_to_string(fused.join("run.json")).unwrap()).unwrap();
    assert_eq!(info["engine"], "fused");
    assert_eq!(info["backend"], "ndarray");
    train(
        &config,
        &fused,
        &["--engine", "autodiff", "--resume", "--epochs", "3"],
    );
    assert_eq!(losses(&fused).len(), 3);
    assert!(eval(&fused)["lin_cos"].as_f64().unwrap().is_finite());
}

#[test]
fn check_equivariance_refuses_zero_samples() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
    let o = mshgnn()
        .args(["check-equivariance", "--samples", "0", "--config"])
        .arg(&config)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--samples 0") && !err.contains("panicked"),
        "{err}"
    );
}
