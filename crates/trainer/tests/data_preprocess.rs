//! `mshgnn preprocess` end to end (arguments parsed by clap, run in-process).
//!
//! The command module is compiled into this test from its source file, so the test does not
//! depend on how `commands/mod.rs` and `cli.rs` wire it.

mod fixtures_data;

use clap::Parser;
#[allow(unused_imports)]
use mshgnn_trainer::{data, output, robots};

#[allow(dead_code)]
#[path = "../src/commands/preprocess.rs"]
mod preprocess;

use fixtures_data::{quadsdk_arrays, umich_arrays, write};
use mshgnn_trainer::data::store::load_store;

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
        "solo-com",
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
            "--format", "solo-com", "--input", "solo", "--robot", "a1", "--output", o,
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
