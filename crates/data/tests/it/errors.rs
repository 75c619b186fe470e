//! Bad raw files and tampered stores end in clear errors naming the file and the array.

use crate::fixtures::{encoded, quadsdk_arrays, set, umich_arrays, write, Arr};
use crate::load_robot;
use mshgnn_data::convert::{MatConverter, ReadOptions};
use mshgnn_data::formats::{QUADSDK_GRF, UMICH_CONTACT};
use mshgnn_data::store::{load_store, write_store};
use mshgnn_data::DataError;
use std::path::Path;

fn convert(path: &Path, options: ReadOptions) -> Result<mshgnn_data::Sequence, DataError> {
    let robot = load_robot("mini_cheetah", None).unwrap();
    let conv = MatConverter::new(&UMICH_CONTACT, &robot, "mini_cheetah", options).unwrap();
    conv.convert(path)
}

fn umich_error(name: &str, edit: impl FnOnce(&mut Vec<Arr>)) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    let mut arrays = umich_arrays(10);
    edit(&mut arrays);
    write(&path, &arrays);
    let e = convert(&path, ReadOptions::default()).unwrap_err();
    e.to_string()
}

#[test]
fn missing_array() {
    let m = umich_error("grass.mat", |a| a.retain(|x| x.0 != "qd"));
    assert!(m.contains("grass.mat: array qd is missing"), "{m}");
    assert!(m.contains("umich-contact"), "{m}");
}

#[test]
fn wrong_shape() {
    let m = umich_error("grass.mat", |a| set(a, encoded("q", 100, 11, 0.0)));
    assert!(
        m.contains("grass.mat: array q has shape [100, 11], expected [N, 12]"),
        "{m}"
    );
}

#[test]
fn non_finite_values() {
    let m = umich_error("pebble.mat", |a| {
        let q = a.iter_mut().find(|x| x.0 == "q").unwrap();
        q.3[7 * 12 + 2] = f64::NAN;
        q.3[8 * 12 + 5] = f64::INFINITY;
        q.3[9 * 12] = f64::NEG_INFINITY;
    });
    assert!(
        m.contains("pebble.mat: array q: 3 non-finite values, first at row 7 column 2"),
        "{m}"
    );
}

#[test]
fn mismatched_rows() {
    let m = umich_error("road.mat", |a| set(a, encoded("qd", 9, 12, 0.0)));
    assert!(
        m.contains("road.mat: array qd has 9 rows, but array imu_acc has 10"),
        "{m}"
    );
}

#[test]
fn too_few_rows() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("short.mat");
    write(&path, &umich_arrays(10));
    let e = convert(
        &path,
        ReadOptions {
            min_rows: 20,
            fk: false,
        },
    )
    .unwrap_err();
    assert!(e
        .to_string()
        .contains("short.mat: array imu_acc has 10 rows, fewer than the minimum 20"));
    // Zero rows are refused by the default minimum of 1.
    write(&path, &umich_arrays(0));
    let e = convert(&path, ReadOptions::default()).unwrap_err();
    assert!(matches!(e, DataError::TooFewRows { rows: 0, .. }), "{e}");
}

#[test]
fn contact_values_must_be_binary() {
    let m = umich_error("c.mat", |a| {
        let c = a.iter_mut().find(|x| x.0 == "contacts").unwrap();
        c.3[5 * 4 + 1] = 0.5;
    });
    assert!(
        m.contains("c.mat: array contacts: row 5: value 0.5 in column 1"),
        "{m}"
    );
}

#[test]
fn corrupt_file_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("corrupt.mat");
    let mut x: u32 = 12345;
    let bytes: Vec<u8> = (0..3000)
        .map(|_| {
            x = x.wrapping_mul(1_103_515_245).wrapping_add(12345);
            (x >> 16) as u8
        })
        .collect();
    std::fs::write(&path, bytes).unwrap();
    let e = convert(&path, ReadOptions::default()).unwrap_err();
    assert!(matches!(e, DataError::Mat { .. }), "{e}");
    assert!(e.to_string().contains("corrupt.mat"), "{e}");
    // Too short, and absent.
    std::fs::write(&path, b"MATLAB").unwrap();
    assert!(convert(&path, ReadOptions::default())
        .unwrap_err()
        .to_string()
        .contains("shorter than"));
    let e = convert(&dir.path().join("absent.mat"), ReadOptions::default()).unwrap_err();
    assert!(e.to_string().contains("absent.mat: cannot read"), "{e}");
}

