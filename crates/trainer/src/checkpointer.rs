//! What training writes to its run folder each epoch, and reads back to resume: the last and best
//! weights, the optimiser state, the progress and `metrics.csv`. Each file is written under a
//! temporary name, then renamed ([`write_atomic`]), so a reader never sees half a file.

use crate::run_dir::{files, RunDir};
use crate::run_info::RunInfo;
use anyhow::{Context, Result};
use burn::module::Module;
use burn::optim::{ModuleOptimizer, OptimizerRecord};
use burn::store::ModuleRecord;
use mshgnn_data::write_atomic;
use mshgnn_model::MsHgnn;
use serde::{Deserialize, Serialize};

/// `metrics.csv`'s header.
pub const METRICS_HEADER: &str = "epoch,train_loss,val_loss,val_metric,seconds";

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

/// One finished epoch's figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpochRecord {
    /// The epoch, 0-based.
    pub epoch: usize,
    /// Mean training loss.
    pub train_loss: f64,
    /// Mean validation loss.
    pub val_loss: f64,
    /// The task's primary validation metric.
    pub val_metric: f64,
    /// Wall-clock seconds of the epoch.
    pub seconds: f64,
}

impl Progress {
    /// Records a finished epoch; returns whether its validation loss is the best so far.
    pub fn record(&mut self, e: &EpochRecord) -> bool {
        self.rows.push(format!(
            "{},{:.6},{:.6},{:.6},{:.1}",
            e.epoch + 1,
            e.train_loss,
            e.val_loss,
            e.val_metric,
            e.seconds
        ));
        self.epoch = e.epoch + 1;
        let improved = self.best_val_loss.is_none_or(|b| e.val_loss < b);
        if improved {
            self.best_val_loss = Some(e.val_loss);
            self.best_epoch = Some(e.epoch + 1);
        }
        improved
    }

    /// Epochs since the best one.
    pub fn since_best(&self) -> usize {
        self.best_epoch.map_or(0, |b| self.epoch - b)
    }

    /// `metrics.csv`: the header and a row per epoch.
    pub fn csv(&self) -> String {
        std::iter::once(METRICS_HEADER.to_string())
            .chain(self.rows.iter().cloned())
            .collect::<Vec<_>>()
            .join("\n")
            + "\n"
    }
}

/// Writes and reads a run folder's per-epoch files.
#[derive(Debug, Clone, Copy)]
pub struct Checkpointer<'a> {
    run: &'a RunDir,
}

impl<'a> Checkpointer<'a> {
    /// The checkpointer of `run`.
    pub fn new(run: &'a RunDir) -> Self {
        Self { run }
    }

    /// Saves an epoch: `best.bpk` when it `improved`, then `last.bpk`, `last-optim.bpk`,
    /// `last.json` and `metrics.csv`.
    pub fn save_epoch(
        &self,
        model: &MsHgnn,
        optim: &ModuleOptimizer,
        progress: &Progress,
        improved: bool,
    ) -> Result<()> {
        let run = self.run;
        let weights = model
            .clone()
            .into_record()
            .into_bytes()
            .map_err(|e| anyhow::anyhow!("cannot serialise the model: {e:?}"))?;
        if improved {
            write_atomic(&run.best(), &weights)?;
        }
        write_atomic(&run.last(), &weights)?;
        let optim_bytes = optim
            .to_record()
            .into_bytes()
            .map_err(|e| anyhow::anyhow!("cannot serialise the optimiser state: {e:?}"))?;
        write_atomic(&run.last_optim(), &optim_bytes)?;
        write_atomic(
            &run.progress(),
            serde_json::to_string_pretty(progress)?.as_bytes(),
        )?;
        Ok(write_atomic(&run.metrics(), progress.csv().as_bytes())?)
    }

    /// Saves the traceability record.
    pub fn save_run_info(&self, info: &RunInfo) -> Result<()> {
        Ok(write_atomic(
            &self.run.run_info(),
            serde_json::to_string_pretty(info)?.as_bytes(),
        )?)
    }

    /// The progress of the last epoch (to resume).
    pub fn load_progress(&self) -> Result<Progress> {
        let run = self.run;
        let text = std::fs::read_to_string(run.progress()).with_context(|| {
            format!(
                "{}: nothing to resume (no {})",
                run.display(),
                files::PROGRESS
            )
        })?;
        serde_json::from_str(&text)
            .with_context(|| format!("{}: corrupt {}", run.display(), files::PROGRESS))
    }

    /// `model` with the last epoch's weights, and the last epoch's optimiser record when there is
    /// a readable one (to resume).
    pub fn load_last(&self, model: MsHgnn) -> Result<(MsHgnn, Option<OptimizerRecord>)> {
        let run = self.run;
        // Read into memory: a lazily file-backed record is not accepted by every backend.
        let bytes = std::fs::read(run.last())
            .with_context(|| format!("{}: cannot read {}", run.display(), files::LAST))?;
        let record = ModuleRecord::from_bytes(burn::tensor::Bytes::from_bytes_vec(bytes))
            .with_context(|| format!("{}: cannot read {}", run.display(), files::LAST))?;
        let model = model.try_load_record(record).map_err(|e| {
            anyhow::anyhow!(
                "{}: {} does not fit the model: {e:?}",
                run.display(),
                files::LAST
            )
        })?;
        let optim = std::fs::read(run.last_optim())
            .ok()
            .and_then(|b| OptimizerRecord::from_bytes(burn::tensor::Bytes::from_bytes_vec(b)).ok());
        Ok((model, optim))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn progress_keeps_the_best_epoch_and_the_csv_rows() {
        let mut p = Progress::default();
        let e = |epoch, val_loss| EpochRecord {
            epoch,
            train_loss: 1.0,
            val_loss,
            val_metric: 0.5,
            seconds: 2.0,
        };
        assert!(p.record(&e(0, 3.0)));
        assert!(!p.record(&e(1, 4.0)));
        assert_eq!((p.epoch, p.best_epoch, p.since_best()), (2, Some(1), 1));
        assert!(p.record(&e(2, 2.0)));
        assert_eq!(p.since_best(), 0);
        assert_eq!(
            p.csv(),
            "epoch,train_loss,val_loss,val_metric,seconds\n\
             1,1.000000,3.000000,0.500000,2.0\n\
             2,1.000000,4.000000,0.500000,2.0\n\
             3,1.000000,2.000000,0.500000,2.0\n"
        );
    }
}
