//! The robot as a rapier3d reduced-coordinate multibody: a free-floating base, one revolute joint
//! per actuated joint (with the URDF limits), the merged bodies' masses and inertias from the
//! morphology crate, a sphere per foot, a box for the trunk, flat ground or a heightfield
//! ([`crate::terrain`]), gravity -Z.
//!
//! rapier works in `f32` glam types; everything here converts at the boundary and hands out
//! nalgebra `f64` values.

use crate::error::SimError;
use crate::terrain::{HeightMap, ROUGH_CELL};
use ::nalgebra::{Isometry3, Matrix3, Quaternion, Translation3, UnitQuaternion, Vector3};
use mshgnn_morphology::{KinematicTree, Motion};
use rapier3d::prelude::*;

/// Gravity, world frame (z up).
pub const GRAVITY: f64 = 9.81;
/// Foot sphere radius (m).
pub const FOOT_RADIUS: f64 = 0.02;

/// Options of the physical world.
#[derive(Debug, Clone)]
pub struct WorldOptions {
    /// Rough ground (a rapier heightfield of this map), or `None` for the flat ground plane.
    pub terrain: Option<HeightMap>,
    /// Physics step (s).
    pub dt: f64,
    /// Coulomb friction coefficient of ground and feet.
    pub friction: f64,
    /// Reflected rotor inertia added to every joint (kg m^2).
    pub armature: f64,
}

/// One foot's contact this step.
#[derive(Debug, Clone, Copy, Default)]
pub struct FootContact {
    /// In contact: the solver applied a normal impulse this step, or a contact point lies within
    /// 1 mm of the ground.
    pub touching: bool,
    /// Force of the ground on the foot, world frame (N): normal and friction impulses over `dt`.
    pub force: Vector3<f64>,
}

/// The simulated robot and ground.
pub struct SimWorld {
    world: PhysicsWorld,
    dt: f64,
    body_handles: Vec<RigidBodyHandle>,
    joint_handles: Vec<MultibodyJointHandle>,
    foot_colliders: Vec<ColliderHandle>,
    joint_axes: Vec<Vector3<f64>>,
    armature: f64,
}

impl std::fmt::Debug for SimWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SimWorld")
            .field("dt", &self.dt)
            .field("bodies", &self.body_handles.len())
            .finish()
    }
}

fn v3(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

fn nv(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x as f64, v.y as f64, v.z as f64)
}

fn pose(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        v3(&iso.translation.vector),
        Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize(),
    )
}

fn iso(p: &Pose) -> Isometry3<f64> {
    let r = p.rotation;
    Isometry3::from_parts(
        Translation3::from(nv(p.translation)),
        UnitQuaternion::from_quaternion(Quaternion::new(
            r.w as f64, r.x as f64, r.y as f64, r.z as f64,
        )),
    )
}

/// The error of a multibody joint handle that rapier does not know.
fn no_multibody() -> SimError {
    SimError::Multibody {
        part: "multibody".into(),
        problem: "not in the world".into(),
    }
}

/// A rotation taking the x axis onto `axis`.
fn x_to(axis: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}

impl SimWorld {
    /// Builds the world with the base at `base_pose` and the joints at `q0` (project order).
    pub fn new(
        tree: &KinematicTree,
        base_pose: &Isometry3<f64>,
        q0: &[f64],
        options: &WorldOptions,
    ) -> Result<Self, SimError> {
        if q0.len() != tree.joints.len() {
            return Err(SimError::InitialPosture {
                values: q0.len(),
                joints: tree.joints.len(),
            });
        }
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -GRAVITY as f32);
        world.integration_parameters.dt = options.dt as f32;
        let mu = options.friction as f32;

        if let Some(map) = &options.terrain {
            // parry's heightfield is y-up: rows advance along local z, columns along local x. A
            // quarter turn about x maps local (x, h, z) to world (x, -z, h).
            let cells = map.cells();
            let side = 2.0 * map.half_extent;
            let step = side / cells as f64;
            let k = cells + 1;
            let mut heights = Vec::with_capacity(k * k);
            for j in 0..k {
                for i in 0..k {
                    // column-major: index i + j * nrows; row i is local z = world -y.
                    let x = -map.half_extent + j as f64 * step;
                    let y = map.half_extent - i as f64 * step;
                    heights.push(map.height(x, y) as f32);
                }
            }
            debug_assert!((step - ROUGH_CELL).abs() < 0.5 * ROUGH_CELL);
            let field = ColliderBuilder::heightfield(
                rapier3d::parry::utils::Array2::new(k, k, heights),
                Vector::new(side as f32, 1.0, side as f32),
            )
            .rotation(Vector::new(std::f32::consts::FRAC_PI_2, 0.0, 0.0))
            .friction(mu);
            let ground = world.insert_body(RigidBodyBuilder::fixed());
            world
                .colliders
                .insert_with_parent(field, ground, &mut world.bodies);
        } else {
            // Ground: a fixed box whose top face is z = 0.
            let ground = world
                .insert_body(RigidBodyBuilder::fixed().translation(Vector::new(0.0, 0.0, -0.5)));
            world.colliders.insert_with_parent(
                ColliderBuilder::cuboid(100.0, 100.0, 0.5).friction(mu),
                ground,
                &mut world.bodies,
            );
        }

