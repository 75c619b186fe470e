//! A robot as the project uses it: its kinematic tree and, when given, its symmetry file.

use crate::description::Description;
use crate::error::{MorphologyError, Result};
use crate::group::Group;
use crate::symmetry_file::SymmetryFile;
use crate::tree::{KinematicTree, TreeOptions};
use std::path::Path;

/// A loaded robot.
#[derive(Debug, Clone)]
pub struct Robot {
    /// Kinematic tree (joint and foot order follow the symmetry file's branches when given).
    pub tree: KinematicTree,
    /// The symmetry file, when the robot was loaded from one.
    pub symmetry: Option<SymmetryFile>,
}

impl Robot {
    /// Loads a bare URDF: tree, branches and structural classes, no group.
    pub fn from_urdf(path: &Path) -> Result<Self> {
        let description = Description::from_file(path)?;
        Ok(Self {
            tree: KinematicTree::new(description, &TreeOptions::default())?,
            symmetry: None,
        })
    }

    /// Loads a symmetry file and its robot description; `urdf` replaces the description it names
    /// (e.g. to measure how symmetric a real robot's file is under the shipped symmetry).
    pub fn from_symmetry_file(path: &Path, urdf: Option<&Path>) -> Result<Self> {
        let symmetry = SymmetryFile::from_file(path)?;
        let urdf_path = match urdf {
            Some(p) => p.to_path_buf(),
            None => symmetry.urdf_path(),
        };
        let description = Description::from_file(&urdf_path)?;
        let options = TreeOptions {
            base: symmetry.base.clone(),
            branches: symmetry
                .branches
                .as_ref()
                .map(|b| b.iter().map(|e| (e.name.clone(), e.foot.clone())).collect()),
        };
        let tree = KinematicTree::new(description, &options)?;
        Ok(Self {
            tree,
            symmetry: Some(symmetry),
        })
    }

    /// The robot's name from its description.
    pub fn name(&self) -> &str {
        &self.tree.description.name
    }

    /// Names of the groups the symmetry file defines.
    pub fn group_keys(&self) -> Vec<String> {
        self.symmetry
            .as_ref()
            .map(|s| s.groups.keys().cloned().collect())
            .unwrap_or_default()
    }

    /// Generates a named group of the symmetry file (`trivial` always works).
    pub fn group(&self, key: &str) -> Result<Group> {
        if key == "trivial" {
            return Ok(Group::trivial(&self.tree));
        }
        let symmetry = self
            .symmetry
            .as_ref()
            .ok_or_else(|| MorphologyError::Symmetry {
                path: self.tree.description.path.clone(),
                element: format!("group \"{key}\""),
                problem: "a group needs a symmetry file; this robot was loaded from a bare URDF"
                    .into(),
            })?;
        let generators = symmetry.group_generators(key)?;
        Group::generate(key, &generators, &self.tree, &symmetry.path)
    }
}
