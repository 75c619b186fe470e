//! [`BaselinePass`]: a baseline's training step on the host, forward, backward and Burn's Adam
//! on host buffers, one worker per core on a share of each batch (as the graph networks'
//! [`crate::Backprop`]), with checkpoints and the optimiser's record Burn's.

use super::ops::MaskKey;
use super::pass::{self, Cache, LayerGrad, Training};
use super::plan::Plan;
use super::source::Source;
use crate::engine::adam::{self, AdamJob, AdamSettings, Moments};
use crate::engine::linear::combine_into;
use crate::engine::shares;
use crate::error::ModelError;
use crate::spec::Task;
use burn::module::Module;
use burn::optim::OptimizerRecord;
use burn::tensor::Device;

/// One worker's buffers.
#[derive(Debug, Clone, Default)]
struct Worker {
    cache: Cache,
    grads: Vec<LayerGrad>,
}

/// The last batch's gradients of layer `l`'s weight (`part` 0) or bias (1): each share's weight
/// (share size over batch size) and that worker's gradient.
fn shares<'a>(
    workers: &'a [Worker],
    weights: &[f32],
    l: usize,
    part: usize,
) -> Vec<(f32, &'a [f32])> {
    workers
        .iter()
        .zip(weights)
        .map(|(w, &s)| {
            let g = &w.grads[l];
            (s, if part == 0 { &g.w[..] } else { &g.b[..] })
        })
        .collect()
}

/// Forward and backward of a baseline with its task loss, and Burn's Adam, on the host.
///
/// ```text
/// let mut pass = model.host_pass(&net, threads, seed)?.expect("a baseline");
/// pass.import_adam(&model, optim.to_record(), &device)?;
/// for batch in epoch {
///     let loss = pass.loss_and_grads(task, &windows, &targets)?;
///     pass.adam_step(lr);
/// }
/// let (model, record) = pass.export(model, &device);
/// ```
#[derive(Debug, Clone)]
pub struct BaselinePass {
    plan: Plan,
    workers: Vec<Worker>,
    /// Adam's state per parameter of the plan.
    adam: Vec<Option<Moments>>,
    settings: AdamSettings,
    /// The run's seed, for the dropout masks.
    seed: u64,
    /// Steps taken (Adam's step count), for the dropout masks.
    steps: u64,
    /// The last batch's shares' weights (share size over batch size).
    share_weights: Vec<f32>,
    /// Per parameter read through a sparse map: its gradient (scratch).
    param_grads: Vec<Vec<f32>>,
    /// The batch's dense gradient of a sparse-sourced tensor (scratch).
    dense: Vec<f32>,
}

impl BaselinePass {
    /// A pass over `plan` on `threads` threads, its dropout masks drawn from `seed`.
    pub(crate) fn new(plan: Plan, threads: usize, seed: u64) -> Self {
        let workers = vec![Worker::default(); threads.max(1)];
        let adam = vec![None; plan.params.len()];
        let param_grads = vec![Vec::new(); plan.params.len()];
        Self {
            plan,
            workers,
            adam,
            settings: AdamSettings::default(),
            seed,
            steps: 0,
            share_weights: Vec::new(),
            param_grads,
            dense: Vec::new(),
        }
    }

    /// This pass with Adam's hyperparameters `settings`.
    pub fn with_adam(mut self, settings: AdamSettings) -> Self {
        self.settings = settings;
        self
    }

    /// Window `[history, width]` the model reads.
    pub fn window(&self) -> [usize; 2] {
        [self.plan.history, self.plan.width]
    }

    /// Runs the forward pass and the loss of `task` on `windows` (`[batch, history, width]`
    /// row-major, normalised as [`crate::normalize_host`] makes them) against `targets`
    /// (`[batch, target width]`: a 0/1 label per foot, the forces, or the momentum), then the
    /// backward pass. Returns the loss; the gradients wait for [`adam_step`](Self::adam_step).
    ///
    /// # Errors
    /// [`ModelError::EmptyBatch`], [`ModelError::WindowLength`] for windows that do not fit,
    /// [`ModelError::TargetLength`] for targets that do not fit the batch, [`ModelError::Spec`]
    /// for a contact label that names no state.
    pub fn loss_and_grads(
        &mut self,
        task: Task,
        windows: &[f32],
        targets: &[f32],
    ) -> Result<f32, ModelError> {
        let plan = &self.plan;
        let per = plan.history * plan.width;
        if windows.is_empty() {
            return Err(ModelError::EmptyBatch);
        }
        if !windows.len().is_multiple_of(per) {
            return Err(ModelError::WindowLength {
                index: windows.len() / per,
                expected: per,
                actual: windows.len() % per,
            });
        }
        let batch = windows.len() / per;
        let width = pass::target_width(plan, task);
        if targets.len() != batch * width {
            return Err(ModelError::TargetLength {
                expected: batch * width,
                actual: targets.len(),
            });
        }
        let shares = self.workers.len().min(batch);
        let bounds = shares::bounds(batch, shares);
        let key = MaskKey {
            seed: self.seed,
            step: self.steps,
        };
        let run = |worker: &mut Worker, (start, end): (usize, usize)| -> Result<f32, ModelError> {
            let rows = end - start;
            let x = &windows[start * per..end * per];
            let y = &targets[start * width..end * width];
            worker
                .grads
                .resize_with(plan.layers.len(), LayerGrad::default);
            pass::forward(
                plan,
                &mut worker.cache,
                x,
                rows,
                Some(Training { key, start }),
            );
            let loss = pass::loss_and_grad(plan, &mut worker.cache, task, y, rows)?;
            pass::backward(plan, &mut worker.cache, &mut worker.grads, x, rows);
            Ok(loss)
        };
        let losses = shares::run_each(&mut self.workers[..shares], |i, w| run(w, bounds[i]));
        let weight = |(start, end): (usize, usize)| (end - start) as f32 / batch as f32;
        let mut loss = 0.0;
        for (l, &b) in losses.into_iter().zip(&bounds) {
            loss += l? * weight(b);
        }
        self.share_weights = bounds.iter().map(|&b| weight(b)).collect();
        Ok(loss)
    }

