//! Matching (issue "Matching"): the branch permutation a candidate `R_g` induces, each joint's
//! sign, and how far the images of masses and inertias are from the bodies they land on.
//!
//! Branch `i` goes onto the branch `j` of its structural class whose joint origins, joint axes and
//! foot are the images under `R_g` of branch `i`'s (a branch may go onto itself). A joint's sign
//! follows from how `R_g` maps its axis `a` onto the image joint's axis `a'`: for a revolute joint
//! `R Rot(a, q) R^T = Rot(R a, det(R) q)`, so with `a' = sigma R a` the image angle is
//! `det(R) sigma q` (the pseudo-vector rule, `det(R_g) R_g`); a prismatic joint's translation is a
//! vector, its sign is `sigma`.

use super::geometry::{BodyGeometry, BranchGeometry, RobotGeometry};
use crate::tree::KinematicTree;
use nalgebra::{Matrix3, Vector3};

/// Positions must match to this fraction of the robot's size (joint origins, feet) and unit axes
/// to this distance: about a millimetre on a one-metre robot, the rounding of CAD exports.
/// Published descriptions are exact in their kinematics; their near-symmetries are in masses and
/// inertias, which the momentum defect judges.
pub const KINEMATIC_TOLERANCE: f64 = 1e-3;

/// A difference between a body and the image of its counterpart.
#[derive(Debug, Clone, PartialEq)]
pub struct Mismatch {
    /// The branch (`None`: the base body).
    pub branch: Option<usize>,
    /// The branch it is carried onto.
    pub image: Option<usize>,
    /// What differs, e.g. `body "FL_thigh" mass 1.2 kg, its image's 1 kg`.
    pub what: String,
    /// Relative size of the difference.
    pub relative: f64,
}

/// The outcome of matching one candidate.
#[derive(Debug, Clone)]
pub(crate) enum Matching {
    /// Every branch has an image.
    Matched {
        /// `perm[i] = j`.
        perm: Vec<usize>,
        /// Per branch, per joint.
        signs: Vec<Vec<f64>>,
        /// Inertial differences above round-off, largest first.
        mismatches: Vec<Mismatch>,
    },
    /// Some branch has none; the sentence says which and why.
    Unmatched(String),
}

/// Differences this small are round-off, not worth a line.
const ROUND_OFF: f64 = 1e-9;

/// Matches `r` against the robot.
pub(crate) fn match_candidate(
    r: &Matrix3<f64>,
    geometry: &RobotGeometry,
    tree: &KinematicTree,
) -> Matching {
    let names: Vec<&str> = tree.branches.iter().map(|b| b.name.as_str()).collect();
    let n = geometry.branches.len();
    let mut perm = Vec::with_capacity(n);
    for i in 0..n {
        let best = (0..n)
            .filter(|&j| tree.branches[j].class == tree.branches[i].class)
            .map(|j| {
                let (err, what) = kinematic_error(
                    r,
                    &geometry.branches[i],
                    &geometry.branches[j],
                    geometry.scale,
                );
                (j, err, what)
            })
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match best {
            Some((j, err, _)) if err <= KINEMATIC_TOLERANCE => perm.push(j),
            Some((j, err, what)) => {
                return Matching::Unmatched(format!(
                    "branch {} has no image: the nearest, {}, is off by {err:.3e} at {what} \
                     (kinematic tolerance {KINEMATIC_TOLERANCE:e})",
                    names[i], names[j]
                ))
            }
            None => {
                return Matching::Unmatched(format!("branch {} has no class", names[i]));
            }
        }
    }
    let mut hit: Vec<Option<usize>> = vec![None; n];
    for (i, &j) in perm.iter().enumerate() {
        if let Some(other) = hit[j] {
            return Matching::Unmatched(format!(
                "branches {} and {} both land on {}",
                names[other], names[i], names[j]
            ));
        }
        hit[j] = Some(i);
    }
    let det = r.determinant().signum();
    let signs = perm
        .iter()
        .enumerate()
        .map(|(i, &j)| {
            geometry.branches[i]
                .joints
                .iter()
                .zip(&geometry.branches[j].joints)
                .map(|(a, b)| {
                    let sigma = if b.axis.dot(&(r * a.axis)) >= 0.0 {
                        1.0
                    } else {
                        -1.0
                    };
                    if a.revolute {
                        det * sigma
                    } else {
                        sigma
                    }
                })
                .collect()
        })
        .collect();
    let mut mismatches = Vec::new();
    if let Some(m) = body_mismatch(r, &geometry.base, &geometry.base, geometry.scale) {
        mismatches.push(Mismatch {
            branch: None,
            image: None,
            what: format!("the base body: {}", m.1),
            relative: m.0,
        });
    }
    for (i, &j) in perm.iter().enumerate() {
        let worst = geometry.branches[i]
            .joints
            .iter()
            .zip(&geometry.branches[j].joints)
            .filter_map(|(a, b)| body_mismatch(r, &a.body, &b.body, geometry.scale))
            .max_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((relative, what)) = worst {
            mismatches.push(Mismatch {
                branch: Some(i),
                image: Some(j),
                what: format!("branch {} onto {}: {what}", names[i], names[j]),
                relative,
            });
        }
    }
    mismatches.sort_by(|a, b| b.relative.total_cmp(&a.relative));
    Matching::Matched {
        perm,
        signs,
        mismatches,
    }
}

