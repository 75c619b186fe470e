//! Golden tests on a small symmetric fixture: traversal order, feet, dropped frames, group, kinematics.

use mshgnn_morphology::{Representation, Robot};
use nalgebra::DVector;
use std::path::PathBuf;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

#[test]
fn fixture_tree_has_ordered_joints_feet_and_dropped_frames() {
    let robot = Robot::from_symmetry_file(&fixture("two_leg.toml"), None).expect("loads");
    let t = &robot.tree;
    assert_eq!(
        t.joint_names(),
        ["L_hip_joint", "L_knee_joint", "R_hip_joint", "R_knee_joint"]
    );
    assert_eq!(t.foot_names(), ["L_foot", "R_foot"]);
    let mut dropped = t.dropped_frames.clone();
    dropped.sort();
    assert_eq!(dropped, ["L_rotor", "R_rotor", "imu", "world_frame"]);
    assert!((t.total_mass() - 3.1).abs() < 1e-12);
    assert_eq!(t.branches[0].class, t.branches[1].class);
}

#[test]
fn bare_urdf_detects_the_same_feet() {
    let robot = Robot::from_urdf(&fixture("two_leg.urdf")).expect("loads");
    assert_eq!(robot.tree.foot_names(), ["L_foot", "R_foot"]);
    assert_eq!(robot.tree.branches.len(), 2);
}

#[test]
fn fixture_foot_position_matches_hand_computation() {
    let robot = Robot::from_symmetry_file(&fixture("two_leg.toml"), None).expect("loads");
    // Knee bent by -pi/2 about y: the shank points along -x... the foot sits 0.2 m from the knee.
    let q = [0.0, -std::f64::consts::FRAC_PI_2, 0.0, 0.0];
    let (p, v) = robot.tree.foot_kinematics(&q, &[0.0; 4]).expect("fk");
    // Ry(-pi/2) maps (0, 0, -0.2) to (0.2, 0, 0).
    assert!(
        (p[0] - nalgebra::Vector3::new(0.2, 0.13, 0.0)).norm() < 1e-12,
        "{:?}",
        p[0]
    );
    assert!(
        (p[1] - nalgebra::Vector3::new(0.0, -0.13, -0.2)).norm() < 1e-12,
        "{:?}",
        p[1]
    );
    assert!(v[0].norm() == 0.0);
    // Knee velocity 1 rad/s about y moves the foot with w x r.
    let (_, v) = robot
        .tree
        .foot_kinematics(&[0.0; 4], &[0.0, 1.0, 0.0, 0.0])
        .expect("fk");
    assert!(
        (v[0] - nalgebra::Vector3::new(-0.2, 0.0, 0.0)).norm() < 1e-12,
        "{:?}",
        v[0]
    );
}

#[test]
fn fixture_momentum_is_equivariant_under_its_reflection() {
    let robot = Robot::from_symmetry_file(&fixture("two_leg.toml"), None).expect("loads");
    let group = robot.group("c2").expect("group");
    assert_eq!(group.name, "C2");
    let rep = Representation::new(&group.elements[1].action, &robot.tree);
    let q = [0.3, -0.7, -0.2, -1.1];
    let dq = [1.0, 2.0, -0.5, 0.3];
    let h = robot.tree.centroidal_momentum(&q, &dq).expect("h");
    let gq = rep.act_joints(&DVector::from_column_slice(&q));
    let gdq = rep.act_joints(&DVector::from_column_slice(&dq));
    let hg = robot
        .tree
        .centroidal_momentum(gq.as_slice(), gdq.as_slice())
        .expect("h");
    let expect = rep.act_momentum(&h);
    for k in 0..6 {
        assert!(
            (hg[k] - expect[k]).abs() < 1e-12,
            "component {k}: {hg:?} vs {expect:?}"
        );
    }
    assert!(h.iter().any(|x| x.abs() > 1e-3));
}

#[test]
fn momentum_equals_finite_difference_of_com_times_mass() {
    let robot = Robot::from_symmetry_file(&fixture("two_leg.toml"), None).expect("loads");
    let q = [0.3, -0.7, -0.2, -1.1];
    let dq = [1.0, 2.0, -0.5, 0.3];
    let h = robot.tree.centroidal_momentum(&q, &dq).expect("h");
    let eps = 1e-6;
    let qp: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + eps * b).collect();
    let qm: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a - eps * b).collect();
    let cp = robot.tree.center_of_mass(&qp).expect("c");
    let cm = robot.tree.center_of_mass(&qm).expect("c");
    let v = (cp - cm) / (2.0 * eps) * robot.tree.total_mass();
    for k in 0..3 {
        assert!((h[k] - v[k]).abs() < 1e-6, "{h:?} vs {v:?}");
    }
}