#[test]
fn zero_quaternion() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("q0.mat");
    write(&path, &quadsdk_arrays(3, [0.0, 0.0, 0.0, 0.0]));
    let robot = load_robot("a1", None).unwrap();
    let conv = MatConverter::new(&QUADSDK_GRF, &robot, "a1", ReadOptions::default()).unwrap();
    let m = conv.convert(&path).unwrap_err().to_string();
    assert!(
        m.contains("q0.mat: array r_o: row 0:") && m.contains("zero length"),
        "{m}"
    );
}

#[test]
fn robot_without_the_tables_names() {
    // Solo's joints are FL_HAA, ...: the umich table's FR_hip_joint is not there.
    let robot = load_robot("solo", None).unwrap();
    let e = MatConverter::new(&UMICH_CONTACT, &robot, "solo", ReadOptions::default()).unwrap_err();
    let m = e.to_string();
    assert!(
        m.starts_with("format table umich-contact: joint FR_hip_joint"),
        "{m}"
    );
    assert!(m.contains("solo") && m.contains("symmetry.toml"), "{m}");
    assert!(m.contains("FL_HAA"), "{m}");
    // The tripod has other joint names and counts.
    let tripod = load_robot("tripod", None).unwrap();
    assert!(MatConverter::new(&QUADSDK_GRF, &tripod, "tripod", ReadOptions::default()).is_err());
}

#[test]
fn tampered_store_fails_the_checksum() {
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
    let out = dir.path().join("store");
    write_store(&out, conv.header(), &[seq]).unwrap();
    load_store(&out).unwrap();
    let file = out.join("grass.npz");
    let mut bytes = std::fs::read(&file).unwrap();
    let n = bytes.len();
    bytes[n / 2] ^= 0x01; // one bit in the data
    std::fs::write(&file, bytes).unwrap();
    let e = load_store(&out).unwrap_err();
    assert!(matches!(e, DataError::Checksum { .. }), "{e}");
    assert!(e.to_string().contains("manifest.json: checksum"), "{e}");
}

#[test]
fn finite_values_beyond_f32_are_refused_naming_the_mat_array_and_cell() {
    // 1e39 is a finite f64 that f32 cannot hold: the store would get inf.
    let m = umich_error("far.mat", |a| {
        let q = a.iter_mut().find(|x| x.0 == "tau_est").unwrap();
        q.3[4 * 12 + 7] = -1e39;
    });
    assert!(
        m.contains("far.mat: array tau_est: value -1e39 at row 4 column 7 is beyond the store's 32-bit float range"),
        "{m}"
    );
    // f32::MAX itself fits.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("edge.mat");
    let mut arrays = umich_arrays(3);
    let q = arrays.iter_mut().find(|x| x.0 == "tau_est").unwrap();
    q.3[0] = f64::from(f32::MAX);
    write(&path, &arrays);
    let s = convert(&path, ReadOptions::default()).unwrap();
    assert!(s.inputs.contains(&f32::MAX));
}

#[test]
fn mini_cheetah_file_read_as_a1_format_is_refused_suggesting_umich_contact() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cheetah.mat");
    write(&path, &umich_arrays(5));
    let robot = load_robot("a1", None).unwrap();
    let conv = MatConverter::new(&QUADSDK_GRF, &robot, "a1", ReadOptions::default()).unwrap();
    let e = conv.convert(&path).unwrap_err();
    assert!(matches!(e, DataError::WrongFormat { .. }), "{e}");
    let m = e.to_string();
    assert!(
        m.starts_with("")
            && m.contains(
                "cheetah.mat: read as quadsdk-grf but it holds the arrays of a umich-contact file"
            ),
        "{m}"
    );
    assert!(
        m.contains("missing: tau, F, r_p, r_o, timestamps")
            && m.ends_with("use --format umich-contact"),
        "{m}"
    );
    // And the other way round.
    let a1 = dir.path().join("a1.mat");
    write(&a1, &quadsdk_arrays(5, [0.0, 0.0, 0.0, 1.0]));
    let m = convert(&a1, ReadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(m.ends_with("use --format quadsdk-grf"), "{m}");
    // A file of neither format still names the first missing array.
    let m = umich_error("odd.mat", |a| a.retain(|x| x.0 != "contacts"));
    assert!(m.contains("odd.mat: array contacts is missing"), "{m}");
}

#[test]
fn inputs_that_are_devices_are_named_as_such_not_missing() {
    let e = mshgnn_data::expand_inputs(&[std::path::PathBuf::from("/dev/zero")])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("/dev/zero: not a regular file (a pipe, socket or device)"),
        "{e}"
    );
    let e = mshgnn_data::expand_inputs(&[std::path::PathBuf::from("/no/such.mat")])
        .unwrap_err()
        .to_string();
    assert!(e.contains("no such file or folder"), "{e}");
}
