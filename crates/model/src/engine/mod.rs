//! A hand-written training pass: the forward and backward of [`MsHgnn`] and its task loss as one
//! sequence of large products on host buffers, instead of Burn's autodiff graph.
//!
//! # Why
//!
//! Profiling a training step of the paper-size K4 contact net on Burn's CPU backends showed the
//! products at about 45 % of the time; the rest was per-op overhead of the autodiff graph
//! (element-wise kernels one op at a time, the copies of `reshape`/`swap_dims` in backward,
//! bookkeeping). Here every `Linear` of a node type is one product over all its nodes and samples
//! (node-major rows, as in [`crate::hgnn::core`]), the transposes of the backward pass are strided
//! views (no copy), the ReLU masks, sums and residuals are single loops, and the aggregations
//! use `A`'s handful of non-zeros.
//!
//! # What stays Burn's
//!
//! The records. Two ways to step:
//!
//! - [`Backprop::gradients`] hands the gradients to Burn's optimiser as a [`GradientsParams`]
//!   keyed by the model's own parameter ids, and [`Backprop::refresh`] reads the stepped weights
//!   back;
//! - [`Backprop::adam_step`] takes Burn's Adam step on the host weights themselves (`adam.rs`:
//!   a third of a step faster), and [`Backprop::export`] writes the weights into the model and
//!   the Adam state into a Burn optimiser record when a checkpoint is due;
//!   [`Backprop::import_adam`] reads such a record back.
//!
//! Either way checkpoints, resuming and the Adam state are those of the autodiff path, and the
//! two can be mixed within one run.
//!
//! # Same function
//!
//! The forward is the formula of [`crate::HgnnCore`] followed by [`MsHgnn::forward`]'s decoder;
//! the backward is its exact gradient (the `W_root_e` of relations into one node type all get
//! `h_t^T dM_t`, each relation bias `sum_rows dM_t`). Tests compare loss and every parameter's
//! gradient with Burn's autodiff to 1e-5 for every head and group, C3 included.

//! # Two cores
//!
//! With `threads = 2` the batch is cut in two shares, one worker per core runs the forward and
//! backward of its share on the shared weights, and the two gradients are summed weighted by the
//! shares' sizes (every task loss is a mean over samples, so this is the whole batch's gradient):
//! one join per step, and every product stays large enough to run near the core's peak.

pub(crate) mod adam;
pub(crate) mod gemm;
pub(crate) mod linear;
mod loss;
mod net;
pub(crate) mod shares;

use self::adam::AdamStates;
pub use self::adam::{AdamSettings, HostAdam};
use self::linear::Grad;
use self::loss::{loss_and_grad, Decoded};
use self::net::{Cache, Net};
use crate::error::ModelError;
use crate::hgnn::batch::HostBatch;
use crate::hgnn::core::check_inputs;
use crate::hgnn::model::MsHgnn;
use crate::spec::Task;
use burn::optim::{GradientsParams, OptimizerRecord};
use burn::tensor::Device;
use mshgnn_graph::NodeType;

/// The last batch's gradients of `Linear` `slot`: each share's weight (`weights`, one per worker
/// that ran) and that worker's gradient.
fn shares<'a>(weights: &[f32], workers: &'a [Worker], slot: usize) -> Vec<(f32, &'a Grad)> {
    weights
        .iter()
        .zip(workers)
        .map(|(&w, worker)| (w, &worker.grads[slot]))
        .collect()
}

/// One worker's buffers: the forward's cache and its gradients.
#[derive(Debug, Clone, Default)]
struct Worker {
    cache: Cache,
    grads: Vec<Grad>,
}

/// Forward and backward of an [`MsHgnn`] with its task loss, on the host.
///
/// ```text
/// let mut pass = Backprop::new(&model, 2)?;
/// pass.import_adam(&model, optim.to_record(), &device)?;   // resume Adam where it was
/// for batch in epoch {
///     let loss = pass.loss_and_grads(task, &batch.inputs, &batch.targets)?;
///     pass.adam_step(lr);
/// }
/// let (model, record) = pass.export(model, &device);        // weights and Adam state to Burn
/// let optim = AdamConfig::new().init().load_record(record);
///
/// // or, with Burn's optimiser taking every step:
/// let loss = pass.loss_and_grads(task, &inputs, &targets)?;
/// model = optim.step(lr, model, pass.gradients(&device));
/// pass.refresh(&model)?;
/// ```
#[derive(Debug, Clone)]
pub struct Backprop {
    net: Net,
    workers: Vec<Worker>,
    pred: Vec<f32>,
    /// Adam's state per `Linear` slot (weight, bias), for [`Backprop::adam_step`].
    adam: AdamStates,
    /// Adam's hyperparameters.
    adam_settings: AdamSettings,
    /// The last batch's shares' weights (share size over batch size), one per worker that ran.
    share_weights: Vec<f32>,
}