/// The largest kinematic difference between the image of branch `a` under `r` and branch `b`
/// (positions relative to `scale`, axes up to sign), and where it is.
fn kinematic_error(
    r: &Matrix3<f64>,
    a: &BranchGeometry,
    b: &BranchGeometry,
    scale: f64,
) -> (f64, String) {
    let mut worst = (
        (r * a.foot - b.foot).norm() / scale,
        "the foot position".to_string(),
    );
    for (ja, jb) in a.joints.iter().zip(&b.joints) {
        let pos = (r * ja.position - jb.position).norm() / scale;
        let image = r * ja.axis;
        let axis = (image - jb.axis).norm().min((image + jb.axis).norm());
        let kind = if ja.revolute == jb.revolute {
            0.0
        } else {
            f64::INFINITY
        };
        for (err, what) in [
            (pos, format!("joint {} (origin)", ja.name)),
            (axis, format!("joint {} (axis)", ja.name)),
            (kind, format!("joint {} (type)", ja.name)),
        ] {
            if err > worst.0 {
                worst = (err, what);
            }
        }
    }
    worst
}

/// How far body `b` is from the image of body `a` under `r`: mass relative to the larger, centre
/// of mass relative to the robot's size, inertia relative to the larger (Frobenius norm); `None`
/// below round-off.
fn body_mismatch(
    r: &Matrix3<f64>,
    a: &BodyGeometry,
    b: &BodyGeometry,
    scale: f64,
) -> Option<(f64, String)> {
    let mass = (a.mass - b.mass).abs() / a.mass.max(b.mass).max(f64::MIN_POSITIVE);
    let image_com: Vector3<f64> = r * a.com;
    let com = (image_com - b.com).norm() / scale;
    let image_inertia = r * a.inertia * r.transpose();
    let inertia = (image_inertia - b.inertia).norm()
        / a.inertia
            .norm()
            .max(b.inertia.norm())
            .max(f64::MIN_POSITIVE);
    let onto = if a.name == b.name {
        format!("body \"{}\" and its own image", a.name)
    } else {
        format!("body \"{}\" onto \"{}\"", a.name, b.name)
    };
    let found = [
        (
            mass,
            format!("{onto}: mass {} kg against {} kg", a.mass, b.mass),
        ),
        (
            com,
            format!(
                "{onto}: centre of mass {:.3e} m from the image's (of a robot {scale:.3} m in size)",
                (image_com - b.com).norm()
            ),
        ),
        (inertia, format!("{onto}: inertia differs by {inertia:.3e} (relative)")),
    ];
    found
        .into_iter()
        .filter(|(v, _)| *v > ROUND_OFF)
        .max_by(|a, b| a.0.total_cmp(&b.0))
}
