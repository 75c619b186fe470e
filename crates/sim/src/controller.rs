//! Joint-space control: leg inverse kinematics, joint PD toward targets with a stance-force
//! feed-forward, torque-limited by the URDF effort; foot targets for standing and trotting
//! (Raibert-style foot placement from the velocity error).

use crate::error::SimError;
use crate::gait::{swing_point, Gait, GaitTiming, LegPhase};
use crate::world::GRAVITY;
use mshgnn_morphology::{KinematicTree, Motion};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Torque limit used where the URDF gives none (N m).
const DEFAULT_EFFORT: f64 = 30.0;

/// Foot positions and per-foot 3x3 leg Jacobians, branch order.
pub type LegJacobians = (Vec<Vector3<f64>>, Vec<Matrix3<f64>>);

/// Foot positions (base frame) and, per foot, the 3x3 Jacobian of the foot position with respect to
/// its branch's joints (base frame), at `q`.
pub fn leg_jacobians(tree: &KinematicTree, q: &[f64]) -> Result<LegJacobians, SimError> {
    let zeros = vec![0.0; q.len()];
    let s = tree
        .body_states(q, &zeros)
        .map_err(SimError::kinematics("forward kinematics"))?;
    let mut feet = Vec::with_capacity(tree.branches.len());
    let mut jacs = Vec::with_capacity(tree.branches.len());
    for branch in &tree.branches {
        let foot = &tree.feet[branch.foot];
        let p = (s.poses[foot.body] * foot.pose).translation.vector;
        let mut jm = Matrix3::zeros();
        for (k, &j) in branch.joints.iter().take(3).enumerate() {
            let joint = &tree.joints[j];
            let frame = s.poses[joint.parent] * joint.origin;
            let col = match joint.motion {
                Motion::Revolute(axis) => {
                    let a = frame.rotation * axis.into_inner();
                    a.cross(&(p - frame.translation.vector))
                }
                Motion::Prismatic(axis) => frame.rotation * axis.into_inner(),
            };
            jm.set_column(k, &col);
        }
        feet.push(p);
        jacs.push(jm);
    }
    Ok((feet, jacs))
}

/// Damped Gauss-Newton leg inverse kinematics: moves `q` (all legs at once) toward base-frame foot
/// `targets`, within the joint limits; returns the largest remaining foot error (m).
pub fn solve_ik(
    tree: &KinematicTree,
    q: &mut [f64],
    targets: &[Vector3<f64>],
    iterations: usize,
) -> Result<f64, SimError> {
    let mut err = f64::INFINITY;
    for _ in 0..iterations {
        let (feet, jacs) = leg_jacobians(tree, q)?;
        err = 0.0;
        for (b, branch) in tree.branches.iter().enumerate() {
            let e = targets[b] - feet[b];
            err = f64::max(err, e.norm());
            let j = jacs[b];
            let jtj = j.transpose() * j + Matrix3::identity() * 1e-6;
            let step = jtj
                .lu()
                .solve(&(j.transpose() * e))
                .unwrap_or_else(Vector3::zeros);
            for (k, &ji) in branch.joints.iter().take(3).enumerate() {
                let l = tree.joints[ji].limits;
                let mut v = q[ji] + step[k].clamp(-0.5, 0.5);
                if l.lower.is_finite() && l.upper.is_finite() && l.lower < l.upper {
                    v = v.clamp(l.lower, l.upper);
                }
                q[ji] = v;
            }
        }
    }
    Ok(err)
}

/// Controller gains and commands.
#[derive(Debug, Clone, Copy)]
pub struct ControlParams {
    /// Joint stiffness (N m / rad).
    pub kp: f64,
    /// Joint damping (N m s / rad).
    pub kd: f64,
    /// Forward speed command (m/s, base heading frame).
    pub speed: f64,
    /// Turn rate command (rad/s).
    pub turn: f64,
    /// Raibert gain on the velocity error (s).
    pub raibert: f64,
    /// Attitude stiffness (N m / rad) of the roll / pitch moment.
    pub attitude_kp: f64,
    /// Attitude damping (N m s / rad).
    pub attitude_kd: f64,
}

