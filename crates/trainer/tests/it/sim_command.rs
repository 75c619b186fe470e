//! `commands::simulate::run`: writes a `.mat`, the same bytes for the same seed, refuses bad
//! options, and the shipped samples are what it makes; the `--out` extension picks the writer
//! (`.bag`, `.mcap`, `.csv` robot logs for any robot, solo included), any other is refused.

use mshgnn_data::logs::{open_log, LogFormat};
use mshgnn_data::msg::{decode, Schema, Value};
use mshgnn_trainer::commands::simulate::{run, SimulateArgs};
use std::path::PathBuf;

fn args(out: PathBuf) -> SimulateArgs {
    SimulateArgs {
        robot: "mini_cheetah".into(),
        gait: "trot".into(),
        seconds: 0.2,
        speed: 0.2,
        turn: 0.1,
        friction: 0.8,
        terrain: "flat".into(),
        noise: false,
        seed: 3,
        out,
        encoding: "ros1".into(),
    }
}

#[test]
fn simulate_writes_the_same_bytes_for_the_same_seed() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.mat");
    let b = dir.path().join("b.mat");
    run(&args(a.clone())).unwrap();
    run(&args(b.clone())).unwrap();
    let (a, b) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    assert!(a.len() > 128);
    assert_eq!(a, b);
}

/// A change to the arguments.
type Edit = fn(&mut SimulateArgs);

#[test]
fn bad_options_are_refused_with_a_message_and_nothing_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.mat");
    let cases: [(&str, Edit); 8] = [
        ("nothing to record", |a| a.seconds = 1e-9),
        ("solo", |a| a.robot = "solo".into()),
        ("--gait gallop", |a| a.gait = "gallop".into()),
        ("--terrain hilly", |a| a.terrain = "hilly".into()),
        ("--seconds", |a| a.seconds = -1.0),
        ("--seconds", |a| a.seconds = f64::NAN),
        ("--friction", |a| a.friction = 0.0),
        ("--speed", |a| a.speed = f64::INFINITY),
    ];
    for (needle, edit) in cases {
        let mut a = args(out.clone());
        edit(&mut a);
        let msg = format!("{:#}", run(&a).unwrap_err());
        assert!(msg.contains(needle), "{needle}: {msg}");
    }
    assert!(!out.exists());
}

#[test]
fn every_gait_terrain_and_noise_runs_from_the_command() {
    let dir = tempfile::tempdir().unwrap();
    for gait in ["walk", "pace", "bound", "pronk"] {
        let mut a = args(dir.path().join(format!("{gait}.mat")));
        a.gait = gait.into();
        a.seconds = 0.05;
        a.terrain = "rough".into();
        a.noise = true;
        run(&a).unwrap();
        assert!(a.out.exists());
    }
}

#[test]
fn shipped_simulated_samples_are_what_the_simulator_makes() {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = tempfile::tempdir().unwrap();
    for (robot, speed, file) in [
        ("mini_cheetah", "0.4", "mini_cheetah-trot.mat"),
        ("a1", "0.3", "a1-trot.mat"),
    ] {
        let out = dir.path().join(file);
        let o = assert_cmd::Command::cargo_bin("mshgnn")
            .unwrap()
            .current_dir(&root)
            .args([
                "simulate",
                "--robot",
                robot,
                "--gait",
                "trot",
                "--seconds",
                "3",
                "--speed",
                speed,
                "--seed",
                "1",
                "--out",
            ])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let shipped = std::fs::read(root.join("datasets/sim").join(file)).unwrap();
        assert!(
            std::fs::read(&out).unwrap() == shipped,
            "{file} differs from a fresh simulation"
        );
    }
}

#[test]
fn the_out_extension_picks_the_log_writer() {
    let dir = tempfile::tempdir().unwrap();
    for (file, format) in [("x.bag", LogFormat::Bag), ("x.mcap", LogFormat::Mcap)] {
        let out = dir.path().join(file);
        run(&args(out.clone())).unwrap();
        let log = open_log(&out).unwrap();
        assert_eq!(log.format(), format, "{file}");
        let topics: Vec<&str> = log.channels().iter().map(|c| c.topic.as_str()).collect();
        for t in ["/joint_states", "/imu", "/foot_contact"] {
            assert!(topics.contains(&t), "{file}: {topics:?}");
        }
        assert_eq!(
            topics
                .iter()
                .filter(|t| t.starts_with("/foot_force/"))
                .count(),
            4
        );
        // 0.2 s at the Mini-Cheetah's 1 kHz: 200 samples, one message per topic each.
        assert_eq!(log.message_count(), Some(200 * 7), "{file}");
    }
    let csv = dir.path().join("x.csv");
    run(&args(csv.clone())).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("time,q."), "{}", &text[..40]);
    assert_eq!(text.lines().count(), 201);
}

#[test]
fn logs_written_by_the_command_are_the_same_bytes_for_the_same_seed() {
    let dir = tempfile::tempdir().unwrap();
    for ext in ["bag", "mcap", "csv"] {
        let a = dir.path().join(format!("a.{ext}"));
        let b = dir.path().join(format!("b.{ext}"));
        run(&args(a.clone())).unwrap();
        run(&args(b.clone())).unwrap();
        assert!(
            std::fs::read(a).unwrap() == std::fs::read(b).unwrap(),
            "{ext}"
        );
    }
}

#[test]
fn an_out_extension_without_a_writer_is_refused_naming_the_ones_there_are() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.txt");
    let msg = format!("{:#}", run(&args(out.clone())).unwrap_err());
    for needle in ["--out", "\"txt\"", ".mat", ".bag", ".mcap", ".csv"] {
        assert!(msg.contains(needle), "{needle}: {msg}");
    }
    assert!(!out.exists());
    let o = assert_cmd::Command::cargo_bin("mshgnn")
        .unwrap()
        .args([
            "simulate",
            "--robot",
            "mini_cheetah",
            "--seconds",
            "0.01",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains(".bag") && stderr.contains(".csv"),
        "{stderr}"
    );
    assert!(!out.exists());
}

#[test]
fn solo_simulates_to_a_bag_naming_its_own_joints_and_feet() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("solo.bag");
    let mut a = args(out.clone());
    a.robot = "solo".into();
    run(&a).unwrap();
    let log = open_log(&out).unwrap();
    let c = log.channels_on("/joint_states").next().unwrap().clone();
    let schema = Schema::parse(&c.type_name, &c.schema, c.schema_encoding).unwrap();
    let m = log
        .messages(Some(&["/joint_states"]))
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
    let v = decode(&schema, c.message_encoding, &m.data).unwrap();
    let names = v.get("name").and_then(Value::as_array).unwrap();
    assert_eq!(names.len(), 12);
    assert!(names.iter().all(|n| !n.as_str().unwrap().is_empty()));
    let forces = log
        .channels()
        .iter()
        .filter(|c| c.topic.starts_with("/foot_force/"))
        .count();
    assert_eq!(forces, 4);
}
