//! The simulator's robot logs (`mshgnn_sim::log`): a second of trot written as a bag, an MCAP
//! file and a CSV table and read back (bag and MCAP through `mshgnn_data::logs::open_log` and
//! `msg::decode` from the definition text each file carries), every topic's values equal to the
//! recording's arrays, names in robot order, log times `round(time * 1e9)`; the same recording
//! gives the same bytes; the extension picks the writer. Message layouts: ROS common_msgs
//! `sensor_msgs/JointState`, `sensor_msgs/Imu`, `geometry_msgs/WrenchStamped`, and the
//! simulator's `mshgnn_msgs/FootContact`.

use crate::load_robot;
use mshgnn_data::logs::{open_log, BagCompression, LogFormat, McapCompression};
use mshgnn_data::msg::{decode, Schema, Value};
use mshgnn_morphology::Robot;
use mshgnn_sim::log::{csv_bytes, stamp_ns, FOOT_CONTACT_TOPIC, IMU_TOPIC, JOINT_STATES_TOPIC};
use mshgnn_sim::{
    simulate, write_bag, write_csv, write_mcap, write_output, Gait, OutputFormat, Recording,
    SimError, SimOptions,
};
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::OnceLock;

fn trot(robot: &Robot, seconds: f64, seed: u64) -> Recording {
    let config = SimOptions {
        gait: Gait::Trot,
        seconds,
        speed: 0.3,
        noise: true,
        seed,
        ..SimOptions::default()
    };
    simulate(robot, &config).unwrap()
}

/// One second of noisy trot on the Mini-Cheetah, simulated once for every test here.
fn cheetah() -> &'static (Robot, Recording) {
    static REC: OnceLock<(Robot, Recording)> = OnceLock::new();
    REC.get_or_init(|| {
        let robot = load_robot("mini_cheetah", None).unwrap();
        let rec = trot(&robot, 1.0, 5);
        (robot, rec)
    })
}

fn floats(v: &Value, path: &str) -> Vec<f64> {
    v.get(path)
        .and_then(Value::as_array)
        .unwrap_or_else(|| panic!("{path} is not an array"))
        .iter()
        .map(|x| match x {
            Value::F64(x) => *x,
            other => panic!("{path}: {other:?} is not a float64"),
        })
        .collect()
}

fn float(v: &Value, path: &str) -> f64 {
    match v.get(path) {
        Some(Value::F64(x)) => *x,
        other => panic!("{path}: {other:?} is not a float64"),
    }
}

fn strings(v: &Value, path: &str) -> Vec<String> {
    v.get(path)
        .and_then(Value::as_array)
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect()
}

fn string(v: &Value, path: &str) -> String {
    v.get(path).and_then(Value::as_str).unwrap().to_string()
}

