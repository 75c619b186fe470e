//! `.npz` inputs: arrays named by the mapping (configs/imports/npz-arrays.toml), a time array or a
//! fixed rate, and the errors that name the file and the array.

use super::import::{force_z, q_of};
use super::load_robot;
use mshgnn_data::import::{import, Mapping};
use ndarray::{Array1, Array2};
use ndarray_npy::NpzWriter;
use std::path::{Path, PathBuf};

const SAMPLES: usize = 20;

fn mapping(edit: impl Fn(String) -> String) -> Mapping {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/imports/npz-arrays.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    Mapping::parse(&edit(text), &path).unwrap()
}

/// Which array to spoil.
#[derive(Default, Clone, Copy)]
struct Faults {
    /// Leave `dq` out.
    no_dq: bool,
    /// Write `imu_acc` as [N, 2].
    short_imu: bool,
    /// A NaN in `tau` at sample 7, joint 3.
    nan_tau: bool,
    /// Leave `time` out.
    no_time: bool,
}

/// Sample k at k ms: q as the bag fixture's formula, dq = 2 q, tau = -q (robot order), the IMU
/// (0.1 k, 0, 9.81) / (1, 2, 3) as f32, orientation the identity as w, x, y, z, each foot's force
/// z component `force_z`, contact where it is positive (bool).
fn write(path: &Path, faults: Faults) {
    let n = SAMPLES;
    let mut npz = NpzWriter::new(std::fs::File::create(path).unwrap());
    if !faults.no_time {
        let time = Array1::from_shape_fn(n, |k| k as f64 * 1e-3);
        npz.add_array("time", &time).unwrap();
    }
    let joint =
        |factor: f64| Array2::from_shape_fn((n, 12), |(k, j)| factor * q_of(j, k as f64 * 1e-3));
    npz.add_array("q", &joint(1.0)).unwrap();
    if !faults.no_dq {
        npz.add_array("dq", &joint(2.0)).unwrap();
    }
    let mut tau = joint(-1.0);
    if faults.nan_tau {
        tau[(7, 3)] = f64::NAN;
    }
    npz.add_array("tau", &tau).unwrap();
    let acc = Array2::from_shape_fn((n, if faults.short_imu { 2 } else { 3 }), |(k, a)| {
        [0.1 * k as f64, 0.0, 9.81][a]
    });
    npz.add_array("imu_acc", &acc).unwrap();
    let omega = Array2::from_shape_fn((n, 3), |(_, a)| [1.0f32, 2.0, 3.0][a]);
    npz.add_array("imu_omega", &omega).unwrap();
    let quat = Array2::from_shape_fn((n, 4), |(_, c)| if c == 0 { 1.0 } else { 0.0 });
    npz.add_array("orientation", &quat).unwrap();
    let robot = load_robot("mini_cheetah", None).unwrap();
    for (f, foot) in robot.tree.foot_names().iter().enumerate() {
        let force =
            Array2::from_shape_fn((n, 3), |(k, a)| if a == 2 { force_z(f, k) } else { 0.0 });
        npz.add_array(format!("force_{foot}"), &force).unwrap();
    }
    let contact = Array2::from_shape_fn((n, 4), |(k, f)| force_z(f, k) > 0.0);
    npz.add_array("contact", &contact).unwrap();
    npz.finish().unwrap();
}

fn fixture(faults: Faults) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.npz");
    write(&path, faults);
    (dir, path)
}

fn run(m: &Mapping, file: &Path) -> Result<mshgnn_data::import::Imported, String> {
    let robot = load_robot("mini_cheetah", None).unwrap();
    import(m, &robot, &[file.to_path_buf()], &mut ()).map_err(|e| e.to_string())
}

fn channel<'a>(imp: &'a mshgnn_data::import::Imported, name: &str, k: usize) -> &'a [f32] {
    let c = imp.header.channels.iter().find(|c| c.name == name).unwrap();
    let w = imp.header.inputs_width();
    &imp.sequences[0].inputs[k * w + c.offset..k * w + c.offset + c.columns]
}

