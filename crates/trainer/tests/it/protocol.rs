//! The paper's protocol around a run: both weights' test results recorded, `eval --weights`,
//! test groups pooled into one metric each, and sweeps over seeds and sizes split into shards.

use super::train_eval::{mshgnn, root, tiny_config, train};
use crate::fixtures_data::{quadsdk_arrays, write};
use serde_json::Value;
use std::path::Path;

fn eval_json(args: &[&str]) -> Value {
    let o = mshgnn()
        .arg("eval")
        .arg("--json")
        .args(args)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn a_finished_run_records_both_weights_results_and_eval_picks_either() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 3);
    let run = dir.path().join("run");
    train(&config, &run, &[]);
    let results: Value =
        serde_json::from_slice(&std::fs::read(run.join("results.json")).unwrap()).unwrap();
    let run_s = run.to_str().unwrap();
    for weights in ["best", "last"] {
        let v = eval_json(&["--checkpoint", run_s, "--weights", weights]);
        assert!(
            v["checkpoint"]
                .as_str()
                .unwrap()
                .ends_with(&format!("{weights}.bpk")),
            "{}",
            v["checkpoint"]
        );
        assert_eq!(v["mse"], results[weights]["mse"], "{weights}");
        assert_eq!(v["lin_cos"], results[weights]["lin_cos"], "{weights}");
        assert_eq!(v["reference"], results[weights]["reference"], "{weights}");
        // The reference's MSE is over both C2 base nodes' outputs; ours is of their average,
        // which can only be closer to the target (Jensen).
        let (ours, theirs) = (
            v["mse"].as_f64().unwrap(),
            v["reference"]["mse"].as_f64().unwrap(),
        );
        assert!(theirs >= ours - 1e-9, "{weights}: {theirs} < {ours}");
        let cos = v["reference"]["lin_cos"].as_f64().unwrap();
        assert!((-1.0..=1.0).contains(&cos), "{weights}: {cos}");
    }
    // The run folder alone means its best weights.
    let v = eval_json(&["--checkpoint", run_s]);
    assert!(v["checkpoint"].as_str().unwrap().ends_with("best.bpk"));
}

#[test]
fn test_groups_are_pooled_into_one_rmse_each() {
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("raw");
    std::fs::create_dir_all(&raw).unwrap();
    for (name, r_o) in [
        ("alpha", [0.0, 0.0, 0.0, 1.0]),
        ("delta", [0.0, 0.0, 0.3826834, 0.9238795]),
        ("bravo", [0.0, 0.0, 0.0, 1.0]),
    ] {
        write(&raw.join(format!("{name}.mat")), &quadsdk_arrays(40, r_o));
    }
    let store = dir.path().join("store");
    let o = mshgnn()
        .args(["preprocess", "--format", "quadsdk-grf", "--input"])
        .arg(&raw)
        .arg("--output")
        .arg(&store)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let config = dir.path().join("grf.toml");
    std::fs::write(
        &config,
        format!(
            r#"name = "grf-groups"
[model]
task = "grf"
robot = "a1"
kind = "ms-hgnn"
group = "c2"
inputs = ["imu_acc", "imu_omega", "q", "dq", "tau"]
history = 5
hidden = 8
layers = 1
grf_dims = 1
window_norm = "none"
[data]
store = {store:?}
test_sequences = ["alpha", "delta"]
[data.test_groups]
friction = ["alpha", "delta"]
first = ["alpha"]
[train]
batch_size = 16
lr = 1e-3
epochs = 1
"#
        ),
    )
    .unwrap();
    let run = dir.path().join("run");
    train(&config, &run, &[]);
    let v = eval_json(&["--checkpoint", run.to_str().unwrap()]);
    let group = |g: &str| v["rmse_per_group"][g].as_f64().unwrap();
    // A group of one sequence is that sequence's RMSE; a group of every test sequence is the
    // whole test set's.
    let alpha = v["rmse_per_sequence"]["alpha"].as_f64().unwrap();
    assert!((group("first") - alpha).abs() < 1e-9, "{v}");
    assert!(
        (group("friction") - v["rmse"].as_f64().unwrap()).abs() < 1e-9,
        "{v}"
    );
    // 40 rows, history 5: 36 window ends, less the last one the reference drops.
    assert_eq!(v["groups"]["first"]["windows"], 35);
}

