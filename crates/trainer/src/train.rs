//! `mshgnn train`: Adam over shuffled batches, validation each epoch, early stopping, best and last
//! checkpoints written atomically, `metrics.csv`, and `--resume` from the last checkpoint.
//!
//! [`train`] is a sequence of named steps: resolve the experiment, open or resume the run folder,
//! load the robot and the data, write the run's files, build the model and its optimiser, then
//! per epoch [`train_epoch`], [`validate`] and save through the [`Checkpointer`].

use crate::checkpointer::{Checkpointer, EpochRecord, FixedFiles, Progress};
use crate::dataset::{ensure_data, Dataset};
use crate::engine::{resolve_threads, Engine, Stepper};
use crate::evaluate::{batch_host_augmented, metrics, predict};
use crate::evaluation::RunResults;
use crate::experiment::Experiment;
use crate::resume;
use crate::robots::load_robot;
use crate::run_dir::{files, RunDir};
use crate::run_info::{git_commit, now_utc, RunInfo};
use anyhow::{bail, Context, Result};
use burn::module::Module;
use burn::optim::ModuleOptimizer;
use burn::tensor::Device;
use indicatif::{ProgressBar, ProgressStyle};
use mshgnn_model::baselines::{AugmentPolicy, Augmenter};
use mshgnn_model::checkpoint::robot_copy_files;
use mshgnn_model::standardize::SavedStandardization;
use mshgnn_model::{AnyModel, Network};
use mshgnn_morphology::Robot;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};

/// Command-line overrides of the experiment file.
#[derive(Debug, Clone, Default)]
pub struct TrainOptions {
    /// Run folder (default `runs/NAME`).
    pub out: Option<PathBuf>,
    /// Maximum epochs.
    pub epochs: Option<usize>,
    /// Early-stopping patience in epochs.
    pub patience: Option<usize>,
    /// Fraction of training windows kept.
    pub train_fraction: Option<f64>,
    /// Seed.
    pub seed: Option<u64>,
    /// Continue from the run folder's last checkpoint.
    pub resume: bool,
    /// With `resume`: go on although settings, data or robot changed (they are listed).
    pub force: bool,
    /// Hide the progress bar.
    pub quiet: bool,
    /// The Burn backend the model and the record live on.
    pub backend: mshgnn_model::Backend,
    /// Where gradients come from.
    pub engine: Engine,
    /// Threads of the fused pass (0: one per core).
    pub threads: usize,
}

/// Batches prepared ahead of the one training.
const PREFETCH: usize = 2;

