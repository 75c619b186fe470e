//! Experiment files (`configs/experiments/*.toml`): the model spec, the data and the optimiser.
//!
//! ```toml
//! name = "quickstart"
//! [model]                    # mshgnn_model::ModelSpec
//! task = "com"
//! robot = "solo"
//! kind = "ms-hgnn"
//! group = "c2"
//! inputs = ["q", "dq"]
//! history = 1
//! [data]
//! store = "datasets/generated/solo-com-20k"      # a preprocessed store (relative to the current folder)
//! generate = { samples = 20000, seed = 0 }       # solo-com only: make it on first use
//! [train]
//! batch_size = 256
//! lr = 1e-3
//! epochs = 30
//! ```

use anyhow::{Context, Result};
use mshgnn_model::ModelSpec;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// How to make a generated data set on first use.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Generate {
    /// Samples to draw.
    pub samples: usize,
    /// RNG seed.
    #[serde(default)]
    pub seed: u64,
}

fn default_val_fraction() -> f64 {
    0.15
}
fn one() -> usize {
    1
}

/// Where the data come from and how they split.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DataConfig {
    /// The preprocessed store folder.
    pub store: PathBuf,
    /// For `solo-com`: generate the store when it is missing.
    #[serde(default)]
    pub generate: Option<Generate>,
    /// Sequences held out for testing (contact and GRF); the others are split train/val.
    #[serde(default)]
    pub test_sequences: Vec<String>,
    /// Fraction of each training sequence (its last part) used for validation.
    #[serde(default = "default_val_fraction")]
    pub val_fraction: f64,
    /// Use every `stride`-th window end (1 = every time step).
    #[serde(default = "one")]
    pub stride: usize,
}

fn default_batch() -> usize {
    64
}
fn default_lr() -> f64 {
    1e-4
}
fn default_epochs() -> usize {
    49
}
fn default_fraction() -> f64 {
    1.0
}

/// Optimiser and schedule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainConfig {
    /// Batch size.
    #[serde(default = "default_batch")]
    pub batch_size: usize,
    /// Adam learning rate.
    #[serde(default = "default_lr")]
    pub lr: f64,
    /// Maximum epochs.
    #[serde(default = "default_epochs")]
    pub epochs: usize,
    /// Stop after this many epochs without a better validation loss.
    #[serde(default)]
    pub patience: Option<usize>,
    /// Seed of weights and batch order.
    #[serde(default)]
    pub seed: u64,
    /// Keep this fraction of the training windows (sample-efficiency runs).
    #[serde(default = "default_fraction")]
    pub train_fraction: f64,
}

/// A whole experiment file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Experiment {
    /// Name (defaults to the file stem).
    #[serde(default)]
    pub name: Option<String>,
    /// The model.
    pub model: ModelSpec,
    /// The data.
    pub data: DataConfig,
    /// The optimiser.
    #[serde(default)]
    pub train: TrainConfig,
}

impl Default for TrainConfig {
    fn default() -> Self {
        Self {
            batch_size: default_batch(),
            lr: default_lr(),
            epochs: default_epochs(),
            patience: None,
            seed: 0,
            train_fraction: default_fraction(),
        }
    }
}

impl Experiment {
    /// Reads an experiment file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("{}: cannot read", path.display()))?;
        let mut e: Experiment = toml::from_str(&text)
            .with_context(|| format!("{}: not a valid experiment file", path.display()))?;
        if e.name.is_none() {
            e.name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
        }
        e.validate()
            .with_context(|| format!("{}: invalid experiment", path.display()))?;
        Ok(e)
    }

    /// Checks values a TOML type cannot.
    pub fn validate(&self) -> Result<()> {
        let t = &self.train;
        anyhow::ensure!(t.batch_size > 0, "train.batch_size must be positive");
        anyhow::ensure!(t.lr > 0.0 && t.lr.is_finite(), "train.lr must be positive");
        anyhow::ensure!(
            t.train_fraction > 0.0 && t.train_fraction <= 1.0,
            "train.train_fraction must be in (0, 1]"
        );
        anyhow::ensure!(self.model.history > 0, "model.history must be positive");
        anyhow::ensure!(self.data.stride > 0, "data.stride must be positive");
        anyhow::ensure!(
            (0.0..1.0).contains(&self.data.val_fraction),
            "data.val_fraction must be in [0, 1)"
        );
        Ok(())
    }

    /// The name used for run folders.
    pub fn name(&self) -> &str {
        self.name.as_deref().unwrap_or("run")
    }
}
