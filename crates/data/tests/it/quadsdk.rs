//! quadsdk-grf: legs FL, RL, FR, RR onto the A1 by name; 3-D forces from the world into the base
//! frame, the vertical label as recorded; the reference's `QuadSDK-A1-*/processed/data.mat` tree.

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

#[test]
fn vertical_label_is_the_stored_z_not_rotated() {
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("tilt.mat");
    // Roll of +90 degrees about x: the base-frame z of a force is minus its world y, so the
    // vertical label (world z as stored) and the 3-D target's z differ on every row.
    write(&raw, &quadsdk_arrays(3, [S, 0.0, 0.0, S]));
    let robot = load_robot("a1", None).unwrap();
    let conv = MatConverter::new(&QUADSDK_GRF, &robot, "a1", ReadOptions::default()).unwrap();
    let feet = robot.tree.foot_names();
    let expected_names: Vec<String> = feet.iter().map(|f| format!("{f}_z")).collect();
    assert_eq!(conv.header().targets.vertical, expected_names);
    let seq = conv.convert(&raw).unwrap();
    assert_eq!(seq.vertical.len(), 3 * 4);
    for (l, leg) in ["FL", "RL", "FR", "RR"].iter().enumerate() {
        let f = feet
            .iter()
            .position(|n| *n == format!("{leg}_foot"))
            .unwrap();
        for r in 0..3 {
            let v = seq.vertical[r * 4 + f] as f64;
            assert!((v - force(r, 3 * l + 2)).abs() < 1e-5, "{leg} row {r}: {v}");
            let base_z = seq.targets[r * 12 + 3 * f + 2] as f64;
            assert!((base_z + force(r, 3 * l + 1)).abs() < 1e-5, "{base_z}");
            assert!((v - base_z).abs() > 1.0);
        }
    }
}

#[test]
fn vertical_labels_round_trip_through_the_store() {
    use mshgnn_data::store::{load_store, read_manifest, write_store};
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("flat.mat");
    write(&raw, &quadsdk_arrays(4, [0.0, 0.0, S, S]));
    let robot = load_robot("a1", None).unwrap();
    let conv = MatConverter::new(&QUADSDK_GRF, &robot, "a1", ReadOptions::default()).unwrap();
    let (header, seqs) = conv.convert_files(&[raw], |_, _| {}).unwrap();
    let out = dir.path().join("store");
    write_store(&out, &header, &seqs).unwrap();
    let m = read_manifest(&out).unwrap();
    assert_eq!(m.targets.vertical.len(), 4);
    let (_, loaded) = load_store(&out).unwrap();
    assert_eq!(loaded, seqs);
    assert!(loaded[0].vertical.iter().all(|v| *v >= 8.0));
}

#[test]
fn a_store_with_vertical_names_but_sequences_without_values_is_refused() {
    use mshgnn_data::store::write_store;
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("flat.mat");
    write(&raw, &quadsdk_arrays(2, [0.0, 0.0, 0.0, 1.0]));
    let robot = load_robot("a1", None).unwrap();
    let conv = MatConverter::new(&QUADSDK_GRF, &robot, "a1", ReadOptions::default()).unwrap();
    let mut seq = conv.convert(&raw).unwrap();
    seq.vertical.clear();
    let e = write_store(&dir.path().join("store"), conv.header(), &[seq]).unwrap_err();
    assert!(e.to_string().contains("vertical-label values"), "{e}");
}

/// Writes a small A1 sequence as the reference's processing lays it out:
/// `root/QuadSDK-A1-{name}/processed/data.mat`, with a `raw/` folder beside it.
fn a1_sequence_folder(root: &std::path::Path, name: &str, rows: usize) -> std::path::PathBuf {
    let folder = root.join(format!("QuadSDK-A1-{name}"));
    std::fs::create_dir_all(folder.join("processed")).unwrap();
    std::fs::create_dir_all(folder.join("raw")).unwrap();
    std::fs::write(folder.join("raw").join("data.bag"), b"not read").unwrap();
    std::fs::write(folder.join("processed").join("info.txt"), b"not read").unwrap();
    write(
        &folder.join("processed").join("data.mat"),
        &quadsdk_arrays(rows, [0.0, 0.0, 0.0, 1.0]),
    );
    folder
}

#[test]
fn a1_reference_tree_names_sequences_after_their_folders() {
    use mshgnn_data::convert::{expand_inputs, sequence_name};
    use mshgnn_data::store::{load_store, write_store};
    let dir = tempfile::tempdir().unwrap();
    let datasets = dir.path().join("datasets");
    a1_sequence_folder(&datasets, "Bravo", 3);
    let alpha = a1_sequence_folder(&datasets, "Alpha", 5);

    // The folder of sequence folders: every processed/data.mat, sorted.
    let files = expand_inputs(std::slice::from_ref(&datasets)).unwrap();
    let names: Vec<String> = files.iter().map(|f| sequence_name(f)).collect();
    assert_eq!(names, ["alpha", "bravo"]);
    assert!(files[0].ends_with("QuadSDK-A1-Alpha/processed/data.mat"));
    // One sequence folder, and its data.mat given as a file, name the same sequence.
    let one = expand_inputs(std::slice::from_ref(&alpha)).unwrap();
    assert_eq!(one, vec![alpha.join("processed").join("data.mat")]);
    assert_eq!(sequence_name(&one[0]), "alpha");

    // The whole tree converts into one store: no "two sequences named data".
    let robot = load_robot("a1", None).unwrap();
    let conv = MatConverter::new(&QUADSDK_GRF, &robot, "a1", ReadOptions::default()).unwrap();
    let (header, seqs) = conv.convert_files(&files, |_, _| {}).unwrap();
    let out = dir.path().join("store");
    write_store(&out, &header, &seqs).unwrap();
    let (m, _) = load_store(&out).unwrap();
    let stored: Vec<(&str, usize)> = m
        .sequences
        .iter()
        .map(|s| (s.name.as_str(), s.samples))
        .collect();
    assert_eq!(stored, [("alpha", 5), ("bravo", 3)]);
    assert!(m.sequences[1]
        .source
        .ends_with("QuadSDK-A1-Bravo/processed/data.mat"));
}

#[test]
fn sequence_names_outside_the_a1_layout_stay_the_file_stem() {
    use mshgnn_data::convert::sequence_name;
    use std::path::Path;
    assert_eq!(sequence_name(Path::new("raw/grass.mat")), "grass");
    assert_eq!(
        sequence_name(Path::new("QuadSDK-A1-Alpha/data.mat")),
        "data"
    );
    // A processed folder of another layout keeps its folder name, lower-cased.
    assert_eq!(
        sequence_name(Path::new("runs/Trial_2/processed/data.mat")),
        "trial_2"
    );
    assert_eq!(
        sequence_name(Path::new("quadsdk-a1-Kilo/processed/data.mat")),
        "kilo"
    );
    // Only the reference's file name: other files of a processed folder keep their stems.
    assert_eq!(
        sequence_name(Path::new("QuadSDK-A1-Kilo/processed/extra.mat")),
        "extra"
    );
}

#[test]
fn a_folder_with_neither_mat_files_nor_sequence_folders_is_refused_naming_both() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("QuadSDK-A1-Alpha").join("raw")).unwrap();
    let e = mshgnn_data::expand_inputs(&[dir.path().to_path_buf()]).unwrap_err();
    let m = e.to_string();
    assert!(m.contains("no .mat files"), "{m}");
    assert!(m.contains("processed/data.mat"), "{m}");
}
