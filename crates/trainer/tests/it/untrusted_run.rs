//! A run folder from someone else is safe to open: its manifest names files inside it only, no
//! link inside it is followed, its robot copy is read from it alone, and only the results it
//! checksums count; outputs never replace what is not a regular file; eval never makes data.

use super::train_eval::{mshgnn, tiny_config, train};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// A trained one-epoch run (on one thread), shared by the tests that copy it.
fn base_run() -> &'static Path {
    static DIR: std::sync::OnceLock<tempfile::TempDir> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
        train(&config, &dir.path().join("run"), &["--threads", "1"]);
        dir
    })
    .path()
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        let target = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), target).unwrap();
        }
    }
}

/// A copy of the base run at `DIR/runs/run`, and the base's config.
fn run_copy(dir: &Path) -> (PathBuf, PathBuf) {
    let run = dir.join("runs/run");
    copy_dir(&base_run().join("run"), &run);
    (run, base_run().join("tiny-ms-hgnn-c2.toml"))
}

fn fails(args: &[&str]) -> String {
    let o = mshgnn().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "{err}");
    err
}

fn resume(config: &Path, run: &Path, extra: &[&str]) -> String {
    let mut args = vec![
        "train",
        "--quiet",
        "--threads",
        "1",
        "--resume",
        "--config",
        config.to_str().unwrap(),
        "--out",
        run.to_str().unwrap(),
    ];
    args.extend(extra);
    fails(&args)
}

fn eval_fails(checkpoint: &Path, extra: &[&str]) -> String {
    let mut args = vec!["eval", "--checkpoint", checkpoint.to_str().unwrap()];
    args.extend(extra);
    fails(&args)
}

fn add_manifest_entry(run: &Path, name: &str, bytes: &[u8]) {
    let path = run.join("manifest.json");
    let mut m: serde_json::Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    m["files"][name] = mshgnn_model::checkpoint::manifest::sha256_hex(bytes).into();
    std::fs::write(&path, serde_json::to_vec(&m).unwrap()).unwrap();
}

#[test]
fn a_manifest_entry_that_leaves_the_folder_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let outside = dir.path().join("outside");
    std::fs::create_dir_all(&outside).unwrap();
    let victim = outside.join("victim.txt");
    std::fs::write(&victim, b"victim").unwrap();
    std::fs::write(outside.join("victim.txt.pending"), b"evil").unwrap();
    let absolute = victim.to_str().unwrap().to_string();
    for entry in ["../../outside/victim.txt", absolute.as_str()] {
        let case = tempfile::tempdir_in(dir.path()).unwrap();
        let (run, config) = run_copy(case.path());
        // The relative entry from DIR/CASE/runs/run reaches DIR/CASE/outside: put the victim there.
        let near = case.path().join("outside");
        std::fs::create_dir_all(&near).unwrap();
        std::fs::write(near.join("victim.txt"), b"victim").unwrap();
        std::fs::write(near.join("victim.txt.pending"), b"evil").unwrap();
        add_manifest_entry(&run, entry, b"evil");
        for err in [
            resume(&config, &run, &["--epochs", "2"]),
            eval_fails(&run, &[]),
        ] {
            assert!(
                err.contains("manifest.json") && err.contains(&format!("\"{entry}\"")),
                "{entry}: {err}"
            );
        }
        assert_eq!(std::fs::read(near.join("victim.txt")).unwrap(), b"victim");
        assert_eq!(
            std::fs::read(near.join("victim.txt.pending")).unwrap(),
            b"evil"
        );
    }
    assert_eq!(std::fs::read(&victim).unwrap(), b"victim");
    assert!(outside.join("victim.txt.pending").exists());
}

