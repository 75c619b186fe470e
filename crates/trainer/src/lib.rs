//! The `mshgnn` command: robots, graphs, parameter counts, equivariance checks, data sets,
//! training and evaluation. `main.rs` only parses arguments and reports errors.
//!
//! The data formats and the store are [`mshgnn_data`]'s, the simulator is [`mshgnn_sim`]'s; this
//! crate turns command-line flags into their options and adds the flag names to their errors.

pub mod checkpoint;
pub mod checkpointer;
pub mod cli;
pub mod commands;
pub mod dataset;
pub mod engine;
pub mod evaluate;
pub mod evaluation;
pub mod experiment;
pub mod metrics;
pub mod output;
pub mod prediction;
pub mod report;
pub mod resume;
pub mod robots;
pub mod run_dir;
pub mod run_info;
pub mod solo;
pub mod standardize;
pub mod sweep;
pub mod train;
