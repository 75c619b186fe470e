//! `task = "momentum"` mappings: the simulator's Solo logs imported through
//! `configs/imports/sim-bag-momentum.toml` give a `generated-com` store whose every label is the
//! centroidal momentum of that row's own q and dq through the URDF (base at the identity), which
//! `train` and `eval` take as a generated store; a mapping without `dq` is refused.

use super::train_eval::{eval, mshgnn, root, train};
use mshgnn_data::formats::{Format, TargetKind};
use mshgnn_data::store::load_store;
use mshgnn_trainer::robots::load_robot;
use std::path::Path;

fn run(args: &[&str]) {
    let o = mshgnn().args(args).output().unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn simulate(out: &Path, gait: &str, seed: &str) {
    run(&[
        "simulate",
        "--robot",
        "solo",
        "--gait",
        gait,
        "--seconds",
        "1",
        "--seed",
        seed,
        "--out",
        out.to_str().unwrap(),
    ]);
}

fn shipped_mapping() -> std::path::PathBuf {
    root().join("configs/imports/sim-bag-momentum.toml")
}

#[test]
fn imported_momentum_labels_are_the_centroidal_momentum_of_the_stored_joint_states() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let logs = d.join("logs");
    std::fs::create_dir(&logs).unwrap();
    simulate(&logs.join("walk.bag"), "trot", "1");
    simulate(&logs.join("pace.bag"), "pace", "2");
    let store = d.join("store");
    run(&[
        "import",
        "--mapping",
        shipped_mapping().to_str().unwrap(),
        "--input",
        logs.to_str().unwrap(),
        "--output",
        store.to_str().unwrap(),
    ]);
    let (manifest, sequences) = load_store(&store).unwrap();
    assert_eq!(manifest.format, Format::GeneratedCom);
    assert_eq!(manifest.targets.kind, TargetKind::Com);
    assert_eq!(
        manifest.targets.names,
        ["lin_x", "lin_y", "lin_z", "ang_x", "ang_y", "ang_z"]
    );
    assert!(manifest.targets.vertical.is_empty());
    assert!(manifest.generator.is_none());
    let robot = load_robot("solo", None).unwrap();
    let nj = robot.tree.joints.len();
    let names: Vec<(&str, usize)> = manifest
        .channels
        .iter()
        .map(|c| (c.name.as_str(), c.columns))
        .collect();
    assert_eq!(names, [("q", nj), ("dq", nj)]);
    let names: Vec<&str> = sequences.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["pace", "walk"]);
    let width = 2 * nj;
    let mut rows = 0;
    let mut largest: f64 = 0.0;
    for seq in &sequences {
        assert!(seq.samples > 900, "{}: {} rows", seq.name, seq.samples);
        assert_eq!(seq.targets.len(), 6 * seq.samples);
        for r in 0..seq.samples {
            let row = &seq.inputs[r * width..(r + 1) * width];
            let q: Vec<f64> = row[..nj].iter().map(|&x| f64::from(x)).collect();
            let dq: Vec<f64> = row[nj..].iter().map(|&x| f64::from(x)).collect();
            let h = robot.tree.centroidal_momentum(&q, &dq).unwrap();
            let norm = h.iter().map(|x| x * x).sum::<f64>().sqrt();
            largest = largest.max(norm);
            for (c, (&want, &got)) in h.iter().zip(&seq.targets[r * 6..r * 6 + 6]).enumerate() {
                // The label is computed from the f64 joint state the store rounds to f32: both
                // roundings are some 1e-7 of the momentum.
                let tol = 2e-6 * norm + 1e-9;
                assert!(
                    (f64::from(got) - want).abs() <= tol,
                    "{}: row {r}, column {c}: stored {got}, recomputed {want}",
                    seq.name
                );
            }
            rows += 1;
        }
    }
    assert!(rows > 1800);
    // The robot moves: the labels are not all zero.
    assert!(largest > 1e-2, "largest momentum {largest}");

    // The store trains and evaluates as a generated momentum store.
    let config = d.join("com.toml");
    std::fs::write(
        &config,
        format!(
            r#"name = "imported-com"
[model]
task = "com"
robot = "solo"
kind = "ms-hgnn"
group = "c2"
inputs = ["q", "dq"]
history = 1
hidden = 8
layers = 2
window_norm = "none"
[data]
store = {store:?}
test_sequences = ["pace"]
[train]
batch_size = 64
lr = 3e-3
epochs = 1
seed = 1
"#
        ),
    )
    .unwrap();
    let out = d.join("run");
    train(&config, &out, &[]);
    let v = eval(&out);
    for k in ["lin_cos", "ang_cos", "mse"] {
        assert!(v[k].as_f64().is_some_and(f64::is_finite), "{k}: {v}");
    }
}

#[test]
fn a_momentum_mapping_without_dq_is_refused_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let log = d.join("walk.bag");
    simulate(&log, "trot", "1");
    let text = std::fs::read_to_string(shipped_mapping()).unwrap();
    let cut = text.find("[signals.dq]").unwrap();
    let mapping = d.join("no-dq.toml");
    std::fs::write(&mapping, &text[..cut]).unwrap();
    let store = d.join("store");
    let o = mshgnn()
        .args([
            "import",
            "--mapping",
            mapping.to_str().unwrap(),
            "--input",
            log.to_str().unwrap(),
            "--output",
            store.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("[signals.dq] is missing"), "{err}");
    assert!(err.contains("momentum"), "{err}");
    assert!(!store.exists(), "a store was written");
}
