//! The graph network of the paper's Methodology: the robot's heterogeneous graph lowered to dense
//! relations, the message-passing core, and the morphological encoder and decoder around it.
//!
//! - [`topology`]: the fixed graph as dense per-relation aggregation matrices;
//! - [`plan`]: [`Plan`](plan::Plan), the topology and the core's settings lowered once into the
//!   steps every compute path executes (with `liveness` and `sparse`, which it uses);
//! - [`conv`]: [`RelationConv`](conv::RelationConv), PyG's `GraphConv` for one relation;
//! - [`core`](mod@core): [`HgnnCore`](core::HgnnCore), the `L` message-passing layers, batched
//!   and dense (the Burn 0.22 API notes are at the top of that module);
//! - [`encoder`], [`decoder`], [`normalize`], [`batch`]: physical windows to node features and
//!   node outputs back to physical predictions (Methodology step 6);
//! - [`model`]: [`MsHgnn`](model::MsHgnn), the Burn module; [`loss`]: the task losses;
//! - [`network`]: [`Network`](network::Network), everything fixed about a model before its
//!   weights exist, assembled from a [`ModelSpec`](crate::ModelSpec);
//! - `host`: a model's weights read out of Burn onto plain buffers, for the engine and the
//!   frozen path.

pub mod batch;
pub mod conv;
pub mod core;
pub mod decoder;
pub(crate) mod dense;
pub mod encoder;
pub(crate) mod host;
pub(crate) mod liveness;
pub mod loss;
pub mod model;
pub mod network;
pub mod normalize;
pub mod plan;
pub(crate) mod sparse;
pub mod topology;
