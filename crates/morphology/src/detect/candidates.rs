//! Candidate isometries of the base frame (issue "Candidates"): reflections through planes that
//! contain the base frame's origin, rotations about axes through it by `2 pi / n`, rotoreflections
//! and the inversion. `R_g` acts linearly on base-frame vectors, so every candidate fixes the
//! origin; a base whose centre of mass lies off a plane shows in the momentum defect.
//!
//! Axes come from the data as well as from the URDF: the base frame's axes, the principal axes of
//! the base body's inertia, the normal of the plane through the hips, and the directions that swap
//! or fix hips. A robot whose base frame is turned against its symmetry planes is still found.

use super::geometry::RobotGeometry;
use nalgebra::{Matrix3, Rotation3, SymmetricEigen, Unit, Vector3};
use std::f64::consts::PI;

/// What kind of isometry a candidate is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IsometryKind {
    /// `I - 2 n n^T`: the reflection through the plane with unit normal `normal`.
    Reflection {
        /// Unit normal of the mirror plane (base frame).
        normal: Vector3<f64>,
    },
    /// The rotation by `2 pi / order` about `axis` (right-handed).
    Rotation {
        /// Unit axis (base frame).
        axis: Vector3<f64>,
        /// `n` in `2 pi / n`.
        order: usize,
    },
    /// The rotation by `2 pi / order` about `axis` followed by the reflection through the plane
    /// normal to it.
    RotoReflection {
        /// Unit axis (base frame).
        axis: Vector3<f64>,
        /// `n` in `2 pi / n`.
        order: usize,
    },
    /// `-I`, the point reflection through the base frame's origin.
    Inversion,
}

/// One candidate `R_g` and where its axis came from.
#[derive(Debug, Clone)]
pub struct Candidate {
    /// The isometry.
    pub kind: IsometryKind,
    /// `R_g` on base-frame vectors.
    pub rotation: Matrix3<f64>,
    /// The data each axis came from, e.g. `base frame y axis`, `hips FL and FR`.
    pub sources: Vec<String>,
}

/// Two matrices closer than this (largest entry) are the same candidate.
const SAME_MATRIX: f64 = 1e-9;

/// Entries this close to `0, +-1/2, +-sqrt(2)/2, +-sqrt(3)/2, +-1` are written as that value, so
/// the axis-aligned candidates of a symmetric description are exact and the file reads cleanly.
const SNAP: f64 = 1e-12;

/// The candidates for a robot (`names`: its branches, in order) whose largest class of isomorphic branches has `max_class`
/// branches: rotations and rotoreflections of order `n` permute branches in cycles of `n` (or fix
/// those on the axis), so `n` runs from 2 to `max_class`.
pub(crate) fn candidates(
    geometry: &RobotGeometry,
    names: &[String],
    max_class: usize,
) -> Vec<Candidate> {
    let mut axes: Vec<(Vector3<f64>, String)> = Vec::new();
    for (k, name) in ["x", "y", "z"].iter().enumerate() {
        add_axis(
            &mut axes,
            Vector3::ith(k, 1.0),
            format!("base frame {name} axis"),
        );
    }
    let base = &geometry.base.inertia;
    if base.abs().max() > 0.0 {
        let eigen = SymmetricEigen::new(*base);
        for k in 0..3 {
            add_axis(
                &mut axes,
                eigen.eigenvectors.column(k).into_owned(),
                format!(
                    "principal axis of the base inertia ({:.4e} kg m^2)",
                    eigen.eigenvalues[k]
                ),
            );
        }
    }
    let hips = geometry.hips();
    let hip_normal = plane_normal(&hips);
    if let Some(n) = hip_normal {
        add_axis(&mut axes, n, "normal of the hips' plane".into());
    }
    let mut normals = axes.clone();
    for i in 0..hips.len() {
        for j in i + 1..hips.len() {
            add_axis(
                &mut normals,
                hips[i] - hips[j],
                format!(
                    "hips {} and {} (the plane between them)",
                    names[i], names[j]
                ),
            );
        }
        if let Some(n) = hip_normal {
            add_axis(
                &mut normals,
                n.cross(&hips[i]),
                format!(
                    "hip {} (the plane through it and the hips' normal)",
                    names[i]
                ),
            );
        }
    }

    let mut out: Vec<Candidate> = Vec::new();
    for (normal, source) in &normals {
        let r = Matrix3::identity() - 2.0 * normal * normal.transpose();
        push(
            &mut out,
            IsometryKind::Reflection { normal: *normal },
            r,
            source,
        );
    }
    for order in 2..=max_class.max(2) {
        for (axis, source) in &axes {
            let rot = rotation(axis, order);
            push(
                &mut out,
                IsometryKind::Rotation { axis: *axis, order },
                rot,
                source,
            );
        }
    }
    for order in 3..=max_class {
        for (axis, source) in &axes {
            let mirror = Matrix3::identity() - 2.0 * axis * axis.transpose();
            let r = mirror * rotation(axis, order);
            push(
                &mut out,
                IsometryKind::RotoReflection { axis: *axis, order },
                r,
                source,
            );
        }
    }
    push(
        &mut out,
        IsometryKind::Inversion,
        -Matrix3::identity(),
        "the base frame's origin",
    );
    out
}

