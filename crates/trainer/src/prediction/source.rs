//! The input of `mshgnn predict`: sequences from a store or from logs read through a mapping,
//! checked against the checkpoint's robot, rate and inputs before any window is predicted.

use crate::dataset::model_columns;
use crate::robots::{load_robot, mapping_robot};
use crate::solo::StderrProgress;
use anyhow::{bail, Context, Result};
use mshgnn_data::import::{import, Mapping};
use mshgnn_data::store::{load_store, Channel, Sequence, MANIFEST};
use mshgnn_model::{Network, Predictor};
use mshgnn_morphology::Robot;
use std::path::{Path, PathBuf};

/// Sequences to predict on, with the store columns each model input column reads.
#[derive(Debug)]
pub struct Source {
    /// The sequences (inputs `[samples, store width]`; targets are not read).
    pub sequences: Vec<Sequence>,
    /// Columns per sample in `sequences`.
    pub store_width: usize,
    /// For each model input column (time-step order), its store column.
    pub columns: Vec<usize>,
    /// Samples per second (none for a generated store, whose rows are independent draws).
    pub rate_hz: Option<f64>,
    /// What was read, for messages (`store DIR` or `logs through MAPPING`).
    pub what: String,
}

impl Source {
    /// Reads `inputs`: one or more store folders, or log files (and folders of them) through
    /// `mapping`.
    ///
    /// # Errors
    ///
    /// When an input cannot be read, or does not fit the checkpoint: another robot (joint or
    /// foot names), another rate than the run was trained at (`trained_rate`, where the run
    /// recorded it), a missing input channel, or no sequence long enough for one window.
    pub fn read(
        inputs: &[PathBuf],
        mapping: Option<&Path>,
        predictor: &Predictor,
        net: &Network,
        robot: &Robot,
        trained_rate: Option<f64>,
    ) -> Result<Self> {
        let stores = inputs.iter().filter(|p| p.join(MANIFEST).is_file()).count();
        let (sequences, channels, rate_hz, input_robot, what) = match (mapping, stores) {
            (None, n) if n == inputs.len() => read_stores(inputs)?,
            (None, _) => bail!(
                "--input names log files: give --mapping FILE (docs/importing.md) to read them, \
                 or give store folders (with {MANIFEST})"
            ),
            (Some(_), n) if n > 0 => bail!(
                "--input mixes store folders and logs: give stores alone, or logs with --mapping"
            ),
            (Some(m), _) => read_logs(m, inputs)?,
        };
        check_same_robot(&input_robot, robot, &what)?;
        if let (Some(rate_hz), Some(trained)) = (rate_hz, trained_rate) {
            if (rate_hz - trained).abs() > 1e-6 * trained {
                bail!(
                    "{what} is sampled at {rate_hz} Hz, the model was trained at {trained} Hz: \
                     resample it (the mapping's rate_hz) to {trained} Hz"
                );
            }
        }
        let columns = model_columns(&channels, net)
            .with_context(|| format!("{what} does not hold the model's inputs"))?;
        let history = predictor.history();
        if !sequences.iter().any(|s| s.samples >= history) {
            let longest = sequences.iter().map(|s| s.samples).max().unwrap_or(0);
            bail!(
                "{what}: no sequence is as long as one window ({history} samples; the longest has \
                 {longest})"
            );
        }
        let store_width = channels.iter().map(|c| c.columns).sum();
        Ok(Self {
            sequences,
            store_width,
            columns,
            rate_hz,
            what,
        })
    }

    /// Windows per sequence (one per sample from the `history`-th on; none for a shorter one).
    pub fn windows_of(&self, history: usize) -> Vec<usize> {
        self.sequences
            .iter()
            .map(|s| (s.samples + 1).saturating_sub(history))
            .collect()
    }

    /// Appends the window of `sequence` ending at `end` (`[history, width]`, time-major) to `out`.
    pub fn window_into(&self, sequence: usize, end: usize, history: usize, out: &mut Vec<f32>) {
        let seq = &self.sequences[sequence];
        for row in end + 1 - history..=end {
            let at = row * self.store_width;
            out.extend(self.columns.iter().map(|&c| seq.inputs[at + c]));
        }
    }
}

type Read = (Vec<Sequence>, Vec<Channel>, Option<f64>, Robot, String);

fn read_stores(dirs: &[PathBuf]) -> Result<Read> {
    let mut all = Vec::new();
    let mut first: Option<(Vec<Channel>, Option<f64>, String, PathBuf)> = None;
    for dir in dirs {
        let (manifest, sequences) =
            load_store(dir).with_context(|| format!("loading {}", dir.display()))?;
        let rate = manifest.rate_hz;
        match &first {
            Some((channels, r, robot, path))
                if *channels != manifest.channels || *r != rate || *robot != manifest.robot =>
            {
                bail!(
                    "{}: robot, rate or channels differ from {}",
                    dir.display(),
                    path.display()
                )
            }
            Some(_) => {}
            None => first = Some((manifest.channels, rate, manifest.robot, dir.clone())),
        }
        all.extend(sequences);
    }
    let Some((channels, rate, robot_name, path)) = first else {
        bail!("no --input given")
    };
    let robot = load_robot(&robot_name, None).with_context(|| {
        format!(
            "{}: the store's robot (its {MANIFEST}) cannot be loaded here",
            path.display()
        )
    })?;
    let what = if dirs.len() == 1 {
        format!("store {}", path.display())
    } else {
        format!("the stores {} ...", path.display())
    };
    Ok((all, channels, rate, robot, what))
}

fn read_logs(mapping_path: &Path, inputs: &[PathBuf]) -> Result<Read> {
    // Labels are not needed to predict: a log without a contact or force topic reads as well.
    let mapping = Mapping::load(mapping_path)?.inputs_only();
    let robot = mapping_robot(mapping_path, &mapping.robot)?;
    let imported = import(&mapping, &robot, inputs, &mut StderrProgress::default())?;
    let what = format!("the logs read through {}", mapping_path.display());
    Ok((
        imported.sequences,
        imported.header.channels,
        Some(mapping.rate_hz),
        robot,
        what,
    ))
}

/// Refuses data of another robot: the joints and feet must be the checkpoint robot's, by name
/// and in order (a store's columns follow that order).
fn check_same_robot(input: &Robot, trained: &Robot, what: &str) -> Result<()> {
    let (a, b) = (&input.tree, &trained.tree);
    for (kind, ours, theirs) in [
        ("joints", a.joint_names(), b.joint_names()),
        ("feet", a.foot_names(), b.foot_names()),
    ] {
        if ours != theirs {
            bail!(
                "{what} is of robot \"{}\" with {kind} [{}], the model's robot \"{}\" has [{}]",
                input.name(),
                ours.join(", "),
                trained.name(),
                theirs.join(", ")
            );
        }
    }
    Ok(())
}
