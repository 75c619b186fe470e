//! The report's figures, SVG drawn with plotters: per-model bars with their deviation (the
//! paper's Fig. 3 left), legs-average F1 against the training ratio (Fig. 3 right), linear cosine
//! against the parameter count on a log axis (Fig. 4 right), and every run's training and
//! validation curves. Text is laid out by plotters' own estimate (no system fonts), so the same
//! runs give the same bytes on every machine.

use super::collect::RunEntry;
use super::stats::{mean_std, rows};
use super::tables::contact_f1;
use crate::metrics::Metrics;
use anyhow::{anyhow, Context, Result};
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// A figure: its file name inside the report folder and its SVG text.
pub type Figure = (String, String);

fn plot<T, E: std::fmt::Debug>(r: std::result::Result<T, E>) -> Result<T> {
    r.map_err(|e| anyhow!("drawing a figure: {e:?}"))
}

/// The primary metric's name of a task, as an axis title.
fn primary_name(task: &str) -> &'static str {
    match task {
        "contact" => "legs-average F1",
        "grf" => "test RMSE (N)",
        _ => "angular cosine similarity",
    }
}

/// Every figure for `runs`.
pub fn figures(runs: &[RunEntry]) -> Result<Vec<Figure>> {
    let mut out = Vec::new();
    for task in ["contact", "grf", "com"] {
        if let Some(f) = bars(runs, task)? {
            out.push(f);
        }
    }
    if let Some(f) = sample_efficiency(runs)? {
        out.push(f);
    }
    if let Some(f) = model_efficiency(runs)? {
        out.push(f);
    }
    for run in runs {
        out.push(curves(run)?);
    }
    Ok(out)
}

/// Bars of each row's primary metric, mean with a whisker of one deviation.
fn bars(runs: &[RunEntry], task: &str) -> Result<Option<Figure>> {
    let rows: Vec<_> = rows(runs)
        .into_iter()
        .filter(|(k, _)| k.task == task)
        .collect();
    if rows.is_empty() {
        return Ok(None);
    }
    let stats: Vec<(String, f64, f64)> = rows
        .iter()
        .map(|(k, rs)| {
            let v: Vec<f64> = rs.iter().map(|r| r.metrics().primary()).collect();
            let (m, s) = mean_std(&v);
            // The model's name, and of its settings only those another bar of it differs in.
            let others: Vec<_> = rows
                .iter()
                .map(|(o, _)| o)
                .filter(|o| o.model == k.model && *o != k)
                .collect();
            let mut label = k.model.clone();
            if others
                .iter()
                .any(|o| (o.hidden, o.layers) != (k.hidden, k.layers))
            {
                label.push_str(&format!(" {}x{}", k.hidden, k.layers));
            }
            if others.iter().any(|o| o.grf_dims != k.grf_dims) {
                label.push_str(&format!(" {}-D", k.grf_dims));
            }
            if others.iter().any(|o| o.train_ratio != k.train_ratio) {
                label.push_str(&format!(" r{}", k.train_ratio));
            }
            if others.iter().any(|o| o.store != k.store) {
                label.push_str(&format!(" ({})", k.store));
            }
            (label, m, s.unwrap_or(0.0))
        })
        .collect();
    let top = stats.iter().map(|s| s.1 + s.2).fold(0.0_f64, f64::max) * 1.1;
    let top = if top > 0.0 { top } else { 1.0 };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (720, 420)).into_drawing_area();
        plot(root.fill(&WHITE))?;
        let n = stats.len();
        let mut chart = plot(
            ChartBuilder::on(&root)
                .caption(
                    format!("{task}: last-epoch weights, mean ± std over seeds"),
                    ("sans-serif", 18),
                )
                .margin(12)
                .x_label_area_size(60)
                .y_label_area_size(60)
                .build_cartesian_2d(0.0..n as f64, 0.0..top),
        )?;
        let labels: Vec<String> = stats.iter().map(|s| s.0.clone()).collect();
        let label_of = move |x: &f64| {
            let i = x.floor() as usize;
            if (x - i as f64 - 0.5).abs() < 1e-9 {
                labels.get(i).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        };
        plot(
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(2 * n + 1)
                .x_label_formatter(&label_of)
                .y_desc(primary_name(task))
                .draw(),
        )?;
        plot(chart.draw_series(stats.iter().enumerate().map(|(i, s)| {
            Rectangle::new(
                [(i as f64 + 0.2, 0.0), (i as f64 + 0.8, s.1)],
                Palette99::pick(i).mix(0.8).filled(),
            )
        })))?;
        plot(chart.draw_series(stats.iter().enumerate().map(|(i, s)| {
            PathElement::new(
                vec![(i as f64 + 0.5, s.1 - s.2), (i as f64 + 0.5, s.1 + s.2)],
                BLACK.stroke_width(2),
            )
        })))?;
        plot(root.present())?;
    }
    Ok(Some((format!("fig-{task}.svg"), svg)))
}

/// One line per model of `y` against `x` over the runs of `task`, mean over seeds at each `x`.
fn lines(
    runs: &[RunEntry],
    task: &str,
    x: impl Fn(&RunEntry) -> f64,
    y: impl Fn(&Metrics) -> Option<f64>,
) -> BTreeMap<String, Vec<(f64, f64)>> {
    let mut by_model: BTreeMap<String, BTreeMap<u64, Vec<f64>>> = BTreeMap::new();
    for r in runs.iter().filter(|r| r.task().name() == task) {
        if let Some(v) = y(r.metrics()) {
            by_model
                .entry(r.model())
                .or_default()
                .entry(x(r).to_bits())
                .or_default()
                .push(v);
        }
    }
    by_model
        .into_iter()
        .map(|(m, pts)| {
            let mut line: Vec<(f64, f64)> = pts
                .into_iter()
                .map(|(x, v)| (f64::from_bits(x), mean_std(&v).0))
                .collect();
            line.sort_by(|a, b| a.0.total_cmp(&b.0));
            (m, line)
        })
        .filter(|(_, l)| l.len() > 1)
        .collect()
}