/// Reads a log back and checks every message against the recording: each topic once per sample
/// in time order, header stamps and log times `round(time * 1e9)`, every value bit for bit.
fn check_log(path: &Path, format: LogFormat, robot: &Robot, rec: &Recording) {
    let log = open_log(path).unwrap();
    assert_eq!(log.format(), format);
    let joints: Vec<String> = robot
        .tree
        .joint_names()
        .iter()
        .map(|s| s.to_string())
        .collect();
    let feet: Vec<String> = robot
        .tree
        .foot_names()
        .iter()
        .map(|s| s.to_string())
        .collect();
    let (n, nj, nf) = (rec.len(), joints.len(), feet.len());
    let mut want_topics: Vec<(String, &str)> = vec![
        (JOINT_STATES_TOPIC.into(), "sensor_msgs/JointState"),
        (IMU_TOPIC.into(), "sensor_msgs/Imu"),
    ];
    for f in &feet {
        want_topics.push((format!("/foot_force/{f}"), "geometry_msgs/WrenchStamped"));
    }
    want_topics.push((FOOT_CONTACT_TOPIC.into(), "mshgnn_msgs/FootContact"));
    let mut schemas = BTreeMap::new();
    for (topic, ty) in &want_topics {
        let chans: Vec<_> = log.channels_on(topic).collect();
        assert_eq!(chans.len(), 1, "{topic}");
        let c = chans[0];
        assert_eq!(c.type_name, *ty, "{topic}");
        assert!(c.schema.contains("MSG: std_msgs/Header"), "{topic}");
        assert_eq!(c.message_count, Some(n as u64), "{topic}");
        let schema = Schema::parse(&c.type_name, &c.schema, c.schema_encoding).unwrap();
        schemas.insert(c.id, (topic.clone(), schema, c.message_encoding));
    }
    assert_eq!(log.channels().len(), want_topics.len());
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    for m in log.messages(None).unwrap() {
        let m = m.unwrap();
        let (topic, schema, enc) = &schemas[&m.channel.id];
        let v = decode(schema, *enc, &m.data).unwrap();
        let k = *seen.entry(topic.clone()).or_default();
        *seen.get_mut(topic).unwrap() += 1;
        let ns = stamp_ns(rec.time[k]);
        assert_eq!(m.log_time_ns, ns, "{topic} sample {k}");
        assert_eq!(
            v.get("header.stamp").and_then(Value::as_nanos),
            Some(ns as i64),
            "{topic} sample {k}"
        );
        assert_eq!(v.get("header.seq"), Some(&Value::U64(k as u64)));
        let row = |a: &[f64], w: usize| a[k * w..(k + 1) * w].to_vec();
        if topic == JOINT_STATES_TOPIC {
            assert_eq!(string(&v, "header.frame_id"), "");
            assert_eq!(strings(&v, "name"), joints);
            assert_eq!(floats(&v, "position"), row(&rec.q, nj));
            assert_eq!(floats(&v, "velocity"), row(&rec.dq, nj));
            assert_eq!(floats(&v, "effort"), row(&rec.tau_est, nj));
        } else if topic == IMU_TOPIC {
            assert_eq!(string(&v, "header.frame_id"), "base");
            let o: Vec<f64> = ["x", "y", "z", "w"]
                .iter()
                .map(|a| float(&v, &format!("orientation.{a}")))
                .collect();
            assert_eq!(o, row(&rec.base_quat, 4));
            let xyz = |field: &str| -> Vec<f64> {
                ["x", "y", "z"]
                    .iter()
                    .map(|a| float(&v, &format!("{field}.{a}")))
                    .collect()
            };
            assert_eq!(xyz("angular_velocity"), row(&rec.imu_omega, 3));
            assert_eq!(xyz("linear_acceleration"), row(&rec.imu_acc, 3));
            for cov in [
                "orientation_covariance",
                "angular_velocity_covariance",
                "linear_acceleration_covariance",
            ] {
                assert_eq!(floats(&v, cov), vec![0.0; 9]);
            }
        } else if topic == FOOT_CONTACT_TOPIC {
            assert_eq!(string(&v, "header.frame_id"), "");
            assert_eq!(strings(&v, "name"), feet);
            let contact: Vec<bool> = v
                .get("contact")
                .and_then(Value::as_array)
                .unwrap()
                .iter()
                .map(|c| match c {
                    Value::Bool(b) => *b,
                    other => panic!("contact {other:?} is not a bool"),
                })
                .collect();
            let want: Vec<bool> = row(&rec.contacts, nf).iter().map(|&c| c == 1.0).collect();
            assert_eq!(contact, want);
        } else {
            let f = feet
                .iter()
                .position(|f| topic == &format!("/foot_force/{f}"))
                .unwrap();
            assert_eq!(string(&v, "header.frame_id"), "world");
            let force: Vec<f64> = ["x", "y", "z"]
                .iter()
                .map(|a| float(&v, &format!("wrench.force.{a}")))
                .collect();
            let at = 3 * (k * nf + f);
            assert_eq!(force, rec.force[at..at + 3].to_vec());
            for a in ["x", "y", "z"] {
                assert_eq!(float(&v, &format!("wrench.torque.{a}")), 0.0);
            }
        }
    }
    for (topic, _) in &want_topics {
        assert_eq!(seen.get(topic), Some(&n), "{topic}");
    }
}

#[test]
fn bag_holds_every_topic_equal_to_the_recording_and_bz2_reads_the_same() {
    let (robot, rec) = cheetah();
    assert!(rec.len() >= 999);
    assert!(rec.contacts.contains(&0.0) && rec.contacts.contains(&1.0));
    let dir = tempfile::tempdir().unwrap();
    for (name, compression) in [
        ("lz4.bag", BagCompression::Lz4),
        ("bz2.bag", BagCompression::Bz2),
    ] {
        let path = dir.path().join(name);
        write_bag(&path, rec, robot, compression).unwrap();
        check_log(&path, LogFormat::Bag, robot, rec);
    }
}

