//! Burn's Adam, step for step, on the fused pass's host weights; and the conversion of its state
//! to and from Burn's optimiser record, so that checkpoints stay Burn's.
//!
//! # Why
//!
//! With the gradients computed on the host, Burn's Adam was a third of a training step at the
//! paper's size (measured, docs/performance.md: 10-12 ms of 37 ms at batch 64, plus 3 ms to hand the
//! gradients over and read the weights back): every one of its element-wise operations over each
//! parameter allocates a fresh array. Here the update of one parameter is one loop over its
//! values, on the buffers the next forward pass reads.
//!
//! # Same function
//!
//! The arithmetic is `burn::optim::Adam`'s with an [`AdamConfig`](burn::optim::AdamConfig) of the
//! same [`AdamSettings`] (the trainer's optimiser): the same `f32` operations in the same order, so the
//! weights agree with Burn's bit for bit in practice (tests check 1e-6). A parameter the loss
//! does not reach gets no step, and its moments and step count stay as they are, as in Burn.
//!
//! # Records
//!
//! Burn keeps an optimiser's per-parameter state private, and its record can only be built by
//! its own `ModuleOptimizer`. So the state crosses over through two small `Optimizer`s whose
//! per-parameter state is Burn's own [`AdamState`]: [`Restore`] takes each parameter's new value,
//! moments and step count from a stacked "gradient" and records them, so its record is an Adam
//! record that Burn's Adam loads; [`Extract`] loads an Adam record and hands each parameter's
//! moments out in place of its value.

use super::linear::{combine_into, HostLinear};
use crate::error::ModelError;
use burn::module::{Module, ModuleVisitor, Param, ParamId};
use burn::optim::{
    AdamState, AdaptiveMomentumState, GradientsParams, LearningRate, ModuleOptimizer, Optimizer,
    OptimizerRecord,
};
use burn::tensor::{DType, Device, Tensor, TensorData};
use std::collections::HashMap;

/// Adam's hyperparameters, as Burn's [`AdamConfig`](burn::optim::AdamConfig) takes them. The
/// default is `AdamConfig`'s: the one place the project writes Adam's constants (the trainer's
/// `[train.optimizer]` defaults and its Burn optimiser come from here).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdamSettings {
    /// Decay of the first moment.
    pub beta1: f32,
    /// Decay of the second moment.
    pub beta2: f32,
    /// Added to the second moment's square root, for numerical stability.
    pub epsilon: f32,
    /// L2 penalty added to the gradient, `g + weight_decay * param`, as Burn's `WeightDecay`
    /// does before the moments (0: none).
    pub weight_decay: f32,
}

impl Default for AdamSettings {
    fn default() -> Self {
        Self {
            beta1: 0.9,
            beta2: 0.999,
            epsilon: 1e-5,
            weight_decay: 0.0,
        }
    }
}

impl AdamSettings {
    /// Burn's Adam with these settings: the record format of both engines, and the optimiser
    /// [`HostAdam`] hands a parameter held in another float type than `f32`.
    pub fn burn_config(self) -> burn::optim::AdamConfig {
        let config = burn::optim::AdamConfig::new()
            .with_beta_1(self.beta1)
            .with_beta_2(self.beta2)
            .with_epsilon(self.epsilon);
        if self.weight_decay == 0.0 {
            config
        } else {
            config.with_weight_decay(Some(burn::optim::decay::WeightDecayConfig::new(
                self.weight_decay,
            )))
        }
    }

    /// The optimiser of the models Burn's autodiff trains (the baselines, `--engine autodiff`):
    /// [`HostAdam`] with these settings, whose records Burn's Adam reads and writes.
    pub fn optimizer(self) -> ModuleOptimizer {
        ModuleOptimizer::from(HostAdam { settings: self })
    }
}