        // Bodies at their forward-kinematics poses.
        let zeros = vec![0.0; q0.len()];
        let states = tree
            .body_states(q0, &zeros)
            .map_err(SimError::kinematics("forward kinematics"))?;
        let mut body_handles = Vec::with_capacity(tree.bodies.len());
        for (b, body) in tree.bodies.iter().enumerate() {
            let world_pose = base_pose * states.poses[b];
            let inertia = &body.inertia;
            let mass = inertia.mass.max(1e-3);
            let i = inertia.inertia + Matrix3::identity() * 1e-7;
            let mat = Matrix::from_cols(
                Vector::new(i[(0, 0)] as f32, i[(1, 0)] as f32, i[(2, 0)] as f32),
                Vector::new(i[(0, 1)] as f32, i[(1, 1)] as f32, i[(2, 1)] as f32),
                Vector::new(i[(0, 2)] as f32, i[(1, 2)] as f32, i[(2, 2)] as f32),
            );
            let mprops =
                MassProperties::with_inertia_matrix(v3(&inertia.com.coords), mass as f32, mat);
            let rb = RigidBodyBuilder::dynamic()
                .pose(pose(&world_pose))
                .additional_mass_properties(mprops)
                .can_sleep(false)
                .linear_damping(0.0)
                .angular_damping(0.0);
            body_handles.push(world.insert_body(rb));
        }

        // Trunk box from the extent of the hips.
        let (mut hx, mut hy) = (0.05_f64, 0.05_f64);
        for j in tree.joints.iter().filter(|j| j.parent == 0) {
            hx = hx.max(j.origin.translation.vector.x.abs());
            hy = hy.max(j.origin.translation.vector.y.abs() * 0.8);
        }
        world.colliders.insert_with_parent(
            ColliderBuilder::cuboid(hx as f32, hy as f32, 0.05)
                .density(0.0)
                .friction(mu),
            body_handles[0],
            &mut world.bodies,
        );
        let mut foot_colliders = Vec::new();
        for foot in &tree.feet {
            let c = ColliderBuilder::ball(FOOT_RADIUS as f32)
                .position(pose(&foot.pose))
                .density(0.0)
                .friction(mu);
            foot_colliders.push(world.colliders.insert_with_parent(
                c,
                body_handles[foot.body],
                &mut world.bodies,
            ));
        }

        // Joints, parents first.
        let mut order: Vec<usize> = (0..tree.joints.len()).collect();
        order.sort_by_key(|&j| tree.joints[j].child);
        let mut joint_handles = vec![None; tree.joints.len()];
        let mut joint_axes = vec![Vector3::z(); tree.joints.len()];
        for j in order {
            let joint = &tree.joints[j];
            let Motion::Revolute(axis) = joint.motion else {
                return Err(SimError::UnsupportedJoint {
                    joint: joint.name.clone(),
                });
            };
            joint_axes[j] = axis.into_inner();
            let align = x_to(&axis);
            let frame1 = joint.origin * Isometry3::from_parts(Translation3::identity(), align);
            let frame2 = Isometry3::from_parts(Translation3::identity(), align);
            let mut builder = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
                .local_frame1(pose(&frame1))
                .local_frame2(pose(&frame2))
                .contacts_enabled(false);
            let l = joint.limits;
            if l.lower.is_finite() && l.upper.is_finite() && l.lower < l.upper {
                builder = builder.limits(JointAxis::AngX, [l.lower as f32, l.upper as f32]);
            }
            let h = world
                .multibody_joints
                .insert(
                    body_handles[joint.parent],
                    body_handles[joint.child],
                    builder,
                    true,
                )
                .ok_or_else(|| SimError::Multibody {
                    part: format!("joint {}", joint.name),
                    problem: "rapier refused the multibody joint".into(),
                })?;
            joint_handles[j] = Some(h);
        }
        let joint_handles: Vec<MultibodyJointHandle> = joint_handles
            .into_iter()
            .map(|h| h.expect("every joint inserted"))
            .collect();

