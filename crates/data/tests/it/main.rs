//! The crate's integration tests, one module per file, linked into one test binary: one link of
//! the dependencies instead of one per file keeps a clean build's disk use and link time down.

mod errors;
mod fixtures;
mod fuzz;
mod import;
mod import_npz;
mod logs;
mod mat;
mod matbytes;
mod msg;
mod quadsdk;
mod reader;
mod solo;
mod store;
mod umich;

use mshgnn_morphology::{MorphologyError, Robot};
use std::path::{Path, PathBuf};

/// A shipped robot: `configs/robots/NAME/symmetry.toml`, optionally with another URDF.
pub fn load_robot(name: &str, urdf: Option<&Path>) -> Result<Robot, MorphologyError> {
    Robot::from_symmetry_file(&robot_file(name), urdf)
}

/// The symmetry file of the shipped robot `name`.
pub fn robot_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../configs/robots")
        .join(name)
        .join("symmetry.toml")
}