fn line_chart(
    name: &str,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    data: &BTreeMap<String, Vec<(f64, f64)>>,
    log_x: bool,
) -> Result<Figure> {
    let xs = data.values().flatten().map(|p| p.0);
    let ys = data.values().flatten().map(|p| p.1);
    let (x0, x1) = xs.fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    let (y0, y1) = ys.fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    let pad = ((y1 - y0) * 0.1).max(1e-3);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (720, 420)).into_drawing_area();
        plot(root.fill(&WHITE))?;
        let mut builder = ChartBuilder::on(&root);
        builder
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(60);
        // Parameter counts as whole numbers; ratios and epochs as they are.
        let x_label = |x: &f64| {
            if log_x {
                super::tables::group_thousands(x.round() as usize)
            } else {
                let s = format!("{x:.4}");
                s.trim_end_matches('0').trim_end_matches('.').to_string()
            }
        };
        macro_rules! draw {
            ($chart:expr, $labels:expr) => {{
                let mut chart = $chart;
                plot(
                    chart
                        .configure_mesh()
                        .x_labels($labels)
                        .x_label_formatter(&x_label)
                        .x_desc(x_desc)
                        .y_desc(y_desc)
                        .draw(),
                )?;
                for (i, (model, pts)) in data.iter().enumerate() {
                    let color = Palette99::pick(i).to_rgba();
                    plot(
                        chart.draw_series(LineSeries::new(
                            pts.iter().copied(),
                            color.stroke_width(2),
                        )),
                    )?
                    .label(model.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
                    plot(
                        chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled()))),
                    )?;
                }
                plot(
                    chart
                        .configure_series_labels()
                        .position(SeriesLabelPosition::LowerRight)
                        .background_style(WHITE.mix(0.8))
                        .border_style(BLACK)
                        .draw(),
                )?;
            }};
        }
        if log_x {
            draw!(
                plot(
                    builder
                        .build_cartesian_2d((x0 * 0.8..x1 * 1.25).log_scale(), y0 - pad..y1 + pad)
                )?,
                6
            );
        } else {
            let xpad = ((x1 - x0) * 0.05).max(1e-3);
            draw!(
                plot(builder.build_cartesian_2d(x0 - xpad..x1 + xpad, y0 - pad..y1 + pad))?,
                10
            );
        }
        plot(root.present())?;
    }
    Ok((name.to_string(), svg))
}

/// Legs-average F1 against the training ratio (contact runs at several ratios).
fn sample_efficiency(runs: &[RunEntry]) -> Result<Option<Figure>> {
    let data = lines(
        runs,
        "contact",
        |r| {
            r.experiment
                .data
                .train_ratio
                .unwrap_or(1.0 - r.experiment.data.val_fraction)
        },
        contact_f1,
    );
    if data.is_empty() {
        return Ok(None);
    }
    line_chart(
        "fig-sample-efficiency.svg",
        "sample efficiency: legs-average F1 against training ratio",
        "training ratio (first part of each training sequence)",
        "legs-average F1",
        &data,
        false,
    )
    .map(Some)
}

/// Linear cosine against the parameter count (momentum runs at several sizes), log x.
fn model_efficiency(runs: &[RunEntry]) -> Result<Option<Figure>> {
    let data = lines(
        runs,
        "com",
        |r| r.params as f64,
        |m| match m {
            Metrics::Com(m) => Some(m.lin_cos),
            _ => None,
        },
    );
    if data.is_empty() {
        return Ok(None);
    }
    line_chart(
        "fig-model-efficiency.svg",
        "model efficiency: linear cosine against parameters",
        "parameters (log scale)",
        "linear cosine similarity",
        &data,
        true,
    )
    .map(Some)
}

/// A run's training and validation loss per epoch, from its `metrics.csv`.
fn curves(run: &RunEntry) -> Result<Figure> {
    let path = run.dir.join(crate::run_dir::files::METRICS);
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    let mut train = Vec::new();
    let mut val = Vec::new();
    for (i, line) in text.lines().skip(1).enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        let num = |c: usize| -> Result<f64> {
            cells
                .get(c)
                .and_then(|v| v.parse().ok())
                .with_context(|| format!("{}: line {} is not a metrics row", path.display(), i + 2))
        };
        let epoch = num(0)?;
        train.push((epoch, num(1)?));
        val.push((epoch, num(2)?));
    }
    let mut data = BTreeMap::new();
    data.insert("train loss".to_string(), train);
    data.insert("validation loss".to_string(), val);
    if data.values().all(|l| l.len() < 2) {
        // One epoch: a line of one point; draw the points over a unit span.
        for l in data.values_mut() {
            if let Some(&(x, y)) = l.first() {
                l.push((x + 1e-3, y));
            }
        }
    }
    line_chart(
        &format!("curves/{}.svg", run.name()),
        &format!("{}: loss per epoch", run.name()),
        "epoch",
        "loss",
        &data,
        false,
    )
}

/// Writes `figures` under `out`, each atomically.
pub fn write_figures(out: &Path, figures: &[Figure]) -> Result<()> {
    for (name, svg) in figures {
        let path = out.join(name);
        // A figure's name may hold a folder (`curves/`), which the report makes.
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent)
                .with_context(|| format!("{}: cannot create the folder", parent.display()))?;
        }
        mshgnn_data::write_atomic(&path, svg.as_bytes())?;
    }
    Ok(())
}
