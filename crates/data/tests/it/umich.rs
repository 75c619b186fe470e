//! umich-contact: data columns (legs FR, FL, RR, RL) land on the robot's joints and feet by name.

use crate::fixtures::{code, contact, umich_arrays, write, UMICH_BASES};
use crate::load_robot;
use mshgnn_data::convert::{MatConverter, ReadOptions};
use mshgnn_data::formats::{Format, TargetKind, UMICH_CONTACT};
use mshgnn_data::store::{load_store, write_store};

fn base(name: &str) -> f64 {
    UMICH_BASES.iter().find(|b| b.0 == name).unwrap().2
}

#[test]
fn columns_land_on_robot_names() {
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("grass.mat");
    write(&raw, &umich_arrays(10));
    let robot = load_robot("mini_cheetah", None).unwrap();
    let conv = MatConverter::new(
        &UMICH_CONTACT,
        &robot,
        "mini_cheetah",
        ReadOptions::default(),
    )
    .unwrap();
    let seq = conv.convert(&raw).unwrap();
    let mut header = conv.header().clone();
    header.sources = vec![raw.display().to_string()];
    let out = dir.path().join("store");
    write_store(&out, &header, &[seq]).unwrap();
    let (m, seqs) = load_store(&out).unwrap();

    assert_eq!(m.format, Format::UmichContact);
    assert_eq!(m.rate_hz, Some(1000.0));
    assert_eq!(m.robot, "mini_cheetah");
    let names: Vec<(&str, usize, usize)> = m
        .channels
        .iter()
        .map(|c| (c.name.as_str(), c.offset, c.columns))
        .collect();
    assert_eq!(
        names,
        vec![
            ("imu_acc", 0, 3),
            ("imu_omega", 3, 3),
            ("q", 6, 12),
            ("dq", 18, 12),
            ("tau", 30, 12),
            ("p", 42, 12),
            ("v", 54, 12)
        ]
    );
    assert_eq!(m.inputs_width, 66);
    assert_eq!(m.targets.kind, TargetKind::Contact);
    assert_eq!(
        m.targets.names,
        vec!["FL_foot", "FR_foot", "RL_foot", "RR_foot"]
    );
    assert_eq!(m.sequences[0].name, "grass");
    assert_eq!(m.sequences[0].samples, 10);
    assert_eq!(m.sequences[0].split, None);
    assert!(m.sequences[0].source.ends_with("grass.mat"));

    let s = &seqs[0];
    let w = m.inputs_width;
    let at = |r: usize, c: usize| s.inputs[r * w + c] as f64;
    let joints = robot.tree.joint_names();
    let j = |n: &str| joints.iter().position(|x| *x == n).unwrap();
    let feet = robot.tree.foot_names();
    let f = |n: &str| feet.iter().position(|x| *x == n).unwrap();
    let q0 = m.channel("q").unwrap().offset;
    let dq0 = m.channel("dq").unwrap().offset;
    let tau0 = m.channel("tau").unwrap().offset;
    let p0 = m.channel("p").unwrap().offset;
    let v0 = m.channel("v").unwrap().offset;

    // Row 7, FR knee: data leg FR is leg 0, knee = column 2.
    assert_eq!(at(7, q0 + j("FR_calf_joint")), code(base("q"), 7, 2));
    // FL abduction: data leg 1, column 3; RL hip (thigh): data leg 3, column 10.
    assert_eq!(at(7, q0 + j("FL_hip_joint")), code(base("q"), 7, 3));
    assert_eq!(at(3, dq0 + j("RL_thigh_joint")), code(base("qd"), 3, 10));
    assert_eq!(
        at(9, tau0 + j("RR_calf_joint")),
        code(base("tau_est"), 9, 8)
    );
    // Every joint column, every row.
    for r in 0..10 {
        for (c, name) in [
            "FR_hip_joint",
            "FR_thigh_joint",
            "FR_calf_joint",
            "FL_hip_joint",
            "FL_thigh_joint",
            "FL_calf_joint",
            "RR_hip_joint",
            "RR_thigh_joint",
            "RR_calf_joint",
            "RL_hip_joint",
            "RL_thigh_joint",
            "RL_calf_joint",
        ]
        .iter()
        .enumerate()
        {
            assert_eq!(at(r, q0 + j(name)), code(base("q"), r, c));
        }
    }
    // p of the FL foot: data leg 1 -> data columns 3..6 -> robot foot FL_foot's x, y, z.
    for k in 0..3 {
        assert_eq!(at(7, p0 + 3 * f("FL_foot") + k), code(base("p"), 7, 3 + k));
        assert_eq!(at(2, v0 + 3 * f("RR_foot") + k), code(base("v"), 2, 6 + k));
        assert_eq!(at(2, v0 + 3 * f("RL_foot") + k), code(base("v"), 2, 9 + k));
    }
    // IMU copied as is.
    assert_eq!(at(4, 1), code(base("imu_acc"), 4, 1));
    assert_eq!(at(4, 5), code(base("imu_omega"), 4, 2));
    // Contact of data leg RL (3) in robot foot RL_foot's target column; FR (0) in FR_foot's.
    for r in 0..10 {
        assert_eq!(s.targets[r * 4 + f("RL_foot")] as f64, contact(r, 3));
        assert_eq!(s.targets[r * 4 + f("FR_foot")] as f64, contact(r, 0));
        assert_eq!(s.targets[r * 4 + f("FL_foot")] as f64, contact(r, 1));
        assert_eq!(s.targets[r * 4 + f("RR_foot")] as f64, contact(r, 2));
    }
}

#[test]
fn single_precision_files_are_accepted() {
    use mshgnn_data::mat_writer::{write_mat, MatArray};
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("single.mat");
    let arrays = umich_arrays(3);
    let singles: Vec<Vec<f32>> = arrays
        .iter()
        .map(|a| a.3.iter().map(|&v| v as f32).collect())
        .collect();
    let list: Vec<MatArray> = arrays
        .iter()
        .zip(&singles)
        .map(|(a, s)| MatArray::single(&a.0, a.1, a.2, s))
        .collect();
    write_mat(&raw, &list).unwrap();
    let robot = load_robot("mini_cheetah", None).unwrap();
    let conv = MatConverter::new(
        &UMICH_CONTACT,
        &robot,
        "mini_cheetah",
        ReadOptions::default(),
    )
    .unwrap();
    let seq = conv.convert(&raw).unwrap();
    assert_eq!(seq.samples, 3);
    let j = robot
        .tree
        .joint_names()
        .iter()
        .position(|n| *n == "FR_calf_joint")
        .unwrap();
    assert_eq!(seq.inputs[2 * 66 + 6 + j] as f64, code(base("q"), 2, 2));
}
