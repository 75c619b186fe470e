//! A sweep: one experiment trained at every combination of seeds, training ratios and model sizes,
//! one run folder per point, as the paper's multi-seed tables and its sample- and model-efficiency
//! figures need (paper, Experiments and Appendix).
//!
//! A sweep is resumable point by point: a point whose run recorded its results is skipped, one
//! killed mid-run is resumed from its last committed epoch. `--shard K/N` takes every N-th point
//! from the K-th, so N machines sharing a file system run one sweep between them (each point's
//! run folder lock keeps two from ever writing one point).

use crate::evaluation::RunResults;
use crate::experiment::Experiment;
use crate::run_dir::RunDir;
use crate::train::{train, TrainOptions};
use anyhow::{bail, Context, Result};
use mshgnn_data::write_atomic;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// The axes of a sweep; an empty axis keeps the experiment's own value.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SweepAxes {
    /// Seeds of weights and batch order.
    pub seeds: Vec<u64>,
    /// Training ratios (`data.train_ratio`: the first part of each training sequence).
    pub train_ratios: Vec<f64>,
    /// Model sizes (hidden width, layers).
    pub sizes: Vec<Size>,
}

/// A model size, `HIDDEN:LAYERS` on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Size {
    /// Hidden width.
    pub hidden: usize,
    /// Message-passing layers.
    pub layers: usize,
}

impl FromStr for Size {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let (h, l) = s
            .split_once(':')
            .ok_or_else(|| format!("\"{s}\": a size is HIDDEN:LAYERS, e.g. 64:4"))?;
        let parse = |v: &str, what: &str| {
            v.trim()
                .parse::<usize>()
                .map_err(|_| format!("\"{s}\": {what} \"{v}\" is not a whole number"))
        };
        Ok(Self {
            hidden: parse(h, "hidden")?,
            layers: parse(l, "layers")?,
        })
    }
}

/// One point of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// The run folder's name inside the sweep folder.
    pub name: String,
    /// Seed.
    pub seed: Option<u64>,
    /// Training ratio.
    pub train_ratio: Option<f64>,
    /// Model size.
    pub size: Option<Size>,
}

impl Point {
    /// The experiment of this point.
    pub fn apply(&self, base: &Experiment) -> Experiment {
        let mut e = base.clone();
        if let Some(s) = self.seed {
            e.train.seed = s;
        }
        if let Some(r) = self.train_ratio {
            e.data.train_ratio = Some(r);
        }
        if let Some(z) = self.size {
            e.model.hidden = z.hidden;
            e.model.layers = z.layers;
        }
        e.name = Some(format!("{}-{}", base.name(), self.name));
        e
    }
}

/// A shard `K/N` of a sweep: the points `i` with `i % N == K - 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which part, from 1.
    pub k: usize,
    /// Of how many.
    pub n: usize,
}

impl Default for Shard {
    fn default() -> Self {
        Self { k: 1, n: 1 }
    }
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("\"{s}\": a shard is K/N with 1 <= K <= N, e.g. 2/8");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(Self { k, n })
    }
}

impl Shard {
    /// Whether point `i` (from 0) belongs to this shard.
    pub fn owns(&self, i: usize) -> bool {
        i % self.n == self.k - 1
    }
}

/// Every point of `axes`, sizes outermost, then ratios, then seeds (so the points of one model
/// and ratio are neighbours); named by the axes that vary.
pub fn points(axes: &SweepAxes) -> Vec<Point> {
    let sizes: Vec<Option<Size>> = opt_axis(&axes.sizes);
    let ratios: Vec<Option<f64>> = opt_axis(&axes.train_ratios);
    let seeds: Vec<Option<u64>> = opt_axis(&axes.seeds);
    let mut out = Vec::new();
    for size in &sizes {
        for ratio in &ratios {
            for seed in &seeds {
                let mut parts = Vec::new();
                if let Some(z) = size {
                    parts.push(format!("h{}-l{}", z.hidden, z.layers));
                }
                if let Some(r) = ratio {
                    parts.push(format!("r{r}"));
                }
                if let Some(s) = seed {
                    parts.push(format!("s{s}"));
                }
                if parts.is_empty() {
                    parts.push("run".into());
                }
                out.push(Point {
                    name: parts.join("_"),
                    seed: *seed,
                    train_ratio: *ratio,
                    size: *size,
                });
            }
        }
    }
    out
}