/// Trains an experiment; returns the run folder.
pub fn train(config: &Path, opts: &TrainOptions) -> Result<PathBuf> {
    let experiment = resolve_experiment(config, opts)?;
    let run = RunDir::for_experiment(opts.out.as_deref(), experiment.name(), config)?;
    run.check_target()?;
    // The network is assembled without allocating its weights, so a model too large for the
    // machine is refused before the run folder or its lock exists.
    let robot = load_robot(&experiment.model.robot, None)?;
    let net = Network::new(&experiment.model, &robot)?;
    crate::experiment::check_model_size(
        &experiment.model,
        &net,
        crate::experiment::memory_ceiling(),
    )
    .with_context(|| config.display().to_string())?;
    let _lock = run.lock()?;
    if !opts.resume && run.has_run() {
        bail!(
            "{}: a run already lives here; pass --resume to continue it or --out for a new folder",
            run.display()
        );
    }
    let engine = opts.engine;
    // The fused pass splits each batch's sum over its threads, so the count is part of what the
    // weights' bytes are: recorded as the count used, not 0 for "one per core".
    let threads = (engine == Engine::Fused).then(|| resolve_threads(opts.threads));
    let opts = &TrainOptions {
        engine,
        threads: threads.unwrap_or(opts.threads),
        ..opts.clone()
    };
    let augmenter = if experiment.train.augment {
        Some(Augmenter::new(
            &net,
            AugmentPolicy::for_kind(net.spec.kind),
        )?)
    } else {
        None
    };
    let (data_dir, data) = load_data(&experiment, &net)?;
    let fixed = fixed_files(&experiment, &robot, &data)?;
    let checksum = data.manifest.checksum.clone();
    let (mut checkpointer, mut progress) = if opts.resume {
        open_run(
            &run,
            &experiment,
            config,
            &fixed,
            &checksum,
            threads,
            opts.force,
        )?
    } else {
        (
            Checkpointer::create(&run, &fixed, &checksum, threads)?,
            Progress::default(),
        )
    };
    let mut info = run_info(config, &experiment, &net, &data, &data_dir, opts)?;
    info.epochs_run = progress.epoch;
    info.best_epoch = progress.best_epoch;
    info.best_val_loss = progress.best_val_loss;
    checkpointer.save_run_info(&info)?;

    let device = opts.backend.device();
    device.seed(experiment.train.seed);
    let (mut model, mut optim) = init_model(&net, &experiment, &device, &checkpointer)?;
    eprintln!(
        "training {} ({}, {} parameters, {} engine{}) on {} train / {} val windows, run folder {}",
        experiment.name(),
        experiment.model_name(),
        info.params,
        engine.name(),
        if augmenter.is_some() {
            ", augmented"
        } else {
            ""
        },
        data.train.len(),
        data.val.len(),
        run.display()
    );
    let t = &experiment.train;
    let mut stopped = "epochs";
    for epoch in progress.epoch..t.epochs {
        let started = std::time::Instant::now();
        // Dropout (the CNNs') on Burn's autodiff draws from the device's generator: seeded per
        // epoch, a resumed run draws what the uninterrupted one drew. The fused engine's masks
        // come from the run's seed and the step count instead; the graph networks draw nothing.
        device.seed(t.seed.wrapping_mul(1_000_033).wrapping_add(epoch as u64));
        let (trained, train_loss, windows_per_second) = train_epoch(
            &net,
            &data,
            model,
            &mut optim,
            &experiment,
            epoch,
            &device,
            opts,
            augmenter.as_ref(),
        )?;
        model = trained;
        let inference = model.valid();
        let (val_loss, val_metric) = validate(&net, &inference, &data, &robot, &device);
        if !(train_loss.is_finite() && val_loss.is_finite() && val_metric.is_finite()) {
            bail!(
                "epoch {}: the training diverged (train loss {train_loss}, val loss {val_loss}, val metric {val_metric}); \
                 the run folder keeps epoch {}: lower the learning rate and start again",
                epoch + 1,
                progress.epoch
            );
        }
        let record = EpochRecord {
            epoch,
            train_loss,
            val_loss,
            val_metric,
            seconds: started.elapsed().as_secs_f64(),
        };
        let improved = progress.record(&record);
        checkpointer.save_epoch(&inference, &optim, &progress, improved)?;
        report_epoch(&record, t.epochs, windows_per_second, improved);
        if t.patience.is_some_and(|pat| progress.since_best() >= pat) {
            stopped = "early-stopping";
            break;
        }
    }
    info.finished = Some(now_utc());
    info.epochs_run = progress.epoch;
    info.best_epoch = progress.best_epoch;
    info.best_val_loss = progress.best_val_loss;
    info.stopped = Some(stopped.into());
    checkpointer.save_run_info(&info)?;
    if data.test.is_empty() {
        eprintln!("no test windows: no results.json");
    } else {
        let results = RunResults::of_run(&run, opts.backend)?;
        checkpointer.save_results(serde_json::to_string_pretty(&results)?.as_bytes())?;
    }
    Ok(run.path().to_path_buf())
}

/// The experiment file with the command line's overrides, validated.
fn resolve_experiment(config: &Path, opts: &TrainOptions) -> Result<Experiment> {
    let mut experiment = Experiment::from_file(config)?;
    if let Some(e) = opts.epochs {
        experiment.train.epochs = e;
    }
    if let Some(p) = opts.patience {
        experiment.train.patience = Some(p);
    }
    if let Some(f) = opts.train_fraction {
        experiment.train.train_fraction = f;
    }
    if let Some(s) = opts.seed {
        experiment.train.seed = s;
    }
    experiment.validate()?;
    Ok(experiment)
}

