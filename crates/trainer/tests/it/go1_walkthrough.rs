//! The walk-through of a robot we do not ship (docs/adding-a-robot.md, "a Go1, end to end"), in
//! small: its committed symmetry file is what `detect-symmetry` finds in its URDF, and a
//! simulated bag of it imports through its mapping (which names the robot beside itself) into a
//! store that its experiment, run from the repository root, trains on and evaluates.

use super::train_eval::mshgnn;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

fn run_in(dir: &Path, args: &[&str]) -> String {
    let o = mshgnn().current_dir(dir).args(args).output().unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

#[test]
fn the_go1_symmetry_file_is_what_detection_finds_in_its_urdf() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("symmetry.toml");
    let go1 = root().join("docs/examples/go1");
    run_in(
        &root(),
        &[
            "detect-symmetry",
            "--urdf",
            go1.join("robot.urdf").to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
    );
    // Every line but the URDF's path, which is written relative to the output file.
    let body = |text: &str| -> Vec<String> {
        text.lines()
            .filter(|l| !l.starts_with("urdf = "))
            .map(str::to_string)
            .collect()
    };
    let committed = std::fs::read_to_string(go1.join("symmetry.toml")).unwrap();
    let detected = std::fs::read_to_string(&out).unwrap();
    assert_eq!(body(&detected), body(&committed));
    assert!(committed.contains("k4 = "), "the Go1 file names K4");
}

#[test]
fn a_simulated_go1_bag_imports_trains_and_evaluates_through_the_walkthrough_files() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let repo = root();
    let go1 = repo.join("docs/examples/go1");
    std::fs::create_dir(d.join("logs")).unwrap();
    for (name, seed) in [("trot", "1"), ("trot-fast", "4")] {
        run_in(
            &repo,
            &[
                "simulate",
                "--robot",
                "docs/examples/go1/symmetry.toml",
                "--gait",
                "trot",
                "--seconds",
                "1.5",
                "--seed",
                seed,
                "--out",
                d.join("logs").join(format!("{name}.bag")).to_str().unwrap(),
            ],
        );
    }
    // The mapping names `symmetry.toml` beside itself; given by its absolute path here, the
    // store must record a robot that resolves from the repository root as well.
    let store = d.join("store");
    run_in(
        &repo,
        &[
            "import",
            "--mapping",
            go1.join("go1-bag.toml").to_str().unwrap(),
            "--input",
            d.join("logs").to_str().unwrap(),
            "--output",
            store.to_str().unwrap(),
        ],
    );
    // The walk-through's experiment, one epoch, on this store.
    let config = std::fs::read_to_string(go1.join("contact-go1.toml")).unwrap();
    assert!(config.contains("store = \"stores/go1\""));
    let config = config
        .replace(
            "store = \"stores/go1\"",
            &format!("store = \"{}\"", store.display()),
        )
        .replace("epochs = 15", "epochs = 1");
    std::fs::write(d.join("contact-go1.toml"), config).unwrap();
    let run = d.join("run");
    run_in(
        &repo,
        &[
            "train",
            "--quiet",
            "--threads",
            "1",
            "--config",
            d.join("contact-go1.toml").to_str().unwrap(),
            "--out",
            run.to_str().unwrap(),
        ],
    );
    let report: serde_json::Value = serde_json::from_str(&run_in(
        &repo,
        &["eval", "--checkpoint", run.to_str().unwrap(), "--json"],
    ))
    .unwrap();
    assert!(report["test_windows"].as_u64().unwrap() > 0, "{report}");
    let f1 = report["f1_avg"]
        .as_f64()
        .unwrap_or_else(|| panic!("no legs-average F1 in {report}"));
    assert!((0.0..=1.0).contains(&f1), "{report}");
}
