//! Settings that would change what a result means without a word: a store of another robot, a
//! ratio a tagged store ignored, a sweep or a report mixing settings, bounds checked in the
//! precision and against the data they are used with.

use super::train_eval::{mshgnn, tiny_config, train};
use std::path::Path;

/// Runs `mshgnn ARGS`; asserts failure, no panic, and every needle in stderr; returns stderr.
fn refused(args: &[&std::ffi::OsStr], needles: &[&str]) -> String {
    let o = mshgnn().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!o.status.success(), "{args:?} succeeded: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: expected {n:?} in {err}");
    }
    err
}

fn os(s: &str) -> &std::ffi::OsStr {
    s.as_ref()
}

/// The tiny config with `from` replaced by `to`, written as `name` beside it.
fn edited(config: &Path, name: &str, edits: &[(&str, &str)]) -> std::path::PathBuf {
    let mut text = std::fs::read_to_string(config).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{from} not in the config");
        text = text.replace(from, to);
    }
    let path = config.with_file_name(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_config_for_another_robot_than_the_store_is_refused_naming_both() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
    train(&config, &dir.path().join("solo-run"), &["--threads", "1"]);
    let a1 = edited(
        &config,
        "a1.toml",
        &[
            ("robot = \"solo\"", "robot = \"a1\""),
            ("generate = { samples = 400, seed = 3 }\n", ""),
        ],
    );
    let out = dir.path().join("a1-run");
    refused(
        &[
            os("train"),
            os("--quiet"),
            os("--config"),
            a1.as_os_str(),
            os("--out"),
            out.as_os_str(),
        ],
        &["model.robot = \"a1\"", "robot \"solo\""],
    );
}

#[test]
fn history_above_one_on_a_generated_store_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
    train(&config, &dir.path().join("warm"), &["--threads", "1"]);
    // Through the config's generator, and through the store alone.
    let with_generate = edited(&config, "h2.toml", &[("history = 1", "history = 2")]);
    let store_only = edited(
        &with_generate,
        "h2-store.toml",
        &[("generate = { samples = 400, seed = 3 }\n", "")],
    );
    for c in [with_generate, store_only] {
        let out = dir.path().join(c.file_stem().unwrap());
        refused(
            &[
                os("train"),
                os("--quiet"),
                os("--config"),
                c.as_os_str(),
                os("--out"),
                out.as_os_str(),
            ],
            &["model.history = 2", "independent samples"],
        );
    }
}

#[test]
fn the_training_ratio_applies_to_a_store_with_split_tags() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
    let mut weights = Vec::new();
    for r in ["0.3", "0.6"] {
        let c = edited(
            &config,
            &format!("r{r}.toml"),
            &[("[train]\n", &format!("train_ratio = {r}\n[train]\n"))],
        );
        let out = dir.path().join(format!("r{r}"));
        train(&c, &out, &["--threads", "1"]);
        weights.push(std::fs::read(out.join("last.bpk")).unwrap());
    }
    assert!(
        weights[0] != weights[1],
        "two training ratios gave the same weights"
    );
}

#[test]
fn threads_beyond_the_bound_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
    let out = dir.path().join("run");
    refused(
        &[
            os("train"),
            os("--config"),
            config.as_os_str(),
            os("--out"),
            out.as_os_str(),
            os("--threads"),
            os("100000"),
        ],
        &["--threads", "at most 256"],
    );
    assert!(!out.exists());
}

#[test]
fn duplicate_or_unwritable_sweep_seeds_and_sizes_are_refused_before_any_folder() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
    let out = dir.path().join("sweep");
    for (axis, values, needle) in [
        ("--seeds", "1,1", "--seeds: 1 is given twice"),
        ("--sizes", "8:4,8:4", "--sizes: 8:4 is given twice"),
        (
            "--seeds",
            "18446744073709551615",
            "at most 9223372036854775807",
        ),
        (
            "--sizes",
            "4096:64",
            "model.hidden = 4096, model.layers = 64",
        ),
    ] {
        refused(
            &[
                os("sweep"),
                os("--config"),
                config.as_os_str(),
                os("--out"),
                out.as_os_str(),
                os(axis),
                os(values),
            ],
            &[needle],
        );
        assert!(!out.exists(), "{axis} {values}: the sweep folder was made");
    }
}

#[test]
fn a_sweep_into_a_folder_of_other_settings_is_refused_naming_what_differs() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
    let out = dir.path().join("sweep");
    let sweep = |config: &Path, extra: &[&str]| {
        let mut args: Vec<&std::ffi::OsStr> = vec![
            os("sweep"),
            os("--threads"),
            os("1"),
            os("--config"),
            config.as_os_str(),
            os("--out"),
            out.as_os_str(),
        ];
        args.extend(extra.iter().map(|s| os(s)));
        args.into_iter().map(|s| s.to_owned()).collect::<Vec<_>>()
    };
    let o = mshgnn()
        .args(sweep(&config, &["--seeds", "1"]))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let args = sweep(&config, &["--seeds", "1", "--epochs", "2"]);
    let args: Vec<&std::ffi::OsStr> = args.iter().map(|s| s.as_os_str()).collect();
    refused(&args, &["train.epochs = 1 before, 2 now"]);
    let lr = edited(&config, "lr.toml", &[("lr = 3e-3", "lr = 1e-2")]);
    let args = sweep(&lr, &["--seeds", "1,2"]);
    let args: Vec<&std::ffi::OsStr> = args.iter().map(|s| s.as_os_str()).collect();
    refused(&args, &["train.lr = 0.003 before, 0.01 now"]);
    assert!(!out.join("s2").exists());
}

/// Runs `mshgnn report DIR --out OUT`.
fn report_args<'a>(dir: &'a Path, out: &'a Path) -> Vec<&'a std::ffi::OsStr> {
    vec![os("report"), dir.as_os_str(), os("--out"), out.as_os_str()]
}

#[test]
fn a_report_refuses_to_pool_runs_made_with_other_settings() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
    let runs = dir.path().join("runs");
    train(
        &config,
        &runs.join("s1"),
        &["--threads", "1", "--seed", "1"],
    );
    let lr = edited(&config, "lr.toml", &[("lr = 3e-3", "lr = 1e-2")]);
    train(&lr, &runs.join("s2"), &["--threads", "1", "--seed", "2"]);
    let out = dir.path().join("report");
    refused(&report_args(&runs, &out), &["train.lr", "mean ± std"]);
}

#[test]
fn a_report_refuses_a_non_finite_mean_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "c2", 1);
    let runs = dir.path().join("runs");
    for s in ["1", "2"] {
        let run = runs.join(format!("s{s}"));
        train(&config, &run, &["--threads", "1", "--seed", s]);
        let path = run.join("results.json");
        let mut v: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
        v["last"]["lin_cos"] = serde_json::json!(1.7e308);
        let bytes = serde_json::to_vec(&v).unwrap();
        std::fs::write(&path, &bytes).unwrap();
        // results.json is under the manifest's checksums: re-sign it, as a run that really
        // wrote such a value would have, so the report's own check is what is tested.
        let manifest = run.join("manifest.json");
        let mut m: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&manifest).unwrap()).unwrap();
        m["files"]["results.json"] =
            serde_json::json!(mshgnn_model::checkpoint::manifest::sha256_hex(&bytes));
        std::fs::write(&manifest, serde_json::to_vec_pretty(&m).unwrap()).unwrap();
    }
    let out = dir.path().join("report");
    let err = refused(
        &report_args(&runs, &out),
        &["last.metrics.lin_cos", "results.json"],
    );
    assert!(!err.contains("inf ± inf"), "{err}");
}
