//! Criterion benchmarks of the paths `mshgnn bench` measures, on the K4 contact net of the paper
//! (2,144,642 parameters: hidden 128, 8 layers, 150 steps of history), random weights and windows:
//!
//! - `train_step/{ndarray,flex}`: forward, backward and an Adam step at batch 64 through Burn's
//!   autodiff; `train_step/fused-{1,2}-thread(s)`: the fused pass and its own Adam step;
//!   `train_step/fused-2-burn-adam`: the fused pass's gradients into Burn's Adam;
//! - `infer_batch64/{ndarray,flex,frozen,frozen-2-threads}`: batched inference without autodiff, encoding included;
//! - `latency/{ndarray,flex,frozen,frozen-2-threads}`: one window, as a control loop calls it;
//! - `baseline_infer/{cnn-30,mlp-256}-{1,2}-thread(s)`: the baselines' host inference
//!   (`HostBaseline`) on the reference's contact CNN (10,855,440 parameters) at its batch of 30
//!   and a Solo momentum MLP at 256, normalised windows in.
//!
//! `cargo bench -p mshgnn-model --bench core` (add `-- latency` to run one group).

// criterion's macros generate undocumented items.
#![allow(missing_docs)]

#[path = "../tests/it/common/mod.rs"]
mod common;

use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Device, Tensor, TensorData};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use mshgnn_model::kinds::equivariance::random_windows;
use mshgnn_model::{
    backend, encode_batch, encode_host, normalize_host, task_loss, Backprop, FrozenNet, ModelKind,
    ModelSpec, Network, Task, Workspace,
};

const BATCH: usize = 64;

fn contact_k4() -> Network {
    let robot = common::shipped_robot("mini_cheetah");
    Network::new(&common::paper_contact_spec("k4"), &robot).expect("paper spec is valid")
}

fn backends() -> Vec<(&'static str, Device)> {
    backend::BACKENDS
        .iter()
        .map(|name| (*name, backend::device(name).expect("compiled-in backend")))
        .collect()
}

fn train_step(c: &mut Criterion) {
    let net = contact_k4();
    let windows = random_windows(&net, BATCH, 1);
    let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();
    let mut group = c.benchmark_group("train_step");
    group.throughput(Throughput::Elements(BATCH as u64));
    group.sample_size(10);
    for (name, device) in backends() {
        let ad = device.autodiff();
        let mut model = Some(net.init(&ad).expect("init"));
        let mut optim = AdamConfig::new().init();
        let inputs = encode_batch(&net.encoder, &refs, &ad);
        let target =
            Tensor::<2>::from_data(TensorData::new(vec![1.0f32; BATCH * 4], [BATCH, 4]), &ad);
        group.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                let m = model.take().expect("model");
                let out = m.forward(inputs.clone());
                let loss = task_loss(Task::Contact, &out, target.clone());
                let grads = GradientsParams::from_grads(loss.backward(), &m);
                let m = optim.step(1e-4, m, grads);
                let _ = ad.sync();
                model = Some(m);
            })
        });
    }
    // The fused pass (one and two workers) and its own Adam step, as `mshgnn train` runs it;
    // and, for comparison, its gradients into Burn's Adam on Flex.
    let device = backend::flex();
    let host = encode_host(&net.encoder, &refs);
    let labels = vec![1.0f32; BATCH * 4];
    for threads in [1, 2] {
        let ad = device.clone().autodiff();
        let model = net.init(&ad).expect("init");
        let mut pass = Backprop::new(&model, threads).expect("readable");
        let id = format!("fused-{threads}-thread(s)");
        group.bench_function(BenchmarkId::from_parameter(id), |b| {
            b.iter(|| {
                pass.loss_and_grads(Task::Contact, &host, &labels)
                    .expect("fits");
                pass.adam_step(1e-4);
            })
        });
    }
    let ad = device.clone().autodiff();
    let mut model = Some(net.init(&ad).expect("init"));
    let mut optim = AdamConfig::new().init();
    let mut pass = Backprop::new(model.as_ref().expect("model"), 2).expect("readable");
    group.bench_function(BenchmarkId::from_parameter("fused-2-burn-adam"), |b| {
        b.iter(|| {
            let m = model.take().expect("model");
            pass.loss_and_grads(Task::Contact, &host, &labels)
                .expect("fits");
            let m = optim.step(1e-4, m, pass.gradients(&device));
            pass.refresh(&m).expect("readable");
            model = Some(m);
        })
    });
    group.finish();
}

fn inference(c: &mut Criterion, group_name: &str, samples: usize) {
    let net = contact_k4();
    let windows = random_windows(&net, samples, 2);
    let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();
    let mut group = c.benchmark_group(group_name);
    group.throughput(Throughput::Elements(samples as u64));
    let mut frozen = None;
    for (name, device) in backends() {
        let model = net.init(&device).expect("init");
        group.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                model
                    .forward(encode_batch(&net.encoder, &refs, &device))
                    .prediction
                    .try_into_vec_as::<f32>()
                    .expect("readable")
            })
        });
        if frozen.is_none() {
            frozen = Some(FrozenNet::new(&model, &net.encoder).expect("freezes"));
        }
    }
    let frozen = frozen.expect("at least one backend");
    let mut ws = Workspace::default();
    group.bench_function(BenchmarkId::from_parameter("frozen"), |b| {
        b.iter(|| frozen.predict(&refs, &mut ws).expect("valid windows").len())
    });
    let mut ws = Workspace::with_threads(2);
    group.bench_function(BenchmarkId::from_parameter("frozen-2-threads"), |b| {
        b.iter(|| frozen.predict(&refs, &mut ws).expect("valid windows").len())
    });
    group.finish();
}

fn infer_batch64(c: &mut Criterion) {
    inference(c, "infer_batch64", BATCH);
}

fn latency(c: &mut Criterion) {
    inference(c, "latency", 1);
}

fn baseline_infer(c: &mut Criterion) {
    let mut group = c.benchmark_group("baseline_infer");
    for (name, kind, robot, batch) in [
        ("cnn-30", ModelKind::Cnn, "mini_cheetah", 30),
        ("mlp-256", ModelKind::Mlp, "solo", 256),
    ] {
        let spec = if kind == ModelKind::Cnn {
            ModelSpec {
                kind,
                ..common::paper_contact_spec("k4")
            }
        } else {
            let mut s = common::small_spec(robot, "k4", (Task::Com, 3), 128, 1);
            s.kind = kind;
            s
        };
        let net = Network::new(&spec, &common::shipped_robot(robot)).expect("paper spec is valid");
        let model = net.init_any(&backend::ndarray()).expect("init");
        let windows = random_windows(&net, batch, 3);
        let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();
        let x = normalize_host(&net.encoder, &refs).data;
        group.throughput(Throughput::Elements(batch as u64));
        for threads in [1, 2] {
            let mut host = model
                .host_baseline(&net)
                .expect("readable")
                .expect("a baseline")
                .with_threads(threads);
            let id = format!(
                "{name}-{threads}-thread{}",
                if threads > 1 { "s" } else { "" }
            );
            group.bench_function(BenchmarkId::from_parameter(id), |b| {
                b.iter(|| host.forward(&x, batch).len())
            });
        }
    }
    group.finish();
}

criterion_group!(benches, train_step, infer_batch64, latency, baseline_infer);
criterion_main!(benches);
