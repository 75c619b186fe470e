//! Where a training step's gradients come from, and who takes the step: Burn's autodiff graph
//! and Burn's Adam, or the hand-written forward, backward and Adam step on host buffers (the
//! same gradients to 1e-5 and the same Adam arithmetic, in a fraction of the time on a CPU):
//! [`mshgnn_model::engine`] for the graph networks, [`mshgnn_model::baselines::host`] for the
//! baselines. Either way the checkpoints and the optimiser's record are Burn's: the fused
//! engine takes Burn's Adam state when it starts and hands the weights and its state back at
//! [`Stepper::finish`].

use crate::evaluate::HostData;
use anyhow::{bail, Result};
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::tensor::Device;
use mshgnn_model::{
    task_loss, AdamSettings, AnyModel, Backprop, BaselinePass, HostInputs, Network, Task,
};

/// How gradients are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Engine {
    /// The hand-written pass (`mshgnn_model::Backprop`, `mshgnn_model::BaselinePass`).
    #[default]
    Fused,
    /// Burn's autodiff on the backend's tensors.
    Autodiff,
}

impl Engine {
    /// Name as on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::Fused => "fused",
            Self::Autodiff => "autodiff",
        }
    }
}

/// `threads`, or one per core for 0.
pub fn resolve_threads(threads: usize) -> usize {
    match threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    }
}

/// The hand-written pass of a model's kind.
enum Pass {
    Graph(Box<Backprop>),
    Baseline(Box<BaselinePass>),
}

/// Takes optimisation steps of one model with one engine.
pub struct Stepper {
    task: Task,
    /// The backend's device, and the same with autodiff (the model's).
    device: Device,
    ad: Device,
    pass: Option<Pass>,
    /// Adam's hyperparameters (to rebuild Burn's optimiser from the fused pass's state).
    settings: AdamSettings,
}

impl Stepper {
    /// A stepper for `model` (on `device` with autodiff) whose Adam continues from `optim`'s
    /// state; `optim` must be [`AdamSettings::optimizer`]'s, whose Adam the fused pass steps with.
    /// The fused pass runs on `threads` threads, each on a share of every batch (0: one per core);
    /// a baseline's dropout masks are drawn from `seed` (the run's) and the step count.
    ///
    /// # Errors
    ///
    /// If the model's weights or the optimiser's state cannot be read back for the fused pass.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        engine: Engine,
        net: &Network,
        model: &AnyModel,
        device: &Device,
        threads: usize,
        optim: &ModuleOptimizer,
        settings: AdamSettings,
        seed: u64,
    ) -> Result<Self> {
        let task = net.spec.task;
        let threads = resolve_threads(threads);
        let pass = match (engine, model.graph()) {
            (Engine::Fused, Some(graph)) => {
                let mut pass = Backprop::new(graph, threads)?.with_adam(settings);
                pass.import_adam(graph, optim.to_record(), device)?;
                Some(Pass::Graph(Box::new(pass)))
            }
            (Engine::Fused, None) => {
                let Some(pass) = model.host_pass(net, threads, seed)? else {
                    bail!("a {} model has no host pass", net.spec.kind.name())
                };
                let mut pass = pass.with_adam(settings);
                pass.import_adam(model, optim.to_record(), device)?;
                Some(Pass::Baseline(Box::new(pass)))
            }
            (Engine::Autodiff, _) => None,
        };
        Ok(Self {
            task,
            device: device.clone(),
            ad: device.clone().autodiff(),
            pass,
            settings,
        })
    }

    /// One step on `batch` with learning rate `lr`: returns the batch's loss (before the step)
    /// and the model. With the fused engine the step is taken on the host weights and the
    /// returned model keeps its old values until [`finish`](Self::finish).
    ///
    /// # Errors
    ///
    /// If the batch does not fit the model, or the loss is not finite (training diverged; no
    /// step is taken).
    pub fn step(
        &mut self,
        model: AnyModel,
        optim: &mut ModuleOptimizer,
        lr: f64,
        batch: HostData,
    ) -> Result<(f64, AnyModel)> {
        let finite = |loss: f64| {
            if loss.is_finite() {
                Ok(loss)
            } else {
                bail!("training diverged: the loss is {loss}")
            }
        };
        match &mut self.pass {
            Some(Pass::Graph(pass)) => {
                let Some(inputs) = batch.inputs.graph() else {
                    bail!("the fused engine was given a baseline's batch")
                };
                let loss = pass.loss_and_grads(self.task, inputs, &batch.targets)?;
                let loss = finite(f64::from(loss))?;
                pass.adam_step(lr);
                Ok((loss, model))
            }
            Some(Pass::Baseline(pass)) => {
                let HostInputs::Windows(windows) = &batch.inputs else {
                    bail!("the baseline's pass was given a graph network's batch")
                };
                let loss = pass.loss_and_grads(self.task, &windows.data, &batch.targets)?;
                let loss = finite(f64::from(loss))?;
                pass.adam_step(lr);
                Ok((loss, model))
            }
            None => {
                let (inputs, targets) = batch.into_tensors(&self.ad);
                let loss = task_loss(self.task, &model.forward(inputs), targets);
                let value = finite(f64::from(loss.clone().into_scalar::<f32>()))?;
                let grads = GradientsParams::from_grads(loss.backward(), &model);
                Ok((value, optim.step(lr, model, grads)))
            }
        }
    }

    /// The model with every step taken so far, and `optim` holding the Adam state (for
    /// validation, checkpoints and the next stepper). Nothing to do for the autodiff engine.
    pub fn finish(&self, model: AnyModel, optim: &mut ModuleOptimizer) -> AnyModel {
        match (&self.pass, model) {
            (Some(Pass::Graph(pass)), AnyModel::Graph(graph)) => {
                let (graph, record) = pass.export(graph, &self.device);
                *optim = self.settings.optimizer().load_record(record);
                AnyModel::Graph(graph)
            }
            (Some(Pass::Baseline(pass)), model) => {
                let (model, record) = pass.export(model, &self.device);
                *optim = self.settings.optimizer().load_record(record);
                model
            }
            (_, model) => model,
        }
    }
}
