//! `import`: small bags written in the test (JointState, Imu, one WrenchStamped per foot, a
//! FootContact topic, as the simulator logs them) read through mapping files: values in store
//! channel order, joints matched by name, linear against hold alignment, threshold contacts with
//! hysteresis, gap splits, CSV, and each bad input refused naming the file, topic and field.

use super::load_robot;
use super::msg::defs::{
    join, IMU, JOINT_STATE, QUATERNION, ROS1_HEADER, VECTOR3, WRENCH, WRENCH_STAMPED,
};
use mshgnn_data::import::{import, ImportError, Mapping};
use mshgnn_data::logs::{BagCompression, BagWriter};
use mshgnn_data::msg::{encode, MessageEncoding, Schema, SchemaEncoding, Value};
use mshgnn_morphology::Robot;
use std::path::{Path, PathBuf};

const FOOT_CONTACT: &str = "std_msgs/Header header\nstring[] name\nbool[] contact\n";
const T0: i64 = 1_700_000_000_000_000_000;

fn defs() -> [(&'static str, &'static str, String); 4] {
    [
        (
            "/joint_states",
            "sensor_msgs/JointState",
            join(JOINT_STATE, &[("std_msgs/Header", ROS1_HEADER)]),
        ),
        (
            "/imu",
            "sensor_msgs/Imu",
            join(
                IMU,
                &[
                    ("std_msgs/Header", ROS1_HEADER),
                    ("geometry_msgs/Quaternion", QUATERNION),
                    ("geometry_msgs/Vector3", VECTOR3),
                ],
            ),
        ),
        (
            "/foot_force",
            "geometry_msgs/WrenchStamped",
            join(
                WRENCH_STAMPED,
                &[
                    ("std_msgs/Header", ROS1_HEADER),
                    ("geometry_msgs/Wrench", WRENCH),
                    ("geometry_msgs/Vector3", VECTOR3),
                ],
            ),
        ),
        (
            "/foot_contact",
            "mshgnn_msgs/FootContact",
            join(FOOT_CONTACT, &[("std_msgs/Header", ROS1_HEADER)]),
        ),
    ]
}

fn header(t: i64) -> Value {
    Value::Struct(vec![
        ("seq".into(), Value::U64(0)),
        (
            "stamp".into(),
            Value::Time {
                sec: t.div_euclid(1_000_000_000),
                nsec: t.rem_euclid(1_000_000_000) as u32,
            },
        ),
        ("frame_id".into(), Value::String(String::new())),
    ])
}
fn vec3(x: f64, y: f64, z: f64) -> Value {
    Value::Struct(vec![
        ("x".into(), Value::F64(x)),
        ("y".into(), Value::F64(y)),
        ("z".into(), Value::F64(z)),
    ])
}
fn floats(v: impl IntoIterator<Item = f64>) -> Value {
    Value::Array(v.into_iter().map(Value::F64).collect())
}
fn strings(v: &[String]) -> Value {
    Value::Array(v.iter().map(|s| Value::String(s.clone())).collect())
}

/// The test signals at time `s` seconds from the start.
pub fn q_of(j: usize, s: f64) -> f64 {
    0.1 * j as f64 + s
}
pub fn force_z(f: usize, k: usize) -> f64 {
    // Foot f in contact for ticks where (k / 10 + f) is even, with a one-tick dip at k % 10 == 5.
    if (k / 10 + f).is_multiple_of(2) && k % 10 != 5 {
        50.0
    } else {
        0.0
    }
}

/// How a fixture bag is changed to make it bad.
#[derive(Default, Clone)]
pub struct Faults {
    pub joint_count: bool,
    pub backwards: bool,
    pub nan: bool,
    pub gap_after_ms: Option<usize>,
}

