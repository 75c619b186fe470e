//! What the simulator records per sample, and writing it as a `.mat` file holding the union of the
//! umich-contact and quadsdk-grf layouts, in the leg order of the robot's real data set.

use crate::error::SimError;
use mshgnn_data::formats::{MatLayout, QUADSDK_GRF, UMICH_CONTACT};
use mshgnn_data::mat_writer::{mat_bytes, MatArray};
use mshgnn_data::write_atomic;
use mshgnn_morphology::Robot;
use std::path::Path;

/// A recorded episode set, every per-joint and per-foot array in ROBOT order (the project's
/// joint and foot order), row-major.
#[derive(Debug, Clone, Default)]
pub struct Recording {
    /// Sample rate (Hz).
    pub rate_hz: f64,
    /// Physics step (s).
    pub dt: f64,
    /// Number of joints.
    pub n_joints: usize,
    /// Number of feet.
    pub n_feet: usize,
    /// Sample times (s), `[N]`.
    pub time: Vec<f64>,
    /// IMU specific force in the base frame (m/s^2), `[N, 3]`.
    pub imu_acc: Vec<f64>,
    /// IMU angular velocity in the base frame (rad/s), `[N, 3]`.
    pub imu_omega: Vec<f64>,
    /// Joint positions, `[N, n_joints]`.
    pub q: Vec<f64>,
    /// Joint velocities, `[N, n_joints]`.
    pub dq: Vec<f64>,
    /// Applied joint torques, `[N, n_joints]`.
    pub tau: Vec<f64>,
    /// Estimated joint torques (`tau` plus the sensor noise, if any), `[N, n_joints]`.
    pub tau_est: Vec<f64>,
    /// Foot positions in the base frame by forward kinematics, `[N, 3 n_feet]`.
    pub p: Vec<f64>,
    /// Foot velocities in the base frame by forward kinematics, `[N, 3 n_feet]`.
    pub v: Vec<f64>,
    /// Contact 0/1 per foot from the contact solver, `[N, n_feet]`.
    pub contacts: Vec<f64>,
    /// Scheduled stance 0/1 per foot, `[N, n_feet]`.
    pub stance: Vec<f64>,
    /// Ground force on each foot, world frame (N), `[N, 3 n_feet]`.
    pub force: Vec<f64>,
    /// Base position (world), `[N, 3]`.
    pub base_pos: Vec<f64>,
    /// Base orientation quaternion `(x, y, z, w)`, base to world, `[N, 4]`.
    pub base_quat: Vec<f64>,
    /// Total mass (kg).
    pub mass: f64,
    /// Number of falls (each reset the episode).
    pub falls: usize,
    /// Fraction of the recorded time that belongs to episodes that ended in a fall.
    pub fallen_fraction: f64,
    /// Physics steps per wall-clock second.
    pub steps_per_second: f64,
    /// Gait cycle period (s), for averaging over whole cycles.
    pub period: f64,
}

/// Averages of a recording over whole gait cycles (see [`Recording::summary`]).
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct Summary {
    /// First and one-past-last sample averaged over.
    pub from: usize,
    /// One past the last sample averaged over.
    pub to: usize,
    /// Mean total vertical ground force over m g.
    pub weight_ratio: f64,
    /// Fraction of samples in contact, per foot (robot foot order).
    pub duty: Vec<f64>,
    /// Fraction of samples scheduled in stance, per foot (robot foot order).
    pub scheduled_duty: Vec<f64>,
    /// Mean forward speed of the base, along its heading (m/s).
    pub speed: f64,
    /// Mean yaw rate (rad/s).
    pub turn: f64,
}

