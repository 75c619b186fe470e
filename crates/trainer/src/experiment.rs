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
//! generate = { samples = 20000, seed = 0 }       # generated-com only: make it on first use
//! [train]
//! batch_size = 256
//! lr = 1e-3
//! epochs = 30
//! [train.optimizer]          # Adam; each value optional (OptimizerConfig)
//! weight_decay = 1e-4
//! ```

use anyhow::{Context, Result};
use mshgnn_model::{AdamSettings, ModelKind, ModelSpec};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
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
    /// For `generated-com`: generate the store when it is missing.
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
    /// The reference's sample-efficiency split: train on the first `train_ratio` of each
    /// training sequence (at most `1 - val_fraction`, which is all of its training part); its
    /// last `val_fraction` still validates. On a store whose sequences carry split tags (every
    /// generated-com store) it is the first `train_ratio` of each `train` sequence, whose
    /// validation is the `val` split. Unset: all of the training part.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub train_ratio: Option<f64>,
    /// Named groups of test sequences, each evaluated pooled as one set (the paper's GRF rows:
    /// unseen friction, speed, terrain, all, total); `eval` reports each group's metrics.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub test_groups: BTreeMap<String, Vec<String>>,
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
    /// Adam's hyperparameters (`[train.optimizer]`).
    #[serde(default, skip_serializing_if = "OptimizerConfig::is_default")]
    pub optimizer: OptimizerConfig,
    /// Transform training batches by the model's group (MLP-Aug, CNN-Aug; the baselines only,
    /// [`mshgnn_model::baselines::augment`]).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub augment: bool,
}

/// Adam's hyperparameters (`[train.optimizer]`); a value left out is
/// [`AdamSettings::default`]'s (Burn's `AdamConfig` defaults).
///
/// ```toml
/// [train.optimizer]
/// beta1 = 0.9
/// beta2 = 0.999
/// epsilon = 1e-5
/// weight_decay = 0.0     # L2 penalty added to the gradient
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimizerConfig {
    /// Decay of the first moment, in `[0, 1)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beta1: Option<f64>,
    /// Decay of the second moment, in `[0, 1)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beta2: Option<f64>,
    /// Numerical-stability term, positive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub epsilon: Option<f64>,
    /// L2 penalty on the weights, 0 or more.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weight_decay: Option<f64>,
}

impl OptimizerConfig {
    /// Whether nothing is set (all defaults).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// The settings both engines step with.
    pub fn settings(&self) -> AdamSettings {
        let d = AdamSettings::default();
        let or = |v: Option<f64>, default: f32| v.map_or(default, |v| v as f32);
        AdamSettings {
            beta1: or(self.beta1, d.beta1),
            beta2: or(self.beta2, d.beta2),
            epsilon: or(self.epsilon, d.epsilon),
            weight_decay: or(self.weight_decay, d.weight_decay),
        }
    }

    /// Checks the values (as the engines' `f32` take them), naming the field.
    pub fn validate(&self) -> Result<()> {
        let s = self.settings();
        let field = |name: &str, v: f32, ok: bool, rule: &str| {
            anyhow::ensure!(
                v.is_finite() && ok,
                "train.optimizer.{name} must be {rule} (got {v})"
            );
            Ok(())
        };
        field("beta1", s.beta1, (0.0..1.0).contains(&s.beta1), "in [0, 1)")?;
        field("beta2", s.beta2, (0.0..1.0).contains(&s.beta2), "in [0, 1)")?;
        field("epsilon", s.epsilon, s.epsilon > 0.0, "positive")?;
        field(
            "weight_decay",
            s.weight_decay,
            s.weight_decay >= 0.0,
            "0 or more",
        )
    }
}

/// The largest batch: far above the paper's (30 to 64 windows), and small enough that a mistyped
/// size is refused before its buffers are allocated.
pub const MAX_BATCH: usize = 65_536;

