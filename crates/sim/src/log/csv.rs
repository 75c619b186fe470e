//! The recording as one CSV table: a header row, then a row per sample (`/work/sim-topics.md`):
//! `time`, `q.<JOINT>`..., `dq.<JOINT>`..., `tau.<JOINT>`... (tau_est), `imu_acc.x|y|z`,
//! `imu_omega.x|y|z`, `orientation.x|y|z|w`, `force.<FOOT>.x|y|z` (world frame), `contact.<FOOT>`
//! (0/1). Numbers are written with Rust's `{}` (the shortest text that reads back as the same
//! f64). A name holding a comma, quote or line break is quoted as RFC 4180 says.

use super::check_shapes;
use crate::error::SimError;
use crate::record::Recording;
use mshgnn_data::write_atomic;
use mshgnn_morphology::Robot;
use std::fmt::Write as _;
use std::path::Path;

/// The CSV text of `rec`, joints and feet named as `robot` names them, in robot order.
///
/// # Errors
/// [`SimError::RecordingShape`] for an inconsistent recording.
pub fn csv_bytes(rec: &Recording, robot: &Robot) -> Result<Vec<u8>, SimError> {
    let joints = robot.tree.joint_names();
    let feet = robot.tree.foot_names();
    let (nj, nf) = (joints.len(), feet.len());
    check_shapes(rec, nj, nf)?;
    let mut cols = vec!["time".to_string()];
    for prefix in ["q", "dq", "tau"] {
        cols.extend(joints.iter().map(|j| format!("{prefix}.{j}")));
    }
    for prefix in ["imu_acc", "imu_omega"] {
        cols.extend(["x", "y", "z"].map(|a| format!("{prefix}.{a}")));
    }
    cols.extend(["x", "y", "z", "w"].map(|a| format!("orientation.{a}")));
    for foot in &feet {
        cols.extend(["x", "y", "z"].map(|a| format!("force.{foot}.{a}")));
    }
    cols.extend(feet.iter().map(|f| format!("contact.{f}")));
    let mut out = cols.iter().map(|c| quoted(c)).collect::<Vec<_>>().join(",");
    out.push('\n');
    for k in 0..rec.len() {
        let mut row: Vec<f64> = vec![rec.time[k]];
        row.extend_from_slice(&rec.q[k * nj..(k + 1) * nj]);
        row.extend_from_slice(&rec.dq[k * nj..(k + 1) * nj]);
        row.extend_from_slice(&rec.tau_est[k * nj..(k + 1) * nj]);
        row.extend_from_slice(&rec.imu_acc[3 * k..3 * k + 3]);
        row.extend_from_slice(&rec.imu_omega[3 * k..3 * k + 3]);
        row.extend_from_slice(&rec.base_quat[4 * k..4 * k + 4]);
        row.extend_from_slice(&rec.force[3 * nf * k..3 * nf * (k + 1)]);
        for &c in &rec.contacts[k * nf..(k + 1) * nf] {
            row.push(if c > 0.5 { 1.0 } else { 0.0 });
        }
        for (i, x) in row.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            let _ = write!(out, "{x}");
        }
        out.push('\n');
    }
    Ok(out.into_bytes())
}

/// Writes [`csv_bytes`] to `path` atomically (a temporary name beside it, then a rename).
///
/// # Errors
/// As [`csv_bytes`]; [`SimError::Data`] when the file cannot be written.
pub fn write_csv(path: &Path, rec: &Recording, robot: &Robot) -> Result<(), SimError> {
    let bytes = csv_bytes(rec, robot)?;
    Ok(write_atomic(path, &bytes)?)
}

fn quoted(name: &str) -> String {
    if name.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", name.replace('"', "\"\""))
    } else {
        name.to_string()
    }
}
