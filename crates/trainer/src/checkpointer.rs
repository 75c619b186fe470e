//! What training writes to its run folder each epoch, and reads back to resume: the last and best
//! weights, the optimiser state, the progress and `metrics.csv`, committed together with the
//! run's manifest ([`mshgnn_model::checkpoint::manifest`]), so a crash at any point leaves one
//! whole epoch to resume from.

use crate::run_dir::{files, RunDir};
use crate::run_info::RunInfo;
use anyhow::{bail, Context, Result};
use burn::optim::{ModuleOptimizer, OptimizerRecord};
use mshgnn_data::write_atomic;
use mshgnn_model::checkpoint::{manifest, RunManifest};
use mshgnn_model::AnyModel;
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

/// Writes and reads a run folder's files through its manifest: each epoch's set is committed
/// whole ([`manifest::commit`]), and what is read back is the committed set, never a mix of two
/// epochs.
#[derive(Debug)]
pub struct Checkpointer<'a> {
    run: &'a RunDir,
    manifest: RunManifest,
}

/// The files fixed for a run (config, standardisation, robot copy), by name in the folder.
pub type FixedFiles = Vec<(&'static str, Vec<u8>)>;

impl<'a> Checkpointer<'a> {
    /// Starts a run in `run`: commits its fixed files as epoch 0, with the fused engine's
    /// thread count (`None` for an engine without one).
    pub fn create(
        run: &'a RunDir,
        fixed: &FixedFiles,
        data_checksum: &str,
        threads: Option<usize>,
    ) -> Result<Self> {
        let mut manifest = RunManifest {
            data_checksum: Some(data_checksum.to_string()),
            threads,
            ..RunManifest::default()
        };
        let files: Vec<(&str, &[u8])> = fixed.iter().map(|(n, b)| (*n, b.as_slice())).collect();
        manifest::commit(run.path(), &mut manifest, 0, &files)?;
        // Leftovers of an earlier start into this folder that was killed before its first commit.
        manifest.recover(run.path())?;
        Ok(Self { run, manifest })
    }

    /// Opens the run in `run` to resume it: reads its manifest and brings the folder back to the
    /// committed epoch (finishing or dropping an interrupted commit, removing temporary files).
    pub fn open(run: &'a RunDir) -> Result<Self> {
        let Some(manifest) = RunManifest::read(run.path())? else {
            bail!(
                "{}: nothing to resume (no {}; a run folder of an older mshgnn, or one whose first epoch never started)",
                run.display(),
                files::MANIFEST
            );
        };
        manifest.recover(run.path())?;
        Ok(Self { run, manifest })
    }

    /// The committed manifest.
    pub fn manifest(&self) -> &RunManifest {
        &self.manifest
    }

    /// The committed content of a file of the run.
    pub fn committed(&self, name: &str) -> Result<Vec<u8>> {
        Ok(self.manifest.committed(self.run.path(), name)?)
    }

    /// Replaces the run's fixed files and data checksum (a resume told to go on with changes),
    /// keeping the epoch.
    ///
    /// The test results are dropped from the committed set first: they are of the weights before
    /// the resume, and a resume killed before it finishes must not leave them to be read as the
    /// run's.
    pub fn replace_fixed(&mut self, fixed: &FixedFiles, data_checksum: &str) -> Result<()> {
        self.manifest.data_checksum = Some(data_checksum.to_string());
        self.manifest.files.remove(files::RESULTS);
        let files: Vec<(&str, &[u8])> = fixed.iter().map(|(n, b)| (*n, b.as_slice())).collect();
        let epoch = self.manifest.epoch;
        manifest::commit(self.run.path(), &mut self.manifest, epoch, &files)?;
        self.remove_results()
    }

    /// Removes `results.json`, no longer in the committed set (or left unlisted by an older
    /// mshgnn).
    fn remove_results(&self) -> Result<()> {
        let path = self.run.results();
        match std::fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                Err(e).with_context(|| format!("{}: cannot remove", path.display()))
            }
            _ => Ok(()),
        }
    }

    /// Commits the finished run's test results (`results.json`) with the last epoch's set, so
    /// they are read only while they match it.
    pub fn save_results(&mut self, bytes: &[u8]) -> Result<()> {
        let epoch = self.manifest.epoch;
        Ok(manifest::commit(
            self.run.path(),
            &mut self.manifest,
            epoch,
            &[(files::RESULTS, bytes)],
        )?)
    }

    /// Commits an epoch: `best.bpk` when it `improved`, `last.bpk`, `last-optim.bpk`,
    /// `last.json` and `metrics.csv`, with the manifest naming their checksums.
    pub fn save_epoch(
        &mut self,
        model: &AnyModel,
        optim: &ModuleOptimizer,
        progress: &Progress,
        improved: bool,
    ) -> Result<()> {
        let weights = model
            .record_bytes()
            .map_err(|e| anyhow::anyhow!("cannot serialise the model: {e}"))?;
        let optim_bytes = optimizer_bytes(optim)?;
        let progress_bytes = serde_json::to_vec_pretty(progress)?;
        let csv = progress.csv();
        let mut set: Vec<(&str, &[u8])> = vec![
            (files::LAST, &weights),
            (files::LAST_OPTIM, &optim_bytes),
            (files::PROGRESS, &progress_bytes),
            (files::METRICS, csv.as_bytes()),
        ];
        if improved {
            set.push((files::BEST, &weights));
        }
        // Results belong to a finished run's last weights, which this epoch replaces.
        let had_results = self.manifest.files.remove(files::RESULTS).is_some();
        manifest::commit(self.run.path(), &mut self.manifest, progress.epoch, &set)?;
        if had_results {
            self.remove_results()?;
        }
        Ok(())
    }

    /// Saves the traceability record (not part of the committed set: it is rewritten when the
    /// run finishes and read only for display).
    pub fn save_run_info(&self, info: &RunInfo) -> Result<()> {
        Ok(write_atomic(
            &self.run.run_info(),
            serde_json::to_string_pretty(info)?.as_bytes(),
        )?)
    }

    /// The progress of the committed epoch (to resume); none at epoch 0.
    pub fn load_progress(&self) -> Result<Progress> {
        if self.manifest.epoch == 0 {
            return Ok(Progress::default());
        }
        let run = self.run;
        let bytes = self.committed(files::PROGRESS)?;
        let progress: Progress = serde_json::from_slice(&bytes)
            .with_context(|| format!("{}: corrupt {}", run.display(), files::PROGRESS))?;
        if progress.epoch != self.manifest.epoch || progress.rows.len() != progress.epoch {
            bail!(
                "{}: {} is of epoch {} ({} rows) but {} of epoch {}",
                run.display(),
                files::PROGRESS,
                progress.epoch,
                progress.rows.len(),
                files::MANIFEST,
                self.manifest.epoch
            );
        }
        Ok(progress)
    }

    /// `model` with the committed epoch's weights and `optim` with its state (to resume);
    /// unchanged at epoch 0.
    pub fn load_last(
        &self,
        model: AnyModel,
        optim: ModuleOptimizer,
    ) -> Result<(AnyModel, ModuleOptimizer)> {
        if self.manifest.epoch == 0 {
            return Ok((model, optim));
        }
        let run = self.run;
        // Read into memory: a lazily file-backed record is not accepted by every backend.
        let bytes = self.committed(files::LAST)?;
        let model = model.load_bytes(bytes).map_err(|e| {
            anyhow::anyhow!(
                "{}: {} does not fit the model: {e}",
                run.display(),
                files::LAST
            )
        })?;
        let bytes = self.committed(files::LAST_OPTIM)?;
        let record = OptimizerRecord::from_bytes(burn::tensor::Bytes::from_bytes_vec(bytes))
            .map_err(|e| {
                anyhow::anyhow!(
                    "{}: cannot read {}: {e:?}",
                    run.display(),
                    files::LAST_OPTIM
                )
            })?;
        Ok((model, optim.load_record(record)))
    }
}

/// The optimiser's state in a burnpack whose tensors are in name order. Burn lists them in the
/// order of a hash map seeded afresh by each process, so two runs of one seed would write the
/// same state in different bytes; sorted, the bytes are a function of the state.
fn optimizer_bytes(optim: &ModuleOptimizer) -> Result<Vec<u8>> {
    let error =
        |e: &dyn std::fmt::Debug| anyhow::anyhow!("cannot serialise the optimiser state: {e:?}");
    let bytes = optim.to_record().into_bytes().map_err(|e| error(&e))?;
    let reader = burn_pack::Reader::from_bytes(bytes).map_err(|e| error(&e))?;
    let scalars = reader.scalars().clone();
    let metadata = reader.metadata().clone();
    let mut tensors = reader.into_tensors().map_err(|e| error(&e))?;
    tensors.sort_by(|a, b| a.name.cmp(&b.name));
    let mut writer = burn_pack::Writer::new(tensors);
    for (k, v) in &scalars {
        writer = writer.with_scalar(k, *v);
    }
    for (k, v) in &metadata {
        writer = writer.with_metadata(k, v);
    }
    Ok(writer.into_bytes().map_err(|e| error(&e))?.to_vec())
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
