//! The equivariance check `f(g . x) = g . f(x)` for every group element, on random inputs, through
//! the whole model: per-window normalisation, morphological encoder, network and decoder.

use crate::hgnn::batch::encode_batch;
use crate::hgnn::model::MsHgnn;
pub use crate::hgnn::network::random_windows;
use crate::hgnn::network::Network;
use crate::kinds::any_model::{AnyModel, HostInputs};
use burn::tensor::{Device, Tensor};

/// Largest relative error per group element.
#[derive(Debug, Clone)]
pub struct EquivarianceReport {
    /// `(element name, max |f(g.x) - g.f(x)| / max |f(x)|)` over the samples.
    pub per_element: Vec<(String, f64)>,
    /// The largest of them (infinite when an output was not finite).
    pub max_rel_error: f64,
    /// Whether every prediction, of the inputs and of their transformed copies, was there and
    /// finite. A NaN compares as no error at all, so a broken network (NaN weights) would
    /// otherwise pass the check.
    pub finite: bool,
}

fn apply(matrix: &[f64], n: usize, x: &[f32]) -> Vec<f32> {
    x.chunks(n)
        .flat_map(|row| {
            (0..n).map(move |r| {
                (0..n)
                    .map(|c| matrix[r * n + c] * f64::from(row[c]))
                    .sum::<f64>() as f32
            })
        })
        .collect()
}

fn predict(net: &Network, model: &MsHgnn, windows: &[Vec<f32>], device: &Device) -> Vec<f32> {
    let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();
    let out: Tensor<2> = model
        .forward(encode_batch(&net.encoder, &refs, device))
        .prediction;
    out.try_into_vec_as::<f32>().unwrap_or_default()
}

/// Checks every symmetry of the network on `samples` random windows.
pub fn check_equivariance(
    net: &Network,
    model: &MsHgnn,
    samples: usize,
    seed: u64,
    device: &Device,
) -> EquivarianceReport {
    check_equivariance_with(net, samples, seed, |x| predict(net, model, x, device))
}

/// [`check_equivariance`] of any predictor of `net`'s shapes (e.g. a [`crate::FrozenNet`]):
/// `predict` maps windows to their `[samples, n_out]` predictions, row-major.
pub fn check_equivariance_with(
    net: &Network,
    samples: usize,
    seed: u64,
    predict: impl FnMut(&[Vec<f32>]) -> Vec<f32>,
) -> EquivarianceReport {
    check_outputs(
        net,
        samples,
        seed,
        net.decoder.n_out,
        |rep| net.decoder.action(rep),
        predict,
    )
}

/// [`check_equivariance`] of a model of any kind. A model that predicts the joint contact state
/// is checked on its `2^feet` state logits, which `g` permutes
/// ([`state_action`]); the others on their physical prediction, as the graph networks. A
/// baseline that is not equivariant (MLP, CNN) gets its true, large errors.
pub fn check_equivariance_any(
    net: &Network,
    model: &AnyModel,
    samples: usize,
    seed: u64,
    device: &Device,
) -> EquivarianceReport {
    if let AnyModel::Graph(m) = model {
        return check_equivariance(net, m, samples, seed, device);
    }
    let run = |windows: &[Vec<f32>]| {
        let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();
        let out = model.forward(HostInputs::of(net, &refs).into_tensors(device));
        out.states
            .unwrap_or(out.prediction)
            .try_into_vec_as::<f32>()
            .unwrap_or_default()
    };
    if net.spec.kind.predicts_states() {
        let n = 1usize << net.encoder.layout.n_feet;
        check_outputs(net, samples, seed, n, state_action, run)
    } else {
        check_equivariance_with(net, samples, seed, run)
    }
}

/// The action of `rep` on logits over the joint contact states, `[2^feet, 2^feet]` row-major:
/// the logit of state `s` moves to state `g . s` ([`mshgnn_morphology::Representation::contact_states`]).
pub fn state_action(rep: &mshgnn_morphology::Representation) -> Vec<f64> {
    let perm = rep.contact_states();
    let n = perm.len();
    let mut m = vec![0.0; n * n];
    for (s, &gs) in perm.iter().enumerate() {
        m[gs * n + s] = 1.0;
    }
    m
}

/// The check with outputs of width `n_out` on which each element acts by `out_action`.
pub fn check_outputs(
    net: &Network,
    samples: usize,
    seed: u64,
    n_out: usize,
    out_action: impl Fn(&mshgnn_morphology::Representation) -> Vec<f64>,
    mut predict: impl FnMut(&[Vec<f32>]) -> Vec<f32>,
) -> EquivarianceReport {
    let x = random_windows(net, samples.max(1), seed);
    let whole = |p: &[f32]| p.len() == x.len() * n_out && p.iter().all(|v| v.is_finite());
    let fx = predict(&x);
    let mut finite = whole(&fx);
    let scale = fx
        .iter()
        .fold(0.0f64, |m, v| m.max(f64::from(v.abs())))
        .max(1e-12);
    let w = net.encoder.layout.width;
    let mut per_element = Vec::new();
    for (name, rep) in &net.symmetries {
        let a = net.encoder.layout.action(rep);
        let b = out_action(rep);
        let gx: Vec<Vec<f32>> = x.iter().map(|win| apply(&a, w, win)).collect();
        let fgx = predict(&gx);
        finite &= whole(&fgx);
        let gfx = apply(&b, n_out, &fx);
        let err = fgx
            .iter()
            .zip(&gfx)
            .fold(0.0f64, |m, (p, q)| m.max(f64::from((p - q).abs())));
        per_element.push((name.clone(), err / scale));
    }
    let max_rel_error = if finite {
        per_element.iter().fold(0.0f64, |m, (_, e)| m.max(*e))
    } else {
        f64::INFINITY
    };
    EquivarianceReport {
        per_element,
        max_rel_error,
        finite,
    }
}