        let mut sim = Self {
            world,
            dt: options.dt,
            body_handles,
            joint_handles,
            foot_colliders,
            joint_axes,
            armature: options.armature,
        };
        sim.set_joint_positions(q0)?;
        Ok(sim)
    }

    fn set_joint_positions(&mut self, q0: &[f64]) -> Result<(), SimError> {
        let n = self.joint_handles.len();
        let first = self.joint_handles[0];
        {
            let (mb, _) = self
                .world
                .multibody_joints
                .get_mut(first)
                .ok_or_else(no_multibody)?;
            mb.forward_kinematics(&self.world.bodies, true);
            if mb.ndofs() != 6 + n {
                return Err(SimError::Multibody {
                    part: "multibody".into(),
                    problem: format!("{} degrees of freedom, expected {}", mb.ndofs(), 6 + n),
                });
            }
        }
        let ids: Vec<usize> = self
            .joint_handles
            .iter()
            .map(|&h| {
                let (mb, link) = self.world.multibody_joints.get(h).expect("joint");
                mb.link(link).expect("link").assembly_id()
            })
            .collect();
        let (mb, _) = self
            .world
            .multibody_joints
            .get_mut(first)
            .ok_or_else(no_multibody)?;
        let mut disp = vec![0.0f32; 6 + n];
        for (j, &id) in ids.iter().enumerate() {
            disp[id] = q0[j] as f32;
        }
        mb.apply_displacements(&disp);
        mb.forward_kinematics(&self.world.bodies, false);
        mb.update_rigid_bodies(&mut self.world.bodies, true);
        for d in mb.damping_mut().iter_mut() {
            *d = 0.0;
        }
        let arm = self.armature as f32;
        let armature = mb.armature_mut();
        for &id in &ids {
            armature[id] = arm;
        }
        Ok(())
    }

    /// Physics step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Joint positions and velocities, project order.
    pub fn joint_state(&self) -> (Vec<f64>, Vec<f64>) {
        let mut q = Vec::with_capacity(self.joint_handles.len());
        let mut dq = Vec::with_capacity(self.joint_handles.len());
        for &h in &self.joint_handles {
            let (mb, link) = self.world.multibody_joints.get(h).expect("joint");
            let l = mb.link(link).expect("link");
            q.push(l.joint().coords()[3] as f64);
            dq.push(mb.generalized_velocity()[l.assembly_id()] as f64);
        }
        (q, dq)
    }

    /// Base pose (world), velocity of the base frame origin (world) and angular velocity (world).
    pub fn base_state(&self) -> (Isometry3<f64>, Vector3<f64>, Vector3<f64>) {
        let rb = &self.world.bodies[self.body_handles[0]];
        let p = iso(rb.position());
        let w = nv(rb.angvel());
        let com = nv(rb.center_of_mass());
        let v = nv(rb.linvel()) + w.cross(&(p.translation.vector - com));
        (p, v, w)
    }

    /// Pose of every tree body (world).
    pub fn body_poses(&self) -> Vec<Isometry3<f64>> {
        self.body_handles
            .iter()
            .map(|&h| iso(self.world.bodies[h].position()))
            .collect()
    }

    /// Applies joint torques (project order) for the next step: `+tau` about the joint axis on the
    /// child body, `-tau` on the parent.
    pub fn set_torques(&mut self, tree: &KinematicTree, tau: &[f64]) {
        for &h in &self.body_handles {
            if let Some(rb) = self.world.bodies.get_mut(h) {
                rb.reset_torques(false);
                rb.reset_forces(false);
            }
        }
        let poses = self.body_poses();
        for (j, joint) in tree.joints.iter().enumerate() {
            let axis = poses[joint.child].rotation * self.joint_axes[j];
            let t = v3(&(axis * tau[j]));
            self.world.bodies[self.body_handles[joint.child]].add_torque(t, true);
            self.world.bodies[self.body_handles[joint.parent]].add_torque(-t, true);
        }
    }

    /// Advances one step.
    pub fn step(&mut self) {
        self.world.step();
    }

    /// Contacts of each foot with the ground after the last step, foot order.
    pub fn foot_contacts(&self) -> Vec<FootContact> {
        let dt = self.dt;
        self.foot_colliders
            .iter()
            .map(|&fc| {
                let mut out = FootContact::default();
                for pair in self.world.narrow_phase.contact_pairs_with(fc) {
                    let PairContacts::Rigid(rigid) = &pair.contacts else {
                        continue;
                    };
                    let sign = if pair.collider1 == fc { 1.0 } else { -1.0 };
                    for m in rigid.solver_manifolds() {
                        let dir1 = -nv(m.data.normal);
                        for pt in &m.points {
                            let d = &pt.data;
                            if (pt.dist as f64) <= 1e-3 || d.impulse > 0.0 {
                                out.touching = true;
                            }
                            let w = nv(d.warmstart_tangent_world);
                            let (wx, wy) = (
                                d.warmstart_tangent_impulse.x as f64,
                                d.warmstart_tangent_impulse.y as f64,
                            );
                            let (tx, ty) = (d.tangent_impulse.x as f64, d.tangent_impulse.y as f64);
                            let w2 = wx * wx + wy * wy;
                            let friction = if w2 > 1e-20 {
                                let t1 = (w * wx - dir1.cross(&w) * wy) / w2;
                                t1 * tx + dir1.cross(&t1) * ty
                            } else {
                                Vector3::zeros()
                            };
                            out.force += (dir1 * d.impulse as f64 + friction) * (sign / dt);
                        }
                    }
                }
                out
            })
            .collect()
    }
}