impl Backprop {
    /// Reads `model`'s weights and fixed maps. Each step runs on `threads` threads (1 or more;
    /// each takes an equal share of the batch).
    ///
    /// # Errors
    ///
    /// [`ModelError::TensorRead`] if a tensor cannot be read back to the host.
    pub fn new(model: &MsHgnn, threads: usize) -> Result<Self, ModelError> {
        let net = Net::read(model)?;
        let workers = (0..threads.max(1))
            .map(|_| Worker {
                cache: Cache::default(),
                grads: net.linears().map(Grad::zeros).collect(),
            })
            .collect();
        let adam = vec![Default::default(); net.linears().count()];
        Ok(Self {
            net,
            workers,
            pred: Vec::new(),
            adam,
            adam_settings: AdamSettings::default(),
            share_weights: Vec::new(),
        })
    }

    /// This pass with Adam's hyperparameters `settings` for [`adam_step`](Self::adam_step)
    /// (default: [`AdamSettings::default`], `AdamConfig`'s).
    pub fn with_adam(mut self, settings: AdamSettings) -> Self {
        self.adam_settings = settings;
        self
    }

    /// Reads `model`'s current weights (after an optimiser step).
    ///
    /// # Errors
    ///
    /// [`ModelError::TensorRead`] if a weight cannot be read back; [`ModelError::Spec`] if
    /// `model` is not the model this pass was built from (its parameter ids differ).
    pub fn refresh(&mut self, model: &MsHgnn) -> Result<(), ModelError> {
        self.net.refresh(model)
    }

