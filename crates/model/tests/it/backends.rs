//! Both CPU backends compute the same network: the same record gives the same outputs on NdArray
//! and Flex, the model is equivariant on Flex too (C3 included), records written on one backend
//! load on the other, a training step runs on Flex, and an unknown backend name is refused.

use crate::common;

use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams};
use burn::store::ModuleRecord;
use burn::tensor::{Tensor, TensorData};
use mshgnn_model::backend::{self, BACKENDS};
use mshgnn_model::kinds::equivariance::random_windows;
use mshgnn_model::{
    check_equivariance, encode_batch, task_loss, ModelError, ModelKind, ModelSpec, Network, Task,
    WindowNorm,
};
use mshgnn_morphology::Robot;

fn robot(name: &str) -> Robot {
    common::shipped_robot(name)
}

fn spec(robot: &str, group: &str, task: Task) -> ModelSpec {
    ModelSpec {
        task,
        robot: robot.into(),
        kind: ModelKind::MsHgnn,
        group: Some(group.into()),
        inputs: common::contact_inputs(),
        history: 4,
        hidden: 16,
        layers: 3,
        grf_dims: 3,
        window_norm: WindowNorm::PerVector,
        paper_literal_encoder: false,
    }
}

fn predict(net: &Network, model: &mshgnn_model::MsHgnn, device: &burn::tensor::Device) -> Vec<f32> {
    let windows = random_windows(net, 3, 21);
    let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();
    model
        .forward(encode_batch(&net.encoder, &refs, device))
        .prediction
        .try_into_vec_as::<f32>()
        .unwrap()
}

#[test]
fn the_same_record_gives_the_same_outputs_on_ndarray_and_flex() {
    let (nd, fx) = (backend::ndarray(), backend::flex());
    for (name, group) in [("mini_cheetah", "k4"), ("tripod", "c3")] {
        for task in [Task::Contact, Task::Grf, Task::Com] {
            let net = Network::new(&spec(name, group, task), &robot(name)).unwrap();
            nd.seed(4);
            let model = net.init(&nd).unwrap();
            let bytes = model.clone().into_record().into_bytes().unwrap();
            let on_flex = net
                .init(&fx)
                .unwrap()
                .try_load_record(ModuleRecord::from_bytes(bytes).unwrap())
                .unwrap();
            let a = predict(&net, &model, &nd);
            let b = predict(&net, &on_flex, &fx);
            let scale = a.iter().fold(1e-12f32, |m, v| m.max(v.abs()));
            let err = a
                .iter()
                .zip(&b)
                .fold(0.0f32, |m, (x, y)| m.max((x - y).abs()));
            assert!(err / scale < 1e-5, "{name} {group} {task:?}: {err:e}");
        }
    }
}

#[test]
fn every_head_is_equivariant_on_flex_under_k4_and_c3() {
    let device = backend::flex();
    for (name, group) in [("mini_cheetah", "k4"), ("tripod", "c3")] {
        for task in [Task::Contact, Task::Grf, Task::Com] {
            let net = Network::new(&spec(name, group, task), &robot(name)).unwrap();
            let model = net.init(&device).unwrap();
            let report = check_equivariance(&net, &model, 3, 8, &device);
            assert_eq!(report.per_element.len(), net.symmetries.len());
            assert!(
                report.max_rel_error < 1e-4,
                "{name} {group} {task:?}: {:?}",
                report.per_element
            );
        }
    }
}

#[test]
fn a_training_step_on_flex_lowers_the_loss_on_its_batch() {
    let device = backend::flex().autodiff();
    device.seed(3);
    let net = Network::new(
        &spec("mini_cheetah", "c2", Task::Grf),
        &robot("mini_cheetah"),
    )
    .unwrap();
    let windows = random_windows(&net, 8, 5);
    let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();
    let inputs = encode_batch(&net.encoder, &refs, &device);
    let n_out = net.decoder.n_out;
    let y = Tensor::<2>::from_data(
        TensorData::new(vec![0.3f32; 8 * n_out], [8, n_out]),
        &device,
    );
    let mut model = net.init(&device).unwrap();
    let mut optim = AdamConfig::new().init();
    let loss_of = |m: &mshgnn_model::MsHgnn| {
        task_loss(Task::Grf, &m.forward(inputs.clone()), y.clone()).into_scalar::<f32>()
    };
    let before = loss_of(&model);
    for _ in 0..5 {
        let loss = task_loss(Task::Grf, &model.forward(inputs.clone()), y.clone());
        let grads = GradientsParams::from_grads(loss.backward(), &model);
        model = optim.step(1e-2, model, grads);
    }
    let after = loss_of(&model);
    assert!(after.is_finite() && after < before, "{before} -> {after}");
}

#[test]
fn unknown_backend_names_are_refused_with_the_list() {
    assert_eq!(BACKENDS, ["ndarray", "flex"]);
    for name in BACKENDS {
        assert!(backend::device(name).is_ok(), "{name}");
    }
    match backend::device("cuda") {
        Err(e @ ModelError::UnknownBackend { .. }) => {
            let text = e.to_string();
            assert!(
                text.contains("cuda") && text.contains("ndarray, flex"),
                "{text}"
            );
        }
        other => panic!("expected UnknownBackend, got {other:?}"),
    }
}
