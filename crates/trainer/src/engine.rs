//! Where a training step's gradients come from: Burn's autodiff graph, or the hand-written
//! forward and backward of [`mshgnn_model::backprop`] (issue 7: the same gradients to 1e-5, in a
//! fraction of the time on a CPU). Either way Burn's Adam takes the step and owns the
//! parameters, so checkpoints, resuming and the optimiser's record are the same.

use crate::evaluate::HostData;
use anyhow::{bail, Result};
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::tensor::Device;
use mshgnn_model::{task_loss, Backprop, MsHgnn, Task};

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
}

impl Stepper {
    /// A stepper for `model` (on `device` with autodiff). The fused pass runs on `threads`
    /// threads, each on a share of every batch (0: one per core).
    ///
    /// # Errors
    ///
    /// If the model's weights cannot be read back for the fused pass.
    pub fn new(
        engine: Engine,
        task: Task,
        model: &MsHgnn,
        device: &Device,
        threads: usize,
    ) -> Result<Self> {
        let pass = match engine {
            Engine::Fused => Some(Backprop::new(model, resolve_threads(threads))?),
            Engine::Autodiff => None,
        };
        Ok(Self {
            task,
            device: device.clone(),
            ad: device.clone().autodiff(),
            pass,
        })
    }

    /// One step on `batch` with learning rate `lr`: returns the batch's loss (before the step)
    /// and the stepped model.
    ///
    /// # Errors
    ///
    /// If the batch does not fit the model, or the loss is not finite (training diverged; no
    /// step is taken).
    pub fn step(
        &mut self,
        model: MsHgnn,
        optim: &mut ModuleOptimizer,
        lr: f64,
        batch: HostData,
    ) -> Result<(f64, MsHgnn)> {
        let finite = |loss: f64| {
            if loss.is_finite() {
                Ok(loss)
            } else {
                bail!("training diverged: the loss is {loss}")
            }
        };
        let (loss, grads) = match &mut self.pass {
            Some(pass) => {
                let loss = pass.loss_and_grads(self.task, &batch.inputs, &batch.targets)?;
                (finite(f64::from(loss))?, pass.gradients(&self.device))
            }
            None => {
                let (inputs, targets) = batch.into_tensors(&self.ad);
                let loss = task_loss(self.task, &model.forward(inputs), targets);
                let value = finite(f64::from(loss.clone().into_scalar::<f32>()))?;
                (value, GradientsParams::from_grads(loss.backward(), &model))
            }
        };
        let model = optim.step(lr, model, grads);
        if let Some(pass) = &mut self.pass {
            pass.refresh(&model)?;
        }
        Ok((loss, model))
    }
}
