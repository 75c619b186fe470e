//! The crate's integration tests, one module per file, linked into one test binary: one link of
//! the dependencies instead of one per file keeps a clean build's disk use and link time down.

mod backends;
mod backprop;
mod baselines;
mod checkpoint;
mod common;
mod equivariance;
mod frozen;
mod host_adam;
mod host_baselines;
mod morphological_layout;
mod onnx;
mod param_counts;
mod record;
mod reference_agreement;
mod shipped_models;
mod training;
mod validate;
