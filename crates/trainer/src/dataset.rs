//! Windows over a preprocessed store, shaped for one model: channel selection, history windows
//! that never cross two sequences, train/val/test splits, and (for history-1 tasks) data-set
//! standardisation that commutes with the group.

use crate::experiment::Experiment;
use crate::standardize::Standardizer;
use anyhow::{bail, Context, Result};
use mshgnn_data::store::{load_store, Channel, Manifest, Sequence};
use mshgnn_model::{Network, Task};
use mshgnn_morphology::Representation;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};

/// Prepares the data store an experiment names (generating the Solo set on first use).
pub fn ensure_data(experiment: &Experiment) -> Result<PathBuf> {
    let dir = experiment.data.store.clone();
    if let Some(g) = &experiment.data.generate {
        crate::solo::ensure_solo_store(&dir, &experiment.model.robot, g.samples, g.seed)?;
    } else if !dir.join("manifest.json").exists() {
        bail!(
            "{}: no preprocessed data set here (run `mshgnn preprocess ... --output {}` first)",
            dir.display(),
            dir.display()
        );
    }
    Ok(dir)
}

/// One sample: a window ending at row `end` of sequence `seq`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WindowRef {
    /// Sequence index.
    pub seq: usize,
    /// Last row of the window (the row whose target is predicted).
    pub end: usize,
}

/// A store prepared for one network.
#[derive(Debug, Clone)]
pub struct Dataset {
    /// The store's manifest.
    pub manifest: Manifest,
    /// The sequences.
    pub sequences: Vec<Sequence>,
    /// For each model input column, the store column it reads.
    columns: Vec<usize>,
    /// For each model target column, the store target column.
    target_columns: Vec<usize>,
    /// History length.
    pub history: usize,
    /// Whether targets are the store's vertical force labels (1-D GRF) instead of its targets.
    vertical: bool,
    /// Training windows.
    pub train: Vec<WindowRef>,
    /// Validation windows.
    pub val: Vec<WindowRef>,
    /// Test windows.
    pub test: Vec<WindowRef>,
    /// Input standardisation (history-1 tasks).
    pub input_std: Option<Standardizer>,
    /// Target standardisation (momentum).
    pub target_std: Option<Standardizer>,
}

impl Dataset {
    /// Model input columns per time step.
    pub fn width(&self) -> usize {
        self.columns.len()
    }

    /// Model target columns.
    pub fn target_width(&self) -> usize {
        self.target_columns.len()
    }

    /// Loads the store and lays out windows for `net`.
    pub fn load(dir: &Path, experiment: &Experiment, net: &Network) -> Result<Self> {
        let (manifest, sequences) =
            load_store(dir).with_context(|| format!("loading the data set {}", dir.display()))?;
        Self::from_parts(manifest, sequences, experiment, net)
            .with_context(|| format!("data set {}", dir.display()))
    }