fn check_values(imp: &mshgnn_data::import::Imported) {
    assert_eq!(imp.sequences.len(), 1);
    assert_eq!(imp.sequences[0].name, "run");
    assert_eq!(imp.sequences[0].samples, SAMPLES);
    for k in [0, 7, SAMPLES - 1] {
        let s = k as f64 * 1e-3;
        for (j, &x) in channel(imp, "q", k).iter().enumerate() {
            assert_eq!(x, q_of(j, s) as f32, "q[{j}] at tick {k}");
        }
        assert_eq!(channel(imp, "dq", k)[3], (2.0 * q_of(3, s)) as f32);
        assert_eq!(channel(imp, "tau", k)[3], (-q_of(3, s)) as f32);
        assert_eq!(
            channel(imp, "imu_acc", k),
            [(0.1 * k as f64) as f32, 0.0, 9.81]
        );
        assert_eq!(channel(imp, "imu_omega", k), [1.0, 2.0, 3.0]);
        let contact = &imp.sequences[0].targets[k * 4..(k + 1) * 4];
        for (f, &c) in contact.iter().enumerate() {
            assert_eq!(
                c,
                if force_z(f, k) > 0.0 { 1.0 } else { 0.0 },
                "foot {f} at {k}"
            );
        }
    }
}

#[test]
fn an_npz_archive_imports_its_named_arrays_to_the_values_written() {
    let (_d, file) = fixture(Faults::default());
    let imp = run(&mapping(|t| t), &file).unwrap();
    check_values(&imp);
    let names: Vec<&str> = imp
        .header
        .channels
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(names, ["imu_acc", "imu_omega", "q", "dq", "tau", "p", "v"]);
}

#[test]
fn an_npz_archive_without_times_imports_at_the_fixed_rate_the_mapping_gives() {
    let (_d, file) = fixture(Faults {
        no_time: true,
        ..Faults::default()
    });
    let m = mapping(|t| t.replace("time_array = \"time\"", "rate_hz = 1000.0"));
    check_values(&run(&m, &file).unwrap());
    // Without a rate, the missing time array is named with the way out.
    let e = run(&mapping(|t| t), &file).unwrap_err();
    assert!(
        e.contains("run.npz") && e.contains("array time") && e.contains("npz.rate_hz"),
        "{e}"
    );
}

#[test]
fn an_array_the_archive_lacks_is_refused_naming_the_file_the_array_and_those_there_are() {
    let (_d, file) = fixture(Faults {
        no_dq: true,
        ..Faults::default()
    });
    let e = run(&mapping(|t| t), &file).unwrap_err();
    assert!(
        e.contains("run.npz") && e.contains("array dq:") && e.contains("not in the archive"),
        "{e}"
    );
    assert!(e.contains("imu_acc, imu_omega"), "{e}");
}

#[test]
fn an_array_of_the_wrong_shape_is_refused_naming_the_file_the_array_and_the_shape_wanted() {
    let (_d, file) = fixture(Faults {
        short_imu: true,
        ..Faults::default()
    });
    let e = run(&mapping(|t| t), &file).unwrap_err();
    assert!(
        e.contains("run.npz") && e.contains("array imu_acc") && e.contains("[20, 2]"),
        "{e}"
    );
    assert!(e.contains("[20, 3]"), "{e}");
}

#[test]
fn nan_in_an_array_is_refused_naming_the_file_the_array_and_the_sample() {
    let (_d, file) = fixture(Faults {
        nan_tau: true,
        ..Faults::default()
    });
    let e = run(&mapping(|t| t), &file).unwrap_err();
    assert!(
        e.contains("run.npz") && e.contains("array tau") && e.contains("sample 7, column 3"),
        "{e}"
    );
    assert!(e.contains("NaN is not finite"), "{e}");
}

#[test]
fn an_npz_signal_without_an_array_is_refused_naming_the_signal() {
    let (_d, file) = fixture(Faults::default());
    let m = mapping(|t| t.replace("array = \"tau\"", "column = \"tau.{joint}\""));
    let e = run(&m, &file).unwrap_err();
    assert!(e.contains("[signals.tau] has no array"), "{e}");
}

#[test]
fn a_folder_stands_for_its_npz_files_too() {
    let (d, _file) = fixture(Faults::default());
    let robot = load_robot("mini_cheetah", None).unwrap();
    let imp = import(&mapping(|t| t), &robot, &[d.path().to_path_buf()], &mut ()).unwrap();
    check_values(&imp);
}
