//! `mshgnn preprocess` end to end (arguments parsed by clap, run in-process).
//!
//! Also runs the built `mshgnn` binary once to check that `--json` prints exactly one JSON object.

use clap::Parser;
use mshgnn_trainer::commands::preprocess;

use crate::fixtures_data::{quadsdk_arrays, umich_arrays, write};
use mshgnn_data::store::load_store;

#[derive(Parser)]
struct Wrap {
    #[command(flatten)]
    args: preprocess::PreprocessArgs,
}

fn parse(args: &[&str]) -> Result<preprocess::PreprocessArgs, clap::Error> {
    Wrap::try_parse_from(std::iter::once("preprocess").chain(args.iter().copied())).map(|w| w.args)
}

#[test]
fn umich_folder_and_files() {
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("raw");
    std::fs::create_dir(&raw).unwrap();
    write(&raw.join("b_grass.mat"), &umich_arrays(5));
    write(&raw.join("a_rock.mat"), &umich_arrays(7));
    std::fs::write(raw.join("notes.txt"), "not data").unwrap();
    let extra = dir.path().join("forest.mat");
    write(&extra, &umich_arrays(3));
    let out = dir.path().join("store");
    let args = parse(&[
        "--format",
        "umich-contact",
        "--input",
        raw.to_str().unwrap(),
        extra.to_str().unwrap(),
        "--output",
        out.to_str().unwrap(),
    ])
    .unwrap();
    preprocess::run(&args).unwrap();
    let (m, seqs) = load_store(&out).unwrap();
    let names: Vec<&str> = m.sequences.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, vec!["a_rock", "b_grass", "forest"]);
    assert_eq!(seqs.iter().map(|s| s.samples).sum::<usize>(), 15);
    assert_eq!(m.robot, "mini_cheetah");
}

#[test]
fn quadsdk_with_fk_and_default_robot() {
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("flat_slow.mat");
    write(&raw, &quadsdk_arrays(4, [0.0, 0.0, 0.0, 1.0]));
    let out = dir.path().join("grf");
    let args = parse(&[
        "--format",
        "quadsdk-grf",
        "--input",
        raw.to_str().unwrap(),
        "--output",
        out.to_str().unwrap(),
        "--fk",
        "--json",
    ])
    .unwrap();
    preprocess::run(&args).unwrap();
    let (m, _) = load_store(&out).unwrap();
    assert_eq!(m.robot, "a1");
    assert_eq!(m.inputs_width, 66);
    assert!(m.channel("p").is_some() && m.channel("v").is_some());
}

#[test]
fn solo_generation() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("solo");
    let args = parse(&[
        "--format",
        "generated-com",
        "--input",
        "solo",
        "--output",
        out.to_str().unwrap(),
        "--samples",
        "100",
        "--seed",
        "4",
    ])
    .unwrap();
    preprocess::run(&args).unwrap();
    let (m, _) = load_store(&out).unwrap();
    assert_eq!(m.total_samples(), 70 + 15 + 15 * 4);
    assert!(out.join("solo-com.npz").exists());
}

#[test]
fn argument_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x");
    let o = out.to_str().unwrap();
    assert!(parse(&["--format", "nope", "--input", "a", "--output", o]).is_err());
    assert!(parse(&["--format", "umich-contact", "--output", o]).is_err());
    let raw = dir.path().join("r.mat");
    write(&raw, &umich_arrays(3));
    let r = raw.to_str().unwrap();
    let e = preprocess::run(
        &parse(&[
            "--format",
            "umich-contact",
            "--input",
            r,
            "--output",
            o,
            "--samples",
            "5",
        ])
        .unwrap(),
    );
    assert!(e
        .unwrap_err()
        .to_string()
        .contains("--samples and --seed apply only"));
    let e = preprocess::run(
        &parse(&[
            "--format",
            "umich-contact",
            "--input",
            r,
            "--output",
            o,
            "--fk",
        ])
        .unwrap(),
    );
    assert!(e.unwrap_err().to_string().contains("--fk applies only"));
    let e = preprocess::run(
        &parse(&[
            "--format",
            "generated-com",
            "--input",
            "solo",
            "--robot",
            "a1",
            "--output",
            o,
        ])
        .unwrap(),
    );
    assert!(e.unwrap_err().to_string().contains("disagrees"));
    let e = preprocess::run(
        &parse(&[
            "--format",
            "umich-contact",
            "--input",
            "/nonexistent/x.mat",
            "--output",
            o,
        ])
        .unwrap(),
    );
    assert!(format!("{:#}", e.unwrap_err()).contains("/nonexistent/x.mat"));
    let e = preprocess::run(
        &parse(&[
            "--format",
            "umich-contact",
            "--input",
            r,
            "--output",
            o,
            "--robot",
            "solo",
        ])
        .unwrap(),
    );
    assert!(e
        .unwrap_err()
        .to_string()
        .contains("format table umich-contact"));
    assert!(!out.join("manifest.json").exists());
}

#[test]
fn binary_json_is_one_object_on_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("solo");
    let assert = assert_cmd::Command::cargo_bin("mshgnn")
        .unwrap()
        .args([
            "preprocess",
            "--format",
            "solo-com",
            "--input",
            "solo",
            "--samples",
            "40",
        ])
        .arg("--output")
        .arg(&out)
        .arg("--json")
        .assert()
        .success();
    let stdout = String::from_utf8(assert.get_output().stdout.clone()).unwrap();
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    // `solo-com`, the format's earlier name, is still accepted; stores record the new one.
    assert_eq!(v["format"], "generated-com");
    assert_eq!(v["samples"], 28 + 6 + 6 * 4);
    assert_eq!(v["sequences"][2]["split"], "test");
    // Bad input: non-zero exit and one message on stderr naming the file.
    let assert = assert_cmd::Command::cargo_bin("mshgnn")
        .unwrap()
        .args([
            "preprocess",
            "--format",
            "umich-contact",
            "--input",
            "/nonexistent/grass.mat",
        ])
        .arg("--output")
        .arg(dir.path().join("x"))
        .assert()
        .failure();
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert!(stderr.contains("/nonexistent/grass.mat"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