/// Gait controller: stance feet move against the commanded body velocity, swing feet follow
/// [`swing_point`] to a Raibert-style touchdown point.
#[derive(Debug, Clone)]
pub struct Controller {
    /// Gait.
    pub gait: Gait,
    /// Gait timing (trot).
    pub timing: GaitTiming,
    /// Gains and commands.
    pub params: ControlParams,
    /// Nominal foot positions in the base frame (under the hips, at the stand height).
    pub nominal: Vec<Vector3<f64>>,
    /// Stand height of the foot centres below the base origin (m).
    pub height: f64,
    /// Total robot mass (kg).
    pub mass: f64,
    /// Gait phase at `t = 0` (cycles), added to every leg's offset.
    pub phase: f64,
    offsets: Vec<f64>,
    effort: Vec<f64>,
    q_des: Vec<f64>,
    swing_start: Vec<Option<[f64; 2]>>,
}

/// The base's measured motion (world frame).
#[derive(Debug, Clone, Copy)]
pub struct BaseMotion {
    /// Orientation, base to world.
    pub orientation: UnitQuaternion<f64>,
    /// Velocity of the base frame origin.
    pub velocity: Vector3<f64>,
    /// Angular velocity.
    pub angular: Vector3<f64>,
}

/// One control step's outputs.
#[derive(Debug, Clone)]
pub struct Command {
    /// Joint torques to apply (project order).
    pub tau: Vec<f64>,
    /// Whether each foot is scheduled in stance.
    pub stance: Vec<bool>,
}

/// Vertical stance-foot loads that carry `weight` and apply the roll / pitch `moment` (world x, y)
/// about the centre of mass: the regularised least-squares solution of `sum f = W`,
/// `sum f r_i x e_z = M` (feet `r_i` relative to the CoM, world axes), clamped at zero and rescaled to
/// sum to `W`. Where the stance feet cannot
/// balance the moment (a pair on one axle in a bound), the residual moment is the pitch the gait
/// is known for; an equal split would leave the PD loop to correct an off-centre CoM (the
/// legs' mass sits behind the hips with knees backward), so feet behind the CoM were pressed
/// into the ground and touched down early.
pub fn stance_loads(
    feet: &[Vector3<f64>],
    stance: &[bool],
    weight: f64,
    moment: [f64; 2],
) -> Vec<f64> {
    let n = feet.len();
    let mut out = vec![0.0; n];
    let on: Vec<usize> = (0..n).filter(|&i| stance[i]).collect();
    if on.is_empty() {
        return out;
    }
    // A vertical force f at r gives the moment (r_y f, -r_x f, 0): rows A = [1; y; -x],
    // b = (W, M_x, M_y); f = A^T (A A^T + eps I)^-1 b.
    let mut aat = Matrix3::identity() * 1e-6;
    for &i in &on {
        let a = Vector3::new(1.0, feet[i].y, -feet[i].x);
        aat += a * a.transpose();
    }
    let lam = aat
        .lu()
        .solve(&Vector3::new(weight, moment[0], moment[1]))
        .unwrap_or_else(Vector3::zeros);
    let mut total = 0.0;
    for &i in &on {
        let f = (lam.x + lam.y * feet[i].y - lam.z * feet[i].x).max(0.0);
        out[i] = f;
        total += f;
    }
    for &i in &on {
        out[i] = if total > 0.0 {
            out[i] * weight / total
        } else {
            weight / on.len() as f64
        };
    }
    out
}

