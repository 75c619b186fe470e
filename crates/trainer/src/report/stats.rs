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

/// An experiment's settings as JSON, without what may differ between the runs of one row: its
/// name (every point's own) and its seed (what the row averages over).
fn settings_but_seed(run: &RunEntry) -> anyhow::Result<serde_json::Value> {
    let mut v = serde_json::to_value(&run.experiment)?;
    if let Some(map) = v.as_object_mut() {
        map.remove("name");
    }
    if let Some(train) = v.get_mut("train").and_then(|t| t.as_object_mut()) {
        train.remove("seed");
    }
    Ok(v)
}

/// Every number of a run's last-epoch metrics by path (`rmse`, `per_leg[2]`); a value JSON
/// cannot hold (NaN, inf) reads as `None`.
fn metric_values(run: &RunEntry) -> anyhow::Result<Vec<(String, Option<f64>)>> {
    fn walk(path: String, v: &serde_json::Value, out: &mut Vec<(String, Option<f64>)>) {
        use serde_json::Value;
        match v {
            Value::Object(m) => {
                for (k, x) in m {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    walk(p, x, out);
                }
            }
            Value::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    walk(format!("{path}[{i}]"), x, out);
                }
            }
            Value::Number(n) => out.push((path, n.as_f64().filter(|f| f.is_finite()))),
            Value::Null => out.push((path, None)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(
        String::new(),
        &serde_json::to_value(run.metrics())?,
        &mut out,
    );
    Ok(out)
}

/// Refuses rows a mean ± std would misstate: runs of one row made with other settings than the
/// seed (another `lr` or `epochs` in a sweep extended after an edit), and a value, mean or
/// deviation that is not finite (an edited `results.json`, or values whose sum overflows).
///
/// # Errors
/// Naming the runs' folders and what differs, or the `results.json` and the value.
pub fn check_rows(runs: &[RunEntry]) -> anyhow::Result<()> {
    for (_, row) in rows(runs) {
        let first = row[0];
        let settings = settings_but_seed(first)?;
        for r in &row[1..] {
            let diff = crate::sweep::differences(&settings, &settings_but_seed(r)?);
            if !diff.is_empty() {
                anyhow::bail!(
                    "{} and {} would be pooled into one mean ± std but were made with other \
                     settings ({}); report them from separate folders or train them alike",
                    first.dir.display(),
                    r.dir.display(),
                    diff.join("; ")
                );
            }
        }
        let mut by_path: Vec<(String, Vec<f64>)> = Vec::new();
        for r in &row {
            for (path, v) in metric_values(r)? {
                let file = crate::run_dir::RunDir::new(&r.dir).results();
                let Some(v) = v else {
                    anyhow::bail!(
                        "{}: last.metrics.{path} is not a finite number",
                        file.display()
                    );
                };
                match by_path.iter_mut().find(|(p, _)| *p == path) {
                    Some((_, vs)) => vs.push(v),
                    None => by_path.push((path, vec![v])),
                }
            }
        }
        for (path, vs) in by_path {
            let (m, s) = mean_std(&vs);
            if !m.is_finite() || s.is_some_and(|s| !s.is_finite()) {
                anyhow::bail!(
                    "{}: last.metrics.{path}: the mean ± std of {:?} over the row is not finite \
                     (values too large to average; results.json edited?)",
                    row.iter()
                        .map(|r| crate::run_dir::RunDir::new(&r.dir)
                            .results()
                            .display()
                            .to_string())
                        .collect::<Vec<_>>()
                        .join(", "),
                    vs
                );
            }
        }
    }
    Ok(())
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
