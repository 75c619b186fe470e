//! `f(g . x) = g . f(x)` for every model, head and group element, on random inputs through random
//! weights; and the checks that show it can fail.

use crate::common;

use mshgnn_model::{check_equivariance, Channel, ModelKind, ModelSpec, Network, Task, WindowNorm};
use mshgnn_morphology::Robot;
use std::path::PathBuf;

fn robot(name: &str) -> Robot {
    common::shipped_robot(name)
}

fn spec(robot: &str, group: &str, task: Task, grf_dims: usize) -> ModelSpec {
    common::small_spec(robot, group, (task, grf_dims), 16, 5)
}

use crate::common::HEADS;

fn max_error(spec: &ModelSpec, robot: &Robot, seed: u64) -> f64 {
    let device = mshgnn_model::backend::ndarray();
    let net = Network::new(spec, robot).unwrap_or_else(|e| panic!("{e}"));
    let model = net.init(&device).unwrap();
    let report = check_equivariance(&net, &model, 4, seed, &device);
    assert_eq!(report.per_element.len(), net.symmetries.len());
    report.max_rel_error
}

fn check_all_heads(robot_name: &str, group: &str) {
    let r = robot(robot_name);
    for (task, dims) in HEADS {
        let e = max_error(&spec(robot_name, group, task, dims), &r, 3);
        assert!(e < 1e-4, "{robot_name} {group} {task:?} {dims}: {e:e}");
    }
}

#[test]
fn every_head_is_equivariant_under_mini_cheetah_k4() {
    check_all_heads("mini_cheetah", "k4");
}

#[test]
fn every_head_is_equivariant_under_mini_cheetah_c2() {
    check_all_heads("mini_cheetah", "c2");
}

#[test]
fn every_head_is_equivariant_under_a1_c2() {
    check_all_heads("a1", "c2");
}

#[test]
fn every_head_is_equivariant_under_solo_k4() {
    check_all_heads("solo", "k4");
}

#[test]
fn every_head_is_equivariant_under_solo_c2() {
    check_all_heads("solo", "c2");
}

#[test]
fn every_head_is_equivariant_under_tripod_c3() {
    check_all_heads("tripod", "c3");
}

#[test]
fn paper_literal_encoder_fails_the_check_on_c3() {
    let r = robot("tripod");
    let mut s = spec("tripod", "c3", Task::Grf, 3);
    s.paper_literal_encoder = true;
    let e = max_error(&s, &r, 5);
    assert!(
        e > 1e-2,
        "the literal encoder rho(g_p) should break C3 equivariance, got {e:e}"
    );
}

#[test]
fn paper_literal_encoder_agrees_with_ours_on_involutive_groups() {
    // On C2 and K4 every element is its own inverse: the negative test cannot fail there.
    let r = robot("mini_cheetah");
    let mut s = spec("mini_cheetah", "k4", Task::Grf, 3);
    s.paper_literal_encoder = true;
    assert!(max_error(&s, &r, 5) < 1e-4);
}

#[test]
fn a_corrupted_encoder_fails_the_check_on_k4() {
    let r = robot("mini_cheetah");
    let s = spec("mini_cheetah", "k4", Task::Contact, 3);
    let device = mshgnn_model::backend::ndarray();
    let mut net = Network::new(&s, &r).unwrap();
    // Flip the sign a single joint node applies: the encoder no longer inverts rho(g_p).
    let joint_rows = &mut net.encoder.types[1].rows;
    let last = joint_rows.len() - 1;
    joint_rows[last][0].1 *= -1.0;
    let model = net.init(&device).unwrap();
    let report = check_equivariance(&net, &model, 4, 1, &device);
    assert!(report.max_rel_error > 1e-3, "{:?}", report.per_element);
}

#[test]
fn mi_hgnn_is_equivariant_to_leg_permutations_without_signs() {
    let r = robot("mini_cheetah");
    for (task, dims) in HEADS {
        let mut s = spec("mini_cheetah", "k4", task, dims);
        s.kind = ModelKind::MiHgnn;
        let e = max_error(&s, &r, 2);
        assert!(e < 1e-4, "{task:?}: {e:e}");
    }
}

