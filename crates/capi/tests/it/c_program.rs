//! A C program compiled with gcc against the committed header and the built shared library
//! predicts what the Rust `Predictor` predicts, bit for bit; the C++ control-loop example
//! builds and runs.

use super::common::{run_folder, windows};
use mshgnn_model::Predictor;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The folder holding `libmshgnn_capi.so`: the one cargo built beside this test binary
/// (`target/<profile>/deps`, since `cargo test` builds the library's every crate type), else
/// after `cargo build -p mshgnn-capi`.
fn library_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("the test binary's path");
    let deps = exe.parent().expect("deps folder").to_path_buf();
    for dir in [deps.clone(), deps.join("..")] {
        if dir.join("libmshgnn_capi.so").is_file() {
            return dir;
        }
    }
    let status = Command::new(env!("CARGO"))
        .args(["build", "-p", "mshgnn-capi"])
        .status()
        .expect("cargo runs");
    assert!(status.success(), "cargo build -p mshgnn-capi failed");
    let built = deps.join("../../debug");
    assert!(
        built.join("libmshgnn_capi.so").is_file(),
        "no library in {built:?}"
    );
    built
}

/// Compiles `source` with `compiler` against the header and the library; returns the program.
fn compile(compiler: &str, source: &Path, std: &str, out: &Path) -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let lib = library_dir();
    let o = Command::new(compiler)
        .arg(format!("-std={std}"))
        .args(["-Wall", "-Wextra", "-Werror", "-O1"])
        .arg("-I")
        .arg(manifest.join("include"))
        .arg(source)
        .arg("-o")
        .arg(out)
        .arg(format!("-L{}", lib.display()))
        .arg("-lmshgnn_capi")
        .arg(format!("-Wl,-rpath,{}", lib.display()))
        .output()
        .unwrap_or_else(|e| panic!("{compiler} runs: {e}"));
    assert!(
        o.status.success(),
        "{compiler} {source:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    out.to_path_buf()
}

#[test]
fn a_c_program_predicts_what_the_rust_predictor_predicts() {
    let run = run_folder();
    let dir = tempfile::tempdir().unwrap();
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c/parity.c");
    let program = compile("gcc", &source, "c11", &dir.path().join("parity"));

    let mut rust = Predictor::load(run).unwrap();
    let batch = 5;
    let input = windows(batch, rust.window_len());
    let bytes: Vec<u8> = input.iter().flat_map(|v| v.to_le_bytes()).collect();
    std::fs::write(dir.path().join("w.f32"), bytes).unwrap();
    let o = Command::new(&program)
        .arg(run)
        .arg(dir.path().join("w.f32"))
        .arg(batch.to_string())
        .arg(dir.path().join("out.f32"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let mut want = format!(
        "history {}\nwidth {}\nwindow_len {}\nn_out {}\n",
        rust.history(),
        rust.width(),
        rust.window_len(),
        rust.n_out()
    );
    for name in rust.input_columns() {
        want += &format!("input {name}\n");
    }
    for c in rust.columns() {
        let frame = c.frame.unwrap_or("-");
        want += &format!("output {} [{}] {frame}\n", c.name, c.unit.symbol());
    }
    assert_eq!(stdout, want);

    let got: Vec<f32> = std::fs::read(dir.path().join("out.f32"))
        .unwrap()
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    let refs: Vec<&[f32]> = input.chunks(rust.window_len()).collect();
    let expected = rust.predict(&refs).unwrap().to_vec();
    assert_eq!(got, expected, "C and Rust predictions differ");
    // The flat entry point the C API calls is the slice one's.
    assert_eq!(rust.predict_flat(&input).unwrap(), &expected[..]);
}

#[test]
fn the_cpp_control_loop_example_builds_and_runs() {
    let run = run_folder();
    let dir = tempfile::tempdir().unwrap();
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/predict.cpp");
    let program = compile("g++", &source, "c++17", &dir.path().join("predict"));
    let o = Command::new(&program).arg(run).arg("20").output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("momentum.lin_x"), "{stdout}");
    assert!(stdout.contains("ticks 20"), "{stdout}");
}
