//! A run folder survives crashes and refuses to be mixed: kill -9 at random points and resume
//! gives the uninterrupted run's curve and bytes; a damaged, edited or concurrently written
//! folder is an error naming the problem.

use super::train_eval::{eval, mshgnn, root, tiny_config, train};
use rand::{Rng, SeedableRng};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// `metrics.csv` without its wall-clock column.
fn curve(run: &Path) -> Vec<String> {
    std::fs::read_to_string(run.join("metrics.csv"))
        .unwrap()
        .lines()
        .map(|l| l.rsplit_once(',').map_or(l, |(a, _)| a).to_string())
        .collect()
}

fn leftovers(run: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for dir in [run.to_path_buf(), run.join("robot")] {
        for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
            let n = e.file_name().to_string_lossy().into_owned();
            if n.ends_with(".pending") || n.ends_with(".tmp") {
                out.push(e.path());
            }
        }
    }
    out
}

fn train_args(config: &Path, out: &Path) -> Vec<String> {
    [
        "train",
        "--quiet",
        "--threads",
        "1",
        "--config",
        config.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]
    .map(String::from)
    .to_vec()
}

fn stderr_of(config: &Path, out: &Path, extra: &[&str]) -> (bool, String) {
    let o = mshgnn()
        .args(train_args(config, out))
        .args(extra)
        .output()
        .unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stderr).into(),
    )
}

#[test]
fn kill_9_at_random_points_then_resume_gives_the_uninterrupted_run() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "k4", 40);
    // The uninterrupted run (which also generates the shared data store).
    let reference = dir.path().join("reference");
    let started = Instant::now();
    train(&config, &reference, &["--threads", "1"]);
    let span = started.elapsed();

    let crashed = dir.path().join("crashed");
    let bin = assert_cmd::cargo::cargo_bin("mshgnn");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut kills = 0;
    let mut epochs_at_kills = Vec::new();
    for _ in 0..12 {
        let mut args = train_args(&config, &crashed);
        if crashed.join("manifest.json").exists() {
            args.push("--resume".into());
        }
        let mut child = std::process::Command::new(&bin)
            .args(&args)
            .current_dir(root())
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        // Within the first fifth of a whole run: from before the first commit to several epochs
        // in, so most runs die with epochs left.
        std::thread::sleep(Duration::from_secs_f64(
            rng.gen_range(0.0..0.2) * span.as_secs_f64(),
        ));
        if child.try_wait().unwrap().is_some() {
            // It finished before the kill: the run is complete.
            break;
        }
        child.kill().unwrap();
        child.wait().unwrap();
        kills += 1;
        let manifest = std::fs::read(crashed.join("manifest.json")).ok();
        let epoch = manifest
            .map(|m| serde_json::from_slice::<serde_json::Value>(&m).unwrap()["epoch"].clone());
        epochs_at_kills.push(epoch);
    }
    epochs_at_kills.dedup();
    eprintln!("committed epoch at each kill: {epochs_at_kills:?}");
    assert!(
        epochs_at_kills.len() >= 3,
        "the kills did not fall at several epochs: {epochs_at_kills:?}"
    );
    eprintln!("{kills} kills over a {span:?} run");
    assert!(kills >= 6, "only {kills} runs were killed while running");
    let resume: &[&str] = if crashed.join("manifest.json").exists() {
        &["--threads", "1", "--resume"]
    } else {
        &["--threads", "1"]
    };
    train(&config, &crashed, resume);
    assert_eq!(curve(&crashed), curve(&reference));
    for f in ["last.bpk", "best.bpk", "last-optim.bpk"] {
        assert!(
            std::fs::read(crashed.join(f)).unwrap() == std::fs::read(reference.join(f)).unwrap(),
            "{f} differs from the uninterrupted run's"
        );
    }
    assert_eq!(leftovers(&crashed), Vec::<PathBuf>::new());
    assert_eq!(eval(&crashed)["mse"], eval(&reference)["mse"]);
}

#[test]
fn the_same_seed_writes_the_same_checkpoint_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "mi-hgnn", "k4", 1);
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    train(&config, &a, &["--threads", "1"]);
    train(&config, &b, &["--threads", "1"]);
    for f in ["best.bpk", "last.bpk", "last-optim.bpk"] {
        assert!(
            std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap(),
            "{f} differs between two runs of one seed"
        );
    }
    // The manifest also checksums results.json, which holds the run's wall-clock times: the
    // rest of it is the same.
    let manifest = |run: &Path| {
        let mut m: serde_json::Value =
            serde_json::from_slice(&std::fs::read(run.join("manifest.json")).unwrap()).unwrap();
        assert!(m["files"]["results.json"].is_string());
        m["files"].as_object_mut().unwrap().remove("results.json");
        m
    };
    assert_eq!(manifest(&a), manifest(&b));
}