/// The largest seed: TOML integers are i64, and every run writes its settings to `config.toml`.
pub const MAX_SEED: u64 = i64::MAX as u64;

/// Bytes per parameter while training: the f32 weights, their gradients and Adam's two moments.
pub const TRAINING_BYTES_PER_PARAM: u64 = 4 * 4;

/// The memory a model may take while training when `/proc/meminfo` cannot be read.
pub const DEFAULT_MEMORY_CEILING: u64 = 16 << 30;

/// The machine's memory (`MemTotal` of `/proc/meminfo`), else [`DEFAULT_MEMORY_CEILING`].
pub fn memory_ceiling() -> u64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find_map(|l| l.strip_prefix("MemTotal:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        })
        .map_or(DEFAULT_MEMORY_CEILING, |kib| kib.saturating_mul(1024))
}

/// Refuses a model whose parameters, gradients and optimiser state would not fit in `ceiling`
/// bytes, before anything is allocated: each setting may be in range while their product (a
/// width squared times the layers) is not. The count is the model crate's, made without
/// allocating (the equivariant baselines are counted as their dense MLP/CNN, an upper bound).
///
/// # Errors
/// Naming `model.hidden`, `model.layers`, the parameters and the bytes.
pub fn check_model_size(spec: &ModelSpec, net: &mshgnn_model::Network, ceiling: u64) -> Result<()> {
    use mshgnn_model::baselines::{CnnConfig, MlpConfig};
    let params = match spec.kind {
        ModelKind::MsHgnn | ModelKind::MiHgnn => net.num_params()?,
        ModelKind::Mlp | ModelKind::Emlp => MlpConfig::of(net).num_params(),
        ModelKind::Cnn | ModelKind::Ecnn => CnnConfig::of(net)?.num_params(),
    };
    let bytes = (params as u64).saturating_mul(TRAINING_BYTES_PER_PARAM);
    anyhow::ensure!(
        bytes <= ceiling,
        "model.hidden = {}, model.layers = {}: {params} parameters, about {:.1} GiB to train \
         ({TRAINING_BYTES_PER_PARAM} bytes each: weights, gradients, Adam's two moments), more \
         than the {:.1} GiB of memory; choose a smaller model",
        spec.hidden,
        spec.layers,
        bytes as f64 / f64::from(1u32 << 30),
        ceiling as f64 / f64::from(1u32 << 30)
    );
    Ok(())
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
            optimizer: OptimizerConfig::default(),
            augment: false,
        }
    }
}

