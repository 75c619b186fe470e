//! `commands::simulate::run` (not yet wired into the CLI): writes a `.mat`, the same bytes for the
//! same seed, and refuses what is not implemented yet.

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

#[test]
fn unimplemented_options_say_not_yet() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.mat");
    let mut a = args(out.clone());
    a.gait = "bound".into();
    assert!(run(&a).unwrap_err().to_string().contains("not yet"));
    let mut a = args(out.clone());
    a.terrain = "rough".into();
    assert!(run(&a).unwrap_err().to_string().contains("not yet"));
    let mut a = args(out.clone());
    a.noise = true;
    assert!(run(&a).unwrap_err().to_string().contains("not yet"));
    assert!(!out.exists());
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
