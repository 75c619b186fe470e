//! The robot's geometry at the zero configuration in the base frame: what a candidate isometry
//! `R_g` must carry branch onto branch (joint positions and axes, feet, body masses, centres of
//! mass and inertias). At `q = 0` these determine the whole motion: if `R_g` maps branch `i`'s
//! joints, axes and bodies onto branch `j`'s, then for every `q` the configuration `rho_Q(g) q`
//! of the robot is the image of `q` under `R_g` (docs/architecture.md, "The construction").

use crate::error::Result;
use crate::tree::{KinematicTree, Motion};
use nalgebra::{Matrix3, Vector3};

/// One actuated joint at `q = 0`, base frame.
#[derive(Debug, Clone)]
pub(crate) struct JointGeometry {
    /// Joint name.
    pub name: String,
    /// Origin of the joint frame (a point on the axis).
    pub position: Vector3<f64>,
    /// Unit axis.
    pub axis: Vector3<f64>,
    /// Revolute (a pseudo-vector rule for its sign) or prismatic (a vector rule).
    pub revolute: bool,
    /// The body this joint moves.
    pub body: BodyGeometry,
}

/// One rigid body at `q = 0`, base frame.
#[derive(Debug, Clone)]
pub(crate) struct BodyGeometry {
    /// Name of the link whose frame is the body frame.
    pub name: String,
    /// Mass in kg.
    pub mass: f64,
    /// Centre of mass.
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, base-frame axes.
    pub inertia: Matrix3<f64>,
}

/// One branch at `q = 0`.
#[derive(Debug, Clone)]
pub(crate) struct BranchGeometry {
    /// Joints, base to foot.
    pub joints: Vec<JointGeometry>,
    /// Foot frame origin.
    pub foot: Vector3<f64>,
}

/// The whole robot at `q = 0`.
#[derive(Debug, Clone)]
pub(crate) struct RobotGeometry {
    /// The base body.
    pub base: BodyGeometry,
    /// Branches, in tree order.
    pub branches: Vec<BranchGeometry>,
    /// Length scale for relative position errors: the largest distance of a joint, foot or
    /// centre of mass from the base frame's origin.
    pub scale: f64,
}

impl RobotGeometry {
    /// The geometry of `tree` at `q = 0`.
    pub fn of(tree: &KinematicTree) -> Result<Self> {
        let zeros = vec![0.0; tree.joints.len()];
        let states = tree.body_states(&zeros, &zeros)?;
        let body = |b: usize| {
            let pose = states.poses[b];
            let inertia = &tree.bodies[b].inertia;
            let r = pose.rotation.to_rotation_matrix();
            BodyGeometry {
                name: tree.description.links[tree.bodies[b].frame_link]
                    .name
                    .clone(),
                mass: inertia.mass,
                com: (pose * inertia.com).coords,
                inertia: r.matrix() * inertia.inertia * r.matrix().transpose(),
            }
        };
        let branches: Vec<BranchGeometry> = tree
            .branches
            .iter()
            .map(|branch| {
                let joints = branch
                    .joints
                    .iter()
                    .map(|&j| {
                        let joint = &tree.joints[j];
                        let frame = states.poses[joint.parent] * joint.origin;
                        let (axis, revolute) = match joint.motion {
                            Motion::Revolute(a) => (a.into_inner(), true),
                            Motion::Prismatic(a) => (a.into_inner(), false),
                        };
                        JointGeometry {
                            name: joint.name.clone(),
                            position: frame.translation.vector,
                            axis: frame.rotation * axis,
                            revolute,
                            body: body(joint.child),
                        }
                    })
                    .collect();
                let foot = &tree.feet[branch.foot];
                BranchGeometry {
                    joints,
                    foot: (states.poses[foot.body] * foot.pose).translation.vector,
                }
            })
            .collect();
        let scale = branches
            .iter()
            .flat_map(|b| {
                b.joints
                    .iter()
                    .flat_map(|j| [j.position.norm(), j.body.com.norm()])
                    .chain([b.foot.norm()])
            })
            .fold(0.0_f64, f64::max);
        Ok(Self {
            base: body(0),
            branches,
            scale: if scale > 0.0 { scale } else { 1.0 },
        })
    }

    /// The first joint's position of each branch: where the branches leave the base.
    pub fn hips(&self) -> Vec<Vector3<f64>> {
        self.branches
            .iter()
            .map(|b| b.joints.first().map(|j| j.position).unwrap_or(b.foot))
            .collect()
    }
}