/// A bag of `ms` milliseconds: joints and contacts at 1 kHz, the IMU at 500 Hz (its linear
/// acceleration x = seconds since the start), foot forces at 1 kHz.
pub fn write_fixture(path: &Path, robot: &Robot, ms: usize, faults: &Faults) {
    let mut w = BagWriter::create(path, BagCompression::Lz4).unwrap();
    let d = defs();
    let schemas: Vec<Schema> = d
        .iter()
        .map(|(_, ty, text)| Schema::parse(ty, text, SchemaEncoding::Ros1Msg).unwrap())
        .collect();
    let js = w.add_connection(d[0].0, d[0].1, "*", &d[0].2);
    let imu = w.add_connection(d[1].0, d[1].1, "*", &d[1].2);
    let feet: Vec<String> = robot
        .tree
        .foot_names()
        .iter()
        .map(|s| s.to_string())
        .collect();
    let ff: Vec<_> = feet
        .iter()
        .map(|f| w.add_connection(&format!("/foot_force/{f}"), d[2].1, "*", &d[2].2))
        .collect();
    let fc = w.add_connection(d[3].0, d[3].1, "*", &d[3].2);
    let mut joints: Vec<String> = robot
        .tree
        .joint_names()
        .iter()
        .map(|s| s.to_string())
        .collect();
    joints.reverse(); // the log's order is not the robot's
    let n = joints.len();
    for k in 0..ms {
        if faults.gap_after_ms.is_some_and(|g| k > g && k < g + 200) {
            continue;
        }
        let log_t = (T0 + k as i64 * 1_000_000) as u64;
        let mut t = T0 + k as i64 * 1_000_000;
        if faults.backwards && k == ms / 2 {
            // The header stamp goes back; the log (receive) time does not.
            t -= 5_000_000;
        }
        let s = k as f64 * 1e-3;
        let names = if faults.joint_count && k == 3 {
            joints[..n - 1].to_vec()
        } else {
            joints.clone()
        };
        let pos: Vec<f64> = names
            .iter()
            .map(|_| 0.0)
            .enumerate()
            .map(|(i, _)| q_of(n - 1 - i, s))
            .collect();
        let mut vel: Vec<f64> = pos.iter().map(|p| 2.0 * p).collect();
        if faults.nan && k == 7 {
            vel[2] = f64::NAN;
        }
        let eff: Vec<f64> = pos.iter().map(|p| -p).collect();
        let msg = Value::Struct(vec![
            ("header".into(), header(t)),
            ("name".into(), strings(&names)),
            ("position".into(), floats(pos)),
            ("velocity".into(), floats(vel)),
            ("effort".into(), floats(eff)),
        ]);
        w.write(
            js,
            log_t,
            &encode(&schemas[0], MessageEncoding::Ros1, &msg).unwrap(),
        )
        .unwrap();
        if k % 2 == 0 {
            let zeros = floats([0.0; 9]);
            let imu_msg = Value::Struct(vec![
                ("header".into(), header(t)),
                (
                    "orientation".into(),
                    Value::Struct(vec![
                        ("x".into(), Value::F64(0.0)),
                        ("y".into(), Value::F64(0.0)),
                        ("z".into(), Value::F64(0.0)),
                        ("w".into(), Value::F64(1.0)),
                    ]),
                ),
                ("orientation_covariance".into(), zeros.clone()),
                ("angular_velocity".into(), vec3(1.0, 2.0, 3.0)),
                ("angular_velocity_covariance".into(), zeros.clone()),
                ("linear_acceleration".into(), vec3(s, 0.0, 9.81)),
                ("linear_acceleration_covariance".into(), zeros),
            ]);
            w.write(
                imu,
                log_t,
                &encode(&schemas[1], MessageEncoding::Ros1, &imu_msg).unwrap(),
            )
            .unwrap();
        }
        for (f, c) in ff.iter().enumerate() {
            let m = Value::Struct(vec![
                ("header".into(), header(t)),
                (
                    "wrench".into(),
                    Value::Struct(vec![
                        ("force".into(), vec3(0.0, 0.0, force_z(f, k))),
                        ("torque".into(), vec3(0.0, 0.0, 0.0)),
                    ]),
                ),
            ]);
            w.write(
                *c,
                log_t,
                &encode(&schemas[2], MessageEncoding::Ros1, &m).unwrap(),
            )
            .unwrap();
        }
        let m = Value::Struct(vec![
            ("header".into(), header(t)),
            ("name".into(), strings(&feet)),
            (
                "contact".into(),
                Value::Array(
                    (0..feet.len())
                        .map(|f| Value::Bool(force_z(f, k) > 0.0))
                        .collect(),
                ),
            ),
        ]);
        w.write(
            fc,
            log_t,
            &encode(&schemas[3], MessageEncoding::Ros1, &m).unwrap(),
        )
        .unwrap();
    }
    w.finish().unwrap();
}

