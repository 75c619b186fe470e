//! `mshgnn.train`, `mshgnn.eval` and `mshgnn.check_equivariance`: the trainer's library as the
//! command line runs it, with the command line's defaults and its progress on stderr.

use crate::errors::trainer_error;
use crate::json::to_python;
use mshgnn_trainer::commands::args::ComputeArgs;
use mshgnn_trainer::commands::check::{check, CheckArgs};
use mshgnn_trainer::evaluation::{evaluate, EvalOptions, Weights};
use mshgnn_trainer::train::{train as train_run, TrainOptions};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::PathBuf;

/// Trains the experiment file `config` (as `mshgnn train --config`); returns the run folder.
/// The GIL is released while it trains; the progress bar is on stderr unless `quiet`.
#[pyfunction]
#[pyo3(signature = (config, *, out = None, epochs = None, seed = None, train_fraction = None,
                    resume = false, force = false, quiet = false, threads = None,
                    patience = None))]
#[allow(clippy::too_many_arguments)]
pub fn train(
    py: Python<'_>,
    config: PathBuf,
    out: Option<PathBuf>,
    epochs: Option<usize>,
    seed: Option<u64>,
    train_fraction: Option<f64>,
    resume: bool,
    force: bool,
    quiet: bool,
    threads: Option<usize>,
    patience: Option<usize>,
) -> PyResult<PathBuf> {
    if patience == Some(0) {
        return Err(PyValueError::new_err(
            "patience=0: would stop after the first epoch; give at least 1",
        ));
    }
    let compute = ComputeArgs::default();
    let threads = match threads {
        None => compute.threads,
        Some(n) => mshgnn_trainer::commands::args::parse_threads(&n.to_string())
            .map_err(|e| PyValueError::new_err(format!("threads={e}")))?,
    };
    if let Some(s) = seed {
        mshgnn_trainer::commands::args::parse_seed(&s.to_string())
            .map_err(|e| PyValueError::new_err(format!("seed={e}")))?;
    }
    let opts = TrainOptions {
        out,
        epochs,
        patience,
        train_fraction,
        seed,
        resume,
        force,
        quiet,
        backend: compute.backend,
        engine: compute.engine,
        threads,
    };
    py.detach(|| train_run(&config, &opts))
        .map_err(|e| trainer_error(&e))
}

/// A run's test metrics (as `mshgnn eval --json`): its best-validation weights or, with
/// `weights="last"`, the last epoch's; `data`, other stores instead of the run's test split.
#[pyfunction(name = "eval")]
#[pyo3(signature = (checkpoint, *, weights = "best", data = None, force = false))]
pub fn eval_run<'py>(
    py: Python<'py>,
    checkpoint: PathBuf,
    weights: &str,
    data: Option<Vec<PathBuf>>,
    force: bool,
) -> PyResult<Bound<'py, PyAny>> {
    // The names are the command line's (`--weights best|last`), read from the one enum.
    let weights: Weights = serde_json::from_value(serde_json::Value::from(weights))
        .map_err(|_| PyValueError::new_err(format!("weights={weights:?}: \"best\" or \"last\"")))?;
    let opts = EvalOptions {
        checkpoint,
        weights,
        data: data.unwrap_or_default(),
        backend: ComputeArgs::default().backend,
        force,
    };
    let report = py
        .detach(|| evaluate(&opts))
        .map_err(|e| trainer_error(&e))?;
    let value =
        serde_json::to_value(&report).map_err(|e| trainer_error(&anyhow::Error::from(e)))?;
    to_python(py, &value)
}

/// `f(g . x) = g . f(x)` for every group element on random windows (as `mshgnn
/// check-equivariance --json`): random weights of an experiment file `config`, or a trained
/// `checkpoint`'s. Returns the report (`ok`, `max_rel_error`, `per_element`, ...); a failed
/// check is `ok: False`, not an exception.
#[pyfunction]
#[pyo3(signature = (*, config = None, checkpoint = None, samples = 8, seed = 0, force = false))]
pub fn check_equivariance<'py>(
    py: Python<'py>,
    config: Option<PathBuf>,
    checkpoint: Option<PathBuf>,
    samples: usize,
    seed: u64,
    force: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let args = CheckArgs {
        config,
        checkpoint,
        samples,
        seed,
        backend: ComputeArgs::default().backend,
        force,
        json: true,
    };
    let checked = py.detach(|| check(&args)).map_err(|e| trainer_error(&e))?;
    to_python(py, &checked.json)
}
