//! A C program compiled with gcc against the committed header and the built shared library
//! predicts what the Rust `Predictor` predicts, bit for bit; so do the C++ control-loop example
//! (also as the README shows it) and the C++ wrapper `mshgnn.hpp`, which also throws, moves and
//! refuses wrong lengths as documented.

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

/// What the control-loop example predicts at its last tick, replayed through the Rust
/// `Predictor`: the same window shifted the same way, its newest row the example's `state`.
fn control_loop_prediction(run: &Path, ticks: usize) -> Vec<f32> {
    let mut rust = Predictor::load(run).unwrap();
    let (history, width) = (rust.history(), rust.width());
    let mut window = vec![0f32; history * width];
    let mut out = Vec::new();
    for t in 0..ticks {
        window.copy_within(width.., 0);
        for c in 0..width {
            window[(history - 1) * width + c] = 0.001 * ((t * 7 + c * 13) % 1000) as f32 - 0.5;
        }
        out = rust.predict(&[&window]).unwrap().to_vec();
    }
    out
}

/// The example's `name = value unit` lines (the timing line left out).
fn prediction_lines(stdout: &str) -> Vec<(String, f32, String)> {
    stdout
        .lines()
        .filter(|l| !l.starts_with("ticks "))
        .map(|l| {
            let (name, rest) = l.split_once(" = ").unwrap_or_else(|| panic!("line {l:?}"));
            let (value, unit) = rest.split_once(' ').unwrap_or_else(|| panic!("line {l:?}"));
            (name.to_string(), value.parse().unwrap(), unit.to_string())
        })
        .collect()
}

/// The same words, and numbers within 1e-5 relative: another CPU's SIMD kernels may round the
/// last digits of a sum differently from the machine that wrote the README.
fn same_text_and_numbers(a: &str, b: &str) -> bool {
    let (a, b): (Vec<&str>, Vec<&str>) = (
        a.split_whitespace().collect(),
        b.split_whitespace().collect(),
    );
    a.len() == b.len()
        && a.iter()
            .zip(&b)
            .all(|(x, y)| match (x.parse::<f64>(), y.parse::<f64>()) {
                (Ok(x), Ok(y)) => (x - y).abs() <= 1e-5 * x.abs().max(y.abs()).max(1e-3),
                _ => x == y,
            })
}

fn run_example(program: &Path, run: &Path, ticks: usize) -> String {
    let o = Command::new(program)
        .arg(run)
        .arg(ticks.to_string())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

#[test]
fn the_cpp_control_loop_example_prints_what_the_rust_predictor_predicts() {
    let run = run_folder();
    let dir = tempfile::tempdir().unwrap();
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/predict.cpp");
    let program = compile("g++", &source, "c++17", &dir.path().join("predict"));
    let ticks = 20;
    let stdout = run_example(&program, run, ticks);
    assert!(stdout.contains("ticks 20: p50"), "{stdout}");
    let got = prediction_lines(&stdout);
    let want = control_loop_prediction(run, ticks);
    let rust = Predictor::load(run).unwrap();
    assert_eq!(got.len(), rust.n_out());
    for ((name, value, unit), (column, expected)) in
        got.iter().zip(rust.columns().iter().zip(&want))
    {
        assert_eq!(name, &column.name);
        assert_eq!(unit, column.unit.symbol());
        // %.9g gives a float back exactly.
        assert_eq!(value, expected, "{name}");
    }
}

/// The README's "From C++" block: its commands build the example, and the output it shows is
/// what the example prints on the shipped model (the timing line aside).
#[test]
fn the_readme_cpp_example_prints_what_the_readme_shows() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = std::fs::read_to_string(repo.join("README.md")).unwrap();
    let section = readme
        .split("### From C++")
        .nth(1)
        .expect("README has a \"From C++\" section");
    let blocks: Vec<&str> = section.split("```").collect();
    // [prose, "sh\n<commands>", prose, "text\n<output>", ...]
    let commands = blocks[1].strip_prefix("sh\n").expect("a sh block first");
    let shown = blocks[3]
        .strip_prefix("text\n")
        .expect("a text block after it");
    assert!(commands.contains("g++ -std=c++17") && commands.contains("examples/predict.cpp"));
    let run_line = commands
        .lines()
        .find(|l| l.starts_with("./predict "))
        .expect("a ./predict line");
    let args: Vec<&str> = run_line.split_whitespace().collect();
    let (model, ticks) = (repo.join(args[1]), args[2].parse::<usize>().unwrap());

    let dir = tempfile::tempdir().unwrap();
    let program = compile(
        "g++",
        &repo.join("crates/capi/examples/predict.cpp"),
        "c++17",
        &dir.path().join("predict"),
    );
    let stdout = run_example(&program, &model, ticks);
    let printed: Vec<&str> = stdout
        .lines()
        .filter(|l| !l.starts_with("ticks "))
        .collect();
    let readme_lines: Vec<&str> = shown.lines().filter(|l| !l.starts_with("ticks ")).collect();
    assert_eq!(
        printed.len(),
        readme_lines.len(),
        "README's From C++ output is stale"
    );
    for (got, want) in printed.iter().zip(&readme_lines) {
        assert!(
            same_text_and_numbers(got, want),
            "README shows {want:?}, the example printed {got:?}"
        );
    }
    // And those numbers are the Rust Predictor's.
    let want = control_loop_prediction(&model, ticks);
    let got: Vec<f32> = prediction_lines(&stdout)
        .into_iter()
        .map(|(_, v, _)| v)
        .collect();
    assert_eq!(got, want);
}

#[test]
fn the_cpp_wrapper_throws_moves_and_agrees_with_the_c_calls() {
    let run = run_folder();
    let dir = tempfile::tempdir().unwrap();
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cpp/wrapper.cpp");
    let program = compile("g++", &source, "c++17", &dir.path().join("wrapper"));
    let missing = dir.path().join("no-such-run");
    let o = Command::new(&program)
        .arg(run)
        .arg(&missing)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<&str> = stdout.lines().collect();
    assert!(
        lines[0].starts_with("load error -1: ") && lines[0].contains("no-such-run"),
        "{stdout}"
    );
    assert_eq!(lines[1], "moved-from window_len 0");
    assert_eq!(lines[2], "predict_into 0, equal 1");

    let mut rust = Predictor::load(run).unwrap();
    let (len, n_out) = (rust.window_len(), rust.n_out());
    let windows: Vec<f32> = (0..2 * len).map(|i| 0.01 * (i % 97) as f32 - 0.4).collect();
    let want = rust.predict_flat(&windows).unwrap().to_vec();
    let got: Vec<f32> = lines[3..3 + 2 * n_out]
        .iter()
        .map(|l| l.parse().unwrap())
        .collect();
    assert_eq!(got, want);
    let rest = &lines[3 + 2 * n_out..];
    assert!(
        rest[0].starts_with("wrong length -2: ") && rest[0].contains("window_len"),
        "{stdout}"
    );
    assert!(
        rest[1].starts_with("short out -2: ") && rest[1].contains("out_len"),
        "{stdout}"
    );
    let c = &rust.columns()[0];
    assert_eq!(
        rest[2],
        format!(
            "first output {} [{}] {}",
            c.name,
            c.unit.symbol(),
            c.frame.unwrap_or("-")
        )
    );
}
