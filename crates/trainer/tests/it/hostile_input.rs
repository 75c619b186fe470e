//! Settings no run can use, and outputs that cannot be written: each ends with exit status 1 and
//! one message naming the setting or the problem, never a panic (101), an abort (134), a hang or
//! a success with a meaningless result.

use super::train_eval::{mshgnn, tiny_config};
use std::path::Path;

/// Runs `mshgnn ARGS`; asserts exit status 1, no panic, and `needle` in stderr.
fn refused(args: &[&str], needle: &str) {
    let o = mshgnn().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
    assert!(
        err.contains(needle) && !err.contains("panicked"),
        "{args:?}: expected {needle:?} in {err}"
    );
}

/// The tiny experiment with `from` replaced by `to`, written beside it.
fn edited(dir: &Path, from: &str, to: &str) -> String {
    let base = tiny_config(dir, "ms-hgnn", "c2", 1);
    let text = std::fs::read_to_string(&base).unwrap();
    assert!(text.contains(from), "{from} not in the tiny config");
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let path = dir.join(format!("edited-{n}.toml"));
    std::fs::write(&path, text.replace(from, to)).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn degenerate_model_and_training_settings_are_refused_naming_the_setting() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = d.join("run");
    let out = out.to_str().unwrap();
    let cases = [
        (
            edited(d, "inputs = [\"q\", \"dq\"]", "inputs = []"),
            "model.inputs",
        ),
        (edited(d, "layers = 2", "layers = 0"), "model.layers = 0"),
        (
            edited(d, "hidden = 8", "hidden = 100000"),
            "model.hidden = 100000",
        ),
        (
            edited(d, "layers = 2", "layers = 100000"),
            "model.layers = 100000",
        ),
        (
            edited(d, "window_norm = \"none\"", "window_norm = \"per-channel\""),
            "history = 1",
        ),
        (
            edited(d, "batch_size = 64", "batch_size = 1000000000"),
            "train.batch_size",
        ),
        (
            edited(d, "samples = 400", "samples = 1000000000"),
            "1000000000 samples",
        ),
    ];
    for (config, needle) in &cases {
        for command in ["train", "check-equivariance", "bench"] {
            if command != "train" && needle.contains("samples") {
                continue;
            }
            let mut args = vec![command, "--config", config];
            if command == "train" {
                args.extend(["--quiet", "--out", out]);
            }
            refused(&args, needle);
        }
    }
    let config = tiny_config(d, "ms-hgnn", "c2", 1);
    let config = config.to_str().unwrap();
    refused(
        &["train", "--config", config, "--out", out, "--epochs", "0"],
        "train.epochs",
    );
    assert!(!d.join("zero").join("manifest.json").exists());
    for (flag, value) in [
        ("--batch", "0"),
        ("--steps", "0"),
        ("--batch", "1000000000"),
        ("--infer-threads", "3"),
    ] {
        let o = mshgnn()
            .args(["bench", "--config", config, flag, value])
            .output()
            .unwrap();
        // clap's own usage error: exit status 2, naming the flag.
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}: {err}");
        assert!(err.contains(flag), "{flag} {value}: {err}");
    }
    refused(
        &[
            "check-equivariance",
            "--config",
            config,
            "--samples",
            "1000000000",
        ],
        "--samples 1000000000",
    );
}

#[test]
fn a_closed_pipe_or_a_full_disk_on_stdout_is_an_error_not_a_panic() {
    let run = |stdout: std::process::Stdio| {
        let child = std::process::Command::new(assert_cmd::cargo::cargo_bin("mshgnn"))
            .args(["graph", "--robot", "mini_cheetah", "--group", "k4"])
            .current_dir(super::train_eval::root())
            .stdout(stdout)
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let o = child.wait_with_output().unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    // A pipe whose reader is gone.
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let (code, err) = run(writer.into());
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("standard output") && !err.contains("panicked"),
        "{err}"
    );
    if let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") {
        let (code, err) = run(full.into());
        assert_eq!(code, Some(1), "{err}");
        assert!(err.contains("standard output"), "{err}");
    }
}

#[test]
fn a_model_too_large_for_memory_is_refused_before_its_run_folder_exists() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let config = edited(d, "hidden = 8", "hidden = 4096");
    let config = {
        let text = std::fs::read_to_string(&config)
            .unwrap()
            .replace("layers = 2", "layers = 64");
        std::fs::write(&config, text).unwrap();
        config
    };
    let out = d.join("big");
    refused(
        &["train", "--config", &config, "--out", out.to_str().unwrap()],
        "GiB to train",
    );
    assert!(!out.exists(), "the run folder was created");
}

#[test]
fn a_train_seed_beyond_what_a_config_holds_is_a_usage_error() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
    let o = mshgnn()
        .args(["train", "--config", config.to_str().unwrap()])
        .args(["--seed", "18446744073709551615"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--seed") && err.contains("at most"), "{err}");
}
