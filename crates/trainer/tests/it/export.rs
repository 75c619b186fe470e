//! `mshgnn export` on a tiny trained run: the file it writes loads in tract and predicts what the
//! run's frozen path does (standardisation included); an existing file is refused without
//! `--force` and a missing folder with a clear message; a baseline run's file runs like `predict`.

use crate::train_eval::{mshgnn, tiny_config, train};
use mshgnn_model::checkpoint::{load_checkpoint, RobotSource};
use mshgnn_model::kinds::equivariance::random_windows;
use mshgnn_model::Workspace;
use serde_json::Value;
use std::path::Path;
use tract_onnx::prelude::*;

fn export(run: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    mshgnn()
        .args(["export", "--checkpoint", run.to_str().unwrap()])
        .args(["--format", "onnx", "--out", out.to_str().unwrap()])
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn export_writes_an_onnx_file_tract_runs_like_the_run_and_refuses_to_overwrite_it() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "ms-hgnn", "k4", 1);
    let run = dir.path().join("run");
    train(&config, &run, &[]);
    let out = dir.path().join("model.onnx");
    let o = export(&run, &out, &["--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let bytes = std::fs::read(&out).unwrap();
    assert_eq!(v["bytes"], bytes.len());
    assert_eq!(v["path"], out.display().to_string());
    assert_eq!(v["inputs"][0]["name"], "windows");
    assert_eq!(v["inputs"][0]["shape"][0], "batch");
    assert_eq!(v["outputs"][0]["shape"][1], 6);
    assert_eq!(v["checksum"].as_str().unwrap().len(), 64);
    let manifest: Value =
        serde_json::from_slice(&std::fs::read(run.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(v["weights_sha256"], manifest["files"]["best.bpk"]);

    // The run's frozen path, with its standardisation around it, against tract on the file.
    let c = load_checkpoint(
        &run,
        RobotSource::RunFolder,
        &mshgnn_model::backend::ndarray(),
    )
    .unwrap();
    let frozen = c.frozen().unwrap();
    let windows = random_windows(&c.net, 5, 2);
    let mut standardized = windows.clone();
    let std = &c.standardization;
    assert!(std.inputs.is_some() && std.targets.is_some());
    standardized
        .iter_mut()
        .for_each(|w| std.inputs.as_ref().unwrap().apply(w));
    let refs: Vec<&[f32]> = standardized.iter().map(|w| w.as_slice()).collect();
    let mut want = frozen
        .predict(&refs, &mut Workspace::default())
        .unwrap()
        .to_vec();
    std.targets.as_ref().unwrap().invert(&mut want);
    let model = tract_onnx::onnx()
        .model_for_read(&mut &bytes[..])
        .and_then(|m| m.into_optimized())
        .and_then(|m| m.into_runnable())
        .unwrap();
    let width = c.net.encoder.layout.width;
    let x = Tensor::from_shape(&[5, 1, width], &windows.concat()).unwrap();
    let got = model.run(tvec!(x.into())).unwrap();
    let got: Vec<f32> = got[0]
        .to_plain_array_view::<f32>()
        .unwrap()
        .iter()
        .copied()
        .collect();
    assert_eq!(got.len(), want.len());
    for (a, b) in got.iter().zip(&want) {
        assert!((a - b).abs() <= 1e-5 * b.abs().max(1.0), "{a} vs {b}");
    }

    let again = export(&run, &out, &[]);
    assert_eq!(again.status.code(), Some(1));
    let e = String::from_utf8_lossy(&again.stderr);
    assert!(e.contains("already exists") && e.contains("--force"), "{e}");
    assert_eq!(std::fs::read(&out).unwrap(), bytes, "the file was touched");
    let forced = export(&run, &out, &["--force", "--weights", "last"]);
    assert!(
        forced.status.success(),
        "{}",
        String::from_utf8_lossy(&forced.stderr)
    );

    let nowhere = dir.path().join("no/such/folder/model.onnx");
    let o = export(&run, &nowhere, &[]);
    assert_eq!(o.status.code(), Some(1));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("does not exist"), "{e}");
}

#[test]
fn export_of_a_baseline_run_writes_a_file_tract_runs_like_predict() {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), "mlp", "k4", 1);
    let run = dir.path().join("run");
    train(&config, &run, &[]);
    let out = dir.path().join("model.onnx");
    let o = export(&run, &out, &["--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["outputs"][0]["shape"][1], 6);
    // What `predict` gives (the host path, standardisation around it) against tract on the file.
    let mut predictor = mshgnn_model::Predictor::load(&run).unwrap();
    let c = load_checkpoint(
        &run,
        RobotSource::RunFolder,
        &mshgnn_model::backend::ndarray(),
    )
    .unwrap();
    let windows = random_windows(&c.net, 4, 3);
    let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();
    let want = predictor.predict(&refs).unwrap().to_vec();
    let model = tract_onnx::onnx()
        .model_for_path(&out)
        .and_then(|m| m.into_optimized())
        .and_then(|m| m.into_runnable())
        .unwrap();
    let (h, w) = (c.net.spec.history, c.net.encoder.layout.width);
    let x = Tensor::from_shape(&[4, h, w], &windows.concat()).unwrap();
    let got: Vec<f32> = model.run(tvec!(x.into())).unwrap()[0]
        .to_plain_array_view::<f32>()
        .unwrap()
        .iter()
        .copied()
        .collect();
    assert_eq!(got.len(), want.len());
    let scale = want.iter().fold(1e-3f32, |m, v| m.max(v.abs()));
    for (a, b) in got.iter().zip(&want) {
        assert!((a - b).abs() <= 1e-4 * scale, "{a} vs {b}");
    }
}
