//! A physics simulator for the legged robots (rapier3d multibodies): standing and trotting on
//! flat ground, recording what the real data sets hold (IMU, joints, torques, feet, contacts and
//! ground reaction forces) so that simulated sequences go through the same readers.
//!
//! - [`world`]: robot -> rapier3d multibody, ground, contact forces;
//! - [`controller`]: leg IK, joint PD with stance feed-forward, foot targets;
//! - [`gait`]: gait timing and swing trajectories;
//! - [`record`]: the recording and its `.mat` layout.

pub mod controller;
pub mod gait;
pub mod record;
pub mod world;

pub use controller::{ControlParams, Controller};
pub use gait::{Gait, GaitTiming};
pub use record::{layout_for, recording_mat_bytes, write_recording, Recording};
pub use world::{SimWorld, WorldOptions};

use anyhow::Result;
use mshgnn_morphology::Robot;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// Physics step (s): 1 kHz, recorded every step at 1000 Hz or every second step at 500 Hz.
pub const PHYSICS_DT: f64 = 0.001;

/// What to simulate.
#[derive(Debug, Clone, Copy)]
pub struct SimConfig {
    /// Gait.
    pub gait: Gait,
    /// Simulated time (s).
    pub seconds: f64,
    /// Forward speed command (m/s).
    pub speed: f64,
    /// Turn rate command (rad/s).
    pub turn: f64,
    /// Ground friction coefficient.
    pub friction: f64,
    /// Seed of the initial-state jitter (same seed, same recording).
    pub seed: u64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            gait: Gait::Stand,
            seconds: 1.0,
            speed: 0.0,
            turn: 0.0,
            friction: 0.8,
            seed: 0,
        }
    }
}

/// Sample rate of a robot's real data set: 500 Hz for `a1`, 1000 Hz otherwise.
pub fn rate_for(robot: &Robot) -> f64 {
    layout_for(robot).rate_hz
}

/// Default controller gains and commands for `config`.
pub fn control_params(config: &SimConfig) -> ControlParams {
    ControlParams {
        kp: 60.0,
        kd: 1.5,
        speed: config.speed,
        turn: config.turn,
        raibert: 0.03,
    }
}

fn new_episode(
    robot: &Robot,
    controller: &Controller,
    config: &SimConfig,
    rng: &mut ChaCha8Rng,
) -> Result<SimWorld> {
    let tree = &robot.tree;
    let yaw = rng.gen_range(-0.02..0.02);
    let z = controller.height + world::FOOT_RADIUS + 0.002;
    let base = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, z),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
    );
    SimWorld::new(
        tree,
        &base,
        &controller.stand_q(),
        &WorldOptions {
            dt: PHYSICS_DT,
            friction: config.friction,
            armature: 0.01,
        },
    )
}

