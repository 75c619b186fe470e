//! `mshgnn bench`: training and inference speed of an experiment's model on random data of its
//! shapes (the measurements the speed targets are set on).

use crate::engine::{resolve_threads, Engine, Stepper};
use crate::evaluate::HostData;
use crate::experiment::Experiment;
use crate::outln;
use crate::output::print_json;
use crate::robots::load_robot;
use anyhow::Result;
use mshgnn_model::kinds::equivariance::random_windows;
use mshgnn_model::Backend;
use mshgnn_model::{normalize_host, FrozenNet, HostInputs, Network, Task, Workspace};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `mshgnn bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Experiment file.
    #[arg(long)]
    pub config: PathBuf,
    /// Batch size of the training and batched-inference measurements.
    #[arg(long, default_value_t = 64, value_parser = positive(crate::experiment::MAX_BATCH))]
    pub batch: usize,
    /// Timed training steps.
    #[arg(long, default_value_t = 20, value_parser = positive(1_000_000))]
    pub steps: usize,
    /// Timed single-sample calls.
    #[arg(long, default_value_t = 1000, value_parser = positive(100_000_000))]
    pub calls: usize,
    /// Backend: ndarray or flex.
    #[arg(long, default_value = "ndarray", value_parser = crate::commands::args::parse_backend)]
    pub backend: Backend,
    /// Threads of the fused training pass, each on a share of the batch (0: one per core).
    #[arg(long, default_value_t = 0, value_parser = crate::commands::args::parse_threads)]
    pub threads: usize,
    /// Threads of the frozen inference path (1 or 2: output columns split over two cores).
    #[arg(long, default_value_t = 1, value_parser = positive(2))]
    pub infer_threads: usize,
    /// Gradients of the training measurement: fused (hand-written pass) or autodiff (Burn).
    #[arg(long, value_enum, default_value_t = Engine::default())]
    pub engine: Engine,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// A command-line count from 1 to `max`.
fn positive(max: usize) -> clap::builder::RangedU64ValueParser<usize> {
    clap::builder::RangedU64ValueParser::new().range(1..=max as u64)
}

/// Constant targets of the task's shape: `[batch, width]` row-major, and `width`.
fn targets(net: &Network, batch: usize) -> (Vec<f32>, usize) {
    let (width, value): (usize, f32) = match net.spec.task {
        Task::Contact => (net.decoder.n_out / 2, 1.0),
        Task::Grf => (net.decoder.n_out, 0.5),
        Task::Com => (6, 0.5),
    };
    (vec![value; batch * width], width)
}

/// Peak resident memory of this process in MiB (Linux), if known.
pub fn peak_rss_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// Samples per second of `rounds` calls of `call` on `batch` samples, after one warm-up call.
fn batch_rate(rounds: usize, batch: usize, mut call: impl FnMut()) -> f64 {
    call();
    let t = Instant::now();
    for _ in 0..rounds {
        call();
    }
    (rounds * batch) as f64 / t.elapsed().as_secs_f64()
}

/// Median and 99th percentile of one call, in ms.
struct Latency {
    p50: f64,
    p99: f64,
    /// Timed calls that ran alone on a two-thread workspace (the helper was late).
    solo: usize,
}

/// Times `calls` single-sample calls after 20 warm-up calls, as a control loop would make them
/// (normalise, encode, forward, read back). `call` says whether it ran alone on a two-thread
/// workspace.
fn latencies(calls: usize, mut call: impl FnMut() -> bool) -> Latency {
    for _ in 0..20 {
        call();
    }
    let mut solo = 0;
    let mut lat: Vec<f64> = (0..calls.max(1))
        .map(|_| {
            let t = Instant::now();
            solo += usize::from(call());
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    lat.sort_by(f64::total_cmp);
    let pct = |p: f64| lat[((lat.len() as f64 - 1.0) * p).round() as usize];
    Latency {
        p50: pct(0.5),
        p99: pct(0.99),
        solo,
    }
}

/// Runs `mshgnn bench`: training with the engine asked for (fused: the graph networks' or the
/// baselines' host pass), inference on Burn and on the host path (the frozen graph network or
/// the baseline's host plan).
pub fn run(args: &BenchArgs) -> Result<()> {
    let e = Experiment::from_file(&args.config)?;
    let robot = load_robot(&e.model.robot, None)?;
    let net = Network::new(&e.model, &robot)?;
    let engine = args.engine;
    let device = args.backend.device();
    device.seed(0);
    let batch = args.batch;
    let windows = random_windows(&net, batch, 1);
    let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();

    // Training: forward, backward and an Adam step on one fixed batch, as `mshgnn train` takes
    // them (host batch in, stepped weights out).
    let ad = device.clone().autodiff();
    let mut model = net.init_any(&ad)?;
    let mut optim = e.train.optimizer.settings().optimizer();
    let (targets, target_width) = targets(&net, batch);
    let host = HostData {
        inputs: HostInputs::of(&net, &refs),
        targets,
        target_width,
    };
    // The fused pass's workers; Burn's autodiff picks its own (Flex's products use every core).
    let train_threads = (engine == Engine::Fused).then(|| resolve_threads(args.threads));
    let mut stepper = Stepper::new(
        engine,
        &net,
        &model,
        &device,
        train_threads.unwrap_or(1),
        &optim,
        e.train.optimizer.settings(),
        e.train.seed,
    )?;
    for _ in 0..2 {
        model = stepper.step(model, &mut optim, 1e-4, host.clone())?.1;
    }
    let t = Instant::now();
    for _ in 0..args.steps {
        model = stepper.step(model, &mut optim, 1e-4, host.clone())?.1;
    }
    let train_s = t.elapsed().as_secs_f64();
    let train_rate = (args.steps * batch) as f64 / train_s;
    // The fused engine's weights and Adam state go back to Burn once per epoch, not per step.
    let _trained = stepper.finish(model, &mut optim);

    // Batched inference without autodiff, normalisation and encoding included: Burn on the
    // backend, then (graph networks) the frozen path (weights read out and folded, buffers
    // reused).
    let inference = net.init_any(&device)?;
    let rounds = args.steps;
    let burn_predict = |windows: &[&[f32]]| {
        let _ = inference
            .forward(HostInputs::of(&net, windows).into_tensors(&device))
            .prediction
            .try_into_vec_as::<f32>();
    };
    let backend_infer = batch_rate(rounds, batch, || burn_predict(&refs));
    let backend_lat = latencies(args.calls, || {
        burn_predict(&refs[..1]);
        false
    });

    // The host path: the frozen graph network, or a baseline's host plan (`HostBaseline`,
    // what `predict` runs for them).
    let dense = inference
        .host_baseline(&net)?
        .map(|h| h.with_threads(args.infer_threads));
    let host_path = if inference.graph().is_some() {
        "frozen"
    } else {
        "host"
    };
    let frozen = match (inference.graph(), dense) {
        (Some(graph), _) => {
            let frozen = FrozenNet::new(graph, &net.encoder)?;
            let mut ws = Workspace::with_threads(args.infer_threads);
            let rate = batch_rate(rounds, batch, || {
                let _ = frozen.predict(&refs, &mut ws);
            });
            let lat = latencies(args.calls, || {
                let before = ws.solo_calls();
                let _ = frozen.predict(&refs[..1], &mut ws);
                ws.solo_calls() > before
            });
            Some((rate, lat))
        }
        (None, Some(mut dense)) => {
            // Normalisation included, as `predict` runs it; `--infer-threads` shares.
            let rate = batch_rate(rounds, batch, || {
                let x = normalize_host(&net.encoder, &refs);
                let _ = dense.forward(&x.data, refs.len());
            });
            let lat = latencies(args.calls, || {
                let x = normalize_host(&net.encoder, &refs[..1]);
                let _ = dense.forward(&x.data, 1);
                false
            });
            Some((rate, lat))
        }
        (None, None) => None,
    };

    let report = json!({
        "experiment": e.name(),
        "kind": net.spec.kind.name(),
        "backend": args.backend,
        "engine": engine.name(),
        "train_threads": train_threads,
        "infer_threads": args.infer_threads,
        "params": net.num_params_any()?,
        "batch": batch,
        "train_samples_per_s": train_rate,
        "host_path": frozen.as_ref().map(|_| host_path),
        "infer_samples_per_s": frozen.as_ref().map(|f| f.0),
        "latency_ms_p50": frozen.as_ref().map(|f| f.1.p50),
        "latency_ms_p99": frozen.as_ref().map(|f| f.1.p99),
        "latency_solo_calls": frozen.as_ref().map(|f| f.1.solo),
        "backend_infer_samples_per_s": backend_infer,
        "backend_latency_ms_p50": backend_lat.p50,
        "backend_latency_ms_p99": backend_lat.p99,
        "peak_rss_mb": peak_rss_mb(),
    });
    if args.json {
        print_json(&report)
    } else {
        outln!(
            "{} ({}, {} parameters, backend {}):",
            e.name(),
            e.model_name(),
            report["params"],
            args.backend
        );
        outln!(
            "  training, {:<10} {train_rate:8.0} samples/s (batch {batch}, forward + backward + Adam, {})",
            engine.name(),
            train_threads.map_or("Burn's threads".to_string(), |n| format!("{n} thread(s)")),
        );
        match &frozen {
            Some((rate, _)) => {
                outln!(
                "  inference, {host_path:<9} {rate:8.0} samples/s (batch {batch}, {} thread(s))",
                args.infer_threads
            )
            }
            None => outln!("  inference, host      -        (no host path for this kind)"),
        }
        outln!(
            "  inference, {:<9} {backend_infer:8.0} samples/s (batch {batch}, Burn, no autodiff)",
            args.backend
        );
        if let Some((_, lat)) = &frozen {
            outln!(
                "  latency, {host_path:<10} p50 {:.3} ms, p99 {:.3} ms (batch 1, {} calls{})",
                lat.p50,
                lat.p99,
                args.calls,
                if args.infer_threads > 1 {
                    format!(", {} finished on one thread: helper late", lat.solo)
                } else {
                    String::new()
                }
            );
        }
        outln!(
            "  latency, {:<11} p50 {:.3} ms, p99 {:.3} ms (batch 1, Burn)",
            args.backend,
            backend_lat.p50,
            backend_lat.p99
        );
        if let Some(m) = peak_rss_mb() {
            outln!("  peak RSS             {m:.0} MiB");
        }
        Ok(())
    }
}
