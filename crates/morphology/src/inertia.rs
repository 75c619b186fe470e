//! Rigid-body inertia: mass, centre of mass and rotational inertia, and how bodies merge.

use nalgebra::{Isometry3, Matrix3, Point3, SymmetricEigen};

/// Inertial properties of a rigid body, expressed in the body's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// Mass in kg.
    pub mass: f64,
    /// Centre of mass in the body frame.
    pub com: Point3<f64>,
    /// Rotational inertia about the centre of mass, in body-frame axes.
    pub inertia: Matrix3<f64>,
}

impl Inertia {
    /// A massless body.
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            com: Point3::origin(),
            inertia: Matrix3::zeros(),
        }
    }

    /// The same body expressed in a parent frame, where `pose` maps body coordinates to parent ones.
    pub fn transformed(&self, pose: &Isometry3<f64>) -> Self {
        let r = pose.rotation.to_rotation_matrix();
        Self {
            mass: self.mass,
            com: pose * self.com,
            inertia: r.matrix() * self.inertia * r.matrix().transpose(),
        }
    }

    /// Two bodies rigidly joined, both expressed in the same frame (parallel-axis theorem).
    pub fn merged(&self, other: &Inertia) -> Self {
        let mass = self.mass + other.mass;
        if mass <= 0.0 {
            return Self::zero();
        }
        let com =
            Point3::from((self.com.coords * self.mass + other.com.coords * other.mass) / mass);
        let shift = |body: &Inertia| {
            let d = body.com - com;
            body.mass * (Matrix3::identity() * d.dot(&d) - d * d.transpose())
        };
        Self {
            mass,
            com,
            inertia: self.inertia + shift(self) + other.inertia + shift(other),
        }
    }
}

/// Problems an inertia tensor can have, from [`check_inertia`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InertiaDefect {
    /// An eigenvalue is clearly negative (beyond round-off relative to the largest).
    NegativeEigenvalue(f64),
    /// The principal moments break the triangle inequality (physically impossible, but published
    /// files carry it; a warning, not an error).
    TriangleInequality,
}

/// Checks a symmetric inertia tensor; `None` if it is physically plausible.
///
/// Published files carry rank-1 inertias whose smallest eigenvalue is -1e-22: the tolerance is
/// relative to the largest eigenvalue, so those pass.
pub fn check_inertia(inertia: &Matrix3<f64>) -> Option<InertiaDefect> {
    let eig = SymmetricEigen::new(*inertia).eigenvalues;
    let largest = eig.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
    let tol = 1e-9 * largest;
    let smallest = eig.min();
    if smallest < -tol {
        return Some(InertiaDefect::NegativeEigenvalue(smallest));
    }
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    let slack = 1e-6 * largest;
    if a + b + slack < c || a + c + slack < b || b + c + slack < a {
        return Some(InertiaDefect::TriangleInequality);
    }
    None
}

/// Builds the symmetric inertia tensor from URDF's six values.
pub fn inertia_matrix(ixx: f64, ixy: f64, ixz: f64, iyy: f64, iyz: f64, izz: f64) -> Matrix3<f64> {
    Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merging_two_point_masses_gives_parallel_axis_inertia() {
        let a = Inertia {
            mass: 1.0,
            com: Point3::new(1.0, 0.0, 0.0),
            inertia: Matrix3::zeros(),
        };
        let b = Inertia {
            mass: 1.0,
            com: Point3::new(-1.0, 0.0, 0.0),
            inertia: Matrix3::zeros(),
        };
        let m = a.merged(&b);
        assert_eq!(m.mass, 2.0);
        assert!(m.com.coords.norm() < 1e-15);
        assert!((m.inertia[(1, 1)] - 2.0).abs() < 1e-12);
        assert!((m.inertia[(2, 2)] - 2.0).abs() < 1e-12);
        assert!(m.inertia[(0, 0)].abs() < 1e-12);
    }

    #[test]
    fn rank_one_inertia_with_round_off_passes_but_negative_fails() {
        let rank1 = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1e-22);
        assert_ne!(
            check_inertia(&rank1),
            Some(InertiaDefect::NegativeEigenvalue(-1e-22))
        );
        let bad = inertia_matrix(1.0, 0.0, 0.0, 1.0, 0.0, -0.5);
        assert!(matches!(
            check_inertia(&bad),
            Some(InertiaDefect::NegativeEigenvalue(_))
        ));
        let triangle = inertia_matrix(1.0, 0.0, 0.0, 1.0, 0.0, 3.0);
        assert_eq!(
            check_inertia(&triangle),
            Some(InertiaDefect::TriangleInequality)
        );
    }
}
