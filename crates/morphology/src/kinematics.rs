//! Forward kinematics, foot positions and velocities, and centroidal momentum, with the base fixed
//! at the identity (the base frame is the world frame).

use crate::error::{MorphologyError, Result};
use crate::tree::{KinematicTree, Motion};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// Foot positions and velocities in the base frame, one entry per foot.
pub type FootStates = (Vec<Vector3<f64>>, Vec<Vector3<f64>>);

/// Poses and velocities of every body for one state.
#[derive(Debug, Clone)]
pub struct BodyStates {
    /// Pose of each body frame in the base frame.
    pub poses: Vec<Isometry3<f64>>,
    /// Linear velocity of each body frame's origin, base frame.
    pub linear: Vec<Vector3<f64>>,
    /// Angular velocity of each body, base frame.
    pub angular: Vec<Vector3<f64>>,
}

impl KinematicTree {
    fn check_len(&self, v: &[f64]) -> Result<()> {
        if v.len() != self.joints.len() {
            return Err(MorphologyError::StateLength {
                expected: self.joints.len(),
                got: v.len(),
            });
        }
        Ok(())
    }

    /// Forward kinematics of every body for joint positions `q` and velocities `dq` (project order).
    pub fn body_states(&self, q: &[f64], dq: &[f64]) -> Result<BodyStates> {
        self.check_len(q)?;
        self.check_len(dq)?;
        let n = self.bodies.len();
        let mut poses = vec![Isometry3::identity(); n];
        let mut linear = vec![Vector3::zeros(); n];
        let mut angular = vec![Vector3::zeros(); n];
        // Bodies are created parent-first, so a single pass in index order suffices;
        // joint j's child body index is larger than its parent's.
        let mut order: Vec<usize> = (0..self.joints.len()).collect();
        order.sort_by_key(|&j| self.joints[j].child);
        for j in order {
            let joint = &self.joints[j];
            let (p, c) = (joint.parent, joint.child);
            let frame = poses[p] * joint.origin;
            let (motion, axis_world, lin_rate) = match joint.motion {
                Motion::Revolute(axis) => (
                    Isometry3::from_parts(
                        Translation3::identity(),
                        UnitQuaternion::from_axis_angle(&axis, q[j]),
                    ),
                    frame.rotation * axis.into_inner(),
                    false,
                ),
                Motion::Prismatic(axis) => (
                    Isometry3::from_parts(
                        Translation3::from(axis.into_inner() * q[j]),
                        UnitQuaternion::identity(),
                    ),
                    frame.rotation * axis.into_inner(),
                    true,
                ),
            };
            poses[c] = frame * motion;
            let offset = poses[c].translation.vector - poses[p].translation.vector;
            linear[c] = linear[p] + angular[p].cross(&offset);
            angular[c] = angular[p];
            if lin_rate {
                linear[c] += axis_world * dq[j];
            } else {
                angular[c] += axis_world * dq[j];
            }
        }
        Ok(BodyStates {
            poses,
            linear,
            angular,
        })
    }

    /// Foot positions in the base frame, `[n_feet]`, and their velocities.
    pub fn foot_kinematics(&self, q: &[f64], dq: &[f64]) -> Result<FootStates> {
        let s = self.body_states(q, dq)?;
        Ok(self
            .feet
            .iter()
            .map(|f| {
                let pose = s.poses[f.body] * f.pose;
                let p = pose.translation.vector;
                let v = s.linear[f.body]
                    + s.angular[f.body].cross(&(p - s.poses[f.body].translation.vector));
                (p, v)
            })
            .unzip())
    }

    /// Centroidal momentum `[linear(3), angular about the CoM(3)]` with the base fixed at the identity
    /// (the Solo data set's label, docs/reference.md#data-formats), from merged bodies' inertias.
    pub fn centroidal_momentum(&self, q: &[f64], dq: &[f64]) -> Result<[f64; 6]> {
        let s = self.body_states(q, dq)?;
        let mut mass = 0.0;
        let mut com = Vector3::zeros();
        let mut coms = Vec::with_capacity(self.bodies.len());
        for (b, body) in self.bodies.iter().enumerate() {
            let c = (s.poses[b] * body.inertia.com).coords;
            coms.push(c);
            mass += body.inertia.mass;
            com += c * body.inertia.mass;
        }
        if mass > 0.0 {
            com /= mass;
        }
        let mut lin = Vector3::zeros();
        let mut ang = Vector3::zeros();
        for (b, body) in self.bodies.iter().enumerate() {
            let m = body.inertia.mass;
            let v = s.linear[b] + s.angular[b].cross(&(coms[b] - s.poses[b].translation.vector));
            let r = s.poses[b].rotation.to_rotation_matrix();
            let i_world = r.matrix() * body.inertia.inertia * r.matrix().transpose();
            lin += v * m;
            ang += (coms[b] - com).cross(&(v * m)) + i_world * s.angular[b];
        }
        Ok([lin.x, lin.y, lin.z, ang.x, ang.y, ang.z])
    }

    /// Centre of mass of the whole robot in the base frame.
    pub fn center_of_mass(&self, q: &[f64]) -> Result<Point3<f64>> {
        let zeros = vec![0.0; q.len()];
        let s = self.body_states(q, &zeros)?;
        let (m, c) =
            self.bodies
                .iter()
                .enumerate()
                .fold((0.0, Vector3::zeros()), |(m, c), (b, body)| {
                    (
                        m + body.inertia.mass,
                        c + (s.poses[b] * body.inertia.com).coords * body.inertia.mass,
                    )
                });
        Ok(Point3::from(if m > 0.0 { c / m } else { c }))
    }
}