fn opt_axis<T: Copy>(values: &[T]) -> Vec<Option<T>> {
    if values.is_empty() {
        vec![None]
    } else {
        values.iter().copied().map(Some).collect()
    }
}

impl SweepAxes {
    /// Refuses an axis that names one value twice: its point would be trained once and counted
    /// twice in a mean.
    pub fn validate(&self) -> Result<()> {
        fn once<T: PartialEq + std::fmt::Display>(flag: &str, values: &[T]) -> Result<()> {
            for (i, v) in values.iter().enumerate() {
                if values[..i].contains(v) {
                    bail!("{flag}: {v} is given twice; give each value once");
                }
            }
            Ok(())
        }
        once("--seeds", &self.seeds)?;
        once("--train-ratios", &self.train_ratios)?;
        once("--sizes", &self.sizes)
    }
}

impl std::fmt::Display for Size {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.hidden, self.layers)
    }
}

/// The sweep's own record in its folder (`sweep.json`): the experiment file, the settings every
/// point shares, the axes and every point, the same for every shard, so a report reads the whole
/// sweep from any of them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepRecord {
    /// The experiment file (where it was; the sweep is identified by `settings`, not by this).
    pub config: String,
    /// The base experiment as the points get it (the `--epochs` override applied), the same for
    /// every point but for its axes' values. `None` in a record written before it existed.
    #[serde(default)]
    pub settings: Option<serde_json::Value>,
    /// The axes.
    pub axes: SweepAxes,
    /// Every point (of all shards).
    pub points: Vec<Point>,
}

/// The name of the sweep's record inside its folder.
pub const SWEEP_RECORD: &str = "sweep.json";

/// What happened to one point in this process.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    /// Trained from the start.
    Trained,
    /// Resumed from a committed epoch.
    Resumed,
    /// Finished before (its results are recorded).
    Skipped,
}

/// Runs this shard's points of a sweep over `config`; returns each point with its run folder and
/// outcome. `opts` are the training options every point gets (its `out`, `seed` and `resume` are
/// set per point).
pub fn run_sweep(
    config: &Path,
    out: &Path,
    axes: &SweepAxes,
    shard: Shard,
    opts: &TrainOptions,
    mut on_point: impl FnMut(usize, usize, &Point),
) -> Result<Vec<(Point, PathBuf, Outcome)>> {
    let base = Experiment::from_file(config)?;
    axes.validate()?;
    let all = points(axes);
    let robot = crate::robots::load_robot(&base.model.robot, None)?;
    let ceiling = crate::experiment::memory_ceiling();
    for p in &all {
        let e = p.apply(&base);
        e.validate()
            .and_then(|()| {
                let net = mshgnn_model::Network::new(&e.model, &robot)?;
                crate::experiment::check_model_size(&e.model, &net, ceiling)
            })
            .with_context(|| format!("sweep point {}", p.name))?;
    }
    let record = SweepRecord {
        config: config.display().to_string(),
        settings: Some(sweep_settings(&base, opts)?),
        axes: axes.clone(),
        points: all.clone(),
    };
    check_record(out, &record)?;
    std::fs::create_dir_all(out)
        .with_context(|| format!("{}: cannot create the sweep folder", out.display()))?;
    write_atomic(
        &out.join(SWEEP_RECORD),
        serde_json::to_string_pretty(&record)?.as_bytes(),
    )?;
    let mine: Vec<(usize, &Point)> = all
        .iter()
        .enumerate()
        .filter(|(i, _)| shard.owns(*i))
        .collect();
    // Each point's resolved experiment file, in a folder of the sweep's own (atomic writes
    // create no folders).
    let configs = out.join("configs");
    std::fs::create_dir_all(&configs).with_context(|| {
        format!(
            "{}: cannot create the sweep's configs folder",
            configs.display()
        )
    })?;
    let mut done = Vec::new();
    for (n, (_, point)) in mine.iter().enumerate() {
        on_point(n, mine.len(), point);
        let run = RunDir::new(out.join(&point.name));
        if RunResults::read(&run)?.is_some() {
            done.push(((*point).clone(), run.path().to_path_buf(), Outcome::Skipped));
            continue;
        }
        let path = configs.join(format!("{}.toml", point.name));
        write_atomic(&path, toml::to_string(&point.apply(&base))?.as_bytes())?;
        let resume = run.has_run();
        let mut o = opts.clone();
        o.out = Some(run.path().to_path_buf());
        o.resume = resume;
        train(&path, &o).with_context(|| format!("sweep point {}", point.name))?;
        let outcome = if resume {
            Outcome::Resumed
        } else {
            Outcome::Trained
        };
        done.push(((*point).clone(), run.path().to_path_buf(), outcome));
    }
    Ok(done)
}

