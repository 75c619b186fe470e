//! Physical checks of the simulator: force balance, joint torques against J^T f, the IMU at rest,
//! a steady trot's forces, contacts and duty factor, and the `.mat` output read back through the
//! project's umich-contact reader.

use mshgnn_morphology::{Motion, Robot};
use mshgnn_trainer::data::convert::{MatConverter, ReadOptions};
use mshgnn_trainer::data::formats::{QUADSDK_GRF, UMICH_CONTACT};
use mshgnn_trainer::robots::load_robot;
use mshgnn_trainer::sim::world::GRAVITY;
use mshgnn_trainer::sim::{
    recording_mat_bytes, simulate, write_recording, Gait, Recording, SimConfig,
};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

fn robot() -> Robot {
    load_robot("mini_cheetah", None).unwrap()
}

fn stand(seconds: f64) -> (Robot, Recording) {
    let r = robot();
    let rec = simulate(
        &r,
        &SimConfig {
            gait: Gait::Stand,
            seconds,
            ..Default::default()
        },
    )
    .unwrap();
    (r, rec)
}

/// Mean total vertical ground force over samples `from..`.
fn mean_vertical_force(rec: &Recording, from: usize) -> f64 {
    let nf = rec.n_feet;
    let n = rec.len() - from;
    (from..rec.len())
        .map(|r| {
            (0..nf)
                .map(|f| rec.force[r * 3 * nf + 3 * f + 2])
                .sum::<f64>()
        })
        .sum::<f64>()
        / n as f64
}

#[test]
fn standing_robot_carries_its_weight_and_torques_match_jt_f() {
    let (robot, rec) = stand(1.5);
    assert_eq!(rec.falls, 0);
    let tree = &robot.tree;
    let from = rec.len() - (0.5 * rec.rate_hz) as usize;
    let mg = rec.mass * GRAVITY;
    let fz = mean_vertical_force(&rec, from);
    let rel = (fz - mg).abs() / mg;
    println!(
        "stand: mean vertical force {fz:.3} N, m g {mg:.3} N, error {:.4} %",
        100.0 * rel
    );
    assert!(rel < 0.01, "vertical force {fz} vs m g {mg}");

    // Per leg: tau = -J^T f - (moments of the leg's own weight), world frame, averaged.
    let nj = rec.n_joints;
    let nf = rec.n_feet;
    let g = Vector3::new(0.0, 0.0, -GRAVITY);
    let zeros = vec![0.0; nj];
    let mut measured = vec![0.0; nj];
    let mut predicted = vec![0.0; nj];
    for r in from..rec.len() {
        let q = &rec.q[r * nj..(r + 1) * nj];
        let o = &rec.base_quat[r * 4..r * 4 + 4];
        let rot = UnitQuaternion::from_quaternion(Quaternion::new(o[3], o[0], o[1], o[2]));
        let s = tree.body_states(q, &zeros).unwrap();
        for branch in &tree.branches {
            let foot = &tree.feet[branch.foot];
            let p = rot * (s.poses[foot.body] * foot.pose).translation.vector;
            let f = Vector3::new(
                rec.force[r * 3 * nf + 3 * branch.foot],
                rec.force[r * 3 * nf + 3 * branch.foot + 1],
                rec.force[r * 3 * nf + 3 * branch.foot + 2],
            );
            for &j in &branch.joints {
                let joint = &tree.joints[j];
                let Motion::Revolute(axis) = joint.motion else {
                    unreachable!()
                };
                let frame = s.poses[joint.parent] * joint.origin;
                let a = rot * (frame.rotation * axis.into_inner());
                let o = rot * frame.translation.vector;
                // Bodies distal to joint j on this branch: the children of j and below.
                let pos = branch.joints.iter().position(|&x| x == j).unwrap();
                let mut weight = Vector3::zeros();
                for &k in &branch.joints[pos..] {
                    let b = tree.joints[k].child;
                    let c = rot * (s.poses[b] * tree.bodies[b].inertia.com).coords;
                    weight += (c - o).cross(&(g * tree.bodies[b].inertia.mass));
                }
                predicted[j] += -a.dot(&(p - o).cross(&f)) - a.dot(&weight);
                measured[j] += rec.tau[r * nj + j];
            }
        }
    }
    for branch in &tree.branches {
        let m: Vec<f64> = branch.joints.iter().map(|&j| measured[j]).collect();
        let p: Vec<f64> = branch.joints.iter().map(|&j| predicted[j]).collect();
        let diff = m
            .iter()
            .zip(&p)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        let norm = m.iter().map(|a| a * a).sum::<f64>().sqrt();
        let n = (rec.len() - from) as f64;
        println!(
            "leg {}: tau {:?}, -J^T f - weight {:?}, relative error {:.3} %",
            branch.name,
            m.iter().map(|x| x / n).collect::<Vec<_>>(),
            p.iter().map(|x| x / n).collect::<Vec<_>>(),
            100.0 * diff / norm
        );
        assert!(
            diff < 0.05 * norm,
            "leg {}: torques {m:?} vs {p:?}",
            branch.name
        );
    }
}