/// Burn's Adam with each parameter's update taken in one loop over its values on the host (the
/// fused pass's [`Moments`] step), for the models Burn's autodiff trains.
///
/// # Why
///
/// Burn's `Adam` runs about ten element-wise tensor operations per parameter, each allocating a
/// fresh tensor: on the contact CNN's 10.9 M parameters that is 220-260 ms of a 580 ms step
/// (batch 30, Flex), against about 60 ms here (docs/performance.md: measured 2026-12-17).
///
/// # Same function, same records
///
/// The arithmetic is Burn's Adam's with [`AdamSettings::burn_config`] (tests check the weights
/// to 1e-6 after several steps), and the per-parameter state is Burn's own [`AdamState`], so a
/// record written by either optimiser is read by the other. A parameter held in another float
/// type than `f32` is stepped by Burn's Adam itself.
#[derive(Debug, Clone, Copy)]
pub struct HostAdam {
    settings: AdamSettings,
}

impl Optimizer for HostAdam {
    type State<const D: usize> = AdamState<D>;

    fn step<const D: usize>(
        &self,
        lr: LearningRate,
        tensor: Tensor<D>,
        grad: Tensor<D>,
        state: Option<Self::State<D>>,
    ) -> (Tensor<D>, Option<Self::State<D>>) {
        if tensor.dtype() != DType::F32 || grad.dtype() != DType::F32 {
            return self
                .settings
                .burn_config()
                .build()
                .step(lr, tensor, grad, state);
        }
        let device = tensor.device();
        let shape = tensor.shape();
        let mut param = host(tensor);
        let grad = host(grad);
        let mut moments = state.map(|s| Moments {
            time: s.momentum.time,
            m: host(s.momentum.moment_1),
            v: host(s.momentum.moment_2),
        });
        Moments::step_along(
            &mut moments,
            &self.settings,
            lr,
            &mut param,
            grad.into_iter(),
        );
        let tensor = |values: Vec<f32>| {
            Tensor::<D>::from_data(TensorData::new(values, shape.clone()), &device)
        };
        let state = moments
            .map(|s| AdamState::new(AdaptiveMomentumState::new(s.time, tensor(s.m), tensor(s.v))));
        (tensor(param), state)
    }

    fn to_device<const D: usize>(state: Self::State<D>, device: &Device) -> Self::State<D> {
        moved(state, device)
    }
}

/// An `f32` tensor's values. Reading a CPU backend's tensor back cannot fail; a failure is a
/// broken backend, as it would be for Burn's own Adam.
fn host<const D: usize>(tensor: Tensor<D>) -> Vec<f32> {
    tensor
        .try_into_vec_as::<f32>()
        .expect("an f32 tensor of a CPU backend reads back")
}

/// One parameter tensor's Adam state.
#[derive(Debug, Clone, Default)]
pub(crate) struct Moments {
    /// Steps taken.
    time: usize,
    m: Vec<f32>,
    v: Vec<f32>,
}

impl Moments {
    /// Steps taken.
    pub(crate) fn time(&self) -> usize {
        self.time
    }

    /// One Adam step of `param` along `grad` with learning rate `lr` (`state` is `None` before
    /// the first step).
    /// The gradient is the batch's, `sum_k w_k g_k` over its shares' `parts`; two shares are
    /// summed inside the step's loop, more into `summed` first.
    pub(crate) fn step(
        state: &mut Option<Moments>,
        settings: &AdamSettings,
        lr: f64,
        param: &mut [f32],
        parts: &[(f32, &[f32])],
        summed: &mut Vec<f32>,
    ) {
        match parts {
            [] => {}
            [(w0, g0)] if *w0 == 1.0 => {
                Self::step_along(state, settings, lr, param, g0.iter().copied())
            }
            [(w0, g0), (w1, g1)] => Self::step_along(
                state,
                settings,
                lr,
                param,
                g0.iter().zip(*g1).map(|(a, b)| w0 * a + w1 * b),
            ),
            _ => {
                combine_into(parts, summed);
                Self::step_along(state, settings, lr, param, summed.iter().copied());
            }
        }
    }

