//! `mshgnn train`: Adam over shuffled batches, validation each epoch, early stopping, best and last
//! checkpoints written atomically, `metrics.csv`, and `--resume` from the last checkpoint.

use crate::dataset::Dataset;
use crate::engine::{Engine, Stepper};
use crate::evaluate::{batch_host, metrics_json, predict};
use crate::experiment::Experiment;
use crate::output::write_atomic;
use crate::robots::load_robot;
use crate::run_info::{git_commit, now_utc, RunInfo};
use anyhow::{bail, Context, Result};
use burn::module::Module;
use burn::optim::AdamConfig;
use burn::store::ModuleRecord;
use indicatif::{ProgressBar, ProgressStyle};
use mshgnn_model::standardize::SavedStandardization;
use mshgnn_model::{MsHgnn, Network};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Command-line overrides of the experiment file.
#[derive(Debug, Clone, Default)]
pub struct TrainOptions {
    /// Run folder (default `runs/NAME`).
    pub out: Option<PathBuf>,
    /// Maximum epochs.
    pub epochs: Option<usize>,
    /// Fraction of training windows kept.
    pub train_fraction: Option<f64>,
    /// Seed.
    pub seed: Option<u64>,
    /// Continue from the run folder's last checkpoint.
    pub resume: bool,
    /// Hide the progress bar.
    pub quiet: bool,
    /// Backend name (`ndarray` or `flex`, see [`mshgnn_model::backend`]).
    pub backend: String,
    /// Where gradients come from.
    pub engine: Engine,
    /// Threads of the fused pass (0: one per core).
    pub threads: usize,
}

/// Batches prepared ahead of the one training.
const PREFETCH: usize = 2;

/// Progress of a run, saved beside the last checkpoint.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Progress {
    /// Epochs completed.
    pub epoch: usize,
    /// Best validation loss so far.
    pub best_val_loss: Option<f64>,
    /// Epoch of the best validation loss.
    pub best_epoch: Option<usize>,
    /// `metrics.csv` rows so far.
    pub rows: Vec<String>,
}

/// File names inside a run folder.
pub mod files {
    pub use mshgnn_model::checkpoint::files::{BEST, CONFIG, ROBOT_DIR, STANDARDIZATION};
    /// Traceability record.
    pub const RUN: &str = "run.json";
    /// Per-epoch metrics.
    pub const METRICS: &str = "metrics.csv";
    /// Last weights.
    pub const LAST: &str = "last.bpk";
    /// Optimiser state of the last epoch.
    pub const LAST_OPTIM: &str = "last-optim.bpk";
    /// Progress of the last epoch.
    pub const PROGRESS: &str = "last.json";
}

/// Prepares the data store an experiment names (generating the Solo set on first use).
pub fn ensure_data(experiment: &Experiment) -> Result<PathBuf> {
    let dir = experiment.data.store.clone();
    if let Some(g) = &experiment.data.generate {
        crate::data::solo::ensure_solo_store(&dir, &experiment.model.robot, g.samples, g.seed)?;
    } else if !dir.join("manifest.json").exists() {
        bail!(
            "{}: no preprocessed data set here (run `mshgnn preprocess ... --output {}` first)",
            dir.display(),
            dir.display()
        );
    }
    Ok(dir)
}