#[test]
fn damaged_or_mixed_epoch_files_are_refused_on_resume_and_load() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 2);
    let run = dir.path().join("run");
    train(&config, &run, &[]);
    let pristine = std::fs::read(run.join("last.json")).unwrap();
    // An older last.json (another epoch's progress) in a finished run.
    let text = String::from_utf8(pristine.clone()).unwrap();
    std::fs::write(
        run.join("last.json"),
        text.replacen("\"epoch\": 2", "\"epoch\": 1", 1),
    )
    .unwrap();
    let (ok, err) = stderr_of(&config, &run, &["--resume", "--epochs", "3"]);
    assert!(
        !ok && err.contains("last.json") && err.contains("damaged"),
        "{err}"
    );
    std::fs::write(run.join("last.json"), &pristine).unwrap();
    // A truncated optimiser state is refused, not silently reset.
    let optim = std::fs::read(run.join("last-optim.bpk")).unwrap();
    std::fs::write(run.join("last-optim.bpk"), &optim[..optim.len() / 2]).unwrap();
    let (ok, err) = stderr_of(&config, &run, &["--resume", "--epochs", "3"]);
    assert!(!ok && err.contains("last-optim.bpk"), "{err}");
    std::fs::write(run.join("last-optim.bpk"), &optim).unwrap();
    // A flipped bit in the best weights is refused by eval.
    let mut best = std::fs::read(run.join("best.bpk")).unwrap();
    let at = best.len() - 5;
    best[at] ^= 0x10;
    std::fs::write(run.join("best.bpk"), &best).unwrap();
    let o = mshgnn()
        .args(["eval", "--checkpoint", run.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("best.bpk") && err.contains("damaged"), "{err}");
}

#[test]
fn resume_refuses_changed_settings_unless_forced_and_says_what_changed() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
    let run = dir.path().join("run");
    // On the thread count the resumes below use: another count is refused on its own.
    train(&config, &run, &["--threads", "1"]);
    let standardization = std::fs::read(run.join("standardization.json")).unwrap();
    let text = std::fs::read_to_string(&config).unwrap();
    let changed = dir.path().join("changed.toml");
    std::fs::write(&changed, text.replace("lr = 3e-3", "lr = 1e-2")).unwrap();
    let (ok, err) = stderr_of(&changed, &run, &["--resume", "--epochs", "2"]);
    assert!(!ok && err.contains("train.lr: 0.003 -> 0.01"), "{err}");
    assert!(err.contains("--force"), "{err}");
    assert_eq!(
        std::fs::read(run.join("standardization.json")).unwrap(),
        standardization,
        "a refused resume wrote into the run"
    );
    let (ok, err) = stderr_of(&changed, &run, &["--resume", "--force", "--epochs", "2"]);
    assert!(
        ok && err.contains("warning: resuming with a change: train.lr"),
        "{err}"
    );
    assert_eq!(curve(&run).len(), 3);
    // More epochs alone is no change.
    let (ok, err) = stderr_of(&changed, &run, &["--resume", "--epochs", "3"]);
    assert!(ok && !err.contains("warning"), "{err}");
}

#[test]
fn eval_refuses_a_run_whose_config_or_robot_was_edited_unless_forced() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
    let run = dir.path().join("run");
    train(&config, &run, &[]);
    let symmetry = run.join("robot/symmetry.toml");
    let mut text = std::fs::read_to_string(&symmetry).unwrap();
    text.push_str("\n# edited after training\n");
    std::fs::write(&symmetry, text).unwrap();
    let run_s = run.to_str().unwrap();
    let o = mshgnn()
        .args(["eval", "--checkpoint", run_s])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("robot/symmetry.toml") && err.contains("changed since training"),
        "{err}"
    );
    let o = mshgnn()
        .args(["eval", "--json", "--force", "--checkpoint", run_s])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["changed"][0], "robot/symmetry.toml");
}

#[test]
fn a_second_train_into_a_folder_being_written_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
    // Generate the store first, so the first run is still training when the second starts.
    train(&config, &dir.path().join("warm"), &[]);
    let run = dir.path().join("run");
    let bin = assert_cmd::cargo::cargo_bin("mshgnn");
    let long = dir.path().join("long.toml");
    std::fs::write(
        &long,
        std::fs::read_to_string(&config)
            .unwrap()
            .replace("epochs = 1", "epochs = 10000"),
    )
    .unwrap();
    let mut first = std::process::Command::new(bin)
        .args(train_args(&long, &run))
        .current_dir(root())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while !run.join("manifest.json").exists() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(20));
    }
    let (ok, err) = stderr_of(&config, &run, &["--resume"]);
    first.kill().unwrap();
    first.wait().unwrap();
    assert!(!ok && err.contains("another mshgnn train"), "{err}");
}
