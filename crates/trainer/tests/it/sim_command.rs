//! `commands::simulate::run`: writes a `.mat`, the same bytes for the same seed, refuses bad
//! options, and the shipped samples are what it makes.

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