#[test]
fn a_symlinked_robot_folder_is_refused_and_its_target_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let (run, config) = run_copy(dir.path());
    let elsewhere = dir.path().join("elsewhere");
    std::fs::rename(run.join("robot"), &elsewhere).unwrap();
    std::fs::write(elsewhere.join("symmetry.toml"), b"# theirs\n").unwrap();
    std::os::unix::fs::symlink(&elsewhere, run.join("robot")).unwrap();
    let before: Vec<Vec<u8>> = ["symmetry.toml", "robot.urdf"]
        .iter()
        .map(|f| std::fs::read(elsewhere.join(f)).unwrap())
        .collect();
    for err in [
        resume(&config, &run, &["--epochs", "2"]),
        eval_fails(&run, &["--force"]),
    ] {
        assert!(
            err.contains("robot") && err.contains("symbolic link"),
            "{err}"
        );
    }
    let after: Vec<Vec<u8>> = ["symmetry.toml", "robot.urdf"]
        .iter()
        .map(|f| std::fs::read(elsewhere.join(f)).unwrap())
        .collect();
    assert_eq!(before, after);
    assert_eq!(std::fs::read_dir(&elsewhere).unwrap().count(), 2);
}

#[test]
fn an_absolute_urdf_in_the_robot_copy_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (run, _) = run_copy(dir.path());
    let urdf = dir.path().join("elsewhere.urdf");
    std::fs::copy(run.join("robot/robot.urdf"), &urdf).unwrap();
    let symmetry = run.join("robot/symmetry.toml");
    let text = std::fs::read_to_string(&symmetry).unwrap();
    let edited = text.replace(
        "urdf = \"robot.urdf\"",
        &format!("urdf = {:?}", urdf.to_str().unwrap()),
    );
    assert_ne!(edited, text);
    std::fs::write(&symmetry, edited).unwrap();
    // --force: past the checksum, so the copy's own check is what refuses it.
    let err = eval_fails(&run, &["--force"]);
    assert!(
        err.contains("symmetry.toml") && err.contains("urdf") && err.contains("absolute"),
        "{err}"
    );
}

#[test]
fn a_stale_results_json_after_an_interrupted_resume_is_not_reported_as_finished() {
    let dir = tempfile::tempdir().unwrap();
    let (run, config) = run_copy(dir.path());
    let finished = mshgnn_trainer::run_dir::RunDir::new(&run);
    assert!(mshgnn_trainer::evaluation::RunResults::read(&finished)
        .unwrap()
        .is_some());
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("mshgnn"))
        .args([
            "train",
            "--quiet",
            "--threads",
            "1",
            "--resume",
            "--epochs",
            "500",
        ])
        .arg("--config")
        .arg(&config)
        .arg("--out")
        .arg(&run)
        .current_dir(super::train_eval::root())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let epoch = || -> u64 {
        std::fs::read(run.join("manifest.json"))
            .ok()
            .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
            .and_then(|m| m["epoch"].as_u64())
            .unwrap_or(0)
    };
    let deadline = Instant::now() + Duration::from_secs(120);
    while epoch() < 2 && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(10));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(epoch() >= 2, "the resume never committed an epoch");
    assert!(
        mshgnn_trainer::evaluation::RunResults::read(&finished)
            .unwrap()
            .is_none(),
        "a killed resume is read as finished"
    );
    // A results.json put back by hand is not the committed set's either.
    std::fs::copy(
        base_run().join("run/results.json"),
        run.join("results.json"),
    )
    .unwrap();
    assert!(mshgnn_trainer::evaluation::RunResults::read(&finished)
        .unwrap()
        .is_none());
}

#[test]
fn weights_copied_from_another_run_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (run, _) = run_copy(dir.path());
    let foreign = run.join("foreign.bpk");
    std::fs::copy(run.join("best.bpk"), &foreign).unwrap();
    let err = eval_fails(&foreign, &[]);
    assert!(
        err.contains("foreign.bpk") && err.contains("not one of this run's weights"),
        "{err}"
    );
}

#[test]
fn a_resume_on_another_thread_count_is_refused_naming_both() {
    let dir = tempfile::tempdir().unwrap();
    let (run, config) = run_copy(dir.path());
    let err = fails(&[
        "train",
        "--quiet",
        "--threads",
        "3",
        "--resume",
        "--epochs",
        "2",
        "--config",
        config.to_str().unwrap(),
        "--out",
        run.to_str().unwrap(),
    ]);
    assert!(
        err.contains("1 threads") && err.contains("3") && err.contains("--threads 1"),
        "{err}"
    );
    let info: serde_json::Value =
        serde_json::from_slice(&std::fs::read(run.join("run.json")).unwrap()).unwrap();
    assert_eq!(info["threads"], 1);
}

