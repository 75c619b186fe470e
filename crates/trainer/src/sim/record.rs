//! What the simulator records per sample, and writing it as a `.mat` file holding the union of the
//! umich-contact and quadsdk-grf layouts, in the leg order of the robot's real data set.

use crate::data::formats::{MatLayout, QUADSDK_GRF, UMICH_CONTACT};
use crate::data::mat_writer::{mat_bytes, MatArray};
use anyhow::Result;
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
pub fn recording_mat_bytes(rec: &Recording, robot: &Robot, layout: &MatLayout) -> Result<Vec<u8>> {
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
        MatArray::double("tau_est", n, jw, &tau),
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

/// Writes a recording as a `.mat` file, atomically, in the leg order of the robot's data set.
pub fn write_recording(path: &Path, rec: &Recording, robot: &Robot) -> Result<()> {
    let bytes = recording_mat_bytes(rec, robot, layout_for(robot))?;
    crate::output::write_atomic(path, &bytes)
}