#[test]
fn imu_at_rest_reads_plus_g_along_base_z() {
    let (_, rec) = stand(1.0);
    let from = rec.len() - (0.5 * rec.rate_hz) as usize;
    let n = (rec.len() - from) as f64;
    let mut mean = [0.0; 3];
    for r in from..rec.len() {
        for (m, x) in mean.iter_mut().zip(&rec.imu_acc[3 * r..3 * r + 3]) {
            *m += x / n;
        }
    }
    println!("IMU specific force at rest: {mean:?}");
    assert!((mean[2] - GRAVITY).abs() < 0.01 * GRAVITY, "{mean:?}");
    assert!(mean[0].abs() < 0.1 && mean[1].abs() < 0.1, "{mean:?}");
}

#[test]
fn steady_trot_carries_weight_with_consistent_contacts_and_duty() {
    let robot = robot();
    let rec = simulate(
        &robot,
        &SimConfig {
            gait: Gait::Trot,
            seconds: 2.0,
            speed: 0.3,
            ..Default::default()
        },
    )
    .unwrap();
    println!(
        "trot: falls {}, fallen fraction {}, {:.0} steps/s, final x {:.3}",
        rec.falls,
        rec.fallen_fraction,
        rec.steps_per_second,
        rec.base_pos[3 * (rec.len() - 1)]
    );
    assert_eq!(rec.falls, 0);
    // The last three whole cycles (period 0.4 s).
    let from = rec.len() - (1.2 * rec.rate_hz) as usize;
    let mg = rec.mass * GRAVITY;
    let fz = mean_vertical_force(&rec, from);
    let rel = (fz - mg).abs() / mg;
    println!(
        "trot: mean vertical force {fz:.3} N vs m g {mg:.3} N ({:.3} %)",
        100.0 * rel
    );
    assert!(rel < 0.05);
    let nf = rec.n_feet;
    let (mut on, mut on_loaded, mut off, mut off_loaded) = (0, 0, 0, 0);
    for r in from..rec.len() {
        for f in 0..nf {
            let fzf = rec.force[r * 3 * nf + 3 * f + 2];
            if rec.contacts[r * nf + f] == 1.0 {
                on += 1;
                if fzf > 1.0 {
                    on_loaded += 1;
                }
            } else {
                off += 1;
                if fzf.abs() > 1e-9 {
                    off_loaded += 1;
                }
            }
        }
    }
    println!("contact samples {on} ({on_loaded} carrying > 1 N), air samples {off} ({off_loaded} with force)");
    assert!(on_loaded as f64 >= 0.9 * on as f64);
    assert_eq!(off_loaded, 0);
    for f in 0..nf {
        let duty = (from..rec.len())
            .map(|r| rec.contacts[r * nf + f])
            .sum::<f64>()
            / (rec.len() - from) as f64;
        println!("foot {f}: measured duty factor {duty:.3} (commanded 0.6)");
        assert!((duty - 0.6).abs() < 0.12, "foot {f}: duty {duty}");
    }
}

