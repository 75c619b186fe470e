//! Names and words for detected symmetries: what an `R_g` is geometrically (a reflection, a
//! rotation of order n, ...), the generator name that says so (`gs` for the sagittal reflection,
//! `gt` for the transversal one, `r3z` for a third of a turn about z) and a sentence on what it does
//! to the branches ("swaps left and right: FL <-> FR, RL <-> RR").

use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// What an orthogonal matrix is, geometrically.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// The identity.
    Identity,
    /// Reflection through the plane normal to `normal`.
    Reflection {
        /// Unit normal.
        normal: Vector3<f64>,
    },
    /// Rotation by `angle` (radians, in (0, pi]) about `axis`.
    Rotation {
        /// Unit axis (its direction makes the angle positive).
        axis: Vector3<f64>,
        /// Angle in radians.
        angle: f64,
    },
    /// Reflection through the plane normal to `axis` after a rotation by `angle` about it.
    RotoReflection {
        /// Unit axis.
        axis: Vector3<f64>,
        /// Angle in radians.
        angle: f64,
    },
    /// `-I`.
    Inversion,
}

const EPS: f64 = 1e-9;

/// The shape of an orthogonal `r`.
pub fn shape(r: &Matrix3<f64>) -> Shape {
    if r.determinant() > 0.0 {
        match rotation_of(r) {
            None => Shape::Identity,
            Some((axis, angle)) => Shape::Rotation { axis, angle },
        }
    } else {
        // -R is a proper rotation by phi; -Rot(a, phi) is the mirror normal to a after Rot(a, phi + pi).
        match rotation_of(&-r) {
            None => Shape::Inversion,
            Some((axis, phi)) if (phi - PI).abs() < 1e-7 => Shape::Reflection { normal: axis },
            // phi + pi about a is pi - phi about -a, in (0, pi); the mirror plane is the same.
            Some((axis, phi)) => Shape::RotoReflection {
                axis: -axis,
                angle: PI - phi,
            },
        }
    }
}

/// Axis and angle in (0, pi] of a proper rotation; `None` for the identity.
fn rotation_of(r: &Matrix3<f64>) -> Option<(Vector3<f64>, f64)> {
    let cos = ((r.trace() - 1.0) / 2.0).clamp(-1.0, 1.0);
    let angle = cos.acos();
    if angle < 1e-9 {
        return None;
    }
    let skew = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    let axis = if skew.norm() > 1e-6 {
        skew.normalize()
    } else {
        // A half turn: R + I = 2 a a^T; its largest column is along a.
        let s = (r + Matrix3::identity()) / 2.0;
        let k = (0..3)
            .max_by(|&a, &b| s[(a, a)].total_cmp(&s[(b, b)]))
            .unwrap_or(0);
        let mut a = s.column(k).into_owned().normalize();
        let big = a.iamax();
        if a[big] < 0.0 {
            a = -a;
        }
        a
    };
    Some((axis, angle))
}

/// `x`, `y` or `z` when `v` is that base axis up to sign.
fn axis_letter(v: &Vector3<f64>) -> Option<&'static str> {
    ["x", "y", "z"]
        .into_iter()
        .enumerate()
        .find(|(k, _)| (v.abs() - Vector3::ith(*k, 1.0)).abs().max() < EPS)
        .map(|(_, l)| l)
}

/// `n` when `angle` is `2 pi / n` for a whole `n`.
fn turn_order(angle: f64) -> Option<usize> {
    let n = 2.0 * PI / angle;
    let rounded = n.round();
    ((n - rounded).abs() < 1e-6 && rounded >= 1.0).then_some(rounded as usize)
}

fn axis_words(v: &Vector3<f64>) -> String {
    match axis_letter(v) {
        Some(l) => format!("the base {l} axis"),
        None => format!("the axis ({:.4}, {:.4}, {:.4})", v.x, v.y, v.z),
    }
}

/// The generator name for a shape: `gs` (mirror normal to y: sagittal), `gt` (normal to x:
/// transversal), `gz` (normal to z), `m` (another mirror), `r{n}{axis}` (rotation by 2 pi / n),
/// `s{n}{axis}` (rotoreflection), `inv` (inversion). The caller makes names unique.
pub fn generator_name(shape: &Shape) -> String {
    match shape {
        Shape::Identity => "e".into(),
        Shape::Reflection { normal } => match axis_letter(normal) {
            Some("y") => "gs".into(),
            Some("x") => "gt".into(),
            Some(l) => format!("g{l}"),
            None => "m".into(),
        },
        Shape::Rotation { axis, angle } | Shape::RotoReflection { axis, angle } => {
            let letter = if matches!(shape, Shape::Rotation { .. }) {
                "r"
            } else {
                "s"
            };
            let n = turn_order(*angle)
                .map(|n| n.to_string())
                .unwrap_or_default();
            format!("{letter}{n}{}", axis_letter(axis).unwrap_or(""))
        }
        Shape::Inversion => "inv".into(),
    }
}

