//! A physics simulator for legged robots (rapier3d reduced-coordinate multibodies): stand, walk,
//! trot, pace, bound and pronk on flat or rough ground, recording what the real data sets of the
//! MS-HGNN experiments hold (IMU, joints, torques, feet, contacts and ground reaction forces),
//! optionally with sensor noise, and writing it in their `.mat` layouts (the tables of
//! [`mshgnn_data::formats`]), so that simulated sequences go through the same readers as real ones,
//! or as a robot log (ROS 1 bag, MCAP or CSV, [`log`]) for any robot.
//! `datasets/README.md` describes what it models and the shipped samples it made.
//!
//! It is a library of its own so that the physics (and its large rapier dependency) stays out of
//! the model and the data crates, and speaks in its own types: a run is described by
//! [`SimOptions`] (with [`Gait`] and [`Terrain`] enums), and every failure is a [`SimError`] that
//! names the field, joint or computation it is about. Turning command-line flags into options is
//! the trainer's job.
//!
//! - [`world`]: robot -> rapier3d multibody, ground, contact forces;
//! - [`controller`]: leg IK, joint PD with stance feed-forward and attitude feedback, foot targets;
//! - [`gait`]: gait timing, per-leg phase offsets and swing trajectories;
//! - [`terrain`]: flat ground or a seeded rough heightfield;
//! - [`noise`]: the optional sensor noise and its levels;
//! - [`record`]: the recording and its `.mat` layout;
//! - [`log`]: the recording as a bag, MCAP or CSV log in standard ROS messages;
//! - [`error`]: the one error type, [`SimError`].

pub mod controller;
pub mod error;
pub mod gait;
pub mod log;
pub mod noise;
pub mod record;
pub mod terrain;
pub mod world;

pub use controller::{BaseMotion, ControlParams, Controller};
pub use error::SimError;
pub use gait::{Gait, GaitTiming, GAITS};
pub use log::{
    write_bag, write_csv, write_mcap, write_mcap_with, write_output, write_output_with,
    OutputFormat, OUTPUT_FORMATS,
};
pub use noise::SensorNoise;
pub use record::{layout_for, recording_mat_bytes, write_recording, Recording, Summary};
pub use terrain::{HeightMap, Terrain, TERRAINS};
pub use world::{SimWorld, WorldOptions};

use mshgnn_morphology::Robot;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// Physics step (s): 1 kHz, recorded every step at 1000 Hz or every second step at 500 Hz.
pub const PHYSICS_DT: f64 = 0.001;

/// Attitude gains per kg of robot: mass scales the body inertia, so the attitude loop keeps about
/// the same bandwidth (~15 rad/s) on the 9 kg Mini-Cheetah and the 12 kg A1.
const ATT_KP: f64 = 6.0;
const ATT_KD: f64 = 0.4;

/// What to simulate. [`simulate`] checks the numeric fields ([`SimOptions::validate`]).
#[derive(Debug, Clone, Copy)]
pub struct SimOptions {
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
    /// Ground shape.
    pub terrain: Terrain,
    /// Gait phase at `t = 0` (cycles). The sagittal mirror image of a trot, pace or walk is the
    /// same gait half a cycle later (left and right legs swap phases), so a mirrored run needs
    /// `phase = 0.5`; bound, pronk and stand are their own mirror images.
    pub phase: f64,
    /// Amplitude of the seeded initial yaw jitter (rad); zero for runs that must start exactly
    /// (mirror checks).
    pub yaw_jitter: f64,
    /// Whether to add sensor noise to the recorded sensor channels ([`noise`]).
    pub noise: bool,
    /// Seed of the initial-state jitter, the rough terrain and the noise (same seed, same
    /// recording).
    pub seed: u64,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            gait: Gait::Stand,
            seconds: 1.0,
            speed: 0.0,
            turn: 0.0,
            friction: 0.8,
            terrain: Terrain::Flat,
            noise: false,
            phase: 0.0,
            yaw_jitter: 0.02,
            seed: 0,
        }
    }
}

impl SimOptions {
    /// Longest run [`simulate`] accepts (s).
    pub const MAX_SECONDS: f64 = 3600.0;
    /// Largest speed and turn-rate command magnitude (m/s, rad/s).
    pub const MAX_COMMAND: f64 = 3.0;

    /// Checks the numeric fields: `seconds` and `friction` finite and positive, `seconds` at most
    /// [`MAX_SECONDS`](Self::MAX_SECONDS), `speed` and `turn` finite and within
    /// +-[`MAX_COMMAND`](Self::MAX_COMMAND), `phase` and `yaw_jitter` finite.
    ///
    /// # Errors
    /// [`SimError::InvalidOption`] naming the first field that fails, in that order.
    pub fn validate(&self) -> Result<(), SimError> {
        let invalid = |field, value, reason| {
            Err(SimError::InvalidOption {
                field,
                value,
                reason,
            })
        };
        if !(self.seconds.is_finite() && self.seconds > 0.0) {
            return invalid("seconds", self.seconds, "must be positive");
        }
        if !(self.friction.is_finite() && self.friction > 0.0) {
            return invalid("friction", self.friction, "must be positive");
        }
        if !(self.speed.is_finite() && self.speed.abs() <= Self::MAX_COMMAND) {
            return invalid("speed", self.speed, "must be within [-3, 3] m/s");
        }
        if !(self.turn.is_finite() && self.turn.abs() <= Self::MAX_COMMAND) {
            return invalid("turn", self.turn, "must be within [-3, 3] rad/s");
        }
        if self.seconds > Self::MAX_SECONDS {
            return invalid("seconds", self.seconds, "at most 3600");
        }
        if !self.phase.is_finite() {
            return invalid("phase", self.phase, "must be finite");
        }
        if !self.yaw_jitter.is_finite() {
            return invalid("yaw_jitter", self.yaw_jitter, "must be finite");
        }
        Ok(())
    }
}

