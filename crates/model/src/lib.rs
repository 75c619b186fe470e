//! Neural-network core of MS-HGNN: a morphological-symmetry-equivariant heterogeneous graph
//! network for legged robots, on Burn.
//!
//! - [`topology`]: the fixed graph as dense per-relation aggregation matrices;
//! - [`plan`]: [`Plan`], the topology and the core's settings lowered once into the steps every
//!   compute path below executes;
//! - [`conv`]: [`RelationConv`], PyG's `GraphConv` for one relation;
//! - [`core`](mod@core): [`HgnnCore`], encoder, `L` message-passing layers and decoder, batched and
//!   dense (the Burn 0.22 API notes are at the top of that module);
//! - [`backprop`]: [`Backprop`], the forward and backward of a training step by hand, for fast
//!   CPU training with Burn's optimiser;
//! - [`frozen`]: [`FrozenNet`], the trained network read out of Burn with its weights folded, for
//!   fast CPU inference (a control loop's path);
//! - [`checkpoint`]: [`load_checkpoint`](checkpoint::load_checkpoint), a trained run folder
//!   read back without the trainer.

pub mod any_model;
pub mod backend;
pub mod backprop;
pub mod baselines;
pub mod batch;
pub mod channels;
pub mod checkpoint;
pub mod conv;
pub mod core;
pub mod decoder;
mod dense;
pub mod encoder;
pub mod equivariance;
pub mod equivariant_layers;
pub mod error;
pub mod frozen;
mod host;
mod kernel;
mod liveness;
pub mod loss;
pub mod model;
pub mod network;
pub mod normalize;
pub mod plan;
mod sparse;
pub mod spec;
pub mod standardize;
pub mod topology;

pub use crate::conv::{RelationConv, RelationConvConfig};
pub use crate::core::{BaseMlp, HgnnCore, HgnnCoreConfig, HgnnLayer};
pub use crate::error::{ModelError, TopologyError};
pub use crate::topology::{Relation, Topology};

pub use crate::any_model::{AnyModel, HostInputs, ModelInputs};
pub use crate::backend::Backend;
pub use crate::backprop::{AdamSettings, Backprop, HostAdam};
pub use crate::batch::{encode_batch, encode_host, normalize_host, HostBatch, HostWindows};
pub use crate::channels::{Channel, ChannelKind};
pub use crate::decoder::OutputDecoder;
pub use crate::encoder::{InputEncoder, InputLayout};
pub use crate::equivariance::{
    check_equivariance, check_equivariance_any, check_equivariance_with, EquivarianceReport,
};
pub use crate::equivariant_layers::{Ecnn, Emlp, EquivariantConv1d, EquivariantLinear};
pub use crate::frozen::{FrozenNet, Workspace, HELPER_PATIENCE, HELPER_SPIN};
pub use crate::host::DecoderMaps;
pub use crate::loss::task_loss;
pub use crate::model::{ModelOutput, MsHgnn};
pub use crate::network::Network;
pub use crate::normalize::{normalize_window, normalize_window_with};
pub use crate::plan::Plan;
pub use crate::spec::{ModelKind, ModelSpec, Task, WindowNorm};