fn mapping_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/imports/sim-bag.toml")
}

/// The shipped sim-bag mapping, edited by `edit`, with tolerances that fit the 500 Hz IMU.
fn mapping(edit: impl Fn(String) -> String) -> Mapping {
    let text = std::fs::read_to_string(mapping_path())
        .unwrap()
        .replace("tolerance_s = 0.0005", "tolerance_s = 0.0015");
    Mapping::parse(&edit(text), Path::new("test-mapping.toml")).unwrap()
}

fn run(m: &Mapping, files: &[PathBuf]) -> Result<mshgnn_data::import::Imported, ImportError> {
    let robot = load_robot("mini_cheetah", None).unwrap();
    import(m, &robot, files, &mut ())
}

fn fixture(name: &str, ms: usize, faults: &Faults) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    write_fixture(
        &path,
        &load_robot("mini_cheetah", None).unwrap(),
        ms,
        faults,
    );
    (dir, path)
}

fn channel<'a>(imp: &'a mshgnn_data::import::Imported, name: &str, k: usize) -> &'a [f32] {
    let c = imp.header.channels.iter().find(|c| c.name == name).unwrap();
    let w = imp.header.inputs_width();
    &imp.sequences[0].inputs[k * w + c.offset..k * w + c.offset + c.columns]
}

#[test]
fn a_bag_imports_in_store_channel_order_with_joints_matched_by_name() {
    let (_d, bag) = fixture("walk.bag", 100, &Faults::default());
    let imp = run(&mapping(|t| t), &[bag]).unwrap();
    let names: Vec<&str> = imp
        .header
        .channels
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(names, ["imu_acc", "imu_omega", "q", "dq", "tau", "p", "v"]);
    assert_eq!(imp.header.format.name(), "umich-contact");
    assert_eq!(imp.sequences.len(), 1);
    assert_eq!(imp.sequences[0].name, "walk");
    // Clock from the latest first sample to the earliest last one (the IMU's, at 98 ms).
    assert_eq!(imp.sequences[0].samples, 99);
    for k in [0, 10, 57] {
        let s = k as f64 * 1e-3;
        let q = channel(&imp, "q", k);
        for (j, &x) in q.iter().enumerate() {
            assert_eq!(x, q_of(j, s) as f32, "q[{j}] at tick {k}");
        }
        assert_eq!(channel(&imp, "dq", k)[3], (2.0 * q_of(3, s)) as f32);
        assert_eq!(channel(&imp, "tau", k)[3], (-q_of(3, s)) as f32);
        assert_eq!(channel(&imp, "imu_omega", k), [1.0, 2.0, 3.0]);
        let nf = 4;
        let contact = &imp.sequences[0].targets[k * nf..(k + 1) * nf];
        for (f, &c) in contact.iter().enumerate() {
            assert_eq!(c, if force_z(f, k) > 0.0 { 1.0 } else { 0.0 });
        }
    }
    // p and v by forward kinematics from the imported q, dq.
    let robot = load_robot("mini_cheetah", None).unwrap();
    let q: Vec<f64> = (0..12).map(|j| q_of(j, 0.01)).collect();
    let dq: Vec<f64> = q.iter().map(|x| 2.0 * x).collect();
    let (p, _) = robot.tree.foot_kinematics(&q, &dq).unwrap();
    assert!((f64::from(channel(&imp, "p", 10)[0]) - p[0][0]).abs() < 1e-5);
    assert_eq!(imp.messages["/imu"], 50);
    assert_eq!(imp.messages["/joint_states"], 100);
}

