//! `mshgnn.Robot`: a robot's kinematic tree, branches and symmetry groups, as `mshgnn robot`
//! describes them.

use crate::errors::trainer_error;
use crate::json::to_python;
use mshgnn_trainer::commands::robot::describe;
use mshgnn_trainer::robots::{load_robot, shipped_robots};
use pyo3::prelude::*;
use std::path::PathBuf;

/// A robot: a name under `configs/robots/` or a path to a `symmetry.toml`, optionally with
/// another URDF in place of its own (as `mshgnn robot --robot R --urdf F`).
#[pyclass(module = "mshgnn", name = "Robot")]
pub struct Robot {
    inner: mshgnn_morphology::Robot,
}

#[pymethods]
impl Robot {
    #[new]
    #[pyo3(signature = (robot, urdf = None))]
    fn new(robot: &str, urdf: Option<PathBuf>) -> PyResult<Self> {
        load_robot(robot, urdf.as_deref())
            .map(|inner| Self { inner })
            .map_err(|e| trainer_error(&e))
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name().to_string()
    }

    /// The actuated joints in the robot's order (the order of `q.*` columns).
    #[getter]
    fn joints(&self) -> Vec<String> {
        self.inner
            .tree
            .joint_names()
            .iter()
            .map(|s| s.to_string())
            .collect()
    }

    /// The feet in the robot's order.
    #[getter]
    fn feet(&self) -> Vec<String> {
        self.inner
            .tree
            .foot_names()
            .iter()
            .map(|s| s.to_string())
            .collect()
    }

    /// The keys of the symmetry groups its file declares (`c2`, `k4`, ...).
    #[getter]
    fn groups(&self) -> Vec<String> {
        self.inner.group_keys()
    }

    /// `mshgnn robot --json`'s object: tree, branches, total mass and, with `group`, the group's
    /// elements, Cayley table, branch orbits and symmetry defect.
    #[pyo3(signature = (group = None))]
    fn describe<'py>(&self, py: Python<'py>, group: Option<&str>) -> PyResult<Bound<'py, PyAny>> {
        let group = group
            .map(|g| self.inner.group(g))
            .transpose()
            .map_err(|e| trainer_error(&anyhow::Error::from(e)))?;
        let report = describe(&self.inner, group.as_ref()).map_err(|e| trainer_error(&e))?;
        to_python(py, &report)
    }

    /// One group: `key`, `name`, `order`, `elements`, `generators`, `cayley`, `branch_orbits`.
    fn group<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        self.describe(py, Some(key))?.get_item("group")
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot({:?}, joints={}, feet={}, groups={:?})",
            self.inner.name(),
            self.inner.tree.joint_names().len(),
            self.inner.tree.foot_names().len(),
            self.inner.group_keys()
        )
    }
}

/// The robots shipped under `configs/robots/`.
#[pyfunction]
pub fn robots() -> Vec<String> {
    shipped_robots()
}
