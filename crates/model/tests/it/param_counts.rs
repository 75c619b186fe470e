//! Exact parameter counts of the paper's configurations: the contact nets (hidden 128, 8 layers,
//! foot output 2) and the momentum nets on Solo, main table and appendix sweep
//! (docs/reference.md#parameter-counts).

use crate::common;

use crate::common::PAPER_IN_WIDTHS;
use burn::module::Module;
use mshgnn_graph::NodeType;
use mshgnn_model::{Channel, ModelKind, ModelSpec, Network, RelationConvConfig, Task, WindowNorm};

fn count(name: &str) -> (usize, usize) {
    let (_, topology, config) = common::variants(PAPER_IN_WIDTHS, 128, 8)
        .into_iter()
        .find(|(n, _, _)| *n == name)
        .unwrap();
    let model = config
        .init(&topology, &mshgnn_model::backend::ndarray())
        .unwrap();
    (
        model.num_params(),
        config.expected_num_params(&topology).unwrap(),
    )
}

#[test]
fn mi_hgnn_has_1_585_282_parameters() {
    assert_eq!(count("mi_hgnn"), (1_585_282, 1_585_282));
}

#[test]
fn ms_hgnn_k4_has_2_144_642_parameters() {
    assert_eq!(count("ms_hgnn_k4"), (2_144_642, 2_144_642));
}

#[test]
fn ms_hgnn_c2_has_2_407_810_parameters() {
    assert_eq!(count("ms_hgnn_c2"), (2_407_810, 2_407_810));
}

#[test]
fn relation_conv_has_2hh_plus_h_parameters() {
    let conv = RelationConvConfig::new(128).init(&mshgnn_model::backend::ndarray());
    assert_eq!(conv.num_params(), 2 * 128 * 128 + 128);
    assert!(conv.root.bias.is_none());
    assert!(conv.rel.bias.is_some());
}

#[test]
fn topologies_have_the_expected_relations() {
    let names = |t: mshgnn_model::Topology| t.relations.len();
    assert_eq!(names(common::mi_hgnn()), 5);
    assert_eq!(names(common::ms_hgnn_k4()), 7);
    assert_eq!(names(common::ms_hgnn_c2()), 8);
    for (_, topology, _) in common::variants(PAPER_IN_WIDTHS, 128, 8) {
        topology.validate().unwrap();
    }
}

/// The paper's momentum model on Solo (Experiments): joint `q`, `dq` of one step, `kind` under
/// `group`, at `hidden` x `layers`.
fn momentum_spec(kind: ModelKind, group: &str, hidden: usize, layers: usize) -> ModelSpec {
    ModelSpec {
        task: Task::Com,
        robot: "solo".into(),
        kind,
        group: Some(group.into()),
        inputs: vec![Channel::JointPos, Channel::JointVel],
        history: 1,
        hidden,
        layers,
        grf_dims: 3,
        window_norm: WindowNorm::None,
        paper_literal_encoder: false,
    }
}

/// `(Burn module's count, the network's expected count)` of a momentum model.
fn momentum_count(kind: ModelKind, group: &str, hidden: usize, layers: usize) -> (usize, usize) {
    let robot = common::shipped_robot("solo");
    let net = Network::new(&momentum_spec(kind, group, hidden, layers), &robot)
        .unwrap_or_else(|e| panic!("{e}"));
    // The core without its weights drawn: Burn counts lazy parameters without materialising them.
    let core = net
        .core
        .init(&net.topology, &mshgnn_model::backend::ndarray())
        .unwrap();
    (core.num_params(), net.num_params().unwrap())
}

const C2: (ModelKind, &str) = (ModelKind::MsHgnn, "c2");
const K4: (ModelKind, &str) = (ModelKind::MsHgnn, "k4");
const MI: (ModelKind, &str) = (ModelKind::MiHgnn, "k4");