#[test]
fn linear_alignment_interpolates_between_imu_samples_and_hold_keeps_the_last() {
    let (_d, bag) = fixture("a.bag", 40, &Faults::default());
    let linear = run(&mapping(|t| t), std::slice::from_ref(&bag)).unwrap();
    assert!((channel(&linear, "imu_acc", 11)[0] - 0.011).abs() < 1e-7);
    let hold = mapping(|t| {
        t.replace(
            "field = \"linear_acceleration\"",
            "field = \"linear_acceleration\"\nalign = \"hold\"",
        )
    });
    let hold = run(&hold, &[bag]).unwrap();
    assert_eq!(channel(&hold, "imu_acc", 11)[0], 0.010);
    assert_eq!(channel(&hold, "imu_acc", 12)[0], 0.012);
}

#[test]
fn contacts_from_the_foot_force_threshold_ignore_a_one_tick_dip() {
    let (_d, bag) = fixture("c.bag", 60, &Faults::default());
    let m = mapping(|t| {
        let cut = t.find("[signals.contact]").unwrap();
        format!(
            "{}[signals.contact]\nthreshold_n = 20.0\non_n = 2\noff_n = 2\n",
            &t[..cut]
        )
    });
    let imp = run(&m, &[bag]).unwrap();
    let targets = &imp.sequences[0].targets;
    // Foot 0 is loaded on ticks 0..10 with a dip at 5: the dip is held over, the swing at 10
    // starts after off_n = 2 ticks.
    let foot0: Vec<f32> = (0..14).map(|k| targets[k * 4]).collect();
    assert_eq!(
        foot0,
        [1., 1., 1., 1., 1., 1., 1., 1., 1., 1., 1., 0., 0., 0.]
    );
}

#[test]
fn a_gap_splits_the_sequence_with_split_gap_and_is_an_error_naming_the_topic_with_split_file() {
    let faults = Faults {
        gap_after_ms: Some(50),
        ..Faults::default()
    };
    let (_d, bag) = fixture("g.bag", 400, &faults);
    let err = run(&mapping(|t| t), std::slice::from_ref(&bag))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("g.bag") && err.contains("topic /") && err.contains("tolerance_s"),
        "{err}"
    );
    let m = mapping(|t| t.replace("split = \"file\"", "split = \"gap\"\nmax_gap_s = 0.01"));
    let imp = run(&m, &[bag]).unwrap();
    let names: Vec<&str> = imp.sequences.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["g-1", "g-2"]);
    assert_eq!(imp.sequences[0].samples, 51);
}

fn refused(faults: Faults, ms: usize, edit: impl Fn(String) -> String) -> String {
    let (_d, bag) = fixture("bad.bag", ms, &faults);
    let e = run(&mapping(edit), &[bag]).unwrap_err().to_string();
    assert!(e.contains("bad.bag"), "{e}");
    e
}

#[test]
fn a_missing_topic_is_refused_naming_it_and_the_topics_there_are() {
    let e = refused(Faults::default(), 20, |t| {
        t.replace("\"/imu\"", "\"/imu_data\"")
    });
    assert!(
        e.contains("/imu_data") && e.contains("/joint_states"),
        "{e}"
    );
}

#[test]
fn a_missing_field_is_refused_naming_the_topic_and_the_field() {
    let e = refused(Faults::default(), 20, |t| {
        t.replace("\"angular_velocity\"", "\"angular_speed\"")
    });
    assert!(
        e.contains("topic /imu") && e.contains("angular_speed"),
        "{e}"
    );
}

#[test]
fn a_joint_count_that_does_not_match_is_refused_naming_the_missing_joint() {
    let e = refused(
        Faults {
            joint_count: true,
            ..Faults::default()
        },
        20,
        |t| t,
    );
    assert!(
        e.contains("/joint_states")
            && e.contains("name")
            && e.contains("missing URDF joints: FL_hip_joint"),
        "{e}"
    );
}

#[test]
fn timestamps_going_backwards_are_refused() {
    let e = refused(
        Faults {
            backwards: true,
            ..Faults::default()
        },
        20,
        |t| t,
    );
    assert!(e.contains("header.stamp") && e.contains("backwards"), "{e}");
}

#[test]
fn nan_in_a_message_is_refused_naming_the_field() {
    let e = refused(
        Faults {
            nan: true,
            ..Faults::default()
        },
        20,
        |t| t,
    );
    assert!(
        e.contains("/joint_states") && e.contains("velocity[2]") && e.contains("not finite"),
        "{e}"
    );
}

