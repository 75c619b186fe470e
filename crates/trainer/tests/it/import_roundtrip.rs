//! The importer's main check: the simulator's recording written as a ROS 1 bag, an MCAP file (of
//! ROS 1 and of ROS 2 CDR messages) and a CSV file and imported through the shipped mappings
//! gives the same store, to f32 round-off, as the same recording written as `.mat` and
//! preprocessed.

use super::train_eval::mshgnn;
use mshgnn_data::store::load_store;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn run(args: &[&str]) {
    let o = mshgnn().args(args).output().unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn simulate(out: &Path, extra: &[&str]) {
    let mut args = vec![
        "simulate",
        "--robot",
        "mini_cheetah",
        "--gait",
        "trot",
        "--seconds",
        "1",
        "--seed",
        "1",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    run(&args);
}

/// Largest `|a - b| / max(1, |a|)` over two equally long arrays.
fn max_relative(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / x.abs().max(1.0))
        .fold(0.0, f32::max)
}

#[test]
fn simulated_logs_import_to_the_store_the_mat_file_preprocesses_to() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // One recording per format, all of the same seed and so of the same motion.
    for ext in ["mat", "bag", "mcap", "csv"] {
        std::fs::create_dir(d.join(ext)).unwrap();
        simulate(&d.join(ext).join(format!("trot.{ext}")), &[]);
    }
    // ROS 2: CDR messages in an MCAP file, read through the same mapping.
    std::fs::create_dir(d.join("cdr")).unwrap();
    simulate(&d.join("cdr/trot.mcap"), &["--encoding", "cdr"]);
    let reference = d.join("from-mat");
    run(&[
        "preprocess",
        "--format",
        "umich-contact",
        "--input",
        d.join("mat/trot.mat").to_str().unwrap(),
        "--output",
        reference.to_str().unwrap(),
    ]);
    let (want, want_seqs) = load_store(&reference).unwrap();
    for (ext, file, mapping) in [
        ("bag", "bag/trot.bag", "sim-bag.toml"),
        ("mcap", "mcap/trot.mcap", "sim-bag.toml"),
        ("cdr", "cdr/trot.mcap", "sim-bag.toml"),
        ("csv", "csv/trot.csv", "sim-csv.toml"),
    ] {
        let store = d.join(format!("from-{ext}"));
        run(&[
            "import",
            "--mapping",
            root()
                .join("configs/imports")
                .join(mapping)
                .to_str()
                .unwrap(),
            "--input",
            d.join(file).to_str().unwrap(),
            "--output",
            store.to_str().unwrap(),
        ]);
        let (got, got_seqs) = load_store(&store).unwrap();
        assert_eq!(got.channels, want.channels, "{ext}");
        assert_eq!(got.targets.names, want.targets.names, "{ext}");
        assert_eq!(got.targets.kind, want.targets.kind, "{ext}");
        assert_eq!(got_seqs.len(), want_seqs.len(), "{ext}");
        for (g, w) in got_seqs.iter().zip(&want_seqs) {
            assert_eq!(g.name, w.name, "{ext}");
            assert_eq!(g.samples, w.samples, "{ext}: rows of {}", w.name);
            let inputs = max_relative(&w.inputs, &g.inputs);
            assert!(inputs < 1e-5, "{ext}: inputs differ by {inputs}");
            assert_eq!(g.targets, w.targets, "{ext}: contact labels");
        }
    }
}
