//! The crate's integration tests, one module per file, linked into one test binary: one link of
//! the dependencies instead of one per file keeps a clean build's disk use and link time down.

mod corpus;
mod defect_errors;
mod detect;
mod file_limits;
mod fuzz;
mod shipped_robots;
mod symmetry_errors;
mod tree_fixture;
mod urdf_errors;