#[test]
fn bag_connections_carry_the_real_ros1_md5_sums() {
    let (robot, rec) = cheetah();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("x.bag");
    write_bag(&path, rec, robot, BagCompression::None).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    // The md5sums ROS 1 publishes for common_msgs' types (`rosmsg md5`).
    for sum in [
        "3066dcd76a6cfaef579bd0f34173e9fd",
        "6a62c6daae103f4ff57a132d6f95cec2",
        "d78d3cb249ce23087ade7e7d0c40cfa7",
    ] {
        assert!(
            bytes.windows(32).any(|w| w == sum.as_bytes()),
            "md5sum {sum} missing"
        );
    }
}

#[test]
fn mcap_holds_every_topic_equal_to_the_recording() {
    let (robot, rec) = cheetah();
    let dir = tempfile::tempdir().unwrap();
    for (name, compression) in [
        ("zstd.mcap", McapCompression::Zstd),
        ("lz4.mcap", McapCompression::Lz4),
    ] {
        let path = dir.path().join(name);
        write_mcap(&path, rec, robot, compression).unwrap();
        check_log(&path, LogFormat::Mcap, robot, rec);
    }
}

#[test]
fn csv_has_the_documented_header_and_every_value_round_trips() {
    let (robot, rec) = cheetah();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("x.csv");
    write_csv(&path, rec, robot).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let joints = robot.tree.joint_names();
    let feet = robot.tree.foot_names();
    let (nj, nf) = (joints.len(), feet.len());
    let mut want = vec!["time".to_string()];
    for p in ["q", "dq", "tau"] {
        want.extend(joints.iter().map(|j| format!("{p}.{j}")));
    }
    want.extend(["imu_acc.x", "imu_acc.y", "imu_acc.z"].map(String::from));
    want.extend(["imu_omega.x", "imu_omega.y", "imu_omega.z"].map(String::from));
    want.extend(
        [
            "orientation.x",
            "orientation.y",
            "orientation.z",
            "orientation.w",
        ]
        .map(String::from),
    );
    for f in &feet {
        want.extend(["x", "y", "z"].map(|a| format!("force.{f}.{a}")));
    }
    want.extend(feet.iter().map(|f| format!("contact.{f}")));
    assert_eq!(header, want);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), rec.len());
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), want.len());
        let mut expect = vec![rec.time[k]];
        expect.extend_from_slice(&rec.q[k * nj..(k + 1) * nj]);
        expect.extend_from_slice(&rec.dq[k * nj..(k + 1) * nj]);
        expect.extend_from_slice(&rec.tau_est[k * nj..(k + 1) * nj]);
        expect.extend_from_slice(&rec.imu_acc[3 * k..3 * k + 3]);
        expect.extend_from_slice(&rec.imu_omega[3 * k..3 * k + 3]);
        expect.extend_from_slice(&rec.base_quat[4 * k..4 * k + 4]);
        expect.extend_from_slice(&rec.force[3 * nf * k..3 * nf * (k + 1)]);
        expect.extend_from_slice(&rec.contacts[nf * k..nf * (k + 1)]);
        assert_eq!(*r, expect, "row {k}");
    }
    assert!(text
        .lines()
        .skip(1)
        .all(|l| l.ends_with(",0") || l.ends_with(",1")));
}

#[test]
fn the_same_seed_gives_the_same_bytes_in_every_log_format() {
    let robot = load_robot("a1", None).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (trot(&robot, 0.2, 9), trot(&robot, 0.2, 9));
    for ext in ["bag", "mcap", "csv"] {
        let (pa, pb) = (
            dir.path().join(format!("a.{ext}")),
            dir.path().join(format!("b.{ext}")),
        );
        write_output(&pa, &a, &robot).unwrap();
        write_output(&pb, &b, &robot).unwrap();
        let (x, y) = (std::fs::read(&pa).unwrap(), std::fs::read(&pb).unwrap());
        assert!(x.len() > 1000, "{ext}");
        assert!(x == y, "{ext}: the same seed gave different bytes");
    }
    assert_eq!(
        csv_bytes(&a, &robot).unwrap(),
        std::fs::read(dir.path().join("a.csv")).unwrap()
    );
}