    /// One step of Burn's Adam with learning rate `lr` from the last
    /// [`loss_and_grads`](Self::loss_and_grads)'s gradients, on the host parameters; the
    /// sparse-sourced dense tensors are assembled again from them.
    pub fn adam_step(&mut self, lr: f64) {
        let threads = self.workers.len();
        let weights = &self.share_weights;
        let workers = &self.workers[..weights.len()];
        // Gradients of the parameters read through a sparse map: the batch's dense gradient,
        // mapped back through the map's adjoint.
        for (l, layer) in self.plan.layers.iter().enumerate() {
            for (source, part) in [(&layer.weight, 0), (&layer.bias, 1)] {
                let Source::Sparse(p, terms) = source else {
                    continue;
                };
                let parts = shares(workers, weights, l, part);
                combine_into(&parts, &mut self.dense);
                let g = &mut self.param_grads[*p];
                g.clear();
                g.resize(self.plan.params[*p].value.len(), 0.0);
                terms.scatter(&self.dense, g);
            }
        }
        // Each parameter's gradient: a direct one's are the workers' own buffers.
        let mut direct: Vec<Option<(usize, usize)>> = vec![None; self.plan.params.len()];
        for (l, layer) in self.plan.layers.iter().enumerate() {
            for (source, part) in [(&layer.weight, 0), (&layer.bias, 1)] {
                if let Source::Direct(p) = source {
                    direct[*p] = Some((l, part));
                }
            }
        }
        let settings = self.settings;
        let param_grads = &self.param_grads;
        let jobs: Vec<AdamJob> = self
            .plan
            .params
            .iter_mut()
            .zip(&mut self.adam)
            .enumerate()
            .map(|(p, (param, state))| {
                let parts = match direct[p] {
                    Some((l, part)) => shares(workers, weights, l, part),
                    None => vec![(1.0, &param_grads[p][..])],
                };
                (state, param.value.as_mut_slice(), parts)
            })
            .collect();
        adam::step_jobs(jobs, &settings, lr, threads);
        self.steps += 1;
        self.plan.assemble();
    }

    /// `model` (the Burn module this pass was read from) with this pass's parameters, and
    /// Burn's Adam record of its Adam state. `device` is the model's device without autodiff.
    pub fn export<M: Module>(&self, model: M, device: &Device) -> (M, OptimizerRecord) {
        let entries = self
            .plan
            .params
            .iter()
            .zip(&self.adam)
            .map(|(p, s)| (p.id, p.shape.clone(), p.value.as_slice(), s.as_ref()));
        adam::export_states(model, entries, device)
    }

    /// Takes the Adam state of `record` (Burn's Adam's, or [`export`](Self::export)'s) for the
    /// next steps; the dropout masks continue from its step count. `model` is the module this
    /// pass was read from.
    ///
    /// # Errors
    /// [`ModelError::TensorRead`] if a state cannot be read back; [`ModelError::Spec`] if a
    /// state does not fit its parameter.
    pub fn import_adam<M: Module + Clone>(
        &mut self,
        model: &M,
        record: OptimizerRecord,
        device: &Device,
    ) -> Result<(), ModelError> {
        let params: Vec<_> = self
            .plan
            .params
            .iter()
            .map(|p| (p.id, p.shape.clone()))
            .collect();
        self.adam = adam::import_states(model, &params, record, device)?;
        self.steps = self
            .adam
            .iter()
            .flatten()
            .map(Moments::time)
            .max()
            .unwrap_or(0) as u64;
        Ok(())
    }

    /// The gradient of every parameter from the last [`loss_and_grads`](Self::loss_and_grads),
    /// in Burn's layout, by parameter id (for the equivalence tests against Burn's autodiff).
    pub fn param_gradients(&mut self) -> Vec<(burn::module::ParamId, Vec<f32>)> {
        let weights = &self.share_weights;
        let workers = &self.workers[..weights.len()];
        let mut out = Vec::new();
        for (l, layer) in self.plan.layers.iter().enumerate() {
            for (source, part) in [(&layer.weight, 0), (&layer.bias, 1)] {
                let Some(p) = source.param() else {
                    continue;
                };
                let parts = shares(workers, weights, l, part);
                let mut dense = Vec::new();
                combine_into(&parts, &mut dense);
                let g = match source {
                    Source::Sparse(_, terms) => {
                        let mut g = vec![0.0; self.plan.params[p].value.len()];
                        terms.scatter(&dense, &mut g);
                        g
                    }
                    _ => dense,
                };
                out.push((self.plan.params[p].id, g));
            }
        }
        out
    }
}