#[test]
fn a_resume_with_fewer_epochs_is_refused_and_the_config_kept() {
    let dir = tempfile::tempdir().unwrap();
    let (run, config) = run_copy(dir.path());
    let long = dir.path().join("long.toml");
    std::fs::write(
        &long,
        std::fs::read_to_string(&config)
            .unwrap()
            .replace("epochs = 1", "epochs = 3"),
    )
    .unwrap();
    // Raised to 3 epochs by a resume, then asked for 2.
    train(&long, &run, &["--threads", "1", "--resume"]);
    let before = std::fs::read(run.join("config.toml")).unwrap();
    let err = resume(&long, &run, &["--epochs", "2"]);
    assert!(
        err.contains("3 epochs") && err.contains("not lower it to 2") && err.contains("--epochs 3"),
        "{err}"
    );
    assert_eq!(std::fs::read(run.join("config.toml")).unwrap(), before);
}

#[test]
fn eval_never_creates_a_missing_data_store() {
    let dir = tempfile::tempdir().unwrap();
    let (run, _) = run_copy(dir.path());
    // Point the copy's store elsewhere: the copy's config is then changed, so --force.
    let missing = dir.path().join("missing-store");
    let config = run.join("config.toml");
    let text = std::fs::read_to_string(&config).unwrap();
    let store = base_run().join("store");
    let edited = text.replace(
        &format!("{:?}", store.to_str().unwrap()),
        &format!("{:?}", missing.to_str().unwrap()),
    );
    assert_ne!(edited, text);
    std::fs::write(&config, edited).unwrap();
    let err = eval_fails(&run, &["--force"]);
    assert!(
        err.contains("missing-store") && err.contains("mshgnn train --config"),
        "{err}"
    );
    assert!(!missing.exists(), "eval created the store");
}

#[test]
fn train_out_into_a_data_store_is_refused_before_any_lock() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
    let store = dir.path().join("a-store");
    std::fs::create_dir_all(&store).unwrap();
    std::fs::write(store.join("manifest.json"), b"{\"sequences\": []}").unwrap();
    let mine = dir.path().join("mine");
    std::fs::create_dir_all(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), b"mine").unwrap();
    for (out, says) in [(&store, "data store"), (&mine, "notes.txt")] {
        let err = fails(&[
            "train",
            "--quiet",
            "--config",
            config.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(err.contains(says), "{err}");
        assert!(!out.join(".lock").exists());
    }
    assert_eq!(std::fs::read(mine.join("notes.txt")).unwrap(), b"mine");
}

fn graph(extra: &[&str]) -> String {
    let mut args = vec!["graph", "--robot", "solo", "--group", "k4"];
    args.extend(extra);
    fails(&args)
}

#[test]
fn graph_svg_onto_a_symlink_or_a_fifo_fails_and_leaves_it() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("target.svg");
    std::fs::write(&target, b"keep").unwrap();
    let link = dir.path().join("link.svg");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let err = graph(&["--svg", link.to_str().unwrap()]);
    assert!(
        err.contains("link.svg") && err.contains("symbolic link"),
        "{err}"
    );
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(std::fs::read(&target).unwrap(), b"keep");
    let fifo = dir.path().join("fifo.svg");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    if made {
        let err = graph(&["--svg", fifo.to_str().unwrap()]);
        assert!(err.contains("fifo.svg") && err.contains("FIFO"), "{err}");
        use std::os::unix::fs::FileTypeExt;
        assert!(std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo());
    }
}

#[test]
fn graph_dot_into_a_missing_folder_fails_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nowhere");
    let err = graph(&["--dot", missing.join("g.dot").to_str().unwrap()]);
    assert!(
        err.contains("nowhere") && err.contains("does not exist"),
        "{err}"
    );
    assert!(!missing.exists());
}
