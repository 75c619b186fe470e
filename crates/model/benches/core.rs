//! Throughput of the MS-HGNN K4 core (hidden 128, 8 layers, in widths 900/300/900), release mode.
//!
//! `cargo bench -p mshgnn-model` (plain timing loop, `harness = false`; no criterion).
//! `MSHGNN_BENCH_SECS` sets the time per measurement (default 5 s).

#[path = "../tests/common/mod.rs"]
mod common;

use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Device, Tensor};
use common::{random_inputs, Rng, PAPER_IN_WIDTHS};
use std::time::{Duration, Instant};

/// Runs `step` repeatedly for about `budget` after one warm-up call; returns seconds per call.
fn time_per_call(budget: Duration, mut step: impl FnMut()) -> f64 {
    step();
    let start = Instant::now();
    let mut calls = 0u32;
    while calls < 3 || start.elapsed() < budget {
        step();
        calls += 1;
    }
    start.elapsed().as_secs_f64() / f64::from(calls)
}

fn main() {
    let secs: f64 = std::env::var("MSHGNN_BENCH_SECS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5.0);
    let budget = Duration::from_secs_f64(secs);
    let batch = 64;
    let device = Device::default();
    let (name, topology, config) = common::variants(PAPER_IN_WIDTHS, 128, 8).remove(1);
    let mut rng = Rng::new(1);

    // Training: forward + backward + Adam step, autodiff device.
    let ad = device.clone().autodiff();
    let mut model = config.init(&topology, &ad).expect("valid config");
    println!("{name}: {} parameters, batch {batch}", model.num_params());
    let (_, inputs) = random_inputs(&mut rng, &topology, PAPER_IN_WIDTHS, batch, &ad);
    let target = Tensor::<3>::zeros([batch, topology.counts[2], 2], &ad);
    let mut optim = AdamConfig::new().init();
    let mut slot = Some(model.clone());
    let train = time_per_call(budget, || {
        let m = slot.take().expect("model");
        let d = m.forward(inputs.clone()) - target.clone();
        let loss = (d.clone() * d).mean();
        let grads = GradientsParams::from_grads(loss.backward(), &m);
        let m = optim.step(1e-3, m, grads);
        // NdArray is eager; the sync only matters for a lazy backend.
        let _ = ad.sync();
        slot = Some(m);
    });
    model = slot.take().expect("model");
    println!(
        "train  (fwd+bwd+adam, batch {batch}): {:8.2} ms/step, {:8.1} samples/s",
        train * 1e3,
        batch as f64 / train
    );

    // Inference without autodiff.
    let inference = model.valid();
    let (_, inputs) = random_inputs(&mut rng, &topology, PAPER_IN_WIDTHS, batch, &device);
    let infer = time_per_call(budget, || {
        let _ = inference.forward(inputs.clone()).into_data();
    });
    println!(
        "infer  (no autodiff, batch {batch}):   {:8.2} ms/batch, {:8.1} samples/s",
        infer * 1e3,
        batch as f64 / infer
    );

    let (_, single) = random_inputs(&mut rng, &topology, PAPER_IN_WIDTHS, 1, &device);
    let latency = time_per_call(budget, || {
        let _ = inference.forward(single.clone()).into_data();
    });
    println!(
        "latency (no autodiff, batch 1):       {:8.3} ms/sample",
        latency * 1e3
    );
}
