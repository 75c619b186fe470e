//! The report's tables, as Markdown: one per task (the paper's contact, GRF and momentum tables),
//! the sample-efficiency table (contact at several training ratios) and the model-efficiency table
//! (momentum at several sizes). Every figure is the mean ± standard deviation over a row's seeds.

use super::collect::RunEntry;
use super::stats::{rows, show, RowKey};
use crate::metrics::Metrics;
use std::fmt::Write;

/// One row's runs as table cells.
struct Row<'a> {
    key: RowKey,
    runs: Vec<&'a RunEntry>,
}

impl Row<'_> {
    fn values(&self, f: impl Fn(&Metrics) -> Option<f64>) -> Vec<f64> {
        self.runs.iter().filter_map(|r| f(r.metrics())).collect()
    }

    fn params(&self) -> String {
        let p = self.runs[0].params;
        group_thousands(p)
    }
}

/// `1234567` as `1,234,567`.
pub fn group_thousands(n: usize) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

fn line(out: &mut String, cells: &[String]) {
    let _ = writeln!(out, "| {} |", cells.join(" | "));
}

fn header(out: &mut String, cells: &[String]) {
    line(out, cells);
    line(out, &vec!["---".to_string(); cells.len()]);
}

/// The columns that tell a task's rows apart beside the model: size, ratio, data, when they vary.
fn varying(rows: &[Row]) -> (bool, bool, bool) {
    let differ = |f: &dyn Fn(&RowKey) -> String| {
        rows.iter()
            .map(|r| f(&r.key))
            .collect::<std::collections::BTreeSet<_>>()
            .len()
            > 1
    };
    (
        differ(&|k| format!("{}:{}", k.hidden, k.layers)),
        differ(&|k| k.train_ratio.to_string()),
        differ(&|k| k.store.clone()),
    )
}

fn lead(row: &Row, size: bool, ratio: bool, data: bool) -> Vec<String> {
    let mut c = vec![row.key.model.clone()];
    if size {
        c.push(format!("{} x {}", row.key.hidden, row.key.layers));
    }
    if ratio {
        c.push(format!("{}", row.key.train_ratio));
    }
    if data {
        c.push(format!("`{}`", row.key.store));
    }
    c
}

fn lead_header(size: bool, ratio: bool, data: bool) -> Vec<String> {
    let mut c = vec!["model".to_string()];
    if size {
        c.push("hidden x layers".into());
    }
    if ratio {
        c.push("train ratio".into());
    }
    if data {
        c.push("data".into());
    }
    c
}

/// Every table of the report, for the runs given.
pub fn tables(runs: &[RunEntry]) -> String {
    let mut out = String::new();
    for task in ["contact", "grf", "com"] {
        let rows: Vec<Row> = rows(runs)
            .into_iter()
            .filter(|(k, _)| k.task == task)
            .map(|(key, runs)| Row { key, runs })
            .collect();
        if rows.is_empty() {
            continue;
        }
        match task {
            "contact" => contact(&mut out, &rows),
            "grf" => grf(&mut out, &rows),
            _ => com(&mut out, &rows),
        }
    }
    out
}

fn contact(out: &mut String, rows: &[Row]) {
    let (size, ratio, data) = varying(rows);
    let feet: Vec<String> = match rows[0].runs[0].metrics() {
        Metrics::Contact(m) => m.f1_per_leg.0.iter().map(|(n, _)| n.clone()).collect(),
        _ => Vec::new(),
    };
    let _ = writeln!(out, "## Contact detection\n");
    let mut h = lead_header(size, ratio, data);
    h.push("params".into());
    h.extend(feet.iter().map(|f| format!("F1 {f}")));
    h.extend(["legs-avg F1".into(), "state accuracy".into(), "runs".into()]);
    header(out, &h);
    for r in rows {
        let mut c = lead(r, size, ratio, data);
        c.push(r.params());
        for f in &feet {
            c.push(show(
                &r.values(|m| match m {
                    Metrics::Contact(m) => m.f1_per_leg.get(f),
                    _ => None,
                }),
                3,
            ));
        }
        c.push(show(&r.values(contact_f1), 3));
        c.push(show(
            &r.values(|m| match m {
                Metrics::Contact(m) => Some(m.state_acc),
                _ => None,
            }),
            3,
        ));
        c.push(r.runs.len().to_string());
        line(out, &c);
    }
    out.push('\n');
}