/// The rotation by `2 pi / order` about `axis`.
fn rotation(axis: &Vector3<f64>, order: usize) -> Matrix3<f64> {
    Rotation3::from_axis_angle(&Unit::new_normalize(*axis), 2.0 * PI / order as f64).into_inner()
}

/// Adds a unit axis, merged with an existing one that is parallel up to sign; the sign is chosen
/// so that the largest component is positive (a rotation's direction is then reproducible).
fn add_axis(axes: &mut Vec<(Vector3<f64>, String)>, v: Vector3<f64>, source: String) {
    let norm = v.norm();
    if !norm.is_finite() || norm < 1e-12 {
        return;
    }
    let mut a = snap_vector(v / norm);
    let k = a.iamax();
    if a[k] < 0.0 {
        a = -a;
    }
    if let Some((_, s)) = axes
        .iter_mut()
        .find(|(b, _)| (a - b).abs().max() < SAME_MATRIX)
    {
        s.push_str("; ");
        s.push_str(&source);
    } else {
        axes.push((a, source));
    }
}

/// Adds a candidate, merged with an earlier one of the same matrix.
fn push(out: &mut Vec<Candidate>, kind: IsometryKind, r: Matrix3<f64>, source: &str) {
    let r = r.map(snap);
    if (r - Matrix3::identity()).abs().max() < SAME_MATRIX {
        return;
    }
    match out
        .iter_mut()
        .find(|c| (c.rotation - r).abs().max() < SAME_MATRIX)
    {
        Some(c) => c.sources.push(source.to_string()),
        None => out.push(Candidate {
            kind,
            rotation: r,
            sources: vec![source.to_string()],
        }),
    }
}

/// The normal of the best-fitting plane through the points (their covariance's least
/// eigenvector), when there are at least three and they span more than a line.
fn plane_normal(points: &[Vector3<f64>]) -> Option<Vector3<f64>> {
    if points.len() < 3 {
        return None;
    }
    let mean = points.iter().sum::<Vector3<f64>>() / points.len() as f64;
    let cov = points
        .iter()
        .map(|p| (p - mean) * (p - mean).transpose())
        .sum::<Matrix3<f64>>();
    let eigen = SymmetricEigen::new(cov);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
    // A line of hips (all in a row) has no plane.
    if eigen.eigenvalues[order[1]] <= 1e-12 * eigen.eigenvalues[order[2]].max(f64::MIN_POSITIVE) {
        return None;
    }
    Some(eigen.eigenvectors.column(order[0]).into_owned())
}

fn snap_vector(v: Vector3<f64>) -> Vector3<f64> {
    v.map(snap)
}

/// `v`, or the nearby special value it is within [`SNAP`] of.
pub(crate) fn snap(v: f64) -> f64 {
    const SPECIAL: [f64; 5] = [
        0.0,
        0.5,
        std::f64::consts::FRAC_1_SQRT_2,
        0.866_025_403_784_438_6,
        1.0,
    ];
    for s in SPECIAL {
        if (v - s).abs() < SNAP {
            return s;
        }
        if (v + s).abs() < SNAP {
            return -s;
        }
    }
    v
}