/// Simulates `config` on `robot` and records it at the robot's data-set rate.
pub fn simulate(robot: &Robot, config: &SimConfig) -> Result<Recording> {
    let tree = &robot.tree;
    if !(config.seconds.is_finite() && config.seconds > 0.0) {
        anyhow::bail!("--seconds {}: must be positive", config.seconds);
    }
    if !(config.friction.is_finite() && config.friction > 0.0) {
        anyhow::bail!("--friction {}: must be positive", config.friction);
    }
    let rate = rate_for(robot);
    let every = ((1.0 / rate) / PHYSICS_DT).round().max(1.0) as usize;
    let steps = (config.seconds / PHYSICS_DT).round() as usize;
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let params = control_params(config);
    let mut controller = Controller::new(tree, config.gait, GaitTiming::default(), params)?;
    let fresh = controller.clone();
    let mut sim = new_episode(robot, &controller, config, &mut rng)?;
    let nj = tree.joints.len();
    let nf = tree.feet.len();
    let mut rec = Recording {
        rate_hz: rate,
        dt: PHYSICS_DT,
        n_joints: nj,
        n_feet: nf,
        mass: tree.total_mass(),
        ..Default::default()
    };
    let g = Vector3::new(0.0, 0.0, -world::GRAVITY);
    let mut episode_t = 0.0;
    let mut episode_start_sample = 0usize;
    let mut fallen_samples = 0usize;
    // Velocity at the last sample, and contacts accumulated since: a sample holds the mean
    // acceleration and the mean ground force over its period (the impulses of every physics step),
    // and a foot counts as in contact if it was at any step of the period.
    let (_, mut v_prev, _) = sim.base_state();
    let mut acc_force = vec![Vector3::zeros(); nf];
    let mut acc_touch = vec![false; nf];
    let started = Instant::now();
    for step in 0..steps {
        let (q, dq) = sim.joint_state();
        let (pose, v, _) = sim.base_state();
        let cmd = controller.command(tree, episode_t, &q, &dq, &pose.rotation, &v)?;
        sim.set_torques(tree, &cmd.tau);
        sim.step();
        episode_t += PHYSICS_DT;
        let (q, dq) = sim.joint_state();
        let (pose, v, w) = sim.base_state();
        for (f, c) in sim.foot_contacts().iter().enumerate() {
            acc_force[f] += c.force / every as f64;
            acc_touch[f] |= c.touching;
        }
        if (step + 1) % every == 0 {
            let acc = (v - v_prev) / (every as f64 * PHYSICS_DT);
            v_prev = v;
            let r_inv = pose.rotation.inverse();
            let f = r_inv * (acc - g);
            let omega = r_inv * w;
            rec.time.push(rec.time.len() as f64 / rate);
            rec.imu_acc.extend_from_slice(&[f.x, f.y, f.z]);
            rec.imu_omega
                .extend_from_slice(&[omega.x, omega.y, omega.z]);
            rec.q.extend_from_slice(&q);
            rec.dq.extend_from_slice(&dq);
            rec.tau.extend_from_slice(&cmd.tau);
            let (fp, fv) = tree.foot_kinematics(&q, &dq)?;
            for k in 0..nf {
                rec.p.extend_from_slice(&[fp[k].x, fp[k].y, fp[k].z]);
                rec.v.extend_from_slice(&[fv[k].x, fv[k].y, fv[k].z]);
            }
            for f in 0..nf {
                let c = acc_force[f];
                rec.contacts.push(if acc_touch[f] { 1.0 } else { 0.0 });
                rec.force.extend_from_slice(&[c.x, c.y, c.z]);
                let stance = tree
                    .branches
                    .iter()
                    .position(|b| b.foot == f)
                    .map(|b| cmd.stance[b])
                    .unwrap_or(true);
                rec.stance.push(if stance { 1.0 } else { 0.0 });
            }
            let t = pose.translation.vector;
            rec.base_pos.extend_from_slice(&[t.x, t.y, t.z]);
            let qq = pose.rotation.quaternion();
            rec.base_quat.extend_from_slice(&[qq.i, qq.j, qq.k, qq.w]);
            acc_force.iter_mut().for_each(|f| *f = Vector3::zeros());
            acc_touch.iter_mut().for_each(|t| *t = false);
        }
        // Fall: base too low or tilted by more than 45 degrees.
        let up = pose.rotation * Vector3::z();
        let fallen = pose.translation.vector.z < 0.4 * controller.height
            || up.z < std::f64::consts::FRAC_1_SQRT_2;
        if fallen {
            rec.falls += 1;
            fallen_samples += rec.len() - episode_start_sample;
            episode_start_sample = rec.len();
            controller = fresh.clone();
            sim = new_episode(robot, &controller, config, &mut rng)?;
            episode_t = 0.0;
            v_prev = sim.base_state().1;
            acc_force.iter_mut().for_each(|f| *f = Vector3::zeros());
            acc_touch.iter_mut().for_each(|t| *t = false);
        }
    }
    let elapsed = started.elapsed().as_secs_f64();
    rec.steps_per_second = if elapsed > 0.0 {
        steps as f64 / elapsed
    } else {
        0.0
    };
    rec.fallen_fraction = if rec.is_empty() {
        0.0
    } else {
        fallen_samples as f64 / rec.len() as f64
    };
    Ok(rec)
}
