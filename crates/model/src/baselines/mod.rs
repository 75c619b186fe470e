//! The paper's baselines (paper, Experiments), built from Burn's own modules: the momentum
//! [`Mlp`] and the contact [`Cnn`], and the group augmentation of their training batches
//! ([`augment`]) that makes MLP-Aug and CNN-Aug. Their equivariant counterparts (EMLP, ECNN)
//! are built from the equivariant layers ([`equivariant`]); [`crate::AnyModel`] holds any
//! kind.
//!
//! Every baseline reads the normalised physical windows `[batch, history, width]` in the
//! encoder's input layout (the same per-window normalisation as the graph networks) and predicts
//! in the decoder's physical output layout, or, for the CNNs, logits over the `2^feet` joint
//! contact states, so losses, metrics and reports are shared with the graph networks.

pub mod augment;
pub mod cnn;
pub mod equivariant;
pub mod host;
pub mod mlp;

pub use augment::{AugmentPolicy, Augmenter};
pub use cnn::{Cnn, CnnConfig};
pub use host::{BaselinePass, HostBaseline};
pub use mlp::{Mlp, MlpConfig};
