//! The Solo centroidal momentum set: determinism, split sizes, the test set's group orbit.

use crate::load_robot;
use mshgnn_data::formats::{Format, TargetKind};
use mshgnn_data::solo::{
    build_solo_store, check_solo_store, generate_solo, generate_solo_with, largest_group,
    orbit_defect, orbit_extend, split_indices, split_sizes, store_exists, write_solo_store,
    Progress, SOLO_COM_FILE,
};
use mshgnn_data::store::{load_store, read_npz};
use mshgnn_data::DataError;

#[test]
fn same_seed_same_bytes() {
    let robot = load_robot("solo", None).unwrap();
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    write_solo_store(a.path(), &robot, "solo", 300, 7).unwrap();
    write_solo_store(b.path(), &robot, "solo", 300, 7).unwrap();
    for f in [
        SOLO_COM_FILE,
        "manifest.json",
        "train.npz",
        "val.npz",
        "test.npz",
    ] {
        assert_eq!(
            std::fs::read(a.path().join(f)).unwrap(),
            std::fs::read(b.path().join(f)).unwrap(),
            "{f}"
        );
    }
    let c = build_solo_store(&robot, "solo", 300, 8).unwrap();
    assert_ne!(
        std::fs::read(a.path().join(SOLO_COM_FILE)).unwrap(),
        c.com_npz
    );
}

#[test]
fn split_sizes_and_orbit_extension() {
    assert_eq!(split_sizes(100_000), (70_000, 15_000, 15_000));
    assert_eq!(split_sizes(10), (7, 1, 2));
    assert_eq!(split_sizes(1), (0, 0, 1));
    let split = split_indices(1000, 3);
    assert_eq!(
        (split.train.len(), split.val.len(), split.test.len()),
        (700, 150, 150)
    );
    let mut all: Vec<usize> = split
        .train
        .iter()
        .chain(&split.val)
        .chain(&split.test)
        .copied()
        .collect();
    all.sort();
    assert_eq!(all, (0..1000).collect::<Vec<_>>());
    assert_ne!(split.train[..10], (0..10).collect::<Vec<_>>()[..]); // shuffled

    let robot = load_robot("solo", None).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let (m, store) = write_solo_store(dir.path(), &robot, "solo", 1000, 3).unwrap();
    assert_eq!(store.group.key, "k4");
    assert_eq!(store.group.order(), 4);
    let sizes: Vec<(&str, usize, Option<&str>)> = m
        .sequences
        .iter()
        .map(|s| (s.name.as_str(), s.samples, s.split.as_deref()))
        .collect();
    assert_eq!(
        sizes,
        vec![
            ("train", 700, Some("train")),
            ("val", 150, Some("val")),
            ("test", 600, Some("test"))
        ]
    );
    assert_eq!(m.format, Format::GeneratedCom);
    assert_eq!(m.rate_hz, None);
    assert_eq!(m.targets.kind, TargetKind::Com);
    assert_eq!(
        m.targets.names,
        ["lin_x", "lin_y", "lin_z", "ang_x", "ang_y", "ang_z"]
    );
    let g = m.generator.as_ref().unwrap();
    assert_eq!((g.samples, g.seed, g.group.as_str()), (1000, 3, "k4"));
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("manifest.json")).unwrap()).unwrap();
    assert_eq!(json["rate_hz"], serde_json::Value::Null);
    assert_eq!(json["generator"]["group"], "k4");

    // The store's train rows are the shuffled samples of solo-com.npz.
    let (_, seqs) = load_store(dir.path()).unwrap();
    let bytes = std::fs::read(dir.path().join(SOLO_COM_FILE)).unwrap();
    let x = read_npz::<f64>(&dir.path().join(SOLO_COM_FILE), &bytes, "X").unwrap();
    let y = read_npz::<f64>(&dir.path().join(SOLO_COM_FILE), &bytes, "Y").unwrap();
    assert_eq!(x.shape(), &[1000, 24]);
    assert_eq!(y.shape(), &[1000, 6]);
    for (row, &i) in split.train.iter().enumerate().take(50) {
        for c in 0..24 {
            assert_eq!(seqs[0].inputs[row * 24 + c], x[[i, c]] as f32);
        }
        for c in 0..6 {
            assert_eq!(seqs[0].targets[row * 6 + c], y[[i, c]] as f32);
        }
    }
    // Test rows: sample-major, identity first.
    for (k, &i) in split.test.iter().enumerate().take(20) {
        for c in 0..24 {
            assert_eq!(seqs[2].inputs[(4 * k) * 24 + c], x[[i, c]] as f32);
        }
    }
}

#[test]
fn orbit_labels_equal_recomputed_momentum() {
    let robot = load_robot("solo", None).unwrap();
    let data = generate_solo(&robot, 200, 11).unwrap();
    let group = largest_group(&robot).unwrap();
    let ext = orbit_extend(&robot, &group, &data);
    assert_eq!(ext.len(), 800);
    let defect = orbit_defect(&robot, &ext, usize::MAX).unwrap();
    assert!(defect < 1e-9, "relative deviation {defect}");
    // And the labels themselves are the momentum of the generated states.
    for i in 0..200 {
        let (q, dq, h) = data.sample(i);
        assert_eq!(robot.tree.centroidal_momentum(q, dq).unwrap(), h);
    }
    // Non-trivial: the gs image of a sample differs from it.
    assert_ne!(ext.sample(1).2, ext.sample(0).2);
}