fn assert_momentum_counts(model: (ModelKind, &str), expected: &[((usize, usize), usize)]) {
    let measured: Vec<((usize, usize), (usize, usize))> = expected
        .iter()
        .map(|&((h, l), _)| ((h, l), momentum_count(model.0, model.1, h, l)))
        .collect();
    let wanted: Vec<((usize, usize), (usize, usize))> =
        expected.iter().map(|&(size, n)| (size, (n, n))).collect();
    assert_eq!(measured, wanted, "{model:?}");
}

#[test]
fn momentum_ms_hgnn_c2_has_207_494_parameters() {
    assert_momentum_counts(C2, &[((64, 4), 207_494)]);
}

#[test]
fn momentum_ms_hgnn_k4_has_174_470_parameters() {
    assert_momentum_counts(K4, &[((64, 4), 174_470)]);
}

#[test]
fn momentum_mi_hgnn_has_100_102_parameters() {
    assert_momentum_counts(MI, &[((64, 4), 100_102)]);
}

#[test]
fn momentum_c2_model_size_sweep_matches_the_appendix() {
    assert_momentum_counts(
        C2,
        &[
            ((16, 4), 13_478),
            ((16, 8), 26_150),
            ((32, 4), 52_550),
            ((32, 8), 102_470),
            ((64, 4), 207_494),
            ((64, 8), 405_638),
            ((96, 4), 464_838),
            ((128, 4), 824_582),
        ],
    );
}

#[test]
fn momentum_k4_model_size_sweep_matches_the_appendix() {
    assert_momentum_counts(
        K4,
        &[
            ((16, 4), 11_366),
            ((16, 8), 21_926),
            ((32, 4), 44_230),
            ((32, 8), 85_830),
            ((64, 4), 174_470),
            ((64, 8), 339_590),
            ((96, 4), 390_726),
            ((128, 4), 692_998),
        ],
    );
}

#[test]
fn momentum_mi_hgnn_model_size_sweep_matches_the_appendix() {
    assert_momentum_counts(
        MI,
        &[
            ((16, 8), 12_934),
            ((32, 4), 25_478),
            ((32, 8), 50_438),
            ((64, 4), 100_102),
            ((64, 8), 199_174),
            ((96, 4), 223_878),
            ((128, 4), 396_806),
            ((128, 8), 791_558),
        ],
    );
}

#[test]
fn momentum_graph_has_no_foot_nodes_and_a_base_input_of_six_zeros() {
    let robot = common::shipped_robot("solo");
    for (kind, group) in [C2, K4, MI] {
        let net = Network::new(&momentum_spec(kind, group, 64, 4), &robot).unwrap();
        assert!(net.graph.feet.is_empty(), "{kind:?} {group}");
        assert_eq!(net.topology.count(NodeType::Foot), 0, "{kind:?} {group}");
        assert!(
            net.topology
                .relations
                .iter()
                .all(|r| r.src != NodeType::Foot && r.dst != NodeType::Foot),
            "{kind:?} {group}"
        );
        assert_eq!(net.encoder.in_widths(), [6, 2, 0], "{kind:?} {group}");
        let mut encoded: [Vec<f32>; 3] = Default::default();
        let window = vec![0.5; net.encoder.layout.width];
        net.encoder
            .encode_into(&window, &mut Vec::new(), &mut encoded);
        assert_eq!(encoded[0], vec![0.0; 6 * net.graph.base.len()]);
        assert!(encoded[2].is_empty());
    }
}

#[test]
fn momentum_with_foot_inputs_keeps_the_feet() {
    let robot = common::shipped_robot("solo");
    let mut spec = momentum_spec(ModelKind::MsHgnn, "k4", 16, 2);
    spec.inputs.push(Channel::FootPos);
    let net = Network::new(&spec, &robot).unwrap();
    assert_eq!(net.graph.feet.len(), 4);
    assert!(net
        .topology
        .relations
        .iter()
        .any(|r| r.src == NodeType::Foot));
    assert!(net
        .topology
        .relations
        .iter()
        .any(|r| r.dst == NodeType::Foot));
}
