//! Neural-network core of MS-HGNN: a morphological-symmetry-equivariant heterogeneous graph
//! network for legged robots, on Burn.
//!
//! The crate is in rooms, one job each; a room stands only on the rooms listed before it, and
//! `scripts/module-graph.py` checks that no file imports back up or in a circle
//! (docs/architecture.md, "Where things go").
//!
//! - shared by every room: [`spec`] (what a model is: [`ModelSpec`], [`Task`], [`ModelKind`]),
//!   [`error`], [`backend`], [`channels`], [`standardize`] and `kernel` (the host products and
//!   vector loops the fast paths run on);
//! - [`hgnn`]: the graph network itself: the topology, the [`Plan`] every compute path executes,
//!   [`RelationConv`], [`HgnnCore`], the morphological encoder and decoder, the per-window
//!   normalisation, the Burn model [`MsHgnn`] and the assembled [`Network`];
//! - [`engine`]: [`Backprop`], the forward and backward of a training step by hand, for fast CPU
//!   training with Burn's optimiser, and [`HostAdam`];
//! - [`frozen`]: [`FrozenNet`], the trained network read out of Burn with its weights folded, for
//!   fast CPU inference (a control loop's path);
//! - [`baselines`]: the paper's MLP and CNN, their augmentation, and the equivariant layers with
//!   EMLP and ECNN;
//! - [`kinds`]: [`AnyModel`], every model kind behind one type, and the equivariance check over
//!   any of them;
//! - [`checkpoint`]: [`load_checkpoint`](checkpoint::load_checkpoint), a trained run folder
//!   read back without the trainer;
//! - [`export`]: the frozen network as an ONNX graph ([`export::to_onnx`]), one more executor of
//!   the plan;
//! - [`predictor`]: [`Predictor`], a loaded run between physical windows and physical
//!   predictions, with the names and units of both.

pub mod backend;
pub mod channels;
pub mod error;
pub(crate) mod kernel;
pub mod spec;
pub mod standardize;

pub mod hgnn;

pub mod baselines;
pub mod engine;
pub mod frozen;

pub mod kinds;

pub mod checkpoint;

pub mod export;

pub mod predictor;

pub use crate::error::{ModelError, TopologyError};
pub use crate::hgnn::conv::{RelationConv, RelationConvConfig};
pub use crate::hgnn::core::{BaseMlp, HgnnCore, HgnnCoreConfig, HgnnLayer};
pub use crate::hgnn::topology::{Relation, Topology};

pub use crate::backend::Backend;
pub use crate::baselines::equivariant::{Ecnn, Emlp, EquivariantConv1d, EquivariantLinear};
pub use crate::baselines::{BaselinePass, HostBaseline};
pub use crate::channels::{Channel, ChannelKind};
pub use crate::engine::{AdamSettings, Backprop, HostAdam};
pub use crate::frozen::{FrozenNet, Workspace, HELPER_PATIENCE, HELPER_SPIN};
pub use crate::hgnn::batch::{encode_batch, encode_host, normalize_host, HostBatch, HostWindows};
pub use crate::hgnn::decoder::OutputDecoder;
pub use crate::hgnn::encoder::{InputEncoder, InputLayout};
pub use crate::hgnn::host::DecoderMaps;
pub use crate::hgnn::loss::task_loss;
pub use crate::hgnn::model::{ModelOutput, MsHgnn};
pub use crate::hgnn::network::Network;
pub use crate::hgnn::normalize::{normalize_window, normalize_window_with};
pub use crate::hgnn::plan::Plan;
pub use crate::kinds::any_model::{AnyModel, HostInputs, ModelInputs};
pub use crate::kinds::equivariance::{
    check_equivariance, check_equivariance_any, check_equivariance_with, EquivarianceReport,
};
pub use crate::predictor::{OutputColumn, Predictor, Unit};
pub use crate::spec::{ModelKind, ModelSpec, Task, WindowNorm};
