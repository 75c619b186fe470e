//! The momentum MLP baselines on the host ([`DenseMlp`]): MLP (and MLP-Aug, the same model)
//! and EMLP under every shipped group of Solo, random weights, random windows: the dense host
//! layers compute the Burn model's function to 1e-5.

use super::common::{shipped_robot, small_spec, Rng};
use mshgnn_model::baselines::dense::DenseMlp;
use mshgnn_model::{normalize_host, AnyModel, HostInputs, ModelKind, Network, Task};

/// The largest `|dense - burn|` over `batch` random windows, relative to the outputs' scale.
fn dense_against_burn(kind: ModelKind, group: &str, seed: u64) -> f32 {
    let mut spec = small_spec("solo", group, (Task::Com, 3), 32, 1);
    spec.kind = kind;
    let net = Network::new(&spec, &shipped_robot("solo")).unwrap();
    let device = mshgnn_model::backend::ndarray();
    device.seed(seed);
    let model = net.init_any(&device).unwrap();
    let mut dense = match &model {
        AnyModel::Mlp(m) => DenseMlp::from_mlp(m).unwrap(),
        AnyModel::Emlp(m) => DenseMlp::from_emlp(m, &device).unwrap(),
        _ => panic!("{kind:?} is not a momentum MLP"),
    };
    let batch = 37;
    let len = net.encoder.history * net.encoder.layout.width;
    let mut rng = Rng::new(seed);
    // Inputs of a few units, so the ELUs see both signs.
    let windows: Vec<Vec<f32>> = (0..batch)
        .map(|_| rng.vec(len).into_iter().map(|v| 3.0 * v).collect())
        .collect();
    let refs: Vec<&[f32]> = windows.iter().map(Vec::as_slice).collect();
    let burn = model
        .forward(HostInputs::of(&net, &refs).into_tensors(&device))
        .prediction
        .try_into_vec_as::<f32>()
        .unwrap();
    assert_eq!(dense.d_in(), len);
    let host = dense
        .forward(&normalize_host(&net.encoder, &refs).data, batch)
        .to_vec();
    assert_eq!(host.len(), burn.len());
    let scale = burn.iter().fold(1e-3f32, |m, v| m.max(v.abs()));
    host.iter()
        .zip(&burn)
        .map(|(a, b)| (a - b).abs() / scale)
        .fold(0.0, f32::max)
}

#[test]
fn dense_mlp_computes_the_burn_mlp() {
    for seed in [1, 2] {
        let err = dense_against_burn(ModelKind::Mlp, "c2", seed);
        assert!(err <= 1e-5, "seed {seed}: {err:e}");
    }
}

#[test]
fn dense_emlp_computes_the_burn_emlp_under_c2_and_k4() {
    for group in ["c2", "k4"] {
        let err = dense_against_burn(ModelKind::Emlp, group, 3);
        assert!(err <= 1e-5, "{group}: {err:e}");
    }
}

#[test]
fn a_second_call_reuses_the_buffers_and_gives_the_same_rows() {
    let mut spec = small_spec("solo", "k4", (Task::Com, 3), 32, 1);
    spec.kind = ModelKind::Emlp;
    let net = Network::new(&spec, &shipped_robot("solo")).unwrap();
    let device = mshgnn_model::backend::ndarray();
    device.seed(9);
    let AnyModel::Emlp(emlp) = net.init_any(&device).unwrap() else {
        panic!("an EMLP")
    };
    let mut dense = DenseMlp::from_emlp(&emlp, &device).unwrap();
    let x = Rng::new(4).vec(5 * dense.d_in());
    let first = dense.forward(&x, 5).to_vec();
    // A smaller batch in between, then the first again.
    dense.forward(&x[..dense.d_in()], 1);
    assert_eq!(dense.forward(&x, 5), &first[..]);
    assert_eq!(first.len(), 5 * dense.d_out());
}