    /// One step along the gradient values `grad` (one per value of `param`).
    fn step_along(
        state: &mut Option<Moments>,
        settings: &AdamSettings,
        lr: f64,
        param: &mut [f32],
        grad: impl Iterator<Item = f32>,
    ) {
        let AdamSettings {
            beta1: beta_1,
            beta2: beta_2,
            epsilon,
            weight_decay,
        } = *settings;
        let (f1, f2) = (1.0 - beta_1, 1.0 - beta_2);
        let first = state.is_none();
        let s = state.get_or_insert_with(|| Moments {
            time: 0,
            m: vec![0.0; param.len()],
            v: vec![0.0; param.len()],
        });
        s.time += 1;
        let time = i32::try_from(s.time).unwrap_or(i32::MAX);
        let bias_correction2_sqrt = (1.0 - beta_2.powi(time)).sqrt();
        let combined = bias_correction2_sqrt / (1.0 - beta_1.powi(time));
        let eps = epsilon * bias_correction2_sqrt;
        let lr = lr as f32;
        // One pass over the four arrays: the step is bound by memory traffic, not arithmetic.
        let values = param
            .iter_mut()
            .zip(s.m.iter_mut().zip(s.v.iter_mut()))
            .zip(grad);
        // Burn's `WeightDecay::transform`: `param * penalty + grad`, on the value before the step.
        let decayed = |p: f32, g: f32| {
            if weight_decay == 0.0 {
                g
            } else {
                p * weight_decay + g
            }
        };
        if first {
            for ((p, (m, v)), g) in values {
                let g = decayed(*p, g);
                *m = g * f1;
                *v = (g * g) * f2;
                *p -= (*m * combined) / (v.sqrt() + eps) * lr;
            }
        } else {
            for ((p, (m, v)), g) in values {
                let g = decayed(*p, g);
                *m = *m * beta_1 + g * f1;
                *v = *v * beta_2 + (g * g) * f2;
                *p -= (*m * combined) / (v.sqrt() + eps) * lr;
            }
        }
    }
}

/// One parameter's Adam step: its state, its values and its shares' weighted gradients.
pub(crate) type AdamJob<'a> = (
    &'a mut Option<Moments>,
    &'a mut [f32],
    Vec<(f32, &'a [f32])>,
);

/// Takes every job's step on `threads` threads, the parameters dealt out in runs of about
/// equal size (in order, so each thread's share of the memory traffic is about the same).
pub(crate) fn step_jobs(jobs: Vec<AdamJob>, settings: &AdamSettings, lr: f64, threads: usize) {
    let threads = threads.max(1);
    let total: usize = jobs.iter().map(|j| j.1.len()).sum();
    let mut runs: Vec<Vec<_>> = (0..threads).map(|_| Vec::new()).collect();
    let mut done = 0;
    for job in jobs {
        let run = (done * threads / total.max(1)).min(threads - 1);
        done += job.1.len();
        runs[run].push(job);
    }
    let step = |run: Vec<AdamJob>| {
        let mut summed = Vec::new();
        for (state, param, parts) in run {
            Moments::step(state, settings, lr, param, &parts, &mut summed);
        }
    };
    super::shares::run_each(&mut runs, |_, run| step(std::mem::take(run)));
}

/// The Adam state of every parameter of a pass, by [`HostLinear`] slot: weight, then bias.
pub(crate) type AdamStates = Vec<[Option<Moments>; 2]>;

/// The parameters of `linears` with their shapes: `(slot, 0 weight | 1 bias, id, shape)`.
fn params(linears: &[&HostLinear]) -> Vec<(usize, usize, ParamId, Vec<usize>)> {
    let mut out = Vec::new();
    for lin in linears {
        out.push((lin.slot, 0, lin.w_id, vec![lin.d_in, lin.d_out]));
        if let Some(id) = lin.b_id {
            out.push((lin.slot, 1, id, vec![lin.d_out]));
        }
    }
    out
}