/// Sample rate of a robot's real data set: 500 Hz for `a1`, 1000 Hz otherwise.
pub fn rate_for(robot: &Robot) -> f64 {
    layout_for(robot).rate_hz
}

/// Default controller gains and commands for `config`.
pub fn control_params(config: &SimOptions, mass: f64) -> ControlParams {
    ControlParams {
        attitude_kp: ATT_KP * mass,
        attitude_kd: ATT_KD * mass,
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
    config: &SimOptions,
    terrain: &Option<HeightMap>,
    rng: &mut ChaCha8Rng,
) -> Result<SimWorld, SimError> {
    let tree = &robot.tree;
    // Drawn even when the amplitude is zero, so the stream (and the episodes after a fall) do not
    // depend on it.
    let yaw = rng.gen_range(-1.0..1.0) * config.yaw_jitter;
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
            terrain: terrain.clone(),
        },
    )
}

/// Simulates `config` on `robot` and records it at the robot's data-set rate.
///
/// # Errors
/// [`SimError::InvalidOption`] for an option out of range (checked before anything runs);
/// [`SimError::Kinematics`] or [`SimError::Multibody`] when the robot cannot be simulated.
pub fn simulate(robot: &Robot, config: &SimOptions) -> Result<Recording, SimError> {
    let tree = &robot.tree;
    config.validate()?;
    // The map reaches past where the commanded motion could take the robot (with margin for
    // speed overshoot); walking off it would count as a fall.
    let terrain = match config.terrain {
        Terrain::Flat => None,
        Terrain::Rough => Some(HeightMap::rough(
            config.seed,
            (1.5 * config.speed.abs() * config.seconds + 3.0).min(60.0),
        )),
    };
    let mut noise = config.noise.then(|| SensorNoise::new(config.seed));
    let rate = rate_for(robot);
    let every = ((1.0 / rate) / PHYSICS_DT).round().max(1.0) as usize;
    let steps = (config.seconds / PHYSICS_DT).round() as usize;
    if steps < every {
        return Err(SimError::InvalidOption {
            field: "seconds",
            value: config.seconds,
            reason: "shorter than one sample period of the robot's data rate: nothing to record",
        });
    }
    // The run itself fits any robot the controller can stand up; whether the output can hold it
    // (the `.mat` table) is the writer's check (`OutputFormat::check_robot`), made before the run.
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let params = control_params(config, tree.total_mass());
    let mut controller = Controller::new(tree, config.gait, config.gait.timing(), params)?;
    controller.phase = config.phase;
    let fresh = controller.clone();
    let mut sim = new_episode(robot, &controller, config, &terrain, &mut rng)?;
    let nj = tree.joints.len();
    let nf = tree.feet.len();
    let mut rec = Recording {
        rate_hz: rate,
        dt: PHYSICS_DT,
        n_joints: nj,
        n_feet: nf,
        mass: tree.total_mass(),
        period: controller.timing.period,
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
        let (pose, v, w) = sim.base_state();
        let base = BaseMotion {
            orientation: pose.rotation,
            velocity: v,
            angular: w,
        };
        let cmd = controller.command(tree, episode_t, &q, &dq, &base)?;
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
            let mut acc = [f.x, f.y, f.z];
            let mut gyro = [omega.x, omega.y, omega.z];
            let (mut q, mut dq) = (q, dq);
            let mut tau_est = cmd.tau.clone();
            if let Some(n) = noise.as_mut() {
                n.add(&mut acc, noise::SIGMA_ACC);
                n.add(&mut gyro, noise::SIGMA_GYRO);
                n.add(&mut q, noise::SIGMA_Q);
                n.add(&mut dq, noise::SIGMA_DQ);
                n.add(&mut tau_est, noise::SIGMA_TAU_EST);
            }
            rec.imu_acc.extend_from_slice(&acc);
            rec.imu_omega.extend_from_slice(&gyro);
            rec.q.extend_from_slice(&q);
            rec.dq.extend_from_slice(&dq);
            rec.tau.extend_from_slice(&cmd.tau);
            rec.tau_est.extend_from_slice(&tau_est);
            let (fp, fv) = tree
                .foot_kinematics(&q, &dq)
                .map_err(SimError::kinematics("foot kinematics"))?;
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
            sim = new_episode(robot, &controller, config, &terrain, &mut rng)?;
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