/// What the isometry is, in words: `sagittal reflection (y -> -y)`, `rotation by 120 degrees about
/// the base z axis`.
pub fn isometry_words(shape: &Shape) -> String {
    match shape {
        Shape::Identity => "identity".into(),
        Shape::Reflection { normal } => match axis_letter(normal) {
            Some("y") => "sagittal reflection (y -> -y)".into(),
            Some("x") => "transversal reflection (x -> -x)".into(),
            Some(l) => format!("reflection {l} -> -{l}"),
            None => format!(
                "reflection through the plane normal to {}",
                axis_words(normal)
            ),
        },
        Shape::Rotation { axis, angle } => format!(
            "rotation by {} degrees about {}",
            degrees(*angle),
            axis_words(axis)
        ),
        Shape::RotoReflection { axis, angle } => format!(
            "rotation by {} degrees about {} and reflection through the plane normal to it",
            degrees(*angle),
            axis_words(axis)
        ),
        Shape::Inversion => "inversion through the base frame's origin (v -> -v)".into(),
    }
}

fn degrees(angle: f64) -> String {
    let d = angle.to_degrees();
    if (d - d.round()).abs() < 1e-6 {
        format!("{}", d.round())
    } else {
        format!("{d:.3}")
    }
}

/// What the element does to the branches: its cycles (`FL <-> FR`, `L0 -> L1 -> L2 -> L0`) and
/// the branches it keeps, led by `swaps left and right` / `swaps front and hind` where the
/// sagittal / transversal reflection moves branches.
pub fn branch_words(shape: &Shape, perm: &[usize], names: &[String]) -> String {
    let mut seen = vec![false; perm.len()];
    let mut cycles = Vec::new();
    let mut kept = Vec::new();
    for start in 0..perm.len() {
        if seen[start] {
            continue;
        }
        let mut cycle = vec![start];
        seen[start] = true;
        let mut b = perm[start];
        while b != start && !seen[b] {
            seen[b] = true;
            cycle.push(b);
            b = perm[b];
        }
        match cycle.len() {
            1 => kept.push(names[start].clone()),
            2 => cycles.push(format!("{} <-> {}", names[cycle[0]], names[cycle[1]])),
            _ => {
                let mut words: Vec<&str> = cycle.iter().map(|&c| names[c].as_str()).collect();
                words.push(&names[start]);
                cycles.push(words.join(" -> "));
            }
        }
    }
    let lead = match shape {
        Shape::Reflection { normal } if !cycles.is_empty() => match axis_letter(normal) {
            Some("y") => "swaps left and right: ",
            Some("x") => "swaps front and hind: ",
            _ => "",
        },
        _ => "",
    };
    let mut parts = Vec::new();
    if !cycles.is_empty() {
        parts.push(format!("{lead}{}", cycles.join(", ")));
    }
    if !kept.is_empty() {
        parts.push(format!("keeps {} (each onto itself)", kept.join(", ")));
    }
    parts.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    fn rz(angle: f64) -> Matrix3<f64> {
        Rotation3::from_axis_angle(&Vector3::z_axis(), angle).into_inner()
    }

    #[test]
    fn shapes_and_names_of_the_usual_isometries() {
        let sagittal = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
        let transversal = Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, 1.0));
        assert_eq!(generator_name(&shape(&sagittal)), "gs");
        assert_eq!(generator_name(&shape(&transversal)), "gt");
        assert_eq!(generator_name(&shape(&(sagittal * transversal))), "r2z");
        assert_eq!(generator_name(&shape(&rz(2.0 * PI / 3.0))), "r3z");
        assert_eq!(generator_name(&shape(&-Matrix3::identity())), "inv");
        assert_eq!(shape(&Matrix3::identity()), Shape::Identity);
        // A mirror off the base axes, and a rotoreflection (S4 about z).
        let n = Vector3::new(1.0, 1.0, 0.0).normalize();
        let m = Matrix3::identity() - 2.0 * n * n.transpose();
        assert_eq!(generator_name(&shape(&m)), "m");
        let s4 = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0)) * rz(PI / 2.0);
        assert_eq!(generator_name(&shape(&s4)), "s4z");
        assert_eq!(
            isometry_words(&shape(&rz(2.0 * PI / 3.0))),
            "rotation by 120 degrees about the base z axis"
        );
    }

    #[test]
    fn branch_words_name_swaps_cycles_and_fixed_branches() {
        let names: Vec<String> = ["LF", "LM", "LH", "RF", "RM", "RH"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let transversal = Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, 1.0));
        assert_eq!(
            branch_words(&shape(&transversal), &[2, 1, 0, 5, 4, 3], &names),
            "swaps front and hind: LF <-> LH, RF <-> RH; keeps LM, RM (each onto itself)"
        );
        let three: Vec<String> = ["L0", "L1", "L2"].iter().map(|s| s.to_string()).collect();
        assert_eq!(
            branch_words(&shape(&rz(2.0 * PI / 3.0)), &[1, 2, 0], &three),
            "L0 -> L1 -> L2 -> L0"
        );
    }
}