/// `model` with the host values of `linears` and an Adam record holding `states` (see the
/// module's doc: [`Restore`]).
pub(crate) fn export(
    model: crate::hgnn::model::MsHgnn,
    linears: &[&HostLinear],
    states: &AdamStates,
    device: &Device,
) -> (crate::hgnn::model::MsHgnn, OptimizerRecord) {
    let entries = params(linears).into_iter().map(|(slot, which, id, shape)| {
        let lin = linears[slot];
        let value = if which == 0 { &lin.w } else { &lin.b };
        (id, shape, value.as_slice(), states[slot][which].as_ref())
    });
    export_states(model, entries, device)
}

/// `model` with each parameter `(id, shape, values)` of `entries` that has Adam state set to
/// `values`, and an Adam record holding that state; a parameter without state (never stepped)
/// keeps its value and gets none. `model` may be any module the parameters belong to.
pub(crate) fn export_states<'a, M: Module>(
    model: M,
    entries: impl Iterator<Item = (ParamId, Vec<usize>, &'a [f32], Option<&'a Moments>)>,
    device: &Device,
) -> (M, OptimizerRecord) {
    let mut grads = GradientsParams::new();
    for (id, shape, value, state) in entries {
        let Some(s) = state else {
            continue;
        };
        let n = value.len();
        let mut stacked = Vec::with_capacity(3 * n + n / shape[0]);
        stacked.extend_from_slice(value);
        stacked.extend_from_slice(&s.m);
        stacked.extend_from_slice(&s.v);
        // The step count as a last row (exact in f32 up to 2^24 steps).
        stacked.extend(std::iter::repeat_n(s.time as f32, n / shape[0]));
        let mut dims = shape.clone();
        dims[0] = 3 * shape[0] + 1;
        match dims.len() {
            1 => grads.register(
                id,
                Tensor::<1>::from_data(TensorData::new(stacked, dims), device),
            ),
            2 => grads.register(
                id,
                Tensor::<2>::from_data(TensorData::new(stacked, dims), device),
            ),
            _ => grads.register(
                id,
                Tensor::<3>::from_data(TensorData::new(stacked, dims), device),
            ),
        }
    }
    let mut optim = ModuleOptimizer::from(Restore);
    let model = optim.step(0.0, model, grads);
    (model, optim.to_record())
}

/// The Adam state in `record` (Burn's Adam's, or [`export`]'s) for the parameters of
/// `linears`, read through `model` (the model those parameters belong to).
///
/// # Errors
///
/// [`ModelError::TensorRead`] if a state cannot be read back; [`ModelError::Spec`] if a state
/// does not fit its parameter.
pub(crate) fn import(
    model: &crate::hgnn::model::MsHgnn,
    linears: &[&HostLinear],
    record: OptimizerRecord,
    device: &Device,
) -> Result<AdamStates, ModelError> {
    let all = params(linears);
    let shapes: Vec<_> = all
        .iter()
        .map(|(_, _, id, shape)| (*id, shape.clone()))
        .collect();
    let read = import_states(model, &shapes, record, device)?;
    let mut states: AdamStates = vec![Default::default(); linears.len()];
    for ((slot, which, _, _), state) in all.into_iter().zip(read) {
        states[slot][which] = state;
    }
    Ok(states)
}

