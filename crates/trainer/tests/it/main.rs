//! The crate's integration tests, one module per file, linked into one test binary: one link of
//! the dependencies instead of one per file keeps a clean build's disk use and link time down.

mod cli_robot_graph;
mod data_errors;
mod data_mat;
mod data_preprocess;
mod data_quadsdk;
mod data_solo;
mod data_store;
mod data_umich;
mod fixtures_data;
mod sim_command;
mod sim_physics;
mod train_eval;
mod train_windows;
