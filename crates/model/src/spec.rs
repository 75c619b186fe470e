//! What a model is: task, robot, graph kind, group, sizes and inputs. The `[model]` part of an
//! experiment TOML; the trainer embeds it in its run config and saves it beside checkpoints.

use crate::channels::Channel;
use crate::error::ModelError;
use serde::{Deserialize, Serialize};

/// The shortest window a CNN baseline takes: its two pools of 2 must leave a step
/// ([`crate::baselines::Cnn`]). Held here, where a spec is checked, so the check needs nothing
/// from the model it checks.
pub const CNN_MIN_HISTORY: usize = 4;

/// The learning task, which fixes the output head (paper, Experiments).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Task {
    /// Contact detection: 2 logits per foot.
    Contact,
    /// Ground reaction force per foot: 1 (vertical) or 3 components.
    Grf,
    /// Centroidal momentum `[linear, angular]` on the base nodes.
    Com,
}

impl Task {
    /// Name as in configs.
    pub fn name(self) -> &'static str {
        match self {
            Task::Contact => "contact",
            Task::Grf => "grf",
            Task::Com => "com",
        }
    }
}

/// Which network: one of the two graph networks, or one of the paper's baselines (paper,
/// Experiments: CNN, CNN-Aug and ECNN on contact; MLP, MLP-Aug and EMLP on momentum).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ModelKind {
    /// Morphological-symmetry-equivariant HGNN (|G| base nodes, Cayley edges, encoder/decoder).
    #[serde(rename = "ms-hgnn")]
    MsHgnn,
    /// Morphology-informed HGNN (one base node, legs in one class, ReLU layers, no residual).
    #[serde(rename = "mi-hgnn")]
    MiHgnn,
    /// The reference's momentum MLP on one time step ([`crate::baselines::Mlp`]).
    #[serde(rename = "mlp")]
    Mlp,
    /// The MLP with group-equivariant linear layers (needs a group).
    #[serde(rename = "emlp")]
    Emlp,
    /// The reference's contact CNN over the window, 2^feet contact-state logits
    /// ([`crate::baselines::Cnn`]).
    #[serde(rename = "cnn")]
    Cnn,
    /// The CNN with group-equivariant layers (needs a group).
    #[serde(rename = "ecnn")]
    Ecnn,
}

impl ModelKind {
    /// Name as in configs.
    pub fn name(self) -> &'static str {
        match self {
            Self::MsHgnn => "ms-hgnn",
            Self::MiHgnn => "mi-hgnn",
            Self::Mlp => "mlp",
            Self::Emlp => "emlp",
            Self::Cnn => "cnn",
            Self::Ecnn => "ecnn",
        }
    }

    /// Whether it is one of the graph networks (which the fused training pass and the frozen
    /// inference path know); the baselines read the normalised windows instead.
    pub fn is_graph(self) -> bool {
        matches!(self, Self::MsHgnn | Self::MiHgnn)
    }

    /// Whether the network is equivariant by construction, so that it needs a group.
    pub fn needs_group(self) -> bool {
        matches!(self, Self::MsHgnn | Self::Emlp | Self::Ecnn)
    }

    /// Whether it reads one time step (the MLPs).
    pub fn single_step(self) -> bool {
        matches!(self, Self::Mlp | Self::Emlp)
    }

    /// Whether it predicts the joint contact state (the CNNs: `2^feet` logits).
    pub fn predicts_states(self) -> bool {
        matches!(self, Self::Cnn | Self::Ecnn)
    }
}

/// Per-window input normalisation (docs/architecture.md: it must commute with the group).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WindowNorm {
    /// No per-window normalisation (history-1 tasks standardise over the data set instead).
    None,
    /// Subtract each channel's window mean; scale joint scalars by their std and each 3-vector by
    /// the window RMS of its centred norm (one factor for its three components). Commutes with
    /// every orthogonal `R_g`.
    PerVector,
    /// The paper's per-channel std (docs/reference.md#window-normalisation); commutes only when every `R_g` is diagonal.
    PerChannel,
}

fn default_hidden() -> usize {
    128
}
fn default_layers() -> usize {
    8
}
fn default_history() -> usize {
    150
}
fn default_grf_dims() -> usize {
    3
}
fn default_norm() -> WindowNorm {
    WindowNorm::PerVector
}

