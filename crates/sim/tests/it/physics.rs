//! Physical checks of the simulator: force balance, joint torques against J^T f, the IMU at rest,
//! every gait's forces, contacts and duty factor, rough terrain, sensor noise, the mirror symmetry
//! of the data, and the `.mat` output read back through the project's readers.

use crate::load_robot;
use mshgnn_data::convert::{MatConverter, ReadOptions};
use mshgnn_data::formats::{QUADSDK_GRF, UMICH_CONTACT};
use mshgnn_morphology::{Motion, Representation, Robot};
use mshgnn_sim::world::GRAVITY;
use mshgnn_sim::{
    recording_mat_bytes, simulate, write_recording, Gait, HeightMap, Recording, SimOptions, Terrain,
};
use nalgebra::{DVector, Quaternion, UnitQuaternion, Vector3};

fn robot() -> Robot {
    load_robot("mini_cheetah", None).unwrap()
}

fn stand(seconds: f64) -> (Robot, Recording) {
    let r = robot();
    let rec = simulate(
        &r,
        &SimOptions {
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
        &SimOptions {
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
    let config = SimOptions {
        gait: Gait::Trot,
        seconds: 0.1,
        speed: 0.2,
        seed: 7,
        ..Default::default()
    };
    let a = simulate(&robot, &config).unwrap();
    let b = simulate(&robot, &config).unwrap();
    let layout = mshgnn_sim::layout_for(&robot);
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
        &SimOptions {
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

/// Runs `gait` on `robot` for 2 s at 0.4 m/s and checks, over the whole cycles after the first
/// second: no fall, weight carried within 5 %, and the contact duty factor near the schedule.
fn check_gait(robot: &Robot, gait: Gait) {
    let rec = simulate(
        robot,
        &SimOptions {
            gait,
            seconds: 2.0,
            speed: 0.4,
            seed: 5,
            ..Default::default()
        },
    )
    .unwrap();
    let s = rec.summary(1.0);
    let commanded = gait.timing().duty;
    let mean_duty = s.duty.iter().sum::<f64>() / s.duty.len() as f64;
    println!(
        "{} {}: falls {}, fallen fraction {:.3}, weight ratio {:.4}, duty {:?} (mean {:.3}, \
         commanded {commanded}), speed {:.3}, {:.0} steps/s",
        robot.name(),
        gait.name(),
        rec.falls,
        rec.fallen_fraction,
        s.weight_ratio,
        s.duty
            .iter()
            .map(|d| (d * 1000.0).round() / 1000.0)
            .collect::<Vec<_>>(),
        mean_duty,
        s.speed,
        rec.steps_per_second
    );
    let name = format!("{} {}", robot.name(), gait.name());
    assert_eq!(rec.falls, 0, "{name}");
    assert!((s.weight_ratio - 1.0).abs() < 0.05, "{name}: {s:?}");
    for d in &s.scheduled_duty {
        assert!((d - commanded).abs() < 0.02, "{name}: schedule {s:?}");
    }
    // Feet touch down a little early and lift off late (soft joint PD, see datasets/README.md);
    // in the bound and the pronk the body pitches, so the rear feet stay down longer than the
    // front ones. The mean over the feet stays close to the schedule.
    assert!((mean_duty - commanded).abs() < 0.1, "{name}: {s:?}");
    for d in &s.duty {
        assert!((d - commanded).abs() < 0.3, "{name}: {s:?}");
    }
    // A foot in the air carries no force; one in contact carries some most of the time.
    let nf = rec.n_feet;
    let (mut on, mut loaded) = (0, 0);
    for r in s.from..s.to {
        for f in 0..nf {
            let fz = rec.force[r * 3 * nf + 3 * f + 2];
            if rec.contacts[r * nf + f] == 1.0 {
                on += 1;
                loaded += usize::from(fz > 1.0);
            } else {
                assert_eq!(fz, 0.0, "{name}: force on a foot in the air");
            }
        }
    }
    assert!(loaded as f64 >= 0.8 * on as f64, "{name}: {loaded} of {on}");
}

#[test]
fn every_gait_carries_its_weight_on_mini_cheetah() {
    let r = robot();
    for gait in [Gait::Walk, Gait::Pace, Gait::Bound, Gait::Pronk] {
        check_gait(&r, gait);
    }
}

#[test]
fn every_gait_carries_its_weight_on_a1() {
    let r = load_robot("a1", None).unwrap();
    for gait in [Gait::Walk, Gait::Trot, Gait::Pace, Gait::Bound, Gait::Pronk] {
        check_gait(&r, gait);
    }
}

#[test]
fn rough_terrain_is_walkable_uneven_and_deterministic() {
    let robot = robot();
    let config = SimOptions {
        gait: Gait::Trot,
        seconds: 2.0,
        speed: 0.5,
        terrain: Terrain::Rough,
        seed: 4,
        ..Default::default()
    };
    let rec = simulate(&robot, &config).unwrap();
    let s = rec.summary(1.0);
    println!(
        "rough trot: falls {}, weight ratio {:.4}, duty {:?}, speed {:.3}, {:.0} steps/s",
        rec.falls, s.weight_ratio, s.duty, s.speed, rec.steps_per_second
    );
    assert_eq!(rec.falls, 0);
    assert!((s.weight_ratio - 1.0).abs() < 0.05);
    // The ground under the feet in contact is really uneven: world foot heights spread by
    // centimetres (flat ground: all at the foot radius).
    let nf = rec.n_feet;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for r in (0..rec.len()).step_by(5) {
        let o = &rec.base_quat[r * 4..r * 4 + 4];
        let rot = UnitQuaternion::from_quaternion(Quaternion::new(o[3], o[0], o[1], o[2]));
        let base = Vector3::new(
            rec.base_pos[3 * r],
            rec.base_pos[3 * r + 1],
            rec.base_pos[3 * r + 2],
        );
        for f in 0..nf {
            if rec.contacts[r * nf + f] == 1.0 {
                let p = Vector3::new(
                    rec.p[r * 3 * nf + 3 * f],
                    rec.p[r * 3 * nf + 3 * f + 1],
                    rec.p[r * 3 * nf + 3 * f + 2],
                );
                let z = (base + rot * p).z;
                lo = lo.min(z);
                hi = hi.max(z);
            }
        }
    }
    println!("rough: contact foot heights {lo:.4} .. {hi:.4} m");
    assert!(hi - lo > 0.01 && hi - lo < 0.06, "{lo} .. {hi}");
    // Same seed, same bytes; another seed, another ground.
    let short = SimOptions {
        seconds: 1.0,
        ..config
    };
    let layout = mshgnn_sim::layout_for(&robot);
    let bytes = |c: &SimOptions| recording_mat_bytes(&simulate(&robot, c).unwrap(), &robot, layout);
    let a = bytes(&short).unwrap();
    assert_eq!(a, bytes(&short).unwrap());
    assert_ne!(a, bytes(&SimOptions { seed: 5, ..short }).unwrap());
    let map = HeightMap::rough(4, 3.0);
    assert_eq!(map.height(0.1, -0.2), 0.0, "level start");
    assert_ne!(
        map.height(1.3, 0.7),
        HeightMap::rough(5, 3.0).height(1.3, 0.7)
    );
}

#[test]
fn noise_perturbs_the_sensor_channels_by_the_documented_sigma_only() {
    let robot = load_robot("a1", None).unwrap();
    let config = SimOptions {
        gait: Gait::Trot,
        seconds: 1.0,
        speed: 0.3,
        seed: 2,
        ..Default::default()
    };
    let clean = simulate(&robot, &config).unwrap();
    let noisy = simulate(
        &robot,
        &SimOptions {
            noise: true,
            ..config
        },
    )
    .unwrap();
    assert_eq!(clean.tau, clean.tau_est);
    for (name, a, b) in [
        ("contacts", &clean.contacts, &noisy.contacts),
        ("F", &clean.force, &noisy.force),
        ("tau", &clean.tau, &noisy.tau),
        ("r_p", &clean.base_pos, &noisy.base_pos),
        ("r_o", &clean.base_quat, &noisy.base_quat),
    ] {
        assert_eq!(a, b, "{name} must stay clean");
    }
    use mshgnn_sim::noise::*;
    for (name, a, b, sigma) in [
        ("imu_acc", &clean.imu_acc, &noisy.imu_acc, SIGMA_ACC),
        ("imu_omega", &clean.imu_omega, &noisy.imu_omega, SIGMA_GYRO),
        ("q", &clean.q, &noisy.q, SIGMA_Q),
        ("qd", &clean.dq, &noisy.dq, SIGMA_DQ),
        ("tau_est", &clean.tau_est, &noisy.tau_est, SIGMA_TAU_EST),
    ] {
        let n = a.len() as f64;
        let d: Vec<f64> = a.iter().zip(b.iter()).map(|(x, y)| y - x).collect();
        let mean = d.iter().sum::<f64>() / n;
        let sd = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
        println!("{name}: noise mean {mean:.2e}, sd {sd:.4e} (documented {sigma})");
        // n >= 1,500 draws: the sample sd is within 5 % of sigma with overwhelming probability.
        assert!(
            (sd / sigma - 1.0).abs() < 0.05,
            "{name}: sd {sd} vs {sigma}"
        );
        assert!(mean.abs() < 0.2 * sigma, "{name}: mean {mean}");
    }
    // Foot positions and velocities follow the noisy encoders through forward kinematics.
    assert_ne!(clean.p, noisy.p);
    assert_ne!(clean.v, noisy.v);
}

/// One recorded channel of both runs: name, run a, run b, row width, the mirror map.
type Channel<'a> = (
    &'a str,
    &'a [f64],
    &'a [f64],
    usize,
    &'a dyn Fn(&[f64]) -> Vec<f64>,
);

/// Deviation of `b` from `map(a)` over samples `0..n`, relative to the RMS of `a`: the largest
/// and the RMS deviation.
fn mirror_error(
    a: &[f64],
    b: &[f64],
    width: usize,
    n: usize,
    map: &dyn Fn(&[f64]) -> Vec<f64>,
) -> (f64, f64) {
    let (mut worst, mut ss, mut dd) = (0.0_f64, 0.0, 0.0);
    for r in 0..n {
        let row = &a[r * width..(r + 1) * width];
        ss += row.iter().map(|x| x * x).sum::<f64>();
        let m = map(row);
        for (x, y) in m.iter().zip(&b[r * width..(r + 1) * width]) {
            worst = worst.max((x - y).abs());
            dd += (x - y).powi(2);
        }
    }
    let rms = (ss / (n * width) as f64).sqrt().max(1e-12);
    (worst / rms, (dd / (n * width) as f64).sqrt() / rms)
}

#[test]
fn mirrored_command_gives_mirrored_data() {
    // Turning left and turning right, from the same exactly level start, are each other's
    // sagittal mirror images: the C2 generator of the robot maps one recording onto the other
    // (left and right legs swapped, joint signs from the symmetry file, y of polar vectors and
    // x, z of the angular velocity negated). A trot's mirror image is the trot half a cycle on.
    let robot = robot();
    let tree = &robot.tree;
    let group = robot.group("c2").unwrap();
    let rep = Representation::new(&group.elements[1].action, tree);
    let base = SimOptions {
        gait: Gait::Trot,
        seconds: 1.0,
        speed: 0.4,
        turn: 0.5,
        yaw_jitter: 0.0,
        seed: 1,
        ..Default::default()
    };
    let a = simulate(&robot, &base).unwrap();
    let b = simulate(
        &robot,
        &SimOptions {
            turn: -0.5,
            phase: 0.5,
            ..base
        },
    )
    .unwrap();
    assert_eq!((a.falls, b.falls), (0, 0));
    let (nj, nf) = (a.n_joints, a.n_feet);
    let joints = |x: &[f64]| {
        rep.act_joints(&DVector::from_column_slice(x))
            .as_slice()
            .to_vec()
    };
    let feet3 = |x: &[f64]| {
        (&rep.foot_vectors * DVector::from_column_slice(x))
            .as_slice()
            .to_vec()
    };
    let feet1 = |x: &[f64]| {
        (&rep.foot_labels * DVector::from_column_slice(x))
            .as_slice()
            .to_vec()
    };
    let vector = |x: &[f64]| {
        (rep.vector * Vector3::new(x[0], x[1], x[2]))
            .as_slice()
            .to_vec()
    };
    let pseudo = |x: &[f64]| {
        (rep.pseudo_vector * Vector3::new(x[0], x[1], x[2]))
            .as_slice()
            .to_vec()
    };
    let channels: [Channel; 10] = [
        ("imu_acc", &a.imu_acc, &b.imu_acc, 3, &vector),
        ("imu_omega", &a.imu_omega, &b.imu_omega, 3, &pseudo),
        ("q", &a.q, &b.q, nj, &joints),
        ("qd", &a.dq, &b.dq, nj, &joints),
        ("tau", &a.tau, &b.tau, nj, &joints),
        ("p", &a.p, &b.p, 3 * nf, &feet3),
        ("v", &a.v, &b.v, 3 * nf, &feet3),
        ("F", &a.force, &b.force, 3 * nf, &feet3),
        ("contacts", &a.contacts, &b.contacts, nf, &feet1),
        ("r_p", &a.base_pos, &b.base_pos, 3, &vector),
    ];
    // The mirror error grows from round-off: rapier's solver is f32 and visits contacts and links
    // in a fixed order that is not mirror-symmetric, and the controller feeds the differences
    // back. Measured (printed below, RMS of the deviation over the RMS of the signal, first
    // 0.5 s): q, p, r_p ~1e-4; qd, tau, v, imu_omega ~5e-3..9e-3; imu_acc 3.6e-2 and F 6.3e-2
    // (per-step contact impulses, where the solver's split between feet chatters); contact labels
    // identical. Comparing without the mirror map gives 0.15 for q, a thousand times more (the
    // negative control below). Tolerances: 3-10 times the measured values.
    let tolerance = |name: &str| match name {
        "q" | "p" | "r_p" => 1e-3,
        "qd" | "tau" | "v" | "imu_omega" => 3e-2,
        _ => 0.2,
    };
    let mut errors = Vec::new();
    for (name, x, y, w, map) in channels {
        let e = [50, 100, 250, 500, a.len()].map(|n| mirror_error(x, y, w, n, map));
        let f = |v: &[(f64, f64); 5], k: usize| {
            v.iter()
                .map(|p| format!("{:.1e}", if k == 0 { p.0 } else { p.1 }))
                .collect::<Vec<_>>()
                .join(" ")
        };
        println!(
            "mirror {name:9}: over 0.05 0.1 0.25 0.5 1 s, max/RMS {} | rms/RMS {}",
            f(&e, 0),
            f(&e, 1)
        );
        errors.push((name, e));
    }
    for (name, e) in &errors {
        let (_, rms_05) = e[3];
        if *name == "contacts" {
            // 0/1 labels: rms/RMS < 0.1 means under 1 % of the foot samples differ.
            assert!(rms_05 < 0.1, "contacts: {rms_05}");
        } else {
            assert!(rms_05 < tolerance(name), "{name}: {rms_05}");
        }
    }
    // Negative control: without the mirror map the runs disagree (measured 0.15).
    let (_, unmirrored) = mirror_error(&a.q, &b.q, nj, 500, &|x: &[f64]| x.to_vec());
    println!("unmirrored q: rms/RMS {unmirrored:.2e}");
    assert!(unmirrored > 0.1, "{unmirrored}");
}
