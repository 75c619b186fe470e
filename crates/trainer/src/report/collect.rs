//! Finding the finished runs under the folders a report is given, and what each run was.

use crate::evaluation::{EvalReport, RunResults, Weights};
use crate::experiment::Experiment;
use crate::metrics::Metrics;
use crate::run_dir::RunDir;
use crate::sweep::{SweepRecord, SWEEP_RECORD};
use anyhow::{bail, Context, Result};
use mshgnn_model::Task;
use std::path::{Path, PathBuf};

/// One finished run.
#[derive(Debug, Clone)]
pub struct RunEntry {
    /// Its folder.
    pub dir: PathBuf,
    /// The experiment it ran (its `config.toml`).
    pub experiment: Experiment,
    /// Parameters of its model.
    pub params: usize,
    /// Its test results.
    pub results: RunResults,
    /// Which weights' results the report shows.
    pub weights: Weights,
}

impl RunEntry {
    /// The metrics the report shows: the last epoch's weights, as the paper reports its graph
    /// networks, or the best validation epoch's (`report --weights best`), as the reference
    /// tests its baselines.
    pub fn metrics(&self) -> &Metrics {
        &self.report().metrics
    }

    /// The test report of the weights the report shows (see [`RunEntry::metrics`]).
    pub fn report(&self) -> &EvalReport {
        match self.weights {
            Weights::Last => &self.results.last,
            Weights::Best => &self.results.best,
        }
    }

    /// The task.
    pub fn task(&self) -> Task {
        self.experiment.model.task
    }

    /// The model's name as the paper writes it: `MS-HGNN K4`, `MI-HGNN`, `MLP`,
    /// `MLP-Aug (C2)`, `EMLP K4`, `CNN`, `CNN-Aug (K4)`, `ECNN C2`.
    pub fn model(&self) -> String {
        self.experiment.model_name()
    }

    /// The run's figure-file name: its folder's name after its parent's (`sim-contact-k4-s0`), so
    /// that the same point name in two sweeps (`s0` of every model) names two files.
    pub fn name(&self) -> String {
        let part = |p: Option<&std::ffi::OsStr>| p.map(|n| n.to_string_lossy().into_owned());
        let own = part(self.dir.file_name()).unwrap_or_else(|| "run".into());
        match part(self.dir.parent().and_then(|p| p.file_name())) {
            Some(parent) => format!("{parent}-{own}"),
            None => own,
        }
    }
}

/// Every finished run under `dirs`: a run folder itself, a sweep folder's points, or the run and
/// sweep folders directly inside a folder; sorted by path so the same folders give the same
/// report. A run without results (unfinished) is left out and named in the returned list.
pub fn collect(dirs: &[PathBuf], weights: Weights) -> Result<(Vec<RunEntry>, Vec<PathBuf>)> {
    let mut folders = Vec::new();
    for dir in dirs {
        if !dir.is_dir() {
            bail!("{}: not a folder", dir.display());
        }
        if is_run(dir) || dir.join(SWEEP_RECORD).is_file() {
            expand(dir, &mut folders)?;
        } else {
            let mut inside: Vec<PathBuf> = std::fs::read_dir(dir)
                .with_context(|| format!("{}: cannot list", dir.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_dir())
                .collect();
            inside.sort();
            for d in inside {
                expand(&d, &mut folders)?;
            }
        }
    }
    folders.sort();
    folders.dedup();
    let mut runs = Vec::new();
    let mut unfinished = Vec::new();
    for dir in folders {
        let run = RunDir::new(&dir);
        let Some(results) = RunResults::read(&run)? else {
            unfinished.push(dir);
            continue;
        };
        let experiment = Experiment::from_file(&run.config())?;
        let params = run
            .read_run_info()
            .map(|i| i.params)
            .with_context(|| format!("{}: no readable run.json", dir.display()))?;
        runs.push(RunEntry {
            dir,
            experiment,
            params,
            results,
            weights,
        });
    }
    Ok((runs, unfinished))
}

fn is_run(dir: &Path) -> bool {
    RunDir::new(dir).has_run()
}

/// The run folders of `dir`: itself, or a sweep's points.
fn expand(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    let record = dir.join(SWEEP_RECORD);
    if record.is_file() {
        let text = std::fs::read_to_string(&record)
            .with_context(|| format!("{}: cannot read", record.display()))?;
        let sweep: SweepRecord = serde_json::from_str(&text)
            .with_context(|| format!("{}: not a sweep record", record.display()))?;
        for p in sweep.points {
            let d = dir.join(&p.name);
            if is_run(&d) {
                out.push(d);
            }
        }
    } else if is_run(dir) {
        out.push(dir.to_path_buf());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn baseline_names_read_as_the_paper_writes_them() {
        let experiment = |kind: &str, group: &str, augment: bool| -> Experiment {
            let text = format!(
                "[model]\ntask = \"com\"\nrobot = \"solo\"\nkind = \"{kind}\"\n{group}\n\
                 inputs = [\"q\", \"dq\"]\nhistory = 1\nwindow_norm = \"none\"\n\
                 [data]\nstore = \"x\"\n[train]\naugment = {augment}\n"
            );
            toml::from_str(&text).unwrap()
        };
        for (kind, group, augment, name) in [
            ("mlp", "", false, "MLP"),
            ("mlp", "group = \"k4\"", false, "MLP"),
            ("mlp", "group = \"c2\"", true, "MLP-Aug (C2)"),
            ("emlp", "group = \"k4\"", false, "EMLP K4"),
            ("ms-hgnn", "group = \"k4\"", false, "MS-HGNN K4"),
            ("mi-hgnn", "", false, "MI-HGNN"),
        ] {
            assert_eq!(experiment(kind, group, augment).model_name(), name);
        }
        let mut cnn = experiment("cnn", "group = \"k4\"", true);
        cnn.model.task = Task::Contact;
        assert_eq!(cnn.model_name(), "CNN-Aug (K4)");
        cnn.train.augment = false;
        assert_eq!(cnn.model_name(), "CNN");
    }
}