#[test]
fn the_extension_picks_the_writer_and_others_are_refused_naming_the_ones_there_are() {
    for (file, want) in [
        ("x.mat", OutputFormat::Mat),
        ("x.bag", OutputFormat::Bag),
        ("x.MCAP", OutputFormat::Mcap),
        ("dir.v1/x.csv", OutputFormat::Csv),
    ] {
        assert_eq!(OutputFormat::from_path(Path::new(file)).unwrap(), want);
    }
    let (robot, rec) = cheetah();
    let dir = tempfile::tempdir().unwrap();
    for file in ["x.txt", "x"] {
        let path = dir.path().join(file);
        let e = write_output(&path, rec, robot).unwrap_err();
        assert!(matches!(e, SimError::UnknownOutput { .. }), "{e}");
        let msg = e.to_string();
        for ext in [".mat", ".bag", ".mcap", ".csv"] {
            assert!(msg.contains(ext), "{msg}");
        }
        assert!(!path.exists());
    }
    // The bag's first bytes, not its name, say what it is.
    let bag = dir.path().join("x.bag");
    write_output(&bag, rec, robot).unwrap();
    assert!(std::fs::read(&bag).unwrap().starts_with(b"#ROSBAG V2.0\n"));
}

#[test]
fn solo_trots_and_its_logs_name_its_own_joints_and_feet() {
    let robot = load_robot("solo", None).unwrap();
    // The `.mat` table is the real data sets' and has no solo joints: refused before a run.
    let e = OutputFormat::Mat.check_robot(&robot).unwrap_err();
    assert!(e.to_string().contains("joint"), "{e}");
    OutputFormat::Bag.check_robot(&robot).unwrap();
    let rec = trot(&robot, 0.3, 2);
    assert!(!rec.is_empty());
    let dir = tempfile::tempdir().unwrap();
    let bag = dir.path().join("solo.bag");
    write_output(&bag, &rec, &robot).unwrap();
    check_log(&bag, LogFormat::Bag, &robot, &rec);
    let mcap = dir.path().join("solo.mcap");
    write_output(&mcap, &rec, &robot).unwrap();
    check_log(&mcap, LogFormat::Mcap, &robot, &rec);
}

#[test]
fn an_inconsistent_recording_is_refused_naming_the_array() {
    let (robot, rec) = cheetah();
    let mut bad = rec.clone();
    bad.q.pop();
    let dir = tempfile::tempdir().unwrap();
    for ext in ["bag", "mcap", "csv"] {
        let path = dir.path().join(format!("x.{ext}"));
        let e = write_output(&path, &bad, robot).unwrap_err();
        assert!(e.to_string().contains("array q"), "{e}");
        assert!(!path.exists());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}

/// `--encoding cdr`: the recording as an MCAP file of ROS 2 messages (`ros2msg` schemas named
/// `pkg/msg/Type`, `cdr` messages, a header without `seq`) imports through the shipped
/// `configs/imports/sim-bag.toml` to exactly the store the ROS 1 bag of the same recording gives.
#[test]
fn a_ros2_cdr_mcap_imports_to_exactly_the_store_the_ros1_bag_gives() {
    use mshgnn_data::import::{import, Mapping};
    use mshgnn_data::msg::{MessageEncoding, SchemaEncoding};
    let (robot, rec) = cheetah();
    let dir = tempfile::tempdir().unwrap();
    let bag = dir.path().join("trot.bag");
    let cdr = dir.path().join("cdr").join("trot.mcap");
    std::fs::create_dir(dir.path().join("cdr")).unwrap();
    write_bag(&bag, rec, robot, BagCompression::Lz4).unwrap();
    let format = mshgnn_sim::write_output_with(&cdr, rec, robot, MessageEncoding::Cdr).unwrap();
    assert_eq!(format, OutputFormat::Mcap);
    let log = open_log(&cdr).unwrap();
    let js: Vec<_> = log.channels_on(JOINT_STATES_TOPIC).collect();
    assert_eq!(js[0].type_name, "sensor_msgs/msg/JointState");
    assert_eq!(js[0].schema_encoding, SchemaEncoding::Ros2Msg);
    assert_eq!(js[0].message_encoding, MessageEncoding::Cdr);
    assert!(!js[0].schema.contains("seq"));
    let mapping = Mapping::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/imports/sim-bag.toml"),
    )
    .unwrap();
    let from_bag = import(&mapping, robot, &[bag], &mut ()).unwrap();
    let from_cdr = import(&mapping, robot, std::slice::from_ref(&cdr), &mut ()).unwrap();
    assert_eq!(from_cdr.sequences, from_bag.sequences);
    assert_eq!(from_cdr.messages, from_bag.messages);
    // CDR is for MCAP only.
    let e =
        mshgnn_sim::write_output_with(&dir.path().join("x.bag"), rec, robot, MessageEncoding::Cdr)
            .unwrap_err()
            .to_string();
    assert!(e.contains("x.bag") && e.contains(".mcap"), "{e}");
}