    /// Runs the forward pass and the loss of `task` on `inputs` (as [`crate::encode_host`]
    /// makes them) against `targets` (`[batch, target width]` row-major: a 0/1 label per foot,
    /// the physical forces, or the 6 momentum components), then the backward pass. Returns the
    /// loss; the gradients wait in this pass for [`gradients`](Self::gradients).
    ///
    /// # Errors
    ///
    /// [`ModelError::EmptyBatch`], [`ModelError::InputShape`] for inputs that do not fit the
    /// model, [`ModelError::TargetLength`] for targets that do not fit the batch.
    pub fn loss_and_grads(
        &mut self,
        task: Task,
        inputs: &HostBatch,
        targets: &[f32],
    ) -> Result<f32, ModelError> {
        let batch = self.check(inputs)?;
        let net = &self.net;
        let decoded = |batch| Decoded {
            batch,
            nodes: net.maps.nodes,
            width: net.maps.node_width,
            n_out: net.maps.n_out,
        };
        let target_width = decoded(batch).target_width(task);
        if targets.len() != batch * target_width {
            return Err(ModelError::TargetLength {
                expected: batch * target_width,
                actual: targets.len(),
            });
        }
        // Shares of the batch: [start, end) per worker, empty ones dropped.
        let shares = self.workers.len().min(batch);
        let bounds = self::shares::bounds(batch, shares);
        let run = |worker: &mut Worker, (start, end): (usize, usize)| -> f32 {
            let rows = end - start;
            let x = NodeType::ALL.map(|t| {
                let per = net.plan.counts[t] * net.plan.in_widths[t];
                &inputs.data[t.index()][start * per..end * per]
            });
            let y = &targets[start * target_width..end * target_width];
            net.forward(&mut worker.cache, x, rows);
            let mut dflat = std::mem::take(&mut worker.cache.dflat);
            let c = &worker.cache;
            let loss = loss_and_grad(
                task,
                decoded(rows),
                &c.flat,
                &c.pred,
                y,
                &net.maps.pool_t,
                &mut dflat,
            );
            net.backward(&mut worker.cache, &mut worker.grads, &dflat, rows);
            worker.cache.dflat = dflat;
            loss
        };
        let (first, rest) = self.workers.split_at_mut(1);
        let losses: Vec<f32> = std::thread::scope(|scope| {
            let helpers: Vec<_> = rest
                .iter_mut()
                .zip(bounds.iter().skip(1))
                .map(|(w, &b)| scope.spawn(move || run(w, b)))
                .collect();
            let mut losses = vec![run(&mut first[0], bounds[0])];
            for h in helpers {
                // A worker only panics on a bug of this crate; pass the panic on.
                losses.push(h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)));
            }
            losses
        });
        // The batch's loss and gradient: the shares' weighted by their sizes.
        let weight = |(start, end): (usize, usize)| (end - start) as f32 / batch as f32;
        let loss = losses
            .iter()
            .zip(&bounds)
            .map(|(l, &b)| l * weight(b))
            .sum();
        // Summed where they are used (`gradients`, `adam_step`): one pass less over them.
        self.share_weights = bounds.iter().map(|&b| weight(b)).collect();
        self.pred.clear();
        for w in self.workers.iter().take(shares) {
            self.pred.extend_from_slice(&w.cache.pred);
        }
        Ok(loss)
    }

    /// The last [`loss_and_grads`](Self::loss_and_grads)'s prediction, `[batch, n_out]`
    /// row-major (the `prediction` of [`MsHgnn::forward`]).
    pub fn prediction(&self) -> &[f32] {
        &self.pred
    }

    /// The gradients of the last [`loss_and_grads`](Self::loss_and_grads), as tensors on
    /// `device` (the model's device without autodiff) under the model's parameter ids, for
    /// Burn's optimiser.
    pub fn gradients(&self, device: &Device) -> GradientsParams {
        let mut grads = GradientsParams::new();
        for lin in self.net.linears() {
            let shares = shares(&self.share_weights, &self.workers, lin.slot);
            lin.register(&shares, &mut grads, device);
        }
        grads
    }

    /// One step of Burn's Adam (with this pass's [`AdamSettings`]) with learning rate `lr`, on the host
    /// weights, from the gradients of the last [`loss_and_grads`](Self::loss_and_grads). The
    /// model this pass was built from keeps its old values until [`export`](Self::export).
    ///
    /// The parameters are dealt out to this pass's threads in runs of about equal size.
    pub fn adam_step(&mut self, lr: f64) {
        let (workers, weights) = (&self.workers, &self.share_weights);
        let settings = self.adam_settings;
        let mut jobs = Vec::new();
        for (lin, state) in self.net.linears_mut().zip(&mut self.adam) {
            // The shares that reached this layer, with their weights.
            let mut reached = shares(weights, workers, lin.slot);
            reached.retain(|(_, g)| g.reached);
            if reached.is_empty() {
                continue;
            }
            let [sw, sb] = state;
            let part = |f: fn(&Grad) -> &[f32]| -> Vec<(f32, &[f32])> {
                reached.iter().map(|&(w, g)| (w, f(g))).collect()
            };
            jobs.push((sw, lin.w.as_mut_slice(), part(|g| &g.w)));
            if lin.b_id.is_some() {
                jobs.push((sb, lin.b.as_mut_slice(), part(|g| &g.b)));
            }
        }
        let threads = self.workers.len().max(1);
        adam::step_jobs(jobs, &settings, lr, threads);
        self.net.sum_roots(threads);
    }

    /// `model` (the one this pass was built from) with this pass's weights, and Burn's Adam
    /// record of this pass's Adam state (load it with `AdamConfig::new().init().load_record`).
    /// `device` is the model's device without autodiff.
    pub fn export(&self, model: MsHgnn, device: &Device) -> (MsHgnn, OptimizerRecord) {
        let linears: Vec<_> = self.net.linears().collect();
        adam::export(model, &linears, &self.adam, device)
    }

    /// Takes the Adam state of `record` (Burn's Adam's `to_record`, or [`export`](Self::export)'s)
    /// for the next [`adam_step`](Self::adam_step)s. `model` is the model this pass was built
    /// from; `device` its device without autodiff.
    ///
    /// # Errors
    ///
    /// [`ModelError::TensorRead`] if a state cannot be read back; [`ModelError::Spec`] if a state
    /// does not fit its parameter.
    pub fn import_adam(
        &mut self,
        model: &MsHgnn,
        record: OptimizerRecord,
        device: &Device,
    ) -> Result<(), ModelError> {
        let linears: Vec<_> = self.net.linears().collect();
        self.adam = adam::import(model, &linears, record, device)?;
        Ok(())
    }

    /// The batch size, after checking every input against the model.
    fn check(&self, inputs: &HostBatch) -> Result<usize, ModelError> {
        let lens = [0, 1, 2].map(|t| inputs.data[t].len());
        check_inputs(&self.net.plan, inputs.shapes, Some(lens))
    }
}
