//! Finding a robot: a folder name under `configs/robots/`, or a path to a `symmetry.toml`.

use anyhow::{bail, Context, Result};
use mshgnn_morphology::Robot;
use std::path::{Path, PathBuf};

/// The `configs/` folders searched, in order: `$MSHGNN_CONFIGS`, `./configs`, and the checkout the
/// binary was built from.
pub fn config_roots() -> Vec<PathBuf> {
    let mut roots = Vec::new();
    if let Ok(dir) = std::env::var("MSHGNN_CONFIGS") {
        roots.push(PathBuf::from(dir));
    }
    roots.push(PathBuf::from("configs"));
    roots.push(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs"));
    roots
}

/// Resolves `NAME|PATH` to a symmetry file.
pub fn symmetry_path(name_or_path: &str) -> Result<PathBuf> {
    let direct = Path::new(name_or_path);
    if direct.is_file() {
        return Ok(direct.to_path_buf());
    }
    if direct.is_dir() && direct.join("symmetry.toml").is_file() {
        return Ok(direct.join("symmetry.toml"));
    }
    for root in config_roots() {
        let candidate = root.join("robots").join(name_or_path).join("symmetry.toml");
        if candidate.is_file() {
            return Ok(candidate);
        }
    }
    bail!(
        "robot \"{name_or_path}\": no such file, and no configs/robots/{name_or_path}/symmetry.toml (shipped robots: {})",
        shipped_robots().join(", ")
    )
}

/// Names of the robots shipped under the first `configs/robots/` found.
pub fn shipped_robots() -> Vec<String> {
    for root in config_roots() {
        if let Ok(entries) = std::fs::read_dir(root.join("robots")) {
            let mut names: Vec<String> = entries
                .filter_map(|e| e.ok())
                .filter(|e| e.path().join("symmetry.toml").is_file())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect();
            names.sort();
            return names;
        }
    }
    Vec::new()
}

/// Loads a robot by name or symmetry-file path, optionally with another URDF.
pub fn load_robot(name_or_path: &str, urdf: Option<&Path>) -> Result<Robot> {
    let path = symmetry_path(name_or_path)?;
    Robot::from_symmetry_file(&path, urdf)
        .with_context(|| format!("loading robot \"{name_or_path}\""))
}

/// The robot a mapping file names (docs/importing.md): a path beside the mapping file, else a
/// name or path as [`load_robot`] takes it.
pub fn mapping_robot(mapping: &Path, robot: &str) -> Result<Robot> {
    mapping_robot_reference(mapping, robot).map(|(r, _)| r)
}

/// [`mapping_robot`], with the reference a store records for it: the path beside the mapping
/// file as found from the current folder, else `robot` as written. `train` resolves a store's
/// robot from the current folder, so a bare `symmetry.toml` beside the mapping would not
/// resolve there.
pub fn mapping_robot_reference(mapping: &Path, robot: &str) -> Result<(Robot, String)> {
    let beside = mapping
        .parent()
        .map(|d| d.join(robot))
        .filter(|p| p.exists());
    match beside {
        Some(p) => {
            let reference = p.to_string_lossy().into_owned();
            Ok((load_robot(&reference, None)?, reference))
        }
        None => Ok((load_robot(robot, None)?, robot.to_string())),
    }
}