#[test]
fn columns_follow_robot_joint_order() {
    let robot = load_robot("solo", None).unwrap();
    let names = robot.tree.joint_names();
    assert_eq!(names[0..3], ["FL_HAA", "FL_HFE", "FL_KFE"]);
    let data = generate_solo(&robot, 500, 5).unwrap();
    // Column j of q is joint j: within its limits (clipped to [-pi, pi]), and dq within its
    // velocity range.
    let ranges = robot.tree.sampling_ranges();
    for i in 0..500 {
        let (q, dq, _) = data.sample(i);
        for (j, ((lo, hi), v)) in ranges.iter().enumerate() {
            assert!(q[j] >= *lo && q[j] <= *hi, "{} = {}", names[j], q[j]);
            assert!(dq[j].abs() <= *v);
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let (m, _) = write_solo_store(dir.path(), &robot, "solo", 20, 5).unwrap();
    let ch: Vec<(&str, usize, usize)> = m
        .channels
        .iter()
        .map(|c| (c.name.as_str(), c.offset, c.columns))
        .collect();
    assert_eq!(ch, vec![("q", 0, 12), ("dq", 12, 12)]);
    let bytes = std::fs::read(dir.path().join(SOLO_COM_FILE)).unwrap();
    let x = read_npz::<f64>(&dir.path().join(SOLO_COM_FILE), &bytes, "X").unwrap();
    let first = generate_solo(&robot, 20, 5).unwrap();
    let (q, dq, _) = first.sample(0);
    assert_eq!(x.row(0).to_vec(), [q, dq].concat());
}

#[test]
fn check_accepts_its_own_store_and_names_what_differs() {
    let robot = load_robot("solo", None).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let store = dir.path().join("solo-store");
    assert!(!store_exists(&store));
    write_solo_store(&store, &robot, "solo", 100, 2).unwrap();
    assert!(store_exists(&store));
    let m = check_solo_store(&store, "solo", 100, 2).unwrap();
    assert_eq!(m.format, Format::GeneratedCom);
    let e = check_solo_store(&store, "solo", 100, 3).unwrap_err();
    assert!(
        matches!(&e, DataError::StoreMismatch { key, .. } if key == "generator.seed"),
        "{e}"
    );
    assert!(
        e.to_string().contains("the store has 2, asked for 3"),
        "{e}"
    );
    let e = check_solo_store(&store, "solo", 200, 2).unwrap_err();
    assert!(e.to_string().contains("generator.samples"), "{e}");
    let e = check_solo_store(&store, "a1", 100, 2).unwrap_err();
    assert!(e.to_string().contains("robot"), "{e}");
}

#[test]
fn progress_is_told_how_far_the_sampling_got() {
    #[derive(Default)]
    struct Log(Vec<(&'static str, usize, usize)>, bool);
    impl Progress for Log {
        fn update(&mut self, what: &'static str, done: usize, total: usize) {
            self.0.push((what, done, total));
        }
        fn finish(&mut self) {
            self.1 = true;
        }
    }
    let robot = load_robot("solo", None).unwrap();
    let mut log = Log::default();
    let a = generate_solo_with(&robot, 5000, 1, &mut log).unwrap();
    assert_eq!(a, generate_solo(&robot, 5000, 1).unwrap());
    assert_eq!(
        log.0,
        vec![
            ("sampling states", 0, 5000),
            ("sampling states", 4096, 5000)
        ]
    );
    assert!(log.1);
}

/// Times the generation of the full 100,000-sample set (run with `--ignored --nocapture` in a
/// release build; not a timed unit test).
#[test]
#[ignore]
fn time_full_solo_generation() {
    let robot = load_robot("solo", None).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let t = std::time::Instant::now();
    let data = generate_solo(&robot, 100_000, 0).unwrap();
    let gen = t.elapsed().as_secs_f64();
    let t = std::time::Instant::now();
    write_solo_store(dir.path(), &robot, "solo", 100_000, 0).unwrap();
    let all = t.elapsed().as_secs_f64();
    eprintln!("generate_solo(100000): {gen:.3} s; whole store (generate, split, orbit, write): {all:.3} s");
    assert_eq!(data.len(), 100_000);
}

/// Counts the progress reports of a generation.
struct Count(usize);

impl Progress for Count {
    fn update(&mut self, _what: &'static str, _done: usize, _total: usize) {
        self.0 += 1;
    }
}

#[test]
fn a_foreign_folder_is_refused_before_any_sample_is_generated() {
    let robot = load_robot("solo", None).unwrap();
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("notes.txt"), b"mine").unwrap();
    let mut count = Count(0);
    let e = mshgnn_data::solo::write_solo_store_with(
        dir.path(),
        &robot,
        "solo",
        1_000_000,
        0,
        &mut count,
    )
    .unwrap_err();
    assert!(matches!(e, DataError::NotAStore { .. }), "{e}");
    assert_eq!(count.0, 0, "samples were generated before the refusal");
}