#[test]
fn a_log_shorter_than_one_sample_is_refused() {
    let e = refused(Faults::default(), 1, |t| t);
    assert!(e.contains("shorter than one sample"), "{e}");
}

#[test]
fn names_the_urdf_lacks_are_refused_before_reading_naming_them() {
    let text = std::fs::read_to_string(mapping_path()).unwrap() + "\n[joints.FR_knee]\nsign = -1\n";
    let m = Mapping::parse(&text, Path::new("m.toml")).unwrap();
    let e = run(&m, &[PathBuf::from("/nonexistent.bag")])
        .unwrap_err()
        .to_string();
    assert!(e.contains("FR_knee") && e.contains("FR_calf_joint"), "{e}");
}

#[test]
fn an_unknown_mapping_key_is_refused_naming_it() {
    let text = std::fs::read_to_string(mapping_path())
        .unwrap()
        .replace("rate_hz", "rate");
    let e = Mapping::parse(&text, Path::new("m.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("m.toml") && e.contains("rate"), "{e}");
}

#[test]
fn a_csv_file_imports_and_a_short_row_is_refused_naming_row_and_column() {
    let robot = load_robot("mini_cheetah", None).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let joints = robot.tree.joint_names();
    let feet = robot.tree.foot_names();
    let mut head = vec!["time".to_string()];
    for p in ["q", "dq", "tau"] {
        head.extend(joints.iter().map(|j| format!("{p}.{j}")));
    }
    head.extend(
        ["imu_acc", "imu_omega"]
            .iter()
            .flat_map(|c| ["x", "y", "z"].map(|a| format!("{c}.{a}"))),
    );
    head.extend(["x", "y", "z", "w"].map(|a| format!("orientation.{a}")));
    head.extend(
        feet.iter()
            .flat_map(|f| ["x", "y", "z"].map(|a| format!("force.{f}.{a}"))),
    );
    head.extend(feet.iter().map(|f| format!("contact.{f}")));
    let mut text = head.join(",") + "\n";
    for k in 0..10 {
        let s = k as f64 * 1e-3;
        let mut row = vec![format!("{s}")];
        for p in 0..3 {
            row.extend((0..12).map(|j| format!("{}", q_of(j, s) * [1.0, 2.0, -1.0][p])));
        }
        row.extend(["0", "0", "9.81", "1", "2", "3", "0", "0", "0", "1"].map(String::from));
        row.extend((0..4).flat_map(|f| {
            [
                "0".to_string(),
                "0".to_string(),
                format!("{}", force_z(f, k)),
            ]
        }));
        row.extend((0..4).map(|f| if force_z(f, k) > 0.0 { "1" } else { "0" }.to_string()));
        text += &(row.join(",") + "\n");
    }
    let csv = dir.path().join("run.csv");
    std::fs::write(&csv, &text).unwrap();
    let m = Mapping::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/imports/sim-csv.toml"),
    )
    .unwrap();
    let imp = import(&m, &robot, std::slice::from_ref(&csv), &mut ()).unwrap();
    assert_eq!(imp.sequences[0].samples, 10);
    assert_eq!(channel(&imp, "q", 4)[5], q_of(5, 0.004) as f32);
    // A row with a missing column.
    let short = text.lines().take(5).collect::<Vec<_>>().join("\n") + "\n0.005,1,2\n";
    std::fs::write(&csv, short).unwrap();
    let e = import(&m, &robot, &[csv], &mut ()).unwrap_err().to_string();
    assert!(
        e.contains("run.csv") && e.contains("row 6") && e.contains("column imu_acc.x"),
        "{e}"
    );
}

/// The bag `scripts/make-rosbags-fixture.py` wrote with Python `rosbags` (LZ4 chunks, its own
/// serialiser), imported through a mapping of the same topics with contacts from the foot force:
/// every value is the formula the script wrote it from.
#[test]
fn a_bag_written_by_python_rosbags_imports_to_the_values_its_script_wrote() {
    let bag = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/rosbags-mini_cheetah.bag");
    let text = std::fs::read_to_string(mapping_path())
        .unwrap()
        .replace("rate_hz = 1000.0", "rate_hz = 500.0");
    // No contact topic in that bag: contacts from the vertical force, 30 N on, in one tick.
    let contact = text.find("[signals.contact]").unwrap();
    let text = format!(
        "{}[signals.contact]\nthreshold_n = 30.0\nsource = \"force\"\n",
        &text[..contact]
    );
    let m = Mapping::parse(&text, Path::new("rosbags.toml")).unwrap();
    let robot = load_robot("mini_cheetah", None).unwrap();
    let imp = import(&m, &robot, std::slice::from_ref(&bag), &mut ()).unwrap();
    assert_eq!(imp.sequences.len(), 1);
    assert_eq!(imp.sequences[0].samples, 200);
    // The script's joint order: FL, FR, RL, RR legs; hip, thigh, calf.
    let script: Vec<String> = ["FL", "FR", "RL", "RR"]
        .iter()
        .flat_map(|l| ["hip", "thigh", "calf"].map(|p| format!("{l}_{p}_joint")))
        .collect();
    let names = robot.tree.joint_names();
    let feet = robot.tree.foot_names();
    for k in [0usize, 1, 73, 199] {
        let kf = k as f64;
        for (r, name) in names.iter().enumerate() {
            let j = script.iter().position(|s| s == name).unwrap() as f64;
            assert_eq!(
                channel(&imp, "q", k)[r],
                (0.01 * j + 0.001 * kf) as f32,
                "q {name} {k}"
            );
            assert_eq!(
                channel(&imp, "dq", k)[r],
                (0.5 - 0.002 * j * kf) as f32,
                "dq {name}"
            );
            assert_eq!(
                channel(&imp, "tau", k)[r],
                (0.1 * j - 0.0005 * kf) as f32,
                "tau {name}"
            );
        }
        assert_eq!(channel(&imp, "imu_acc", k), [(0.1 * kf) as f32, -0.2, 9.81]);
        assert_eq!(
            channel(&imp, "imu_omega", k),
            [0.01, (0.02 * kf) as f32, -0.03]
        );
        let labels = &imp.sequences[0].targets[k * feet.len()..(k + 1) * feet.len()];
        for (f, foot) in feet.iter().enumerate() {
            let leg = ["FL_foot", "FR_foot", "RL_foot", "RR_foot"]
                .iter()
                .position(|s| s == foot)
                .unwrap();
            let down = (k + 25 * leg) % 100 < 50;
            assert_eq!(labels[f], f32::from(u8::from(down)), "{foot} at {k}");
        }
    }
}

/// A log streamed through the resampler (`split = "file"`: ticks made as the samples arrive,
/// rows in blocks) imports to exactly the rows of the whole-file path (`split = "gap"` with no
/// gap), over enough ticks for many drains and several blocks, for each alignment of the IMU
/// (500 Hz against the 1 kHz clock) and threshold contacts whose hysteresis crosses blocks.
#[test]
fn a_streamed_log_imports_to_exactly_the_rows_of_the_whole_file_path() {
    let (_d, bag) = fixture("long.bag", 20_000, &Faults::default());
    for align in ["linear", "hold", "nearest"] {
        let edit = |t: String, split: &str| {
            let t = t
                .replace(
                    "field = \"linear_acceleration\"",
                    &format!("field = \"linear_acceleration\"\nalign = \"{align}\""),
                )
                .replace("split = \"file\"", split);
            let cut = t.find("[signals.contact]").unwrap();
            format!(
                "{}[signals.contact]\nthreshold_n = 20.0\non_n = 2\noff_n = 3\n",
                &t[..cut]
            )
        };
        let streamed = run(
            &mapping(|t| edit(t, "split = \"file\"")),
            std::slice::from_ref(&bag),
        )
        .unwrap();
        let whole = run(
            &mapping(|t| edit(t, "split = \"gap\"\nmax_gap_s = 1000.0")),
            std::slice::from_ref(&bag),
        )
        .unwrap();
        assert_eq!(streamed.sequences.len(), 1);
        assert!(streamed.sequences[0].samples > 2 * mshgnn_data::import::BLOCK_TICKS);
        assert_eq!(streamed.sequences, whole.sequences, "align = {align}");
        assert_eq!(streamed.messages, whole.messages);
    }
}
