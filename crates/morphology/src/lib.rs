//! Robot morphology for MS-HGNN: URDF -> kinematic tree -> branches -> symmetry group ->
//! representations, and the kinematics (forward kinematics, centroidal momentum) that check a
//! description against its symmetry file.
//!
//! This is the paper's Methodology step 1: determine the morphological symmetry group and the
//! kinematic branches. Plain Rust on nalgebra; no tensors here.

mod defect;
mod description;
pub mod detect;
mod error;
mod group;
mod inertia;
mod input;
mod kinematics;
pub mod limits;
mod representation;
mod robot;
mod sampling;
mod symmetry_file;
mod tree;
mod xml_depth;

pub use defect::symmetry_defect;
pub use description::{Description, Joint, JointId, JointKind, Limits, Link, LinkId};
pub use error::{MorphologyError, Result};
pub use group::{Action, Element, Group, MAX_ORDER};
pub use inertia::{check_inertia, Inertia, InertiaDefect};
pub use kinematics::{BodyStates, FootStates};
pub use representation::Representation;
pub use robot::Robot;
pub use symmetry_file::{BranchEntry, GeneratorEntry, SymmetryFile};
pub use tree::{ActuatedJoint, Body, BodyId, Branch, Foot, KinematicTree, Motion, TreeOptions};
