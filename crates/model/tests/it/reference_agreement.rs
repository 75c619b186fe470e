//! The dense batched core agrees with the plain per-edge f64 reference.

use crate::common;

use crate::common::reference::ReferenceModel;
use crate::common::{random_inputs, to_vec, Rng, PAPER_IN_WIDTHS};
use burn::tensor::{Tensor, TensorData};
use mshgnn_model::RelationConvConfig;

/// `max |dense - reference| / max |reference|`.
fn relative_error(dense: &[f32], reference: &[f64]) -> f64 {
    assert_eq!(dense.len(), reference.len());
    let scale = reference.iter().fold(0.0f64, |m, r| m.max(r.abs()));
    let diff = dense
        .iter()
        .zip(reference)
        .fold(0.0f64, |m, (d, r)| m.max((f64::from(*d) - r).abs()));
    assert!(scale > 0.0, "reference output is all zero");
    diff / scale
}

fn check(in_widths: [usize; 3], hidden: usize, layers: usize, batch: usize, seed: u64) {
    let device = mshgnn_model::backend::ndarray();
    let mut rng = Rng::new(seed);
    for (name, topology, config) in common::variants(in_widths, hidden, layers) {
        let model = config.init(&topology, &device).unwrap();
        let reference = ReferenceModel::from_core(&model, &topology).unwrap();
        let (host, inputs) = random_inputs(&mut rng, &topology, in_widths, batch, &device);
        let dense = model.try_forward(inputs).unwrap();
        assert_eq!(dense.dims(), [batch, topology.counts[2], 2]);
        let host = host.map(|v| v.into_iter().map(f64::from).collect());
        let expected = reference.forward(&host, batch).unwrap();
        let error = relative_error(&to_vec(dense), &expected);
        println!("{name}: hidden {hidden}, layers {layers}: relative error {error:.2e}");
        assert!(error < 1e-5, "{name}: relative error {error:e}");
    }
}

#[test]
fn dense_core_matches_reference_small_all_variants() {
    check([6, 4, 5], 16, 2, 3, 1);
}

#[test]
fn dense_core_matches_reference_deeper_all_variants() {
    check([6, 4, 5], 16, 4, 2, 2);
}

#[test]
fn dense_core_matches_reference_batch_of_one() {
    check([3, 2, 3], 8, 2, 1, 3);
}

#[test]
fn dense_core_matches_reference_hidden_128_paper_widths() {
    check(PAPER_IN_WIDTHS, 128, 2, 2, 4);
}

#[test]
fn relation_conv_forward_matches_per_edge_formula() {
    let device = mshgnn_model::backend::ndarray();
    let (h, batch, n_src, n_dst) = (5, 2, 3, 4);
    let conv = RelationConvConfig::new(h).init(&device);
    let mut rng = Rng::new(9);
    let adjacency: Vec<f32> = (0..n_dst * n_src)
        .map(|k| if k % 3 == 0 { 0.5 } else { 0.0 })
        .collect();
    let xs = rng.vec(batch * n_src * h);
    let xd = rng.vec(batch * n_dst * h);
    let out = conv.forward(
        Tensor::<3>::from_data(TensorData::new(xs.clone(), [batch, n_src, h]), &device),
        Tensor::<3>::from_data(TensorData::new(xd.clone(), [batch, n_dst, h]), &device),
        Tensor::<2>::from_data(TensorData::new(adjacency.clone(), [n_dst, n_src]), &device),
    );
    let rel = crate::common::reference::DenseLinear::from_linear(&conv.rel).unwrap();
    let root = crate::common::reference::DenseLinear::from_linear(&conv.root).unwrap();
    let mut expected = Vec::new();
    for b in 0..batch {
        for i in 0..n_dst {
            let mut agg = vec![0.0f64; h];
            for j in 0..n_src {
                for (k, a) in agg.iter_mut().enumerate() {
                    *a += f64::from(adjacency[i * n_src + j])
                        * f64::from(xs[(b * n_src + j) * h + k]);
                }
            }
            let x_i: Vec<f64> = (0..h)
                .map(|k| f64::from(xd[(b * n_dst + i) * h + k]))
                .collect();
            let m = rel.apply(&agg);
            let r = root.apply(&x_i);
            expected.extend(m.iter().zip(&r).map(|(a, b)| a + b));
        }
    }
    let error = relative_error(&to_vec(out), &expected);
    assert!(error < 1e-6, "relative error {error:e}");
}
