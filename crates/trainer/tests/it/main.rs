//! The crate's integration tests, one module per file, linked into one test binary: one link of
//! the dependencies instead of one per file keeps a clean build's disk use and link time down.
//! The data and simulator libraries test themselves (`crates/data/tests`, `crates/sim/tests`);
//! these are the command line's tests.

mod baselines;
mod cli_robot_graph;
mod data_preprocess;
mod detect_symmetry;
mod export;
/// The data crate's `.mat` fixtures, one copy for both crates.
#[path = "../../../data/tests/it/fixtures.rs"]
mod fixtures_data;
mod go1_walkthrough;
mod hostile_input;
mod import_momentum;
mod import_roundtrip;
mod predict;
mod protocol;
mod run_folder;
mod settings;
mod sim_command;
mod solo_store;
mod train_eval;
mod train_windows;
mod untrusted_run;