impl Experiment {
    /// The experiment's model as the paper writes it ("MS-HGNN K4", "CNN-Aug (C2)"): the name a
    /// report's rows, `params` and `bench` print.
    pub fn model_name(&self) -> String {
        let m = &self.model;
        let group = || m.group.as_deref().unwrap_or("?").to_uppercase();
        let base = match m.kind {
            ModelKind::MsHgnn => return format!("MS-HGNN {}", group()),
            ModelKind::MiHgnn => return "MI-HGNN".to_string(),
            ModelKind::Emlp => return format!("EMLP {}", group()),
            ModelKind::Ecnn => return format!("ECNN {}", group()),
            ModelKind::Mlp => "MLP",
            ModelKind::Cnn => "CNN",
        };
        if self.train.augment {
            format!("{base}-Aug ({})", group())
        } else {
            base.to_string()
        }
    }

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
        anyhow::ensure!(
            (1..=MAX_BATCH).contains(&t.batch_size),
            "train.batch_size = {}: must be from 1 to {MAX_BATCH}",
            t.batch_size
        );
        anyhow::ensure!(t.epochs > 0, "train.epochs must be at least 1");
        // The engines step in f32: a rate that is positive in f64 but rounds to 0 (1e-300) or to
        // inf (1e39) there would train nothing or everything to NaN.
        let lr32 = t.lr as f32;
        anyhow::ensure!(
            t.lr > 0.0 && t.lr.is_finite() && lr32 > 0.0 && lr32.is_finite(),
            "train.lr = {}: must be positive and finite in f32, the precision the engines step in \
             (from {:e} to {:e})",
            t.lr,
            f32::MIN_POSITIVE,
            f32::MAX
        );
        anyhow::ensure!(
            t.patience != Some(0),
            "train.patience = 0: would stop after the first epoch; give at least 1, or leave it \
             out for no early stopping"
        );
        anyhow::ensure!(
            t.seed <= MAX_SEED,
            "train.seed = {}: above {MAX_SEED}, the largest integer a TOML config holds",
            t.seed
        );
        if let Some(g) = &self.data.generate {
            anyhow::ensure!(
                g.seed <= MAX_SEED,
                "data.generate.seed = {}: above {MAX_SEED}, the largest integer a TOML config holds",
                g.seed
            );
            // A generated store's rows are independent draws, not a time series.
            anyhow::ensure!(
                self.model.history == 1,
                "model.history = {}: data.generate makes a generated-com store, whose rows are \
                 independent samples, not a time series; use model.history = 1",
                self.model.history
            );
        }
        anyhow::ensure!(
            t.train_fraction > 0.0 && t.train_fraction <= 1.0,
            "train.train_fraction must be in (0, 1]"
        );
        t.optimizer.validate()?;
        self.model.validate()?;
        if t.augment {
            let kind = self.model.kind;
            anyhow::ensure!(
                !kind.is_graph(),
                "train.augment = true: augmentation is for the baselines (mlp, cnn); a {} model \
                 is trained on the data as they are",
                kind.name()
            );
            anyhow::ensure!(
                self.model.group.is_some(),
                "train.augment = true needs model.group: the group whose elements transform the \
                 training batches"
            );
        }
        anyhow::ensure!(self.data.stride > 0, "data.stride must be positive");
        anyhow::ensure!(
            (0.0..1.0).contains(&self.data.val_fraction),
            "data.val_fraction must be in [0, 1)"
        );
        if let Some(r) = self.data.train_ratio {
            let most = 1.0 - self.data.val_fraction;
            anyhow::ensure!(
                r > 0.0 && r <= most + 1e-12,
                "data.train_ratio = {r}: must be in (0, {most}] (1 - data.val_fraction)"
            );
        }
        for (group, names) in &self.data.test_groups {
            anyhow::ensure!(!names.is_empty(), "data.test_groups.{group} is empty");
            if let Some(n) = names.iter().find(|n| !self.data.test_sequences.contains(n)) {
                anyhow::bail!(
                    "data.test_groups.{group} names \"{n}\", which is not in data.test_sequences"
                );
            }
        }
        Ok(())
    }

    /// The name used for run folders.
    pub fn name(&self) -> &str {
        self.name.as_deref().unwrap_or("run")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn experiment(optimizer: &str) -> Result<Experiment> {
        let text = format!(
            r#"
[model]
task = "com"
robot = "solo"
kind = "ms-hgnn"
group = "c2"
inputs = ["q", "dq"]
[data]
store = "nowhere"
[train]
lr = 1e-3
{optimizer}
"#
        );
        let e: Experiment = toml::from_str(&text)?;
        e.validate()?;
        Ok(e)
    }

    #[test]
    fn the_optimizer_table_is_read_and_defaults_to_burns_adam() {
        let e = experiment("").unwrap();
        assert_eq!(e.train.optimizer.settings(), AdamSettings::default());
        let d = AdamSettings::default();
        assert_eq!(
            (d.beta1, d.beta2, d.epsilon, d.weight_decay),
            (0.9, 0.999, 1e-5, 0.0)
        );
        // Nothing set, nothing written: the saved config stays as before.
        assert!(!toml::to_string(&e).unwrap().contains("optimizer"));

        let e = experiment("[train.optimizer]\nbeta1 = 0.8\nepsilon = 1e-7\nweight_decay = 0.01")
            .unwrap();
        let s = e.train.optimizer.settings();
        assert_eq!(
            (s.beta1, s.beta2, s.epsilon, s.weight_decay),
            (0.8, 0.999, 1e-7, 0.01)
        );
        assert_eq!(e.train.lr, 1e-3);
        // It survives the run folder's config.toml.
        let again: Experiment = toml::from_str(&toml::to_string(&e).unwrap()).unwrap();
        assert_eq!(again, e);
    }

    #[test]
    fn a_learning_rate_that_is_zero_or_inf_in_f32_is_refused() {
        let mut e = experiment("").unwrap();
        for lr in [1e-300, 1e-50, 1e39, 0.0, -1e-3, f64::NAN] {
            e.train.lr = lr;
            let err = e.validate().unwrap_err().to_string();
            assert!(
                err.contains("train.lr") && err.contains("f32"),
                "{lr}: {err}"
            );
        }
        e.train.lr = 1e-30;
        e.validate().unwrap();
    }

    #[test]
    fn patience_zero_is_refused() {
        let e = experiment("patience = 0").unwrap_err().to_string();
        assert!(e.contains("train.patience = 0"), "{e}");
        assert!(experiment("patience = 1").is_ok());
    }

    #[test]
    fn a_seed_above_what_toml_holds_is_refused_naming_the_setting() {
        let mut e = experiment("").unwrap();
        e.train.seed = u64::MAX;
        let err = e.validate().unwrap_err().to_string();
        assert!(err.contains("train.seed = 18446744073709551615"), "{err}");
        e.train.seed = MAX_SEED;
        e.validate().unwrap();
    }

    #[test]
    fn history_above_one_on_a_generated_store_is_refused() {
        let mut e = experiment("").unwrap();
        e.data.generate = Some(Generate {
            samples: 10,
            seed: 0,
        });
        e.model.history = 2;
        let err = e.validate().unwrap_err().to_string();
        assert!(err.contains("model.history = 2"), "{err}");
    }

    #[test]
    fn a_model_too_large_for_memory_is_refused_naming_its_size() {
        let mut e = experiment("").unwrap();
        e.model.hidden = 4096;
        e.model.layers = 64;
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/robots/solo");
        let robot = mshgnn_morphology::Robot::from_symmetry_file(&root.join("symmetry.toml"), None)
            .unwrap();
        let net = mshgnn_model::Network::new(&e.model, &robot).unwrap();
        let err = check_model_size(&e.model, &net, DEFAULT_MEMORY_CEILING)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("model.hidden = 4096, model.layers = 64") && err.contains("GiB"),
            "{err}"
        );
        e.model.hidden = 8;
        e.model.layers = 2;
        let net = mshgnn_model::Network::new(&e.model, &robot).unwrap();
        check_model_size(&e.model, &net, DEFAULT_MEMORY_CEILING).unwrap();
    }

    #[test]
    fn bad_optimizer_values_are_refused_naming_the_field() {
        for (table, field) in [
            ("beta1 = 1.0", "train.optimizer.beta1"),
            ("beta1 = -0.1", "train.optimizer.beta1"),
            ("beta2 = 0.999999999", "train.optimizer.beta2"),
            ("beta2 = nan", "train.optimizer.beta2"),
            ("epsilon = 0.0", "train.optimizer.epsilon"),
            ("epsilon = inf", "train.optimizer.epsilon"),
            ("weight_decay = -1e-3", "train.optimizer.weight_decay"),
            ("weight_decay = 1e300", "train.optimizer.weight_decay"),
        ] {
            let e = experiment(&format!("[train.optimizer]\n{table}")).unwrap_err();
            assert!(e.to_string().contains(field), "{table}: {e}");
        }
        let e = experiment("[train.optimizer]\nbeta = 0.9").unwrap_err();
        assert!(format!("{e:#}").contains("beta"), "{e:#}");
    }
}
