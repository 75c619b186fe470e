//! Exact parameter counts of the paper's configurations (hidden 128, 8 layers, foot output 2).

use crate::common;

use crate::common::PAPER_IN_WIDTHS;
use burn::module::Module;
use mshgnn_model::RelationConvConfig;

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
