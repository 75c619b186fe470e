//! Invalid topologies, configurations and inputs are rejected with the matching error.

use crate::common;

use burn::tensor::Tensor;
use mshgnn_graph::{Aggregation, NodeType};
use mshgnn_model::{HgnnCoreConfig, ModelError, Relation, Topology, TopologyError};

#[test]
fn validate_accepts_the_hand_built_topologies() {
    for t in [
        common::mi_hgnn(),
        common::ms_hgnn_k4(),
        common::ms_hgnn_c2(),
    ] {
        assert_eq!(t.validate(), Ok(()));
    }
}

#[test]
fn validate_rejects_adjacency_length_mismatch() {
    let mut t = common::mi_hgnn();
    t.relations[0].adjacency.pop();
    assert!(matches!(
        t.validate(),
        Err(TopologyError::AdjacencyLength {
            expected: 12,
            actual: 11,
            ..
        })
    ));
}

#[test]
fn validate_rejects_relation_to_empty_node_type() {
    let mut t = common::mi_hgnn();
    t.counts[0] = 0;
    assert!(matches!(
        t.validate(),
        Err(TopologyError::EmptyEndpoint {
            node_type: NodeType::Base,
            ..
        })
    ));
}

#[test]
fn validate_rejects_node_type_without_incoming_relation() {
    let mut t = common::mi_hgnn();
    t.relations.retain(|r| r.dst != NodeType::Foot);
    assert_eq!(
        t.validate(),
        Err(TopologyError::NoIncomingRelation {
            node_type: NodeType::Foot
        })
    );
}

#[test]
fn validate_accepts_empty_node_type_without_relations() {
    let mut t = common::mi_hgnn();
    t.counts[0] = 0;
    t.relations
        .retain(|r| r.src != NodeType::Base && r.dst != NodeType::Base);
    assert_eq!(t.validate(), Ok(()));
}

#[test]
fn validate_rejects_non_finite_entry() {
    let mut t = common::ms_hgnn_k4();
    t.relations[6].adjacency[5] = f32::NAN;
    assert!(matches!(
        t.validate(),
        Err(TopologyError::NonFiniteEntry { index: 5, .. })
    ));
    t.relations[6].adjacency[5] = f32::INFINITY;
    assert!(t.validate().is_err());
}

#[test]
fn from_edges_rejects_edge_out_of_range_and_normalises_mean() {
    let bad = Relation::from_edges(
        "x",
        (NodeType::Base, 2),
        (NodeType::Joint, 3),
        &[(2, 0)],
        Aggregation::Add,
    );
    assert!(matches!(
        bad,
        Err(TopologyError::EdgeOutOfRange { src: 2, .. })
    ));
    let mean = Relation::from_edges(
        "m",
        (NodeType::Base, 2),
        (NodeType::Base, 2),
        &[(0, 0), (1, 0), (1, 0)],
        Aggregation::Mean,
    )
    .unwrap();
    assert_eq!(mean.adjacency, vec![1.0 / 3.0, 2.0 / 3.0, 0.0, 0.0]);
}

fn config() -> HgnnCoreConfig {
    HgnnCoreConfig::new([6, 4, 5], NodeType::Foot, 2)
        .with_hidden(8)
        .with_layers(1)
}

#[test]
fn init_rejects_bad_configurations() {
    let device = mshgnn_model::backend::ndarray();
    let t = common::mi_hgnn();
    let err = |c: HgnnCoreConfig, t: &Topology| c.init(t, &device).err();
    assert!(matches!(
        err(config().with_hidden(0), &t),
        Some(ModelError::ZeroHidden)
    ));
    assert!(matches!(
        err(HgnnCoreConfig::new([6, 4, 5], NodeType::Foot, 0), &t),
        Some(ModelError::ZeroOutWidth)
    ));
    assert!(matches!(
        err(HgnnCoreConfig::new([6, 0, 5], NodeType::Foot, 2), &t),
        Some(ModelError::ZeroInWidth {
            node_type: NodeType::Joint
        })
    ));
    let mut bad = t.clone();
    bad.relations[0].adjacency.clear();
    assert!(matches!(err(config(), &bad), Some(ModelError::Topology(_))));

    let mut no_base = t.clone();
    no_base.counts[0] = 0;
    no_base
        .relations
        .retain(|r| r.src != NodeType::Base && r.dst != NodeType::Base);
    assert!(matches!(
        err(HgnnCoreConfig::new([6, 4, 5], NodeType::Base, 2), &no_base),
        Some(ModelError::EmptyOutNode {
            node_type: NodeType::Base
        })
    ));
}

#[test]
fn empty_node_type_is_skipped_and_its_input_ignored() {
    let device = mshgnn_model::backend::ndarray();
    let mut t = common::mi_hgnn();
    t.counts[0] = 0;
    t.relations
        .retain(|r| r.src != NodeType::Base && r.dst != NodeType::Base);
    let model = HgnnCoreConfig::new([0, 4, 5], NodeType::Foot, 2)
        .with_hidden(8)
        .with_layers(2)
        .init(&t, &device)
        .unwrap();
    let out = model
        .try_forward([
            Tensor::zeros([3, 1, 1], &device),
            Tensor::ones([3, 12, 4], &device),
            Tensor::ones([3, 4, 5], &device),
        ])
        .unwrap();
    assert_eq!(out.dims(), [3, 4, 2]);
}

#[test]
fn try_forward_rejects_bad_input_shapes() {
    let device = mshgnn_model::backend::ndarray();
    let model = config().init(&common::mi_hgnn(), &device).unwrap();
    let inputs = |joint: [usize; 3]| {
        [
            Tensor::zeros([2, 1, 6], &device),
            Tensor::zeros(joint, &device),
            Tensor::zeros([2, 4, 5], &device),
        ]
    };
    assert!(matches!(
        model.try_forward(inputs([2, 12, 3])).err(),
        Some(ModelError::InputShape {
            node_type: NodeType::Joint,
            expected: [2, 12, 4],
            actual: [2, 12, 3],
        })
    ));
    assert!(model.try_forward(inputs([2, 12, 4])).is_ok());
    let empty = [
        Tensor::zeros([0, 1, 6], &device),
        Tensor::zeros([0, 12, 4], &device),
        Tensor::zeros([0, 4, 5], &device),
    ];
    assert!(matches!(
        model.try_forward(empty).err(),
        Some(ModelError::EmptyBatch)
    ));
}