/// Knee-backward initial guesses and IK for the nominal stance.
pub fn stand_posture(tree: &KinematicTree, targets: &[Vector3<f64>]) -> Result<Vec<f64>, SimError> {
    let n = tree.joints.len();
    let mut best: Option<(f64, Vec<f64>)> = None;
    for sign in [1.0, -1.0] {
        let mut q = vec![0.0; n];
        for branch in &tree.branches {
            if branch.joints.len() >= 3 {
                q[branch.joints[1]] = -0.7 * sign;
                q[branch.joints[2]] = 1.4 * sign;
            }
        }
        let err = solve_ik(tree, &mut q, targets, 40)?;
        // Prefer knees behind the hip (both shipped quadrupeds).
        let zeros = vec![0.0; n];
        let s = tree
            .body_states(&q, &zeros)
            .map_err(SimError::kinematics("forward kinematics"))?;
        let mut back = 0.0;
        for branch in &tree.branches {
            if branch.joints.len() >= 3 {
                let hip = &tree.joints[branch.joints[1]];
                let knee = &tree.joints[branch.joints[2]];
                let hx = (s.poses[hip.parent] * hip.origin).translation.vector.x;
                let kx = (s.poses[knee.parent] * knee.origin).translation.vector.x;
                if kx > hx {
                    back += 1.0;
                }
            }
        }
        let score = err + back;
        if best.as_ref().map(|(b, _)| score < *b).unwrap_or(true) {
            best = Some((score, q));
        }
    }
    Ok(best.map(|(_, q)| q).unwrap_or_else(|| vec![0.0; n]))
}

impl Controller {
    /// A controller for `tree`; the nominal feet are the q = 0 feet raised to `height_ratio` of
    /// the straight-leg length.
    pub fn new(
        tree: &KinematicTree,
        gait: Gait,
        timing: GaitTiming,
        params: ControlParams,
    ) -> Result<Self, SimError> {
        let n = tree.joints.len();
        let (p0, _) = tree
            .foot_kinematics(&vec![0.0; n], &vec![0.0; n])
            .map_err(SimError::kinematics("foot kinematics"))?;
        let reach = p0.iter().map(|p| -p.z).sum::<f64>() / p0.len() as f64;
        let height = 0.72 * reach;
        let nominal: Vec<Vector3<f64>> =
            p0.iter().map(|p| Vector3::new(p.x, p.y, -height)).collect();
        let q_des = stand_posture(tree, &nominal)?;
        // Front / rear and left / right from where the feet stand (gait module docs).
        let offsets = nominal
            .iter()
            .map(|n| gait.offset(n.x > 0.0, n.y > 0.0))
            .collect();
        let effort = tree
            .joints
            .iter()
            .map(|j| {
                if j.limits.effort.is_finite() && j.limits.effort > 0.0 {
                    j.limits.effort
                } else {
                    DEFAULT_EFFORT
                }
            })
            .collect();
        Ok(Self {
            gait,
            timing,
            params,
            nominal,
            height,
            mass: tree.total_mass(),
            phase: 0.0,
            offsets,
            effort,
            q_des,
            swing_start: vec![None; tree.branches.len()],
        })
    }

    /// The joint posture of the nominal stance.
    pub fn stand_q(&self) -> Vec<f64> {
        self.q_des.clone()
    }

    /// The scheduled phase of every foot at time `t`.
    pub fn phases(&self, t: f64) -> Vec<LegPhase> {
        if !self.gait.moves() {
            return vec![LegPhase::Stance(0.5); self.nominal.len()];
        }
        self.offsets
            .iter()
            .map(|&o| self.timing.phase(t, o + self.phase))
            .collect()
    }