/// The legs-average F1 of contact metrics.
pub fn contact_f1(m: &Metrics) -> Option<f64> {
    match m {
        Metrics::Contact(m) => Some(m.f1_avg),
        _ => None,
    }
}

fn grf(out: &mut String, rows: &[Row]) {
    let (size, ratio, data) = varying(rows);
    let mut groups: Vec<String> = rows
        .iter()
        .flat_map(|r| r.runs.iter())
        .flat_map(|run| run.report().rmse_per_group.keys().cloned())
        .collect();
    groups.sort();
    groups.dedup();
    let _ = writeln!(out, "## Ground reaction forces (test RMSE, N)\n");
    let mut h = lead_header(size, ratio, data);
    h.extend(["dims".into(), "params".into()]);
    h.extend(groups.iter().cloned());
    h.extend(["all test windows".into(), "runs".into()]);
    header(out, &h);
    for r in rows {
        let mut c = lead(r, size, ratio, data);
        c.push(r.key.grf_dims.to_string());
        c.push(r.params());
        for g in &groups {
            let v: Vec<f64> = r
                .runs
                .iter()
                .filter_map(|run| run.report().rmse_per_group.get(g).copied())
                .collect();
            c.push(if v.is_empty() {
                "-".into()
            } else {
                show(&v, 3)
            });
        }
        c.push(show(
            &r.values(|m| match m {
                Metrics::Grf(m) => Some(m.rmse),
                _ => None,
            }),
            3,
        ));
        c.push(r.runs.len().to_string());
        line(out, &c);
    }
    out.push('\n');
}

/// Our averaged figures, then the reference's per-base-node ones
/// ([`crate::metrics::ReferenceComMetrics`]) where the runs recorded them.
fn com(out: &mut String, rows: &[Row]) {
    let (size, ratio, data) = varying(rows);
    let _ = writeln!(out, "## Centroidal momentum\n");
    let mut h = lead_header(size, ratio, data);
    h.extend([
        "params".into(),
        "lin cos".into(),
        "ang cos".into(),
        "test MSE".into(),
        "lin cos (ref)".into(),
        "ang cos (ref)".into(),
        "test MSE (ref)".into(),
        "runs".into(),
    ]);
    header(out, &h);
    type Pick = fn(&Metrics) -> Option<f64>;
    let picks: [Pick; 6] = [
        |m| match m {
            Metrics::Com(m) => Some(m.lin_cos),
            _ => None,
        },
        |m| match m {
            Metrics::Com(m) => Some(m.ang_cos),
            _ => None,
        },
        |m| match m {
            Metrics::Com(m) => Some(m.mse),
            _ => None,
        },
        |m| match m {
            Metrics::Com(m) => m.reference.as_ref().map(|r| r.lin_cos),
            _ => None,
        },
        |m| match m {
            Metrics::Com(m) => m.reference.as_ref().map(|r| r.ang_cos),
            _ => None,
        },
        |m| match m {
            Metrics::Com(m) => m.reference.as_ref().map(|r| r.mse),
            _ => None,
        },
    ];
    for r in rows {
        let mut c = lead(r, size, ratio, data);
        c.push(r.params());
        for f in picks {
            let v = r.values(f);
            c.push(if v.is_empty() {
                "-".into()
            } else {
                show(&v, 4)
            });
        }
        c.push(r.runs.len().to_string());
        line(out, &c);
    }
    out.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thousands_are_grouped_by_commas() {
        assert_eq!(group_thousands(207_494), "207,494");
        assert_eq!(group_thousands(1_585_282), "1,585,282");
        assert_eq!(group_thousands(12), "12");
    }
}