/// Trains an experiment; returns the run folder.
pub fn train(config: &Path, opts: &TrainOptions) -> Result<PathBuf> {
    let mut experiment = Experiment::from_file(config)?;
    if let Some(e) = opts.epochs {
        experiment.train.epochs = e;
    }
    if let Some(f) = opts.train_fraction {
        experiment.train.train_fraction = f;
    }
    if let Some(s) = opts.seed {
        experiment.train.seed = s;
    }
    experiment.validate()?;
    let run_dir = opts
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(experiment.name()));
    let mut progress = Progress::default();
    if opts.resume {
        let text = std::fs::read_to_string(run_dir.join(files::PROGRESS)).with_context(|| {
            format!(
                "{}: nothing to resume (no {})",
                run_dir.display(),
                files::PROGRESS
            )
        })?;
        progress = serde_json::from_str(&text)
            .with_context(|| format!("{}: corrupt {}", run_dir.display(), files::PROGRESS))?;
        let saved = Experiment::from_file(&run_dir.join(files::CONFIG))?;
        if saved.model != experiment.model {
            bail!(
                "{}: the run was made with another model; cannot resume it with {}",
                run_dir.display(),
                config.display()
            );
        }
    } else if run_dir.join(files::LAST).exists() {
        bail!(
            "{}: a run already lives here; pass --resume to continue it or --out for a new folder",
            run_dir.display()
        );
    }

    let robot = load_robot(&experiment.model.robot, None)?;
    let net = Network::new(&experiment.model, &robot)?;
    let data_dir = ensure_data(&experiment)?;
    let data = Dataset::load(&data_dir, &experiment, &net)?;
    if data.train.is_empty() {
        bail!(
            "{}: the data set gives no training windows",
            data_dir.display()
        );
    }
    std::fs::create_dir_all(&run_dir)
        .with_context(|| format!("{}: cannot create the run folder", run_dir.display()))?;
    write_atomic(
        &run_dir.join(files::CONFIG),
        toml::to_string(&experiment)?.as_bytes(),
    )?;
    // A resumed run keeps the robot copy it was started with.
    if !(opts.resume && mshgnn_model::checkpoint::robot_copy(&run_dir).is_file()) {
        mshgnn_model::checkpoint::save_robot(&robot, &run_dir)?;
    }
    let standardization = SavedStandardization {
        inputs: data.input_std.clone(),
        targets: data.target_std.clone(),
    };
    write_atomic(
        &run_dir.join(files::STANDARDIZATION),
        serde_json::to_string_pretty(&standardization)?.as_bytes(),
    )?;
    let mut info = RunInfo {
        experiment: experiment.name().to_string(),
        config_file: config.display().to_string(),
        seed: experiment.train.seed,
        data: data_dir.display().to_string(),
        data_checksum: data.manifest.checksum.clone(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        git_commit: git_commit(),
        backend: opts.backend.clone(),
        engine: Some(opts.engine.name().into()),
        params: net.num_params()?,
        started: now_utc(),
        finished: None,
        epochs_run: progress.epoch,
        best_epoch: progress.best_epoch,
        best_val_loss: progress.best_val_loss,
        stopped: None,
        windows: [data.train.len(), data.val.len(), data.test.len()],
    };
    write_atomic(
        &run_dir.join(files::RUN),
        serde_json::to_string_pretty(&info)?.as_bytes(),
    )?;

    let device = mshgnn_model::backend::device(&opts.backend)?;
    device.seed(experiment.train.seed);
    let ad = device.clone().autodiff();
    let mut model: MsHgnn = net.init(&ad)?;
    let mut optim = AdamConfig::new().init();
    if opts.resume {
        // Read into memory: a lazily file-backed record is not accepted by every backend.
        let bytes = std::fs::read(run_dir.join(files::LAST))
            .with_context(|| format!("{}: cannot read {}", run_dir.display(), files::LAST))?;
        let record = ModuleRecord::from_bytes(burn::tensor::Bytes::from_bytes_vec(bytes))
            .with_context(|| format!("{}: cannot read {}", run_dir.display(), files::LAST))?;
        model = model.try_load_record(record).map_err(|e| {
            anyhow::anyhow!(
                "{}: {} does not fit the model: {e:?}",
                run_dir.display(),
                files::LAST
            )
        })?;
        let optim_record = std::fs::read(run_dir.join(files::LAST_OPTIM))
            .ok()
            .and_then(|b| {
                burn::optim::OptimizerRecord::from_bytes(burn::tensor::Bytes::from_bytes_vec(b))
                    .ok()
            });
        if let Some(record) = optim_record {
            optim = optim.load_record(record);
        }
    }
    eprintln!(
        "training {} ({} parameters) on {} train / {} val windows, run folder {}",
        experiment.name(),
        info.params,
        data.train.len(),
        data.val.len(),
        run_dir.display()
    );
    let header = "epoch,train_loss,val_loss,val_metric,seconds";
    let t = &experiment.train;
    let mut since_best = progress.best_epoch.map(|b| progress.epoch - b).unwrap_or(0);
    let mut stopped = "epochs";
    for epoch in progress.epoch..t.epochs {
        let started = std::time::Instant::now();
        let mut order = data.train.clone();
        order.shuffle(&mut ChaCha8Rng::seed_from_u64(
            t.seed.wrapping_mul(1_000_003).wrapping_add(epoch as u64),
        ));
        let batches = order.len().div_ceil(t.batch_size);
        let bar = if opts.quiet {
            ProgressBar::hidden()
        } else {
            ProgressBar::new(batches as u64)
        };
        bar.set_style(
            ProgressStyle::with_template(
                "epoch {prefix} [{bar:30}] {pos}/{len} batches {per_sec} eta {eta} loss {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        bar.set_prefix(format!("{}/{}", epoch + 1, t.epochs));
        let mut total = 0.0;
        let train_started = std::time::Instant::now();
        // A second thread assembles, normalises and encodes the next batches while this one
        // trains (DESIGN.md: data loading must not be the bottleneck).
        model = std::thread::scope(|scope| -> Result<MsHgnn> {
            let mut model = model;
            let (tx, rx) = std::sync::mpsc::sync_channel(PREFETCH);
            let (net, data, order) = (&net, &data, &order);
            scope.spawn(move || {
                let mut buf = Vec::new();
                for chunk in order.chunks(t.batch_size) {
                    if tx.send(batch_host(net, data, chunk, &mut buf)).is_err() {
                        break;
                    }
                }
            });
            let mut stepper = Stepper::new(
                opts.engine,
                net.spec.task,
                &model,
                &device,
                opts.threads,
                &optim,
            )?;
            for (b, host) in rx.iter().enumerate() {
                let rows = host.targets.len() / host.target_width.max(1);
                let (value, stepped) = stepper
                    .step(model, &mut optim, t.lr, host)
                    .with_context(|| format!("epoch {} batch {b}", epoch + 1))?;
                model = stepped;
                total += value * rows as f64;
                bar.inc(1);
                if b % 10 == 0 {
                    bar.set_message(format!("{:.4}", total / ((b * t.batch_size + rows) as f64)));
                }
            }
            Ok(stepper.finish(model, &mut optim))
        })?;
        let train_seconds = train_started.elapsed().as_secs_f64();
        bar.finish_and_clear();
        let train_loss = total / order.len().max(1) as f64;
        let inference = model.valid();
        // Without validation windows (tiny data sets) the training windows stand in.
        let val = if data.val.is_empty() {
            &data.train
        } else {
            &data.val
        };
        let p = predict(&net, &inference, &data, val, 256, &device);
        let metric = primary_metric(&metrics_json(
            &net,
            &data,
            val,
            &p,
            &robot.tree.foot_names(),
        ));
        let seconds = started.elapsed().as_secs_f64();
        progress.rows.push(format!(
            "{},{train_loss:.6},{:.6},{metric:.6},{seconds:.1}",
            epoch + 1,
            p.loss
        ));
        progress.epoch = epoch + 1;
        let improved = progress.best_val_loss.is_none_or(|b| p.loss < b);
        if improved {
            progress.best_val_loss = Some(p.loss);
            progress.best_epoch = Some(epoch + 1);
            since_best = 0;
            save_model(&inference, &run_dir.join(files::BEST))?;
        } else {
            since_best += 1;
        }
        save_model(&inference, &run_dir.join(files::LAST))?;
        let optim_bytes = optim
            .to_record()
            .into_bytes()
            .map_err(|e| anyhow::anyhow!("cannot serialise the optimiser state: {e:?}"))?;
        write_atomic(&run_dir.join(files::LAST_OPTIM), &optim_bytes)?;
        write_atomic(
            &run_dir.join(files::PROGRESS),
            serde_json::to_string_pretty(&progress)?.as_bytes(),
        )?;
        let csv = std::iter::once(header.to_string())
            .chain(progress.rows.iter().cloned())
            .collect::<Vec<_>>()
            .join("\n")
            + "\n";
        write_atomic(&run_dir.join(files::METRICS), csv.as_bytes())?;
        eprintln!(
            "epoch {}/{}: train loss {train_loss:.5}, val loss {:.5}, val metric {metric:.4} ({seconds:.1} s; training {:.0} windows/s){}",
            epoch + 1,
            t.epochs,
            p.loss,
            order.len() as f64 / train_seconds.max(1e-9),
            if improved { ", best" } else { "" }
        );
        if t.patience.is_some_and(|pat| since_best >= pat) {
            stopped = "early-stopping";
            break;
        }
    }
    info.finished = Some(now_utc());
    info.epochs_run = progress.epoch;
    info.best_epoch = progress.best_epoch;
    info.best_val_loss = progress.best_val_loss;
    info.stopped = Some(stopped.into());
    write_atomic(
        &run_dir.join(files::RUN),
        serde_json::to_string_pretty(&info)?.as_bytes(),
    )?;
    Ok(run_dir)
}

/// The metric shown per epoch: legs-average F1, RMSE, or angular cosine.
fn primary_metric(m: &serde_json::Value) -> f64 {
    ["f1_avg", "rmse", "ang_cos"]
        .iter()
        .find_map(|k| m[*k].as_f64())
        .unwrap_or(f64::NAN)
}

fn save_model(model: &MsHgnn, path: &Path) -> Result<()> {
    let bytes = model
        .clone()
        .into_record()
        .into_bytes()
        .map_err(|e| anyhow::anyhow!("cannot serialise the model: {e:?}"))?;
    write_atomic(path, &bytes)
}
