//! Where a training step's gradients come from, and who takes the step: Burn's autodiff graph
//! and Burn's Adam, or the hand-written forward, backward and Adam step of
//! [`mshgnn_model::engine`] on host buffers (the same gradients to 1e-5 and the same
//! Adam arithmetic, in a fraction of the time on a CPU). Either way the checkpoints and the
//! optimiser's record are Burn's: the fused engine takes Burn's Adam state when it starts and
//! hands the weights and its state back at [`Stepper::finish`].

use crate::evaluate::HostData;
use anyhow::{bail, Result};
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::tensor::Device;
use mshgnn_model::{task_loss, AdamSettings, AnyModel, Backprop, ModelKind, Task};

/// How gradients are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Engine {
    /// The hand-written pass (`mshgnn_model::Backprop`).
    #[default]
    Fused,
    /// Burn's autodiff on the backend's tensors.
    Autodiff,
}

impl Engine {
    /// The engine a model of `kind` trains with when `self` is asked for: the fused pass knows
    /// the graph networks only, so a baseline trains with Burn's autodiff whatever is asked.
    pub fn for_kind(self, kind: ModelKind) -> Self {
        if kind.is_graph() {
            self
        } else {
            Self::Autodiff
        }
    }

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

/// Takes optimisation steps of one model with one engine.
pub struct Stepper {
    task: Task,
    /// The backend's device, and the same with autodiff (the model's).
    device: Device,
    ad: Device,
    pass: Option<Backprop>,
    /// Adam's hyperparameters (to rebuild Burn's optimiser from the fused pass's state).
    settings: AdamSettings,
}

impl Stepper {
    /// A stepper for `model` (on `device` with autodiff) whose Adam continues from `optim`'s
    /// state; `optim` must be [`AdamSettings::optimizer`]'s, whose Adam the fused pass steps with.
    /// The fused pass runs on `threads` threads, each on a share of every batch (0: one per core).
    ///
    /// # Errors
    ///
    /// If the model's weights or the optimiser's state cannot be read back for the fused pass.
    pub fn new(
        engine: Engine,
        task: Task,
        model: &AnyModel,
        device: &Device,
        threads: usize,
        optim: &ModuleOptimizer,
        settings: AdamSettings,
    ) -> Result<Self> {
        let pass = match (engine, model.graph()) {
            (Engine::Fused, Some(graph)) => {
                let mut pass = Backprop::new(graph, resolve_threads(threads))?.with_adam(settings);
                pass.import_adam(graph, optim.to_record(), device)?;
                Some(pass)
            }
            (Engine::Fused, None) => {
                bail!("the fused engine trains the graph networks only; use --engine autodiff")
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
            Some(pass) => {
                let Some(inputs) = batch.inputs.graph() else {
                    bail!("the fused engine was given a baseline's batch")
                };
                let loss = pass.loss_and_grads(self.task, inputs, &batch.targets)?;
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
            (Some(pass), AnyModel::Graph(graph)) => {
                let (graph, record) = pass.export(graph, &self.device);
                *optim = self.settings.optimizer().load_record(record);
                AnyModel::Graph(graph)
            }
            (_, model) => model,
        }
    }
}
