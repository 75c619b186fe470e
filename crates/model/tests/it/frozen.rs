//! The frozen inference path computes the same function as Burn's: against `MsHgnn::forward` on
//! random weights and windows to 1e-5, on every head and shipped group (C3 included), at the
//! paper's size too; it is equivariant by itself; and it refuses malformed windows.

use crate::common;

use mshgnn_model::kinds::equivariance::random_windows;
use mshgnn_model::{
    check_equivariance_with, encode_batch, FrozenNet, ModelError, ModelKind, ModelSpec, Network,
    Task, Workspace,
};
use mshgnn_morphology::Robot;

fn robot(name: &str) -> Robot {
    common::shipped_robot(name)
}

fn spec(robot: &str, group: &str, task: Task, grf_dims: usize, hidden: usize) -> ModelSpec {
    common::small_spec(robot, group, (task, grf_dims), hidden, 4)
}

use crate::common::HEADS;

/// Largest `|frozen - burn|` relative to `max |burn|`, at batch `batch`.
fn frozen_vs_burn(s: &ModelSpec, r: &Robot, batch: usize, seed: u64) -> f64 {
    let device = mshgnn_model::backend::ndarray();
    device.seed(seed);
    let net = Network::new(s, r).unwrap_or_else(|e| panic!("{e}"));
    let model = net.init(&device).unwrap();
    let frozen = FrozenNet::new(&model, &net.encoder).unwrap();
    let windows = random_windows(&net, batch, seed);
    let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();
    let burn: Vec<f32> = model
        .forward(encode_batch(&net.encoder, &refs, &device))
        .prediction
        .try_into_vec_as::<f32>()
        .unwrap();
    let mut ws = Workspace::default();
    let fast = frozen.predict(&refs, &mut ws).unwrap().to_vec();
    assert_eq!(fast.len(), burn.len());
    assert_eq!(fast.len(), batch * frozen.n_out());
    let scale = burn.iter().fold(1e-12f64, |m, v| m.max(f64::from(v.abs())));
    let err = fast
        .iter()
        .zip(&burn)
        .fold(0.0f64, |m, (a, b)| m.max(f64::from((a - b).abs())));
    err / scale
}

fn every_head_agrees(robot_name: &str, group: &str) {
    let r = robot(robot_name);
    for (task, dims) in HEADS {
        for (hidden, batch) in [(16, 1), (20, 3)] {
            let e = frozen_vs_burn(&spec(robot_name, group, task, dims, hidden), &r, batch, 7);
            assert!(
                e < 1e-5,
                "{robot_name} {group} {task:?} {dims} hidden {hidden} batch {batch}: {e:e}"
            );
        }
    }
}

#[test]
fn frozen_path_matches_burn_on_every_head_under_mini_cheetah_k4() {
    every_head_agrees("mini_cheetah", "k4");
}

#[test]
fn frozen_path_matches_burn_on_every_head_under_mini_cheetah_c2() {
    every_head_agrees("mini_cheetah", "c2");
}

#[test]
fn frozen_path_matches_burn_on_every_head_under_a1_c2_and_solo_k4() {
    every_head_agrees("a1", "c2");
    every_head_agrees("solo", "k4");
}

#[test]
fn frozen_path_matches_burn_on_every_head_under_tripod_c3() {
    every_head_agrees("tripod", "c3");
}

#[test]
fn frozen_path_matches_burn_for_mi_hgnn() {
    let r = robot("mini_cheetah");
    for (task, dims) in HEADS {
        let mut s = spec("mini_cheetah", "k4", task, dims, 16);
        s.kind = ModelKind::MiHgnn;
        let e = frozen_vs_burn(&s, &r, 2, 3);
        assert!(e < 1e-5, "{task:?} {dims}: {e:e}");
    }
}

