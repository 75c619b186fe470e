//! What `--resume` checks before it goes on: that the run continues with what it started with.
//! A resume with another learning rate, data set or robot would give a curve that no single
//! setting made, so each difference is listed and refused unless `--force` is given.

use crate::checkpointer::{Checkpointer, FixedFiles};
use crate::experiment::Experiment;
use crate::run_dir::files;
use anyhow::Result;

/// The differences between the committed run (`saved`, its committed config) and the one asked for: the experiment's settings
/// (all but the number of epochs, which a resume may raise), the data store's checksum and the
/// run's fixed files.
pub fn changes(
    checkpointer: &Checkpointer,
    saved: &Experiment,
    experiment: &Experiment,
    fixed: &FixedFiles,
    data_checksum: &str,
) -> Result<Vec<String>> {
    let mut saved = saved.clone();
    saved.train.epochs = experiment.train.epochs;
    let mut out = Vec::new();
    diff_values(
        "",
        &toml::Value::try_from(&saved)?,
        &toml::Value::try_from(experiment)?,
        &mut out,
    );
    let manifest = checkpointer.manifest();
    if let Some(before) = &manifest.data_checksum {
        if before != data_checksum {
            out.push(format!(
                "data set checksum {} -> {}",
                short(before),
                short(data_checksum)
            ));
        }
    }
    for (name, bytes) in fixed {
        // The config was compared setting by setting above; its epochs may differ.
        if *name == files::CONFIG {
            continue;
        }
        let before = manifest.files.get(*name);
        if before.map(String::as_str)
            != Some(&mshgnn_model::checkpoint::manifest::sha256_hex(bytes))
        {
            out.push(format!("{name} differs"));
        }
    }
    Ok(out)
}

/// The first 12 hex digits of a checksum, enough to tell two apart in a message.
fn short(sum: &str) -> &str {
    &sum[..sum.len().min(12)]
}

/// Appends to `out` a line per setting that differs between `a` and `b` (`key: a -> b`).
fn diff_values(path: &str, a: &toml::Value, b: &toml::Value, out: &mut Vec<String>) {
    match (a, b) {
        (toml::Value::Table(ta), toml::Value::Table(tb)) => {
            let mut keys: Vec<&String> = ta.keys().chain(tb.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                let sub = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                match (ta.get(k), tb.get(k)) {
                    (Some(x), Some(y)) => diff_values(&sub, x, y, out),
                    (Some(x), None) => out.push(format!("{sub}: {x} -> (unset)")),
                    (None, Some(y)) => out.push(format!("{sub}: (unset) -> {y}")),
                    (None, None) => {}
                }
            }
        }
        _ if a != b => out.push(format!("{path}: {a} -> {b}")),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_changed_learning_rate_is_named_with_both_values() {
        let a: toml::Value = toml::from_str("[train]\nlr = 0.003\nseed = 1").unwrap();
        let b: toml::Value = toml::from_str("[train]\nlr = 0.01\nseed = 1\nnew = 2").unwrap();
        let mut out = Vec::new();
        diff_values("", &a, &b, &mut out);
        assert_eq!(out, ["train.lr: 0.003 -> 0.01", "train.new: (unset) -> 2"]);
        out.clear();
        diff_values("", &a, &a, &mut out);
        assert!(out.is_empty());
    }
}
