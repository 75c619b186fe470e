//! Any model kind behind one type, so that the trainer trains, checkpoints, evaluates and
//! benches the graph networks and the baselines through the same code.
//!
//! [`Network::init_any`] is the one place that maps a [`ModelKind`] to its constructor; a new
//! kind is a variant of [`AnyModel`], an arm there, and an arm in [`AnyModel::forward`].
//! Inputs come in two shapes: the graph networks read per-node-type encoded tensors
//! ([`crate::hgnn::batch::encode_host`]), the baselines the normalised windows
//! ([`crate::hgnn::batch::normalize_host`]); [`HostInputs`] holds either.

use crate::baselines::equivariant::{Ecnn, Emlp};
use crate::baselines::host::plan::Plan;
use crate::baselines::host::{BaselinePass, HostBaseline};
use crate::baselines::{Cnn, CnnConfig, Mlp, MlpConfig};
use crate::error::ModelError;
use crate::hgnn::batch::{encode_host, normalize_host, HostBatch, HostWindows};
use crate::hgnn::model::{ModelOutput, MsHgnn};
use crate::hgnn::network::{number_params, Network};
use crate::spec::ModelKind;
use burn::module::Module;
use burn::tensor::{Device, Int, Tensor, TensorData};

/// A model of any kind.
///
/// Burn's derive gives the enum every `Module` method (the optimiser steps it, `valid()` drops
/// autodiff); a graph network's record is written as the bare [`MsHgnn`]'s
/// ([`AnyModel::record_bytes`]), so run folders of graph networks keep their format.
// One value per training run, moved once per step: its size is of no account, and Burn's
// derive wants the modules themselves as the variants' fields.
#[allow(clippy::large_enum_variant)]
#[derive(Module, Debug)]
pub enum AnyModel {
    /// MS-HGNN or MI-HGNN.
    Graph(MsHgnn),
    /// The momentum MLP (MLP and MLP-Aug).
    Mlp(Mlp),
    /// The contact CNN (CNN and CNN-Aug).
    Cnn(Cnn),
    /// The momentum MLP with equivariant layers.
    Emlp(Emlp),
    /// The contact CNN with equivariant layers.
    Ecnn(Ecnn),
}

/// A batch's inputs on the host, in the shape its model reads.
#[derive(Debug, Clone, PartialEq)]
pub enum HostInputs {
    /// Per-node-type encoded inputs (graph networks).
    Graph(HostBatch),
    /// Normalised windows (baselines).
    Windows(HostWindows),
}

/// A batch's inputs on a device.
// Tensor handles (no data), one value per batch.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum ModelInputs {
    /// Per node type `[batch, n_t, in_width_t]`.
    Graph([Tensor<3>; 3]),
    /// `[batch, history, width]`.
    Windows(Tensor<3>),
}

impl HostInputs {
    /// Normalises and, for the graph networks, encodes `windows` (`[history, width]` each) for
    /// `net`'s kind.
    pub fn of(net: &Network, windows: &[&[f32]]) -> Self {
        if net.spec.kind.is_graph() {
            Self::Graph(encode_host(&net.encoder, windows))
        } else {
            Self::Windows(normalize_host(&net.encoder, windows))
        }
    }

    /// The tensors on `device`.
    pub fn into_tensors(self, device: &Device) -> ModelInputs {
        match self {
            Self::Graph(b) => ModelInputs::Graph(b.into_tensors(device)),
            Self::Windows(w) => ModelInputs::Windows(w.into_tensor(device)),
        }
    }

    /// The graph networks' encoded batch (what the fused training pass reads).
    pub fn graph(&self) -> Option<&HostBatch> {
        match self {
            Self::Graph(b) => Some(b),
            Self::Windows(_) => None,
        }
    }
}

impl Network {
    /// A freshly initialised model of the spec's kind on `device` (seed the device first), every
    /// parameter drawn and numbered in declaration order as [`Network::init`] does.
    ///
    /// # Errors
    /// [`ModelError::Spec`] for a kind this build cannot construct, or sizes that do not fit.
    pub fn init_any(&self, device: &Device) -> Result<AnyModel, ModelError> {
        let model = match self.spec.kind {
            ModelKind::MsHgnn | ModelKind::MiHgnn => {
                return Ok(AnyModel::Graph(self.init(device)?))
            }
            ModelKind::Mlp => AnyModel::Mlp(Mlp::new(&MlpConfig::of(self), device)),
            ModelKind::Cnn => AnyModel::Cnn(Cnn::new(&CnnConfig::of(self)?, device)),
            ModelKind::Emlp => {
                AnyModel::Emlp(Emlp::new(self, self.spec.hidden, self.spec.layers, device)?)
            }
            ModelKind::Ecnn => AnyModel::Ecnn(Ecnn::new(self, device)?),
        };
        Ok(number_params(model))
    }

    /// Trainable parameters of the spec's model, whatever its kind.
    ///
    /// # Errors
    /// As [`Network::init_any`].
    pub fn num_params_any(&self) -> Result<usize, ModelError> {
        match self.spec.kind {
            ModelKind::MsHgnn | ModelKind::MiHgnn => self.num_params(),
            ModelKind::Mlp => Ok(MlpConfig::of(self).num_params()),
            ModelKind::Cnn => Ok(CnnConfig::of(self)?.num_params()),
            ModelKind::Emlp | ModelKind::Ecnn => {
                Ok(self.init_any(&crate::backend::ndarray())?.num_params())
            }
        }
    }
}