    /// Joint torques at time `t` from the measured state: joint `q`, `dq` and the base's motion.
    pub fn command(
        &mut self,
        tree: &KinematicTree,
        t: f64,
        q: &[f64],
        dq: &[f64],
        base: &BaseMotion,
    ) -> Result<Command, SimError> {
        let BaseMotion {
            orientation,
            velocity: base_velocity,
            angular: base_angular,
        } = base;
        let phases = self.phases(t);
        let (_, _, yaw) = orientation.euler_angles();
        let heading = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
        // Roll-pitch part: base = heading * tilt.
        let tilt = heading.inverse() * orientation;
        let v_h = heading.inverse() * base_velocity;
        let p = self.params;
        let st = self.timing.stance_time();
        let sw = self.timing.swing_time();
        let mut targets_h = Vec::with_capacity(self.nominal.len());
        let mut vel_h = Vec::with_capacity(self.nominal.len());
        let mut stance = Vec::with_capacity(self.nominal.len());
        for (i, n) in self.nominal.iter().enumerate() {
            // Commanded foot velocity over the ground, heading frame.
            let v_cmd = Vector3::new(p.speed - p.turn * n.y, p.turn * n.x, 0.0);
            match phases[i] {
                LegPhase::Stance(s) => {
                    self.swing_start[i] = None;
                    let d = v_cmd * ((0.5 - s) * st);
                    targets_h.push(Vector3::new(n.x + d.x, n.y + d.y, n.z));
                    vel_h.push(-v_cmd);
                    stance.push(true);
                }
                LegPhase::Swing(s) => {
                    let start = *self.swing_start[i]
                        .get_or_insert([n.x - 0.5 * st * v_cmd.x, n.y - 0.5 * st * v_cmd.y]);
                    let err = Vector3::new(v_h.x, v_h.y, 0.0) - v_cmd;
                    let end = [
                        n.x + 0.5 * st * v_cmd.x + p.raibert * err.x,
                        n.y + 0.5 * st * v_cmd.y + p.raibert * err.y,
                    ];
                    let (pt, vt) = swing_point(start, end, self.timing.lift, s, sw);
                    targets_h.push(Vector3::new(pt[0], pt[1], n.z + pt[2]));
                    vel_h.push(Vector3::new(vt[0], vt[1], vt[2]));
                    stance.push(false);
                }
            }
        }
        // Targets are held in the base frame: the legs then fix the base attitude relative to the
        // ground (targets in a level frame would leave the pitch neutrally stable); the tilt only
        // rotates the commanded foot velocities.
        let targets = targets_h;
        let vels: Vec<Vector3<f64>> = vel_h.iter().map(|x| tilt.inverse() * x).collect();
        solve_ik(tree, &mut self.q_des, &targets, 2)?;
        let (_, jacs) = leg_jacobians(tree, &self.q_des)?;
        let (_, jacs_now) = leg_jacobians(tree, q)?;
        let (feet_now, _) = leg_jacobians(tree, q)?;
        let com = tree
            .center_of_mass(q)
            .map_err(SimError::kinematics("centre of mass"))?
            .coords;
        // Attitude feedback (the legs' own PD holds the posture only softly): a roll / pitch moment
        // from a PD on the tilt, realised by shifting the vertical loads between stance feet.
        let att = heading * tilt.scaled_axis();
        let moment = -(att * p.attitude_kp + base_angular * p.attitude_kd);
        let loads = stance_loads(
            &feet_now
                .iter()
                .map(|p| orientation * (p - com))
                .collect::<Vec<_>>(),
            &stance,
            self.mass * GRAVITY,
            [moment.x, moment.y],
        );
        let mut tau = vec![0.0; q.len()];
        for (b, branch) in tree.branches.iter().enumerate() {
            let dq_des = jacs[b].lu().solve(&vels[b]).unwrap_or_else(Vector3::zeros);
            let ff = if stance[b] {
                let f_base = orientation.inverse() * Vector3::new(0.0, 0.0, loads[b]);
                -(jacs_now[b].transpose() * f_base)
            } else {
                Vector3::zeros()
            };
            for (k, &j) in branch.joints.iter().take(3).enumerate() {
                let t = p.kp * (self.q_des[j] - q[j]) + p.kd * (dq_des[k] - dq[j]) + ff[k];
                tau[j] = t.clamp(-self.effort[j], self.effort[j]);
            }
        }
        Ok(Command { tau, stance })
    }
}