/// The committed run to resume and its progress: refused when the run was made with another
/// model, and when anything else it was made with changed, unless `force` (then the changes are
/// listed on stderr and the run's files replaced).
fn open_run<'a>(
    run: &'a RunDir,
    experiment: &Experiment,
    config: &Path,
    fixed: &FixedFiles,
    data_checksum: &str,
    threads: Option<usize>,
    force: bool,
) -> Result<(Checkpointer<'a>, Progress)> {
    let mut checkpointer = Checkpointer::open(run)?;
    if let (Some(before), Some(now)) = (checkpointer.manifest().threads, threads) {
        if before != now {
            bail!(
                "{}: the run was trained on {before} threads, this resume would use {now}: the \
                 fused engine's sums depend on the count, so the weights would differ from an \
                 uninterrupted run's; resume with --threads {before}",
                run.display()
            );
        }
    }
    let progress = checkpointer.load_progress()?;
    let saved: Experiment = toml::from_str(&String::from_utf8_lossy(
        &checkpointer.committed(files::CONFIG)?,
    ))
    .with_context(|| format!("{}: not a valid experiment", run.config().display()))?;
    if saved.model != experiment.model {
        bail!(
            "{}: the run was made with another model; cannot resume it with {}",
            run.display(),
            config.display()
        );
    }
    if experiment.train.epochs < saved.train.epochs {
        bail!(
            "{}: the run was set for {} epochs ({}); a resume may raise the number of epochs, \
             not lower it to {}: resume with --epochs {} or more, or train a new run with --out",
            run.display(),
            saved.train.epochs,
            run.config().display(),
            experiment.train.epochs,
            saved.train.epochs
        );
    }
    let changes = resume::changes(&checkpointer, &saved, experiment, fixed, data_checksum)?;
    if !changes.is_empty() && !force {
        bail!(
            "{}: cannot resume, the run was made with other settings:\n  {}\npass --resume --force to go on with the new ones",
            run.display(),
            changes.join("\n  ")
        );
    }
    for c in &changes {
        eprintln!("warning: resuming with a change: {c}");
    }
    // Also rewrites a config whose only change is its number of epochs.
    checkpointer.replace_fixed(fixed, data_checksum)?;
    Ok((checkpointer, progress))
}

/// The experiment's data set, with at least one training window.
fn load_data(experiment: &Experiment, net: &Network) -> Result<(PathBuf, Dataset)> {
    let data_dir = ensure_data(experiment)?;
    let data = Dataset::load(&data_dir, experiment, net)?;
    if data.train.is_empty() {
        bail!(
            "{}: the data set gives no training windows",
            data_dir.display()
        );
    }
    Ok((data_dir, data))
}

/// The files fixed for the run: the resolved experiment, the standardisation and the robot's
/// copy.
fn fixed_files(experiment: &Experiment, robot: &Robot, data: &Dataset) -> Result<FixedFiles> {
    let standardization = SavedStandardization {
        inputs: data.input_std.clone(),
        targets: data.target_std.clone(),
    };
    let mut fixed: FixedFiles = vec![
        (files::CONFIG, toml::to_string(experiment)?.into_bytes()),
        (
            files::STANDARDIZATION,
            serde_json::to_vec_pretty(&standardization)?,
        ),
    ];
    fixed.extend(robot_copy_files(robot)?);
    Ok(fixed)
}

