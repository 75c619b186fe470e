//! The crate's integration tests, one module per file, linked into one test binary: one link of
//! the dependencies instead of one per file keeps a clean build's disk use and link time down.

mod log_writer;
mod options;
mod physics;

use mshgnn_morphology::{MorphologyError, Robot};
use std::path::{Path, PathBuf};

/// A shipped robot: `configs/robots/NAME/symmetry.toml`, optionally with another URDF.
pub fn load_robot(name: &str, urdf: Option<&Path>) -> Result<Robot, MorphologyError> {
    let file: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../configs/robots")
        .join(name)
        .join("symmetry.toml");
    Robot::from_symmetry_file(&file, urdf)
}