impl Recording {
    /// Averages over the largest whole number of gait cycles that ends at the last sample and
    /// starts no earlier than `skip` seconds in (the start-up transient); all samples after `skip`
    /// if not even one cycle fits.
    pub fn summary(&self, skip: f64) -> Summary {
        let n = self.len();
        let nf = self.n_feet;
        let start = ((skip * self.rate_hz).round() as usize).min(n.saturating_sub(1));
        let per = (self.period * self.rate_hz).round() as usize;
        let avail = n - start;
        let span = if per > 0 && avail >= per {
            avail / per * per
        } else {
            avail
        };
        let from = n - span;
        let mut out = Summary {
            from,
            to: n,
            duty: vec![0.0; nf],
            scheduled_duty: vec![0.0; nf],
            ..Default::default()
        };
        if span == 0 {
            return out;
        }
        let m = span as f64;
        let mut fz = 0.0;
        for r in from..n {
            for f in 0..nf {
                fz += self.force[r * 3 * nf + 3 * f + 2];
                out.duty[f] += self.contacts[r * nf + f] / m;
                out.scheduled_duty[f] += self.stance[r * nf + f] / m;
            }
        }
        let g = crate::world::GRAVITY;
        out.weight_ratio = fz / m / (self.mass * g);
        // Distance along the heading and yaw change, from the base pose.
        let yaw = |r: usize| {
            let o = &self.base_quat[4 * r..4 * r + 4];
            (2.0 * (o[3] * o[2] + o[0] * o[1])).atan2(1.0 - 2.0 * (o[1] * o[1] + o[2] * o[2]))
        };
        let (mut dist, mut dyaw) = (0.0, 0.0);
        for r in from + 1..n {
            let (y0, y1) = (yaw(r - 1), yaw(r));
            let d = [
                self.base_pos[3 * r] - self.base_pos[3 * r - 3],
                self.base_pos[3 * r + 1] - self.base_pos[3 * r - 2],
            ];
            dist += d[0] * y0.cos() + d[1] * y0.sin();
            dyaw += (y1 - y0 + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
                - std::f64::consts::PI;
        }
        let secs = (span.max(2) - 1) as f64 / self.rate_hz;
        out.speed = dist / secs;
        out.turn = dyaw / secs;
        out
    }
}

impl Recording {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
}

/// The real data set whose leg order a robot's recording is written in: quadsdk-grf for `a1`,
/// umich-contact otherwise.
pub fn layout_for(robot: &Robot) -> &'static MatLayout {
    if robot.name().to_ascii_lowercase().contains("a1") {
        &QUADSDK_GRF
    } else {
        &UMICH_CONTACT
    }
}

/// The `.mat` bytes of a recording: `imu_acc, imu_omega, q, qd, tau, tau_est, p, v, contacts, F,
/// r_p, r_o, timestamps`, joint and foot columns in `layout`'s leg order.
///
/// # Errors
/// [`SimError::Data`] when the robot's joints and feet do not fit `layout`'s table.
pub fn recording_mat_bytes(
    rec: &Recording,
    robot: &Robot,
    layout: &MatLayout,
) -> Result<Vec<u8>, SimError> {
    let map = layout.column_map(robot)?;
    let n = rec.len();
    let nj = rec.n_joints;
    let nf = rec.n_feet;
    let joints = |src: &[f64]| -> Vec<f64> {
        let mut out = Vec::with_capacity(n * map.joints.len());
        for r in 0..n {
            for &j in &map.joints {
                out.push(src[r * nj + j]);
            }
        }
        out
    };
    let feet3 = |src: &[f64]| -> Vec<f64> {
        let mut out = Vec::with_capacity(n * 3 * map.feet.len());
        for r in 0..n {
            for &f in &map.feet {
                out.extend_from_slice(&src[r * 3 * nf + 3 * f..r * 3 * nf + 3 * f + 3]);
            }
        }
        out
    };
    let feet1 = |src: &[f64]| -> Vec<f64> {
        let mut out = Vec::with_capacity(n * map.feet.len());
        for r in 0..n {
            for &f in &map.feet {
                out.push(src[r * nf + f]);
            }
        }
        out
    };
    let q = joints(&rec.q);
    let qd = joints(&rec.dq);
    let tau = joints(&rec.tau);
    let tau_est = joints(&rec.tau_est);
    let p = feet3(&rec.p);
    let v = feet3(&rec.v);
    let contacts = feet1(&rec.contacts);
    let force = feet3(&rec.force);
    let stamps: Vec<f64> = rec.time.iter().flat_map(|&t| [t, t, t]).collect();
    let jw = map.joints.len();
    let fw = map.feet.len();
    let arrays = [
        MatArray::double("imu_acc", n, 3, &rec.imu_acc),
        MatArray::double("imu_omega", n, 3, &rec.imu_omega),
        MatArray::double("q", n, jw, &q),
        MatArray::double("qd", n, jw, &qd),
        MatArray::double("tau", n, jw, &tau),
        MatArray::double("tau_est", n, jw, &tau_est),
        MatArray::double("p", n, 3 * fw, &p),
        MatArray::double("v", n, 3 * fw, &v),
        MatArray::double("contacts", n, fw, &contacts),
        MatArray::double("F", n, 3 * fw, &force),
        MatArray::double("r_p", n, 3, &rec.base_pos),
        MatArray::double("r_o", n, 4, &rec.base_quat),
        MatArray::double("timestamps", n, 3, &stamps),
    ];
    Ok(mat_bytes(&arrays)?)
}

/// Writes a recording as a `.mat` file, atomically (a temporary name in the same folder, then a
/// rename), in the leg order of the robot's data set.
///
/// # Errors
/// [`SimError::Data`]: the layout does not fit the robot, or the file could not be written.
pub fn write_recording(path: &Path, rec: &Recording, robot: &Robot) -> Result<(), SimError> {
    let bytes = recording_mat_bytes(rec, robot, layout_for(robot))?;
    Ok(write_atomic(path, &bytes)?)
}