    /// Builds from an already loaded store (e.g. `eval --data`).
    pub fn from_parts(
        manifest: Manifest,
        sequences: Vec<Sequence>,
        experiment: &Experiment,
        net: &Network,
    ) -> Result<Self> {
        let spec = &net.spec;
        crate::experiment::check_model_size(
            &experiment.model,
            net,
            crate::experiment::memory_ceiling(),
        )?;
        check_robot(&manifest, &experiment.model.robot)?;
        let store_kind = manifest.targets.kind.to_string();
        if store_kind != spec.task.name() {
            bail!(
                "the data set holds {store_kind} targets, the model is a {} model",
                spec.task.name()
            );
        }
        let columns = model_columns(&manifest.channels, net)?;
        let t = manifest.targets.columns;
        // The 1-D force label is the stored (world-frame) z of each foot, unrotated, as the
        // reference takes it (docs/reference.md#data-formats); the store keeps it apart.
        let vertical = spec.task == Task::Grf && spec.grf_dims == 1;
        if vertical && manifest.targets.vertical.is_empty() {
            bail!(
                "the data set has no vertical force labels (made by an older mshgnn preprocess); \
                 preprocess it again for a 1-D GRF model"
            );
        }
        let target_columns: Vec<usize> = if vertical {
            (0..manifest.targets.vertical.len()).collect()
        } else {
            (0..t).collect()
        };
        if target_columns.len()
            != net.decoder.n_out / if spec.task == Task::Contact { 2 } else { 1 }
        {
            bail!(
                "the data set has {t} target columns, the model predicts {} values",
                net.decoder.n_out
            );
        }
        let history = spec.history;
        // A generated store's rows are independent draws, not time steps: a window of several
        // rows would mix unrelated states.
        if history > 1 && manifest.format == mshgnn_data::formats::Format::GeneratedCom {
            bail!(
                "model.history = {history}: the data set is {}, whose rows are independent \
                 samples, not a time series; use model.history = 1",
                manifest.format.name()
            );
        }
        let data = &experiment.data;
        let (mut train, mut val, mut test) = (Vec::new(), Vec::new(), Vec::new());
        // The reference drops the last window of every force sequence (its dynamics data sets
        // cannot use the last entry).
        let drop_last = usize::from(spec.task == Task::Grf);
        for (s, seq) in sequences.iter().enumerate() {
            if seq.samples < history + drop_last {
                bail!(
                    "sequence \"{}\" has {} rows, fewer than one window of {history}",
                    seq.name,
                    seq.samples
                );
            }
            let ends = |from: usize, to: usize| -> Vec<WindowRef> {
                (from + history - 1..to.min(seq.samples - drop_last))
                    .step_by(data.stride)
                    .map(|end| WindowRef { seq: s, end })
                    .collect()
            };
            match seq.split.as_deref() {
                // A tagged training split is all training part (its validation is the `val`
                // split), so the sample-efficiency split takes its first `train_ratio`.
                Some("train") => {
                    let train_end = data
                        .train_ratio
                        .map_or(seq.samples, |r| ((seq.samples as f64) * r).round() as usize);
                    train.extend(ends(0, train_end.max(history.min(seq.samples))))
                }
                Some("val") => val.extend(ends(0, seq.samples)),
                Some("test") => test.extend(ends(0, seq.samples)),
                _ if data.test_sequences.contains(&seq.name) => test.extend(ends(0, seq.samples)),
                _ => {
                    // The last part of each training sequence validates; windows never straddle.
                    let cut = ((seq.samples as f64) * (1.0 - data.val_fraction)).round() as usize;
                    // The sample-efficiency split trains on the first part of the sequence only.
                    let train_end = data.train_ratio.map_or(cut, |r| {
                        (((seq.samples as f64) * r).round() as usize).min(cut)
                    });
                    train.extend(ends(0, train_end.max(history.min(seq.samples))));
                    if cut + history <= seq.samples {
                        val.extend(ends(cut, seq.samples));
                    }
                }
            }
        }
        for name in &data.test_sequences {
            if !sequences.iter().any(|s| &s.name == name) {
                bail!("test sequence \"{name}\" is not in the data set");
            }
        }
        if experiment.train.train_fraction < 1.0 {
            let mut rng = ChaCha8Rng::seed_from_u64(experiment.train.seed ^ 0x5eed);
            train.shuffle(&mut rng);
            let keep = ((train.len() as f64) * experiment.train.train_fraction).ceil() as usize;
            train.truncate(keep.max(1));
            train.sort_by_key(|w| (w.seq, w.end));
        }
        let mut ds = Self {
            manifest,
            sequences,
            columns,
            target_columns,
            history,
            vertical,
            train,
            val,
            test,
            input_std: None,
            target_std: None,
        };
        if history == 1 && !ds.train.is_empty() {
            let group = standardisation_group(&ds.manifest, net)?;
            let acts: Vec<Vec<f64>> = group.iter().map(|r| net.encoder.layout.action(r)).collect();
            ds.input_std = Some(Standardizer::fit(
                &ds.rows(&ds.train, false),
                ds.width(),
                &acts,
                None,
            ));
        }
        if spec.task == Task::Com && !ds.train.is_empty() {
            let group = standardisation_group(&ds.manifest, net)?;
            let acts: Vec<Vec<f64>> = group.iter().map(|r| net.decoder.action(r)).collect();
            let vectors: Vec<(usize, bool)> = vec![(0, diagonal(&group)), (3, diagonal(&group))];
            ds.target_std = Some(Standardizer::fit(
                &ds.rows(&ds.train, true),
                ds.target_width(),
                &acts,
                Some(&vectors),
            ));
        }
        Ok(ds)
    }

    /// Raw rows (one per window end) of inputs or targets, for fitting statistics.
    fn rows(&self, windows: &[WindowRef], targets: bool) -> Vec<f32> {
        let mut out = Vec::new();
        for w in windows {
            if targets {
                self.raw_target(*w, &mut out);
            } else {
                let seq = &self.sequences[w.seq];
                let wid = self.manifest.inputs_width;
                out.extend(self.columns.iter().map(|&c| seq.inputs[w.end * wid + c]));
            }
        }
        out
    }

    fn raw_target(&self, w: WindowRef, out: &mut Vec<f32>) {
        let seq = &self.sequences[w.seq];
        let (values, t) = if self.vertical {
            (&seq.vertical, self.manifest.targets.vertical.len())
        } else {
            (&seq.targets, self.manifest.targets.columns)
        };
        out.extend(self.target_columns.iter().map(|&c| values[w.end * t + c]));
    }