/// The settings that identify a sweep: its base experiment with the `--epochs` and `--patience`
/// overrides applied, as JSON (a value TOML can hold is one JSON can).
pub fn sweep_settings(base: &Experiment, opts: &TrainOptions) -> Result<serde_json::Value> {
    let mut e = base.clone();
    if let Some(epochs) = opts.epochs {
        e.train.epochs = epochs;
    }
    if let Some(p) = opts.patience {
        e.train.patience = Some(p);
    }
    Ok(serde_json::to_value(&e)?)
}

/// The paths (`train.lr`, `model.hidden`) where two JSON values differ, each with both values.
pub fn differences(old: &serde_json::Value, new: &serde_json::Value) -> Vec<String> {
    fn walk(path: &str, a: &serde_json::Value, b: &serde_json::Value, out: &mut Vec<String>) {
        use serde_json::Value;
        match (a, b) {
            (Value::Object(x), Value::Object(y)) => {
                let keys: std::collections::BTreeSet<&String> = x.keys().chain(y.keys()).collect();
                for k in keys {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    walk(
                        &p,
                        x.get(k).unwrap_or(&Value::Null),
                        y.get(k).unwrap_or(&Value::Null),
                        out,
                    );
                }
            }
            _ if a != b => out.push(format!("{path} = {a} before, {b} now")),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk("", old, new, &mut out);
    out
}

/// Refuses a sweep folder that holds another sweep: other settings (the base experiment's
/// contents with `--epochs` applied, wherever its file is), or a point this sweep does not have.
/// Either way its points would mix with this one's: a finished point would be skipped though it
/// was trained otherwise, and a report would pool the two. A sweep extended along its axes (more
/// seeds, ratios or sizes, every earlier point still one of its own under the same name, the same
/// settings) takes the folder over, and its finished points are skipped: four seeds can follow a
/// first one.
fn check_record(out: &Path, record: &SweepRecord) -> Result<()> {
    let path = out.join(SWEEP_RECORD);
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(());
    };
    let old: SweepRecord = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a sweep record", path.display()))?;
    let Some(old_settings) = &old.settings else {
        bail!(
            "{}: records no settings (written by an older mshgnn), so its points cannot be told \
             to share this sweep's; give --out another folder",
            path.display()
        );
    };
    if let Some(new_settings) = &record.settings {
        let diff = differences(old_settings, new_settings);
        if !diff.is_empty() {
            bail!(
                "{}: holds a sweep made with other settings ({}); its points would be skipped \
                 or pooled with these: give --out another folder",
                path.display(),
                diff.join("; ")
            );
        }
    }
    if let Some(p) = old.points.iter().find(|p| !record.points.contains(p)) {
        bail!(
            "{}: holds another sweep (config {}, {} points, among them {} that this one does not \
             have); give --out another folder",
            path.display(),
            old.config,
            old.points.len(),
            p.name
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_are_the_product_of_the_axes_named_by_what_varies() {
        let axes = SweepAxes {
            seeds: vec![0, 42],
            train_ratios: vec![0.1],
            sizes: vec!["16:4".parse().unwrap(), "64:8".parse().unwrap()],
        };
        let names: Vec<String> = points(&axes).into_iter().map(|p| p.name).collect();
        assert_eq!(
            names,
            [
                "h16-l4_r0.1_s0",
                "h16-l4_r0.1_s42",
                "h64-l8_r0.1_s0",
                "h64-l8_r0.1_s42"
            ]
        );
        assert_eq!(points(&SweepAxes::default())[0].name, "run");
    }

    #[test]
    fn a_sweep_may_extend_its_axes_but_not_drop_or_rename_a_point() {
        let dir = tempfile::tempdir().unwrap();
        let record = |seeds: Vec<u64>, ratios: Vec<f64>| {
            let axes = SweepAxes {
                seeds,
                train_ratios: ratios,
                sizes: vec![],
            };
            SweepRecord {
                config: "c.toml".into(),
                settings: Some(serde_json::json!({"train": {"lr": 1e-3, "epochs": 4}})),
                points: points(&axes),
                axes,
            }
        };
        let first = record(vec![0], vec![]);
        std::fs::write(
            dir.path().join(SWEEP_RECORD),
            serde_json::to_string(&first).unwrap(),
        )
        .unwrap();
        assert!(check_record(dir.path(), &first).is_ok());
        assert!(check_record(dir.path(), &record(vec![0, 5, 42, 3407], vec![])).is_ok());
        // Seed 0 is gone, or renamed once a ratio axis names every point.
        assert!(check_record(dir.path(), &record(vec![5], vec![])).is_err());
        assert!(check_record(dir.path(), &record(vec![0], vec![0.1])).is_err());
        // The same settings from another file are the same sweep.
        let mut moved = record(vec![0, 5], vec![]);
        moved.config = "other.toml".into();
        assert!(check_record(dir.path(), &moved).is_ok());
    }

    #[test]
    fn a_sweep_with_other_settings_is_refused_naming_what_differs() {
        let dir = tempfile::tempdir().unwrap();
        let record = |settings: serde_json::Value| {
            let axes = SweepAxes {
                seeds: vec![0, 1],
                ..SweepAxes::default()
            };
            SweepRecord {
                config: "c.toml".into(),
                settings: Some(settings),
                points: points(&axes),
                axes,
            }
        };
        let first = record(serde_json::json!({"train": {"lr": 1e-3, "epochs": 4}}));
        std::fs::write(
            dir.path().join(SWEEP_RECORD),
            serde_json::to_string(&first).unwrap(),
        )
        .unwrap();
        let e = check_record(
            dir.path(),
            &record(serde_json::json!({"train": {"lr": 1e-2, "epochs": 5}})),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("train.lr = 0.001 before, 0.01 now")
                && e.contains("train.epochs = 4 before, 5 now"),
            "{e}"
        );
        // A record that names no settings cannot be matched.
        let mut legacy = first.clone();
        legacy.settings = None;
        std::fs::write(
            dir.path().join(SWEEP_RECORD),
            serde_json::to_string(&legacy).unwrap(),
        )
        .unwrap();
        let e = check_record(dir.path(), &first).unwrap_err().to_string();
        assert!(e.contains("records no settings"), "{e}");
    }

    #[test]
    fn duplicate_values_on_a_sweep_axis_are_refused() {
        for (axes, flag) in [
            (
                SweepAxes {
                    seeds: vec![1, 1],
                    ..SweepAxes::default()
                },
                "--seeds: 1 is given twice",
            ),
            (
                SweepAxes {
                    sizes: vec!["8:4".parse().unwrap(), "8:4".parse().unwrap()],
                    ..SweepAxes::default()
                },
                "--sizes: 8:4 is given twice",
            ),
            (
                SweepAxes {
                    train_ratios: vec![0.1, 0.2, 0.1],
                    ..SweepAxes::default()
                },
                "--train-ratios: 0.1 is given twice",
            ),
        ] {
            let e = axes.validate().unwrap_err().to_string();
            assert!(e.contains(flag), "{e}");
        }
    }

    #[test]
    fn shards_split_the_points_disjointly_and_cover_them() {
        let shards: Vec<Shard> = ["1/3", "2/3", "3/3"]
            .iter()
            .map(|s| s.parse().unwrap())
            .collect();
        for i in 0..10 {
            assert_eq!(shards.iter().filter(|s| s.owns(i)).count(), 1, "point {i}");
        }
        for bad in ["0/2", "3/2", "2", "a/b"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        assert!("64".parse::<Size>().is_err());
    }
}