#[test]
fn frozen_path_matches_burn_at_the_paper_size_of_the_k4_contact_net() {
    // 2,144,642 parameters: hidden 128, 8 layers, 150 steps of history, per-channel std.
    let s = common::paper_contact_spec("k4");
    let r = robot("mini_cheetah");
    assert_eq!(
        Network::new(&s, &r).unwrap().num_params().unwrap(),
        2_144_642
    );
    for batch in [1, 2] {
        let e = frozen_vs_burn(&s, &r, batch, 11);
        assert!(e < 1e-5, "batch {batch}: {e:e}");
    }
}

fn frozen_equivariance(robot_name: &str, group: &str) {
    let r = robot(robot_name);
    let device = mshgnn_model::backend::ndarray();
    for (task, dims) in HEADS {
        device.seed(5);
        let net = Network::new(&spec(robot_name, group, task, dims, 16), &r).unwrap();
        let frozen = FrozenNet::new(&net.init(&device).unwrap(), &net.encoder).unwrap();
        let mut ws = Workspace::default();
        let report = check_equivariance_with(&net, 4, 9, |x| {
            let refs: Vec<&[f32]> = x.iter().map(|w| w.as_slice()).collect();
            frozen.predict(&refs, &mut ws).unwrap().to_vec()
        });
        assert_eq!(report.per_element.len(), net.symmetries.len());
        assert!(
            report.max_rel_error < 1e-4,
            "{robot_name} {group} {task:?} {dims}: {:?}",
            report.per_element
        );
    }
}

#[test]
fn frozen_path_is_equivariant_under_k4_c2_and_c3() {
    frozen_equivariance("mini_cheetah", "k4");
    frozen_equivariance("a1", "c2");
    frozen_equivariance("tripod", "c3");
}

#[test]
fn frozen_path_refuses_an_empty_batch_and_a_short_window() {
    let device = mshgnn_model::backend::ndarray();
    let net = Network::new(
        &spec("mini_cheetah", "k4", Task::Contact, 3, 16),
        &robot("mini_cheetah"),
    )
    .unwrap();
    let frozen = FrozenNet::new(&net.init(&device).unwrap(), &net.encoder).unwrap();
    let mut ws = Workspace::default();
    assert!(matches!(
        frozen.predict(&[], &mut ws),
        Err(ModelError::EmptyBatch)
    ));
    let good = vec![0.5f32; frozen.window_len()];
    let short = vec![0.5f32; frozen.window_len() - 1];
    match frozen.predict(&[&good, &short], &mut ws) {
        Err(ModelError::WindowLength {
            index, expected, ..
        }) => {
            assert_eq!(index, 1);
            assert_eq!(expected, frozen.window_len());
        }
        other => panic!("expected a window-length error, got {other:?}"),
    }
}

#[test]
fn workspace_reuse_gives_the_same_prediction() {
    let device = mshgnn_model::backend::ndarray();
    device.seed(2);
    let s = spec("solo", "k4", Task::Grf, 3, 16);
    let net = Network::new(&s, &robot("solo")).unwrap();
    let frozen = FrozenNet::new(&net.init(&device).unwrap(), &net.encoder).unwrap();
    let windows = random_windows(&net, 3, 4);
    let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();
    let mut ws = Workspace::default();
    let first = frozen.predict(&refs, &mut ws).unwrap().to_vec();
    let _ = frozen.predict(&refs[..1], &mut ws).unwrap();
    let again = frozen.predict(&refs, &mut ws).unwrap().to_vec();
    assert_eq!(first, again);
}

/// Every head, a C3 net and an MI-HGNN (`mi_hidden` wide), for the two-thread tests.
fn two_thread_cases(mi_hidden: usize) -> Vec<(ModelSpec, &'static str)> {
    let mut mi = spec("a1", "c2", Task::Grf, 1, mi_hidden);
    mi.kind = ModelKind::MiHgnn;
    vec![
        (
            spec("mini_cheetah", "k4", Task::Contact, 3, 128),
            "mini_cheetah",
        ),
        (spec("tripod", "c3", Task::Grf, 3, 20), "tripod"),
        (spec("solo", "k4", Task::Com, 3, 16), "solo"),
        (mi, "a1"),
    ]
}

