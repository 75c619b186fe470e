//! Data-set standardisation: the type lives in the model crate (a run folder's
//! `standardization.json` is read by [`mshgnn_model::checkpoint`]); re-exported here for the
//! trainer's data code.

pub use mshgnn_model::standardize::{SavedStandardization, Standardizer};
