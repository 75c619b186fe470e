//! The `mshgnn` command: robots, graphs, parameter counts, equivariance checks, data sets,
//! training and evaluation. `main.rs` only parses arguments and reports errors.

pub mod checkpoint;
pub mod checkpointer;
pub mod cli;
pub mod commands;
pub mod data;
pub mod dataset;
pub mod engine;
pub mod evaluate;
pub mod experiment;
pub mod metrics;
pub mod output;
pub mod robots;
pub mod run_dir;
pub mod run_info;
pub mod sim;
pub mod standardize;
pub mod train;