#[test]
fn two_threads_give_bit_for_bit_the_prediction_of_one() {
    let device = mshgnn_model::backend::ndarray();
    for (s, name) in two_thread_cases(64) {
        device.seed(6);
        let net = Network::new(&s, &robot(name)).unwrap();
        let frozen = FrozenNet::new(&net.init(&device).unwrap(), &net.encoder).unwrap();
        for batch in [1, 3] {
            let windows = random_windows(&net, batch, 10);
            let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();
            let one = frozen
                .predict(&refs, &mut Workspace::default())
                .unwrap()
                .to_vec();
            let mut ws = Workspace::with_threads(2);
            let two = frozen.predict(&refs, &mut ws).unwrap().to_vec();
            assert_eq!(one, two, "{name} {:?} batch {batch}", s.task);
            // And again on the same workspace (buffers reused across calls).
            assert_eq!(frozen.predict(&refs, &mut ws).unwrap(), &one[..]);
        }
    }
}

#[test]
fn a_two_thread_workspace_answers_after_its_helper_naps_and_when_cloned_or_dropped() {
    let device = mshgnn_model::backend::ndarray();
    device.seed(8);
    let s = spec("mini_cheetah", "k4", Task::Contact, 3, 128);
    let net = Network::new(&s, &robot("mini_cheetah")).unwrap();
    let frozen = FrozenNet::new(&net.init(&device).unwrap(), &net.encoder).unwrap();
    let windows = random_windows(&net, 2, 4);
    let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();
    let want = frozen
        .predict(&refs, &mut Workspace::default())
        .unwrap()
        .to_vec();
    let mut ws = Workspace::with_threads(2);
    assert_eq!(frozen.predict(&refs, &mut ws).unwrap(), &want[..]);
    // Long enough for the helper to stop spinning and park: the next call must wake it.
    std::thread::sleep(mshgnn_model::HELPER_SPIN * 5);
    assert_eq!(frozen.predict(&refs, &mut ws).unwrap(), &want[..]);
    let mut copy = ws.clone();
    assert_eq!(frozen.predict(&refs, &mut copy).unwrap(), &want[..]);
    drop(ws);
    assert_eq!(frozen.predict(&refs, &mut copy).unwrap(), &want[..]);
    // Workspaces come and go without leaving a helper behind or hanging on one.
    for _ in 0..20 {
        let mut ws = Workspace::with_threads(2);
        assert_eq!(
            frozen.predict(&refs[..1], &mut ws).unwrap(),
            &want[..frozen.n_out()]
        );
    }
}

#[test]
fn frozen_path_matches_burn_and_is_equivariant_on_the_momentum_graph_without_feet() {
    let r = robot("solo");
    for (kind, group) in [
        (ModelKind::MsHgnn, "c2"),
        (ModelKind::MsHgnn, "k4"),
        (ModelKind::MiHgnn, "k4"),
    ] {
        let mut s = spec("solo", group, Task::Com, 3, 16);
        s.kind = kind;
        let net = Network::new(&s, &r).unwrap();
        assert!(
            net.graph.feet.is_empty(),
            "{kind:?} {group}: the graph has feet"
        );
        for batch in [1, 3] {
            let e = frozen_vs_burn(&s, &r, batch, 17);
            assert!(e < 1e-5, "{kind:?} {group} batch {batch}: {e:e}");
        }
        let device = mshgnn_model::backend::ndarray();
        device.seed(5);
        let frozen = FrozenNet::new(&net.init(&device).unwrap(), &net.encoder).unwrap();
        let mut ws = Workspace::default();
        let report = check_equivariance_with(&net, 4, 9, |x| {
            let refs: Vec<&[f32]> = x.iter().map(|w| w.as_slice()).collect();
            frozen.predict(&refs, &mut ws).unwrap().to_vec()
        });
        assert_eq!(report.per_element.len(), net.symmetries.len());
        assert!(
            report.max_rel_error < 1e-4,
            "{kind:?} {group}: {:?}",
            report.per_element
        );
    }
}