/// The Adam state in `record` of each parameter `(id, shape)` of `params`, read through
/// `model` (any module they belong to); `None` for one never stepped.
///
/// # Errors
///
/// [`ModelError::TensorRead`] if a state cannot be read back; [`ModelError::Spec`] if a state
/// does not fit its parameter.
pub(crate) fn import_states<M: Module + Clone>(
    model: &M,
    params: &[(ParamId, Vec<usize>)],
    record: OptimizerRecord,
    device: &Device,
) -> Result<Vec<Option<Moments>>, ModelError> {
    let mut grads = GradientsParams::new();
    for (id, shape) in params {
        match shape.len() {
            1 => grads.register(*id, Tensor::<1>::zeros(shape.clone(), device)),
            2 => grads.register(*id, Tensor::<2>::zeros(shape.clone(), device)),
            _ => grads.register(*id, Tensor::<3>::zeros(shape.clone(), device)),
        }
    }
    let mut optim = ModuleOptimizer::from(Extract).load_record(record);
    let swapped = optim.step(0.0, model.clone(), grads);
    let mut read = ReadAll::default();
    swapped.visit(&mut read);
    let mut states = Vec::with_capacity(params.len());
    for (id, shape) in params {
        let Some((dims, values)) = read.values.remove(id) else {
            states.push(None);
            continue;
        };
        let values = values?;
        if dims == *shape {
            // No state: the parameter was never stepped.
            states.push(None);
            continue;
        }
        let n: usize = shape.iter().product();
        let row = n / shape[0].max(1);
        if dims[0] != 2 * shape[0] + 1 || dims[1..] != shape[1..] || values.len() != 2 * n + row {
            return Err(ModelError::Spec(format!(
                "the optimiser state of a parameter of shape {shape:?} has shape {dims:?}"
            )));
        }
        states.push(Some(Moments {
            time: values[2 * n] as usize,
            m: values[..n].to_vec(),
            v: values[n..2 * n].to_vec(),
        }));
    }
    Ok(states)
}

/// Sets each parameter to the value stacked in its "gradient" `[value; m; v; time]` and
/// records `m`, `v` and `time` as its [`AdamState`].
#[derive(Debug, Clone, Copy)]
struct Restore;

impl Optimizer for Restore {
    type State<const D: usize> = AdamState<D>;

    fn step<const D: usize>(
        &self,
        _lr: LearningRate,
        tensor: Tensor<D>,
        grad: Tensor<D>,
        _state: Option<Self::State<D>>,
    ) -> (Tensor<D>, Option<Self::State<D>>) {
        let n0 = tensor.dims()[0];
        let time = grad
            .clone()
            .narrow(0, 3 * n0, 1)
            .into_data()
            .iter::<f32>()
            .next()
            .unwrap_or(0.0) as usize;
        let part = |i: usize| grad.clone().narrow(0, i * n0, n0);
        let state = AdaptiveMomentumState::new(time, part(1), part(2));
        (part(0), Some(AdamState::new(state)))
    }

    fn to_device<const D: usize>(state: Self::State<D>, device: &Device) -> Self::State<D> {
        moved(state, device)
    }
}

/// Replaces each parameter that has an [`AdamState`] by `[m; v; time]` stacked along the first
/// axis, and keeps the state.
#[derive(Debug, Clone, Copy)]
struct Extract;

impl Optimizer for Extract {
    type State<const D: usize> = AdamState<D>;

    fn step<const D: usize>(
        &self,
        _lr: LearningRate,
        tensor: Tensor<D>,
        _grad: Tensor<D>,
        state: Option<Self::State<D>>,
    ) -> (Tensor<D>, Option<Self::State<D>>) {
        let Some(state) = state else {
            return (tensor, None);
        };
        let s = &state.momentum;
        let mut dims = tensor.dims();
        dims[0] = 1;
        let time = Tensor::<D>::full(dims, s.time as f32, &s.moment_1.device());
        let stacked = Tensor::cat(vec![s.moment_1.clone(), s.moment_2.clone(), time], 0);
        (stacked, Some(state))
    }

    fn to_device<const D: usize>(state: Self::State<D>, device: &Device) -> Self::State<D> {
        moved(state, device)
    }
}

/// `state` on `device` (as Burn's Adam moves it).
fn moved<const D: usize>(mut state: AdamState<D>, device: &Device) -> AdamState<D> {
    state.momentum = state.momentum.to_device(device);
    state
}

/// A parameter's shape and values (or why they could not be read).
type Read = (Vec<usize>, Result<Vec<f32>, ModelError>);

/// Every float parameter's shape and values, by id.
#[derive(Default)]
struct ReadAll {
    values: HashMap<ParamId, Read>,
}

impl ModuleVisitor for ReadAll {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        let value = param.val();
        let dims = value.dims().to_vec();
        self.values.insert(
            param.id,
            (dims, crate::hgnn::dense::read_host(value.inner())),
        );
    }
}
