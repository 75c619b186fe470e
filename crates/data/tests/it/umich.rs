//! umich-contact: data columns (legs FR, FL, RR, RL) land on the robot's joints and feet by name.

use crate::fixtures::{code, contact, umich_arrays, write, UMICH_BASES};
use crate::load_robot;
use mshgnn_data::convert::{MatConverter, ReadOptions};
use mshgnn_data::formats::{Format, TargetKind, UMICH_CONTACT};
use mshgnn_data::store::{load_store, write_store};
use mshgnn_data::DataError;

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

fn without_tau_est(dir: &std::path::Path, name: &str, rows: usize) -> std::path::PathBuf {
    let path = dir.join(name);
    let mut arrays = umich_arrays(rows);
    arrays.retain(|a| a.0 != "tau_est");
    write(&path, &arrays);
    path
}

fn mini_cheetah_converter(robot: &mshgnn_morphology::Robot) -> MatConverter<'_> {
    MatConverter::new(
        &UMICH_CONTACT,
        robot,
        "mini_cheetah",
        ReadOptions::default(),
    )
    .unwrap()
}

#[test]
fn files_without_tau_est_make_a_store_without_the_tau_channel() {
    let dir = tempfile::tempdir().unwrap();
    let files = vec![
        without_tau_est(dir.path(), "grass.mat", 6),
        without_tau_est(dir.path(), "forest.mat", 4),
    ];
    let robot = load_robot("mini_cheetah", None).unwrap();
    let conv = mini_cheetah_converter(&robot);
    let mut seen = Vec::new();
    let (header, seqs) = conv
        .convert_files(&files, |f, s| seen.push((f.to_path_buf(), s.samples)))
        .unwrap();
    assert_eq!(seen, vec![(files[0].clone(), 6), (files[1].clone(), 4)]);
    let out = dir.path().join("store");
    write_store(&out, &header, &seqs).unwrap();
    let (m, loaded) = load_store(&out).unwrap();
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
            ("p", 30, 12),
            ("v", 42, 12)
        ]
    );
    assert!(m.channel("tau").is_none());
    assert_eq!(m.inputs_width, 54);
    assert!(m.sequences[1].source.ends_with("forest.mat"));
    // The columns after the missing channel moved up, values intact.
    let joints = robot.tree.joint_names();
    let j = joints.iter().position(|n| *n == "FR_calf_joint").unwrap();
    let feet = robot.tree.foot_names();
    let f = feet.iter().position(|n| *n == "FL_foot").unwrap();
    let s = &loaded[0];
    assert_eq!(s.inputs[5 * 54 + 18 + j] as f64, code(base("qd"), 5, 2));
    assert_eq!(s.inputs[5 * 54 + 30 + 3 * f] as f64, code(base("p"), 5, 3));
    assert_eq!(s.targets[5 * 4 + f] as f64, contact(5, 1));
}

#[test]
fn files_with_tau_est_keep_the_tau_channel_through_convert_files() {
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("grass.mat");
    write(&raw, &umich_arrays(3));
    let robot = load_robot("mini_cheetah", None).unwrap();
    let conv = mini_cheetah_converter(&robot);
    let (header, seqs) = conv
        .convert_files(std::slice::from_ref(&raw), |_, _| {})
        .unwrap();
    assert_eq!(header.channels, conv.header().channels);
    assert_eq!(header.sources, vec![raw.display().to_string()]);
    assert_eq!(seqs, vec![conv.convert(&raw).unwrap()]);
}

#[test]
fn converting_a_file_without_tau_est_on_its_own_names_the_array_and_channel() {
    let dir = tempfile::tempdir().unwrap();
    let raw = without_tau_est(dir.path(), "grass.mat", 3);
    let robot = load_robot("mini_cheetah", None).unwrap();
    let e = mini_cheetah_converter(&robot).convert(&raw).unwrap_err();
    assert!(
        matches!(&e, DataError::OptionalArrayMissing { key, channel, .. } if key == "tau_est" && channel == "tau"),
        "{e:?}"
    );
    let m = e.to_string();
    assert!(m.contains("grass.mat: array tau_est is missing"), "{m}");
    assert!(m.contains("convert_files"), "{m}");
}

#[test]
fn files_that_disagree_on_tau_est_are_refused_naming_one_of_each() {
    let dir = tempfile::tempdir().unwrap();
    let with = dir.path().join("grass.mat");
    write(&with, &umich_arrays(3));
    let without = without_tau_est(dir.path(), "forest.mat", 3);
    let robot = load_robot("mini_cheetah", None).unwrap();
    let e = mini_cheetah_converter(&robot)
        .convert_files(&[with, without], |_, _| {})
        .unwrap_err();
    let m = e.to_string();
    assert!(m.contains("forest.mat: array tau_est is missing"), "{m}");
    assert!(m.contains("grass.mat holds it"), "{m}");
}

#[test]
fn a_tau_est_that_is_not_numeric_is_still_an_error_not_an_absence() {
    use crate::matbytes::{LE, MI_UTF16, MX_CHAR};
    use mshgnn_data::mat_writer::{mat_bytes, MatArray};
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("grass.mat");
    let mut arrays = umich_arrays(3);
    arrays.retain(|a| a.0 != "tau_est");
    let list: Vec<MatArray> = arrays
        .iter()
        .map(|(n, r, c, v)| MatArray::double(n, *r, *c, v))
        .collect();
    // The writer's elements (after its 128-byte header), then a text variable named tau_est.
    let numeric = mat_bytes(&list).unwrap()[128..].to_vec();
    let text = LE.element(MI_UTF16, &[b'h', 0, b'i', 0]);
    let tau_est = LE.matrix(MX_CHAR, &[1, 2], "tau_est", &[text]);
    std::fs::write(&raw, LE.file(&[numeric, tau_est])).unwrap();
    let robot = load_robot("mini_cheetah", None).unwrap();
    let e = mini_cheetah_converter(&robot)
        .convert_files(&[raw], |_, _| {})
        .unwrap_err();
    assert!(
        matches!(e, DataError::NotNumeric { ref key, .. } if key == "tau_est"),
        "{e:?}"
    );
}