/// A model's complete description.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// Task (output head).
    pub task: Task,
    /// Robot: a folder name under `configs/robots/` or a path to a `symmetry.toml`.
    pub robot: String,
    /// Which network.
    pub kind: ModelKind,
    /// Group key of the symmetry file (MS-HGNN, EMLP, ECNN); for MI-HGNN the group whose branch
    /// permutations the equivariance check uses (optional); for MLP and CNN the group the
    /// equivariance check and `[train] augment` use (optional).
    #[serde(default)]
    pub group: Option<String>,
    /// Input channels.
    pub inputs: Vec<Channel>,
    /// Time steps per sample window.
    #[serde(default = "default_history")]
    pub history: usize,
    /// Hidden width (the MLPs: the width of every hidden layer; the CNNs: fixed by the
    /// reference, must be left at its default).
    #[serde(default = "default_hidden")]
    pub hidden: usize,
    /// Message-passing layers (the MLPs: hidden layers; the CNNs: fixed, left at its default).
    #[serde(default = "default_layers")]
    pub layers: usize,
    /// GRF components per foot (1: vertical, 3: full), for the `grf` task.
    #[serde(default = "default_grf_dims")]
    pub grf_dims: usize,
    /// Per-window normalisation.
    #[serde(default = "default_norm")]
    pub window_norm: WindowNorm,
    /// Use the paper's literal encoder `rho(g_p)` (and decoder `rho(g_p)^-1`) instead of ours.
    /// Equivariant only for commutative groups; exists for the negative test on C3.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub paper_literal_encoder: bool,
}

/// The largest sizes a model may have. Each is far above what the paper or a 1 kHz controller
/// uses (hidden 128 or 256, 8 layers, 150 steps), and low enough that a mistyped value is refused
/// before its weights are allocated instead of aborting the process.
pub mod limits {
    /// Hidden width.
    pub const MAX_HIDDEN: usize = 4096;
    /// Message-passing layers.
    pub const MAX_LAYERS: usize = 64;
    /// Time steps per window.
    pub const MAX_HISTORY: usize = 10_000;
}

impl ModelSpec {
    /// Checks the values a TOML type cannot: every size positive and within [`limits`], at least
    /// one input, and a window normalisation only over more than one step (over one step every
    /// centred input is zero). The GRF head's width is checked where the head is built.
    ///
    /// # Errors
    /// [`ModelError::Spec`] naming the setting, its value and the rule.
    pub fn validate(&self) -> Result<(), ModelError> {
        let size = |name: &str, v: usize, max: usize| {
            if v == 0 || v > max {
                Err(ModelError::Spec(format!(
                    "model.{name} = {v}: must be from 1 to {max}"
                )))
            } else {
                Ok(())
            }
        };
        size("hidden", self.hidden, limits::MAX_HIDDEN)?;
        size("layers", self.layers, limits::MAX_LAYERS)?;
        size("history", self.history, limits::MAX_HISTORY)?;
        if self.inputs.is_empty() {
            return Err(ModelError::Spec(
                "model.inputs is empty: name at least one input channel".into(),
            ));
        }
        self.validate_kind()?;
        if self.window_norm != WindowNorm::None && self.history == 1 {
            return Err(ModelError::Spec(
                "model.window_norm centres each window on its mean, which over history = 1 makes \
                 every input zero; use window_norm = \"none\" for single-step windows"
                    .into(),
            ));
        }
        Ok(())
    }

    /// The rules of the baselines' kinds: a group for the equivariant ones, one time step for
    /// the MLPs, the contact task and the reference's fixed sizes for the CNNs.
    fn validate_kind(&self) -> Result<(), ModelError> {
        let kind = self.kind.name();
        if self.kind.needs_group() && self.group.is_none() && !self.kind.is_graph() {
            return Err(ModelError::Spec(format!(
                "model.group is missing: an {kind} model is equivariant to a group; name one of \
                 the robot's groups (e.g. group = \"c2\")"
            )));
        }
        if self.kind.single_step() && self.history != 1 {
            return Err(ModelError::Spec(format!(
                "model.history = {}: an {kind} model reads one time step; set history = 1",
                self.history
            )));
        }
        if self.kind.predicts_states() {
            if self.task != Task::Contact {
                return Err(ModelError::Spec(format!(
                    "model.task = \"{}\": a {kind} model predicts the joint contact state; \
                     use task = \"contact\"",
                    self.task.name()
                )));
            }
            if self.history < CNN_MIN_HISTORY {
                return Err(ModelError::Spec(format!(
                    "model.history = {}: a {kind} model pools the window twice by 2, so it \
                     needs at least {} steps",
                    self.history, CNN_MIN_HISTORY
                )));
            }
            if self.hidden != default_hidden() || self.layers != default_layers() {
                return Err(ModelError::Spec(format!(
                    "model.hidden = {}, model.layers = {}: a {kind} model has the reference \
                     contact_cnn's sizes (convolutions of 64 and 128 channels, fully connected \
                     2048 and 512); leave model.hidden and model.layers out",
                    self.hidden, self.layers
                )));
            }
        }
        Ok(())
    }
}