    /// Appends the window `[history, width]` (standardised when history is 1).
    pub fn window_into(&self, w: WindowRef, out: &mut Vec<f32>) {
        let seq = &self.sequences[w.seq];
        let wid = self.manifest.inputs_width;
        let start = out.len();
        for row in w.end + 1 - self.history..=w.end {
            out.extend(self.columns.iter().map(|&c| seq.inputs[row * wid + c]));
        }
        if let Some(s) = &self.input_std {
            s.apply(&mut out[start..]);
        }
    }

    /// Appends the (standardised, for momentum) target of a window.
    pub fn target_into(&self, w: WindowRef, out: &mut Vec<f32>) {
        let start = out.len();
        self.raw_target(w, out);
        if let Some(s) = &self.target_std {
            s.apply(&mut out[start..]);
        }
    }

    /// The test windows of the named sequences (a test group, pooled); `None` when one of them
    /// is not in the data set (e.g. `eval --data` with other stores).
    pub fn test_windows_of(&self, names: &[String]) -> Option<Vec<WindowRef>> {
        let seqs: Vec<usize> = names
            .iter()
            .map(|n| self.sequences.iter().position(|s| &s.name == n))
            .collect::<Option<_>>()?;
        Some(
            self.test
                .iter()
                .copied()
                .filter(|w| seqs.contains(&w.seq))
                .collect(),
        )
    }

    /// Name of the sequence a window belongs to.
    pub fn sequence_name(&self, w: WindowRef) -> &str {
        &self.sequences[w.seq].name
    }
}

/// For each model input column (time-step order), the store column it reads: the store must
/// have every channel the model reads, with the robot's column counts.
///
/// # Errors
/// Naming the missing channel (and those there are) or the one of another width.
pub fn model_columns(channels: &[Channel], net: &Network) -> Result<Vec<usize>> {
    let mut columns = Vec::new();
    for &(channel, _) in &net.encoder.layout.channels {
        let Some(c) = channels.iter().find(|c| c.name == channel.name()) else {
            bail!(
                "the data set has no channel \"{}\" (it has: {}); drop it from model.inputs",
                channel.name(),
                channels
                    .iter()
                    .map(|c| c.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        };
        let want = channel.columns(net.encoder.layout.n_joints, net.encoder.layout.n_feet);
        if c.columns != want {
            bail!(
                "channel \"{}\" has {} columns in the data set, the robot needs {want}",
                c.name,
                c.columns
            );
        }
        columns.extend(c.offset..c.offset + c.columns);
    }
    Ok(columns)
}

/// Refuses a store made for another robot than the experiment's `model.robot`: the two are the
/// same when they are equal as given or name the same symmetry file.
fn check_robot(manifest: &Manifest, robot: &str) -> Result<()> {
    if manifest.robot == robot {
        return Ok(());
    }
    let resolve = |name: &str| {
        crate::robots::symmetry_path(name)
            .ok()
            .and_then(|p| p.canonicalize().ok())
    };
    match (resolve(&manifest.robot), resolve(robot)) {
        (Some(a), Some(b)) if a == b => Ok(()),
        _ => bail!(
            "model.robot = \"{robot}\", but the data set was made for robot \"{}\" (its \
             manifest.json); train on a store of that robot or set model.robot to it",
            manifest.robot
        ),
    }
}

/// The group whose orbit extends the statistics: the generator's group recorded in the store
/// (the data set's own symmetry, so every model sees the same standardisation), else the model's.
fn standardisation_group(manifest: &Manifest, net: &Network) -> Result<Vec<Representation>> {
    if let Some(g) = &manifest.generator {
        let robot = crate::robots::load_robot(&manifest.robot, None)?;
        let group = robot.group(&g.group)?;
        return Ok(group
            .elements
            .iter()
            .map(|e| Representation::new(&e.action, &robot.tree))
            .collect());
    }
    // MI-HGNN's symmetries are sign-less leg permutations, no symmetry of the data; MS-HGNN's
    // and a baseline's are the named group's action (the identity alone without a group).
    Ok(match net.spec.kind {
        mshgnn_model::ModelKind::MiHgnn => Vec::new(),
        _ => net.symmetries.iter().map(|(_, r)| r.clone()).collect(),
    })
}

fn diagonal(reps: &[Representation]) -> bool {
    reps.iter()
        .all(|r| (0..3).all(|i| (0..3).all(|j| i == j || r.vector[(i, j)].abs() < 1e-12)))
}
