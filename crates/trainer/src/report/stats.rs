//! Runs grouped by what differs but the seed, and their figures as mean and standard deviation
//! over the seeds (the paper's "mean +- std over 4 runs").

use super::collect::RunEntry;
use mshgnn_model::Task;

/// Mean and sample standard deviation (n - 1) of `values`; the deviation is `None` for one value.
pub fn mean_std(values: &[f64]) -> (f64, Option<f64>) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    if values.len() < 2 {
        return (mean, None);
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, Some(var.sqrt()))
}

/// `mean +- std` with `digits` decimals (`mean` alone for one run).
pub fn show(values: &[f64], digits: usize) -> String {
    match mean_std(values) {
        (m, Some(s)) => format!("{m:.digits$} ± {s:.digits$}"),
        (m, None) => format!("{m:.digits$}"),
    }
}

/// What makes runs the same point of a table: the task, the model, its size, its output width,
/// the training ratio, and the data it was tested on. The seed is what varies within a row.
#[derive(Debug, Clone, PartialEq, PartialOrd)]
pub struct RowKey {
    /// Task.
    pub task: &'static str,
    /// Model name.
    pub model: String,
    /// Hidden width.
    pub hidden: usize,
    /// Layers.
    pub layers: usize,
    /// GRF output dimensions (0 for other tasks).
    pub grf_dims: usize,
    /// Training ratio (1 for all of the training part).
    pub train_ratio: f64,
    /// The data store.
    pub store: String,
}

impl RowKey {
    /// The row of `run`.
    pub fn of(run: &RunEntry) -> Self {
        let e = &run.experiment;
        Self {
            task: e.model.task.name(),
            model: run.model(),
            hidden: e.model.hidden,
            layers: e.model.layers,
            grf_dims: if e.model.task == Task::Grf {
                e.model.grf_dims
            } else {
                0
            },
            train_ratio: e.data.train_ratio.unwrap_or(1.0 - e.data.val_fraction),
            store: e.data.store.display().to_string(),
        }
    }
}

/// Runs grouped into rows, in a stable order (by key, then by folder within a row).
pub fn rows(runs: &[RunEntry]) -> Vec<(RowKey, Vec<&RunEntry>)> {
    let mut out: Vec<(RowKey, Vec<&RunEntry>)> = Vec::new();
    for r in runs {
        let key = RowKey::of(r);
        match out.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(r),
            None => out.push((key, vec![r])),
        }
    }
    out.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_sample_deviation_over_seeds() {
        let (m, s) = mean_std(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(m, 2.5);
        assert!((s.unwrap() - 1.290_994_448_7).abs() < 1e-9);
        assert_eq!(mean_std(&[0.5]), (0.5, None));
        assert_eq!(show(&[0.25, 0.75], 3), "0.500 ± 0.354");
    }
}