/// The run's traceability record.
fn run_info(
    config: &Path,
    experiment: &Experiment,
    net: &Network,
    data: &Dataset,
    data_dir: &Path,
    opts: &TrainOptions,
) -> Result<RunInfo> {
    Ok(RunInfo {
        experiment: experiment.name().to_string(),
        config_file: config.display().to_string(),
        seed: experiment.train.seed,
        data: data_dir.display().to_string(),
        data_checksum: data.manifest.checksum.clone(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        git_commit: git_commit(),
        backend: opts.backend,
        engine: Some(opts.engine.name().into()),
        threads: (opts.engine == Engine::Fused).then_some(opts.threads),
        params: net.num_params_any()?,
        started: now_utc(),
        finished: None,
        epochs_run: 0,
        best_epoch: None,
        best_val_loss: None,
        stopped: None,
        windows: [data.train.len(), data.val.len(), data.test.len()],
        rate_hz: data.manifest.rate_hz,
    })
}

/// The model (on `device` with autodiff) and its Adam, fresh or from the committed epoch.
fn init_model(
    net: &Network,
    experiment: &Experiment,
    device: &Device,
    checkpointer: &Checkpointer,
) -> Result<(AnyModel, ModuleOptimizer)> {
    let model = net.init_any(&device.clone().autodiff())?;
    let optim = experiment.train.optimizer.settings().optimizer();
    checkpointer.load_last(model, optim)
}

/// One epoch over the shuffled training windows: returns the model, the mean training loss and
/// the windows trained per second.
#[allow(clippy::too_many_arguments)]
fn train_epoch(
    net: &Network,
    data: &Dataset,
    model: AnyModel,
    optim: &mut ModuleOptimizer,
    experiment: &Experiment,
    epoch: usize,
    device: &Device,
    opts: &TrainOptions,
    augmenter: Option<&Augmenter>,
) -> Result<(AnyModel, f64, f64)> {
    let t = &experiment.train;
    let mut order = data.train.clone();
    order.shuffle(&mut ChaCha8Rng::seed_from_u64(
        t.seed.wrapping_mul(1_000_003).wrapping_add(epoch as u64),
    ));
    let bar = progress_bar(
        order.len().div_ceil(t.batch_size),
        epoch,
        t.epochs,
        opts.quiet,
    );
    let mut total = 0.0;
    let started = std::time::Instant::now();
    // A second thread assembles, normalises and encodes the next batches while this one
    // trains (docs/architecture.md: data loading must not be the bottleneck).
    let model = std::thread::scope(|scope| -> Result<AnyModel> {
        let mut model = model;
        let (tx, rx) = std::sync::mpsc::sync_channel(PREFETCH);
        let order = &order;
        scope.spawn(move || {
            let mut buf = Vec::new();
            // The augmentation's draws: a stream of their own per epoch, so a seed gives the same
            // batches, and a resumed run the same as an uninterrupted one.
            let mut rng = ChaCha8Rng::seed_from_u64(
                t.seed.wrapping_mul(7_919).wrapping_add(epoch as u64) ^ 0xa06_5eed,
            );
            for chunk in order.chunks(t.batch_size) {
                let augment = augmenter.map(|a| (a, &mut rng));
                if tx
                    .send(batch_host_augmented(net, data, chunk, &mut buf, augment))
                    .is_err()
                {
                    break;
                }
            }
        });
        let mut stepper = Stepper::new(
            opts.engine,
            net,
            &model,
            device,
            opts.threads,
            optim,
            t.optimizer.settings(),
            t.seed,
        )?;
        for (b, host) in rx.iter().enumerate() {
            let rows = host.targets.len() / host.target_width.max(1);
            let (value, stepped) = stepper
                .step(model, optim, t.lr, host)
                .with_context(|| format!("epoch {} batch {b}", epoch + 1))?;
            model = stepped;
            total += value * rows as f64;
            bar.inc(1);
            if b % 10 == 0 {
                bar.set_message(format!("{:.4}", total / ((b * t.batch_size + rows) as f64)));
            }
        }
        Ok(stepper.finish(model, optim))
    })?;
    let seconds = started.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let loss = total / order.len().max(1) as f64;
    Ok((model, loss, order.len() as f64 / seconds.max(1e-9)))
}

/// The progress bar of an epoch of `batches` batches (hidden when `quiet`).
fn progress_bar(batches: usize, epoch: usize, epochs: usize, quiet: bool) -> ProgressBar {
    let bar = if quiet {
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
    bar.set_prefix(format!("{}/{epochs}", epoch + 1));
    bar
}

/// The validation loss and primary metric (the training windows stand in when there are no
/// validation windows, as in tiny data sets).
fn validate(
    net: &Network,
    inference: &AnyModel,
    data: &Dataset,
    robot: &Robot,
    device: &Device,
) -> (f64, f64) {
    let val = if data.val.is_empty() {
        &data.train
    } else {
        &data.val
    };
    let p = predict(net, inference, data, val, 256, device);
    let m = metrics(net, data, val, &p, &robot.tree.foot_names());
    (p.loss, m.primary())
}

/// The epoch's line on stderr.
fn report_epoch(e: &EpochRecord, epochs: usize, windows_per_second: f64, improved: bool) {
    eprintln!(
        "epoch {}/{epochs}: train loss {:.5}, val loss {:.5}, val metric {:.4} ({:.1} s; training {windows_per_second:.0} windows/s){}",
        e.epoch + 1,
        e.train_loss,
        e.val_loss,
        e.val_metric,
        e.seconds,
        if improved { ", best" } else { "" }
    );
}