impl AnyModel {
    /// Runs the model. For a baseline, `instances` is the prediction as one instance
    /// (`[batch, 1, n_out]`, so the momentum loss is its MSE); a contact-state model also gives
    /// `states` and, as `prediction`, the per-foot logit pairs of its argmax state (1 for the
    /// predicted class, 0 for the other), which the per-leg metrics read, as the reference reads
    /// them from the predicted state.
    ///
    /// # Panics
    /// Never for inputs made by [`HostInputs::of`] for this model's network; a graph batch given
    /// to a baseline (or the reverse) is a programming error.
    pub fn forward(&self, inputs: ModelInputs) -> ModelOutput {
        match (self, inputs) {
            (Self::Graph(m), ModelInputs::Graph(x)) => m.forward(x),
            (Self::Mlp(m), ModelInputs::Windows(x)) => single(m.forward(x)),
            (Self::Cnn(m), ModelInputs::Windows(x)) => from_states(m.forward(x)),
            (Self::Emlp(m), ModelInputs::Windows(x)) => {
                let [batch, history, width] = x.dims();
                single(m.forward(x.reshape([batch, history * width])))
            }
            (Self::Ecnn(m), ModelInputs::Windows(x)) => from_states(m.forward(x)),
            _ => unreachable!("inputs of another model kind"),
        }
    }

    /// The baseline as a host plan over `net`'s windows, or None for a graph network: the one
    /// place that maps a baseline kind to its host reader (inference and training).
    fn host_plan(&self, net: &Network) -> Result<Option<Plan>, ModelError> {
        let (history, width) = (net.spec.history, net.encoder.layout.width);
        let feet = net.encoder.layout.n_feet;
        Ok(Some(match self {
            Self::Graph(_) => return Ok(None),
            Self::Mlp(m) => Plan::of_mlp(m, history, width)?,
            Self::Emlp(m) => Plan::of_emlp(m, history, width)?,
            Self::Cnn(m) => Plan::of_cnn(m, history, width, feet)?,
            Self::Ecnn(m) => Plan::of_ecnn(m, history, width, feet)?,
        }))
    }

    /// The host inference path of a baseline (every baseline kind has one), or None for a
    /// graph network (whose is [`crate::FrozenNet`]). `net` is the model's network.
    ///
    /// # Errors
    /// [`ModelError::TensorRead`] when a weight cannot be read back; [`ModelError::Spec`] when
    /// the weights do not fit `net`'s sizes.
    pub fn host_baseline(&self, net: &Network) -> Result<Option<HostBaseline>, ModelError> {
        Ok(self.host_plan(net)?.map(HostBaseline::new))
    }

    /// The host training pass of a baseline on `threads` threads with dropout masks drawn from
    /// `seed`, or None for a graph network (whose is [`crate::Backprop`]).
    ///
    /// # Errors
    /// As [`AnyModel::host_baseline`].
    pub fn host_pass(
        &self,
        net: &Network,
        threads: usize,
        seed: u64,
    ) -> Result<Option<BaselinePass>, ModelError> {
        Ok(self
            .host_plan(net)?
            .map(|plan| BaselinePass::new(plan, threads, seed)))
    }

    /// The graph network inside, for the paths only it has (fused training, frozen inference).
    pub fn graph(&self) -> Option<&MsHgnn> {
        match self {
            Self::Graph(m) => Some(m),
            _ => None,
        }
    }

    /// The weights as a burnpack. A graph network's are its bare [`MsHgnn`] record, as run
    /// folders have always held them; a baseline's are the enum's.
    ///
    /// # Errors
    /// When Burn cannot serialise the record.
    pub fn record_bytes(&self) -> Result<Vec<u8>, String> {
        let record = match self {
            Self::Graph(m) => m.clone().into_record(),
            other => other.clone().into_record(),
        };
        record
            .into_bytes()
            .map(|b| b.to_vec())
            .map_err(|e| format!("{e:?}"))
    }

    /// The model with the weights of `bytes` (a record [`AnyModel::record_bytes`] wrote).
    ///
    /// # Errors
    /// When the bytes are no record, or not one of this model.
    pub fn load_bytes(self, bytes: Vec<u8>) -> Result<Self, String> {
        let record =
            burn::store::ModuleRecord::from_bytes(burn::tensor::Bytes::from_bytes_vec(bytes))
                .map_err(|e| format!("not a weights record: {e:?}"))?;
        match self {
            Self::Graph(m) => m
                .try_load_record(record)
                .map(Self::Graph)
                .map_err(|e| format!("{e:?}")),
            other => other.try_load_record(record).map_err(|e| format!("{e:?}")),
        }
    }
}

/// A physical prediction as one instance.
fn single(prediction: Tensor<2>) -> ModelOutput {
    ModelOutput {
        instances: prediction.clone().unsqueeze_dim(1),
        prediction,
        states: None,
    }
}

/// Contact-state logits `[batch, 2^feet]` with the per-foot pairs of their argmax.
fn from_states(states: Tensor<2>) -> ModelOutput {
    let [batch, n] = states.dims();
    let feet = n.trailing_zeros() as usize;
    let device = states.device();
    // Column 2f is "foot f not in contact", 2f + 1 "in contact", for every state.
    let bits: Vec<f32> = (0..n)
        .flat_map(|s| {
            (0..feet).flat_map(move |f| {
                let on = (s >> f & 1) as f32;
                [1.0 - on, on]
            })
        })
        .collect();
    let bits = Tensor::<2>::from_data(TensorData::new(bits, [n, 2 * feet]), &device);
    let best: Tensor<1, Int> = states.clone().argmax(1).reshape([batch]);
    let hot: Tensor<2> = best.one_hot::<2>(n).float();
    let prediction = hot.matmul(bits);
    ModelOutput {
        instances: prediction.clone().unsqueeze_dim(1),
        prediction,
        states: Some(states),
    }
}