#[test]
fn per_channel_normalisation_is_refused_for_c3_and_allowed_for_k4() {
    let mut s = spec("tripod", "c3", Task::Grf, 3);
    s.window_norm = WindowNorm::PerChannel;
    let e = Network::new(&s, &robot("tripod")).unwrap_err().to_string();
    assert!(e.contains("per-channel") && e.contains("per-vector"), "{e}");
    let mut s = spec("mini_cheetah", "k4", Task::Grf, 3);
    s.window_norm = WindowNorm::PerChannel;
    assert!(max_error(&s, &robot("mini_cheetah"), 4) < 1e-4);
}

#[test]
fn vertical_force_head_is_refused_when_a_group_element_moves_z() {
    // The two-leg fixture with a generator that turns z upside down (a 180-degree roll).
    let fixtures = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../morphology/tests/fixtures");
    let dir = std::env::temp_dir().join(format!("mshgnn-z-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let toml = format!(
        "urdf = {:?}\nbase = \"base\"\nbranches = [{{ name = \"L\", foot = \"L_foot\" }}, {{ name = \"R\", foot = \"R_foot\" }}]\n[[generators]]\nname = \"roll\"\npermutation = [\"R\", \"L\"]\nrotation = [[1, 0, 0], [0, -1, 0], [0, 0, -1]]\njoint_signs = [[1, -1], [1, -1]]\n[groups]\nc2 = [\"roll\"]\n",
        fixtures.join("two_leg.urdf")
    );
    let path = dir.join("symmetry.toml");
    std::fs::write(&path, toml).unwrap();
    let r = Robot::from_symmetry_file(&path, None).unwrap();
    let mut s = spec("x", "c2", Task::Grf, 1);
    s.inputs = vec![Channel::JointPos];
    let e = Network::new(&s, &r).unwrap_err().to_string();
    let _ = std::fs::remove_dir_all(&dir);
    assert!(e.contains("1-D") && e.contains("roll"), "{e}");
}

#[test]
fn outputs_that_are_not_finite_or_missing_fail_the_check() {
    // A NaN compares as no error at all: without the finiteness check, NaN weights passed.
    let r = robot("solo");
    let net = Network::new(&spec("solo", "k4", Task::Com, 3), &r).unwrap();
    let n_out = net.decoder.n_out;
    let nan =
        mshgnn_model::check_equivariance_with(&net, 3, 0, |x| vec![f32::NAN; x.len() * n_out]);
    assert!(!nan.finite);
    assert!(nan.max_rel_error.is_infinite());
    let short = mshgnn_model::check_equivariance_with(&net, 3, 0, |_| Vec::new());
    assert!(!short.finite);
    let device = mshgnn_model::backend::ndarray();
    let model = net.init(&device).unwrap();
    let fine = check_equivariance(&net, &model, 3, 0, &device);
    assert!(fine.finite && fine.max_rel_error < 1e-4);
}

/// The momentum nets on Solo (paper, Experiments) run on a graph without foot nodes
/// (docs/reference.md#parameter-counts); Burn's forward stays equivariant on it under every
/// element of C2 and K4, and MI-HGNN under K4's leg permutations.
fn foot_less_momentum_error(kind: ModelKind, group: &str) -> f64 {
    let r = robot("solo");
    let mut s = spec("solo", group, Task::Com, 3);
    s.kind = kind;
    let net = Network::new(&s, &r).unwrap();
    assert!(
        net.graph.feet.is_empty(),
        "{kind:?} {group}: the graph has feet"
    );
    assert_eq!(net.topology.counts[2], 0);
    max_error(&s, &r, 7)
}

#[test]
fn momentum_graph_without_feet_is_equivariant_under_k4() {
    let e = foot_less_momentum_error(ModelKind::MsHgnn, "k4");
    assert!(e < 1e-4, "{e:e}");
    let e = foot_less_momentum_error(ModelKind::MiHgnn, "k4");
    assert!(e < 1e-4, "MI-HGNN: {e:e}");
}

#[test]
fn momentum_graph_without_feet_is_equivariant_under_c2() {
    let e = foot_less_momentum_error(ModelKind::MsHgnn, "c2");
    assert!(e < 1e-4, "{e:e}");
}
