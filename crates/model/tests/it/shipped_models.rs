//! The trained run folders shipped in `models/` load with the model crate alone and predict
//! finite numbers in their named physical columns, with the shapes their configs say.

use mshgnn_model::{Predictor, Task};
use std::path::PathBuf;

/// The shipped run folders and the task each holds.
const SHIPPED: [(&str, Task, usize); 4] = [
    ("solo-com-c2", Task::Com, 6),
    ("solo-com-k4", Task::Com, 6),
    ("sim-contact-mini_cheetah-k4", Task::Contact, 8),
    ("sim-grf-a1-c2-3d", Task::Grf, 12),
];

fn models() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models")
}

#[test]
fn every_shipped_model_loads_and_predicts_finite_physical_columns() {
    for (name, task, columns) in SHIPPED {
        let dir = models().join(name);
        let mut p = Predictor::load(&dir).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(p.spec().task, task, "{name}");
        assert_eq!(p.n_out(), columns, "{name}");
        assert_eq!(p.input_columns().len(), p.width(), "{name}");
        // Smooth, varying windows: a sine per column, so per-window normalisation has a spread.
        let (h, w) = (p.history(), p.width());
        let windows: Vec<Vec<f32>> = (0..3)
            .map(|b| {
                (0..h * w)
                    .map(|i| ((i / w) as f32 * 0.01 + (i % w) as f32 + b as f32).sin())
                    .collect()
            })
            .collect();
        let refs: Vec<&[f32]> = windows.iter().map(Vec::as_slice).collect();
        let out = p.predict(&refs).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(out.len(), 3 * columns, "{name}");
        assert!(out.iter().all(|v| v.is_finite()), "{name}: {out:?}");
        if task == Task::Contact {
            for foot in out.chunks(2) {
                assert!((0.0..=1.0).contains(&foot[0]) && (foot[1] == 0.0 || foot[1] == 1.0));
            }
        }
    }
}

#[test]
fn a_shipped_models_weights_are_under_ten_megabytes() {
    for (name, _, _) in SHIPPED {
        let bytes = std::fs::metadata(models().join(name).join("best.bpk"))
            .unwrap_or_else(|e| panic!("{name}: {e}"))
            .len();
        assert!(bytes < 10_000_000, "{name}: {bytes} bytes");
    }
}