#[test]
fn written_mat_reads_back_through_the_umich_contact_reader_unchanged() {
    let (robot, rec) = stand(0.2);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sim_stand.mat");
    write_recording(&path, &rec, &robot).unwrap();
    let converter = MatConverter::new(
        &UMICH_CONTACT,
        &robot,
        "mini_cheetah",
        ReadOptions::default(),
    )
    .unwrap();
    let seq = converter.convert(&path).unwrap();
    assert_eq!(seq.samples, rec.len());
    let (nj, nf) = (rec.n_joints, rec.n_feet);
    let width = 6 + 3 * nj + 6 * nf;
    for r in 0..rec.len() {
        let row = &seq.inputs[r * width..(r + 1) * width];
        let mut expected: Vec<f32> = Vec::with_capacity(width);
        for src in [
            &rec.imu_acc[3 * r..3 * r + 3],
            &rec.imu_omega[3 * r..3 * r + 3],
        ] {
            expected.extend(src.iter().map(|&x| x as f32));
        }
        for src in [&rec.q, &rec.dq, &rec.tau] {
            expected.extend(src[r * nj..(r + 1) * nj].iter().map(|&x| x as f32));
        }
        for src in [&rec.p, &rec.v] {
            expected.extend(src[r * 3 * nf..(r + 1) * 3 * nf].iter().map(|&x| x as f32));
        }
        assert_eq!(row, &expected[..], "row {r}");
        let targets: Vec<f32> = rec.contacts[r * nf..(r + 1) * nf]
            .iter()
            .map(|&x| x as f32)
            .collect();
        assert_eq!(&seq.targets[r * nf..(r + 1) * nf], &targets[..]);
    }
}

#[test]
fn same_seed_gives_the_same_bytes() {
    let robot = robot();
    let config = SimConfig {
        gait: Gait::Trot,
        seconds: 0.1,
        speed: 0.2,
        seed: 7,
        ..Default::default()
    };
    let a = simulate(&robot, &config).unwrap();
    let b = simulate(&robot, &config).unwrap();
    let layout = mshgnn_trainer::sim::layout_for(&robot);
    assert_eq!(
        recording_mat_bytes(&a, &robot, layout).unwrap(),
        recording_mat_bytes(&b, &robot, layout).unwrap()
    );
}

#[test]
fn a1_stands_at_500_hz_and_reads_back_through_the_quadsdk_grf_reader() {
    let robot = load_robot("a1", None).unwrap();
    let rec = simulate(
        &robot,
        &SimConfig {
            gait: Gait::Stand,
            seconds: 1.0,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(rec.rate_hz, 500.0);
    assert_eq!(rec.len(), 500);
    assert_eq!(rec.falls, 0);
    let mg = rec.mass * GRAVITY;
    let fz = mean_vertical_force(&rec, 250);
    println!("a1 stand: mean vertical force {fz:.3} N vs m g {mg:.3} N");
    assert!((fz - mg).abs() < 0.01 * mg);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a1_stand.mat");
    write_recording(&path, &rec, &robot).unwrap();
    let converter = MatConverter::new(&QUADSDK_GRF, &robot, "a1", ReadOptions::default()).unwrap();
    let seq = converter.convert(&path).unwrap();
    assert_eq!(seq.samples, rec.len());
    // Targets: the world forces rotated into the base frame, robot foot order.
    let nf = rec.n_feet;
    let r = rec.len() - 1;
    let o = &rec.base_quat[r * 4..r * 4 + 4];
    let rot = UnitQuaternion::from_quaternion(Quaternion::new(o[3], o[0], o[1], o[2]));
    for f in 0..nf {
        let w = Vector3::new(
            rec.force[r * 3 * nf + 3 * f],
            rec.force[r * 3 * nf + 3 * f + 1],
            rec.force[r * 3 * nf + 3 * f + 2],
        );
        let b = rot.inverse() * w;
        for k in 0..3 {
            let got = seq.targets[r * 3 * nf + 3 * f + k] as f64;
            assert!(
                (got - b[k]).abs() < 1e-3,
                "foot {f} axis {k}: {got} vs {}",
                b[k]
            );
        }
    }
}
