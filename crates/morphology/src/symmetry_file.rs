//! The `symmetry.toml` format: robot file, base, branches, generators and named groups.
//!
//! ```toml
//! urdf = "robot.urdf"            # relative to this file
//! base = "trunk"                 # link whose body is the base
//! branches = [ { name = "FL", foot = "FL_foot" }, ... ]   # order used by everything below
//!
//! [[generators]]
//! name = "gs"
//! permutation = ["FR", "FL", "RR", "RL"]   # branch i is carried onto branch permutation[i]
//! rotation = [[1, 0, 0], [0, -1, 0], [0, 0, 1]]   # R_g on base-frame vectors, rows
//! joint_signs = [[-1, 1, 1], ...]  # per branch, base to foot: q'[perm(i)][k] = s[i][k] q[i][k]
//!
//! [groups]
//! c2 = ["gs"]
//! ```

use crate::error::{MorphologyError, Result};
use crate::input::read_text;
use serde::Deserialize;
use std::collections::{BTreeMap, HashSet};
use std::path::{Path, PathBuf};

/// One branch entry of the symmetry file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BranchEntry {
    /// Branch name (used by permutations).
    pub name: String,
    /// The link that is this branch's foot frame.
    pub foot: String,
}

/// One generator of the symmetry group, as written in the file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneratorEntry {
    /// Generator name, e.g. `gs`.
    pub name: String,
    /// `permutation[i]`: the branch that branch `i` is carried onto.
    pub permutation: Vec<String>,
    /// Orthogonal matrix on base-frame vectors, as rows.
    pub rotation: [[f64; 3]; 3],
    /// Per-branch, per-DOF signs of the joint representation.
    pub joint_signs: Vec<Vec<f64>>,
}

/// A parsed symmetry file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SymmetryFile {
    /// Robot description, relative to the symmetry file.
    pub urdf: PathBuf,
    /// The base link.
    pub base: Option<String>,
    /// Branches in order; when absent, detected from the URDF.
    pub branches: Option<Vec<BranchEntry>>,
    /// Generators, in order.
    #[serde(default)]
    pub generators: Vec<GeneratorEntry>,
    /// Named groups: lists of generator names.
    #[serde(default)]
    pub groups: BTreeMap<String, Vec<String>>,
    /// Where the file was read from (set after parsing).
    #[serde(skip)]
    pub path: PathBuf,
}

impl SymmetryFile {
    /// Reads a symmetry file: a regular file of at most
    /// [`MAX_FILE_BYTES`](crate::limits::MAX_FILE_BYTES).
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = read_text(path)?;
        Self::from_str_at(&text, path)
    }

    /// Parses symmetry-file text; `path` names it in messages and anchors the relative URDF path.
    ///
    /// Names must be unique (branches are found by name in permutations, generators in groups),
    /// a given branch list must not be empty, and a group must list a generator.
    pub fn from_str_at(text: &str, path: &Path) -> Result<Self> {
        let mut file: SymmetryFile =
            toml::from_str(text).map_err(|e| MorphologyError::SymmetrySyntax {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?;
        file.path = path.to_path_buf();
        file.check_names()?;
        Ok(file)
    }

    /// Refuses what the rest of the crate would misread: a second branch or generator of one name
    /// (lookups by name find the first), an empty branch list (a robot with no branches) and a group
    /// with no generators or named `trivial` (a key [`Robot::group`](crate::Robot::group) keeps for
    /// the trivial group, so the file's group would be ignored).
    fn check_names(&self) -> Result<()> {
        let err = |element: String, problem: &str| MorphologyError::Symmetry {
            path: self.path.clone(),
            element,
            problem: problem.to_string(),
        };
        if let Some(branches) = &self.branches {
            if branches.is_empty() {
                return Err(err(
                    "branches".into(),
                    "is an empty list; list the branches, or leave the key out to detect them",
                ));
            }
            if let Some(name) = first_duplicate(branches.iter().map(|b| b.name.as_str())) {
                return Err(err(format!("branch \"{name}\""), "is defined twice"));
            }
        }
        if let Some(name) = first_duplicate(self.generators.iter().map(|g| g.name.as_str())) {
            return Err(err(format!("generator \"{name}\""), "is defined twice"));
        }
        for (key, generators) in &self.groups {
            if key == "trivial" {
                return Err(err(
                    "group \"trivial\"".into(),
                    "is a reserved name: the trivial group is always available under it",
                ));
            }
            if generators.is_empty() {
                return Err(err(
                    format!("group \"{key}\""),
                    "lists no generators (the trivial group is always available as \"trivial\")",
                ));
            }
        }
        Ok(())
    }

    /// The URDF path resolved against the symmetry file's folder.
    pub fn urdf_path(&self) -> PathBuf {
        match self.path.parent() {
            Some(dir) => dir.join(&self.urdf),
            None => self.urdf.clone(),
        }
    }

    /// The generators of a named group, in file order.
    pub fn group_generators(&self, group: &str) -> Result<Vec<&GeneratorEntry>> {
        let names = self
            .groups
            .get(group)
            .ok_or_else(|| MorphologyError::Symmetry {
                path: self.path.clone(),
                element: format!("group \"{group}\""),
                problem: format!(
                    "is not defined (groups here: {})",
                    self.groups.keys().cloned().collect::<Vec<_>>().join(", ")
                ),
            })?;
        names
            .iter()
            .map(|n| {
                self.generators
                    .iter()
                    .find(|g| &g.name == n)
                    .ok_or_else(|| MorphologyError::Symmetry {
                        path: self.path.clone(),
                        element: format!("group \"{group}\""),
                        problem: format!("names generator \"{n}\", which is not defined"),
                    })
            })
            .collect()
    }
}

/// The first name that occurs a second time.
fn first_duplicate<'a>(names: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    let mut seen = HashSet::new();
    names.into_iter().find(|n| !seen.insert(*n))
}
