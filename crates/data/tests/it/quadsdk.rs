//! quadsdk-grf: legs FL, RL, FR, RR onto the A1 by name; forces from the world into the base frame.

use crate::fixtures::{code, force, quadsdk_arrays, write, QUADSDK_BASES};
use crate::load_robot;
use mshgnn_data::convert::{MatConverter, ReadOptions};
use mshgnn_data::formats::{TargetKind, QUADSDK_GRF};

fn base(name: &str) -> f64 {
    QUADSDK_BASES.iter().find(|b| b.0 == name).unwrap().2
}

const S: f64 = std::f64::consts::FRAC_1_SQRT_2;

#[test]
fn legs_map_by_name_and_forces_rotate_into_the_base_frame() {
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("flat.mat");
    // Base yawed by +90 degrees about z: r_o = (x, y, z, w) = (0, 0, sin 45, cos 45).
    write(&raw, &quadsdk_arrays(6, [0.0, 0.0, S, S]));
    let robot = load_robot("a1", None).unwrap();
    let conv = MatConverter::new(&QUADSDK_GRF, &robot, "a1", ReadOptions::default()).unwrap();
    let h = conv.header();
    assert_eq!(h.rate_hz, Some(500.0));
    let names: Vec<&str> = h.channels.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, vec!["imu_acc", "imu_omega", "q", "dq", "tau"]); // no p, v without --fk
    assert_eq!(h.inputs_width(), 42);
    assert_eq!(h.targets.kind, TargetKind::Grf);
    assert_eq!(h.targets.columns, 12);
    assert_eq!(
        h.targets.names[0..3],
        ["FL_foot_x", "FL_foot_y", "FL_foot_z"]
    );

    let seq = conv.convert(&raw).unwrap();
    let joints = robot.tree.joint_names();
    let j = |n: &str| joints.iter().position(|x| *x == n).unwrap();
    let feet = robot.tree.foot_names();
    let f = |n: &str| feet.iter().position(|x| *x == n).unwrap();
    let at = |r: usize, c: usize| seq.inputs[r * 42 + c] as f64;
    // Data leg 1 is RL: its knee is data column 5.
    assert_eq!(at(4, 6 + j("RL_calf_joint")), code(base("q"), 4, 5));
    assert_eq!(at(4, 6 + j("FR_hip_joint")), code(base("q"), 4, 6));
    assert_eq!(at(4, 18 + j("RR_thigh_joint")), code(base("qd"), 4, 10));
    assert_eq!(at(4, 30 + j("FL_calf_joint")), code(base("tau"), 4, 2));

    // By hand: R = Rz(90 deg), so R^T (a, b, c) = (b, -a, c).
    // Row 3, data leg FR (2): F_world = (force(3,6), force(3,7), force(3,8)) = (11.06, 11.07, 11.08).
    let t = |r: usize, c: usize| seq.targets[r * 12 + c] as f64;
    let fr = 3 * f("FR_foot");
    assert!((t(3, fr) - 11.07).abs() < 1e-5, "{}", t(3, fr));
    assert!((t(3, fr + 1) + 11.06).abs() < 1e-5, "{}", t(3, fr + 1));
    assert!((t(3, fr + 2) - 11.08).abs() < 1e-5);
    // Every leg.
    for (l, leg) in ["FL", "RL", "FR", "RR"].iter().enumerate() {
        let c = 3 * f(&format!("{leg}_foot"));
        for r in 0..6 {
            assert!((t(r, c) - force(r, 3 * l + 1)).abs() < 1e-5);
            assert!((t(r, c + 1) + force(r, 3 * l)).abs() < 1e-5);
            assert!((t(r, c + 2) - force(r, 3 * l + 2)).abs() < 1e-5);
        }
    }
}

#[test]
fn general_orientation_unnormalised_quaternion() {
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("tilt.mat");
    // Roll of +90 degrees about x, scaled by 2 (the reader normalises): R^T (a, b, c) = (a, c, -b).
    write(&raw, &quadsdk_arrays(2, [2.0 * S, 0.0, 0.0, 2.0 * S]));
    let robot = load_robot("a1", None).unwrap();
    let conv = MatConverter::new(&QUADSDK_GRF, &robot, "a1", ReadOptions::default()).unwrap();
    let seq = conv.convert(&raw).unwrap();
    let fl = 3 * robot
        .tree
        .foot_names()
        .iter()
        .position(|n| *n == "FL_foot")
        .unwrap();
    let t = |c: usize| seq.targets[12 + c] as f64;
    assert!((t(fl) - force(1, 0)).abs() < 1e-5);
    assert!((t(fl + 1) - force(1, 2)).abs() < 1e-5);
    assert!((t(fl + 2) + force(1, 1)).abs() < 1e-5);
}

#[test]
fn fk_adds_foot_positions_and_velocities() {
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("fk.mat");
    let mut arrays = quadsdk_arrays(3, [0.0, 0.0, 0.0, 1.0]);
    // Plausible joint angles and velocities (the encoded ones are huge angles; fine for FK too,
    // but small ones read better).
    for a in arrays.iter_mut() {
        if a.0 == "q" || a.0 == "qd" {
            for (i, v) in a.3.iter_mut().enumerate() {
                *v = 0.1 * ((i % 12) as f64) - 0.5 + 0.01 * (i / 12) as f64;
            }
        }
    }
    write(&raw, &arrays);
    let robot = load_robot("a1", None).unwrap();
    let conv = MatConverter::new(
        &QUADSDK_GRF,
        &robot,
        "a1",
        ReadOptions {
            min_rows: 1,
            fk: true,
        },
    )
    .unwrap();
    let h = conv.header().clone();
    let names: Vec<&str> = h.channels.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        vec!["imu_acc", "imu_omega", "q", "dq", "tau", "p", "v"]
    );
    assert_eq!(h.inputs_width(), 66);
    let seq = conv.convert(&raw).unwrap();
    for r in 0..3 {
        let row = &seq.inputs[r * 66..(r + 1) * 66];
        let q: Vec<f64> = row[6..18].iter().map(|&v| v as f64).collect();
        let dq: Vec<f64> = row[18..30].iter().map(|&v| v as f64).collect();
        let (p, v) = robot.tree.foot_kinematics(&q, &dq).unwrap();
        for foot in 0..4 {
            for k in 0..3 {
                assert!((row[42 + 3 * foot + k] as f64 - p[foot][k]).abs() < 1e-5);
                assert!((row[54 + 3 * foot + k] as f64 - v[foot][k]).abs() < 1e-5);
            }
        }
    }
}