#[test]
fn two_shards_side_by_side_run_a_sweep_between_them_and_a_rerun_skips_it() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
    // The shared store first, so the shards do not both generate it.
    train(&config, &dir.path().join("warm"), &[]);
    let out = dir.path().join("sweep");
    let shard = |k: &str| {
        std::process::Command::new(assert_cmd::cargo::cargo_bin("mshgnn"))
            .args([
                "sweep",
                "--json",
                "--threads",
                "1",
                "--seeds",
                "1,2",
                "--sizes",
                "8:1,8:2",
            ])
            .arg("--config")
            .arg(&config)
            .arg("--out")
            .arg(&out)
            .args(["--shard", k])
            .current_dir(root())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (shard("1/2"), shard("2/2"));
    let mut names = Vec::new();
    for child in [a, b] {
        let o = child.wait_with_output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: Value = serde_json::from_slice(&o.stdout).unwrap();
        for p in v["points"].as_array().unwrap() {
            assert_eq!(p["outcome"], "trained");
            assert!(p["last"].as_f64().unwrap().is_finite());
            names.push(p["name"].as_str().unwrap().to_string());
        }
    }
    names.sort();
    assert_eq!(names, ["h8-l1_s1", "h8-l1_s2", "h8-l2_s1", "h8-l2_s2"]);
    for n in &names {
        assert!(out.join(n).join("results.json").is_file(), "{n}");
    }
    let record: Value =
        serde_json::from_slice(&std::fs::read(out.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(record["points"].as_array().unwrap().len(), 4);
    // The whole sweep again in one process: every point is skipped.
    let o = mshgnn()
        .args(["sweep", "--json", "--seeds", "1,2", "--sizes", "8:1,8:2"])
        .arg("--config")
        .arg(&config)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let outcomes: Vec<&str> = v["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["outcome"].as_str().unwrap())
        .collect();
    assert_eq!(outcomes, ["skipped"; 4]);
    // The Slurm array script runs its task's shard.
    let o = std::process::Command::new("bash")
        .arg(root().join("scripts/slurm-sweep.sh"))
        .arg(&config)
        .arg(&out)
        .args(["--json", "--seeds", "1,2", "--sizes", "8:1,8:2"])
        .env("SLURM_ARRAY_TASK_ID", "2")
        .env("SLURM_ARRAY_TASK_COUNT", "2")
        .env("SLURM_CPUS_PER_TASK", "1")
        .env("MSHGNN", assert_cmd::cargo::cargo_bin("mshgnn"))
        .current_dir(root())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["shard"], "2/2");
    assert_eq!(v["points"].as_array().unwrap().len(), 2);
    // Another sweep into the same folder is refused.
    let o = mshgnn()
        .args(["sweep", "--seeds", "7"])
        .arg("--config")
        .arg(&config)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("another sweep"));
}

#[test]
fn the_report_tables_are_the_runs_own_results_and_its_bytes_repeat() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 2);
    let sweep = dir.path().join("sweep");
    let o = mshgnn()
        .args([
            "sweep",
            "--seeds",
            "1,2",
            "--sizes",
            "8:1,8:2",
            "--threads",
            "1",
        ])
        .arg("--config")
        .arg(&config)
        .arg("--out")
        .arg(&sweep)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report = |out: &Path| {
        let o = mshgnn()
            .arg("report")
            .arg(&sweep)
            .arg("--out")
            .arg(out)
            .arg("--json")
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice::<Value>(&o.stdout).unwrap()
    };
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let summary = report(&a);
    report(&b);
    assert_eq!(summary["runs"], 4);
    let figures: Vec<&str> = summary["figures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    assert!(figures.contains(&"fig-com.svg"), "{figures:?}");
    assert!(figures.contains(&"fig-model-efficiency.svg"), "{figures:?}");
    for f in figures.iter().copied().chain(["report.md"]) {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(x == y, "{f} differs between two reports of the same runs");
        if f.ends_with(".svg") {
            assert!(String::from_utf8(x).unwrap().starts_with("<svg"), "{f}");
        }
    }
    // The momentum row of the 8 x 1 model: the mean and deviation of its two seeds' own results.
    let lin_of = |weights: &str| -> Vec<f64> {
        ["h8-l1_s1", "h8-l1_s2"]
            .iter()
            .map(|p| {
                let r: Value = serde_json::from_slice(
                    &std::fs::read(sweep.join(p).join("results.json")).unwrap(),
                )
                .unwrap();
                r[weights]["lin_cos"].as_f64().unwrap()
            })
            .collect()
    };
    let lin = lin_of("last");
    let mean = (lin[0] + lin[1]) / 2.0;
    let std = ((lin[0] - mean).powi(2) + (lin[1] - mean).powi(2)).sqrt();
    let md = std::fs::read_to_string(a.join("report.md")).unwrap();
    let row = md
        .lines()
        .find(|l| l.starts_with("| MS-HGNN C2 | 8 x 1 |"))
        .unwrap_or_else(|| panic!("no 8 x 1 row in\n{md}"));
    assert!(row.contains(&format!("{mean:.4} ± {std:.4}")), "{row}");
    assert!(row.ends_with("| 2 |"), "{row}");

    // `--weights best`: the same row from the best validation epoch's results.
    let best_dir = dir.path().join("best");
    let o = mshgnn()
        .args(["report", "--weights", "best", "--out"])
        .arg(&best_dir)
        .arg(&sweep)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let lin = lin_of("best");
    let mean = (lin[0] + lin[1]) / 2.0;
    let md = std::fs::read_to_string(best_dir.join("report.md")).unwrap();
    assert!(md.contains("best validation epoch"), "{md}");
    let row = md
        .lines()
        .find(|l| l.starts_with("| MS-HGNN C2 | 8 x 1 |"))
        .unwrap_or_else(|| panic!("no 8 x 1 row in\n{md}"));
    assert!(row.contains(&format!("{mean:.4} ±")), "{row}");
}
