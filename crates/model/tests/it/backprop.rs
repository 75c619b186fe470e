//! The hand-written training pass computes Burn's loss and gradients: on random weights, windows
//! and targets, every parameter's gradient agrees with Burn's autodiff to 1e-5 on every head and
//! shipped group (C3 included), for MI-HGNN and at the paper's size; its gradients drive Burn's
//! Adam to the same weights; and it refuses inputs and targets that do not fit.

use crate::common;

use burn::module::{Module, ModuleVisitor, Param, ParamId};
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Tensor, TensorData};
use mshgnn_model::kinds::equivariance::random_windows;
use mshgnn_model::{
    encode_host, task_loss, AdamSettings, Backprop, HostBatch, ModelError, ModelKind, ModelSpec,
    MsHgnn, Network, Task,
};

use crate::common::{weights, HEADS};

/// Every float parameter's id and shape, in visiting order.
#[derive(Default)]
struct Params(Vec<(ParamId, Vec<usize>)>);

impl ModuleVisitor for Params {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        self.0.push((param.id, param.val().dims().to_vec()));
    }
}

fn params(model: &MsHgnn) -> Vec<(ParamId, Vec<usize>)> {
    let mut p = Params::default();
    model.visit(&mut p);
    p.0
}

/// A parameter's gradient; `None` where the loss does not depend on it.
fn grad(grads: &GradientsParams, id: ParamId, rank: usize) -> Option<Vec<f32>> {
    let v = match rank {
        1 => grads.get::<1>(id).map(|t| t.try_into_vec_as::<f32>()),
        _ => grads.get::<2>(id).map(|t| t.try_into_vec_as::<f32>()),
    };
    v.map(|v| v.unwrap())
}

/// Random targets of `task` for `batch` samples: 0/1 labels, forces, or momenta.
fn targets(task: Task, batch: usize, n_out: usize, seed: u64) -> (Vec<f32>, usize) {
    let width = match task {
        Task::Contact => n_out / 2,
        Task::Grf => n_out,
        Task::Com => 6,
    };
    let v = (0..batch * width)
        .map(|i| {
            let x = ((i as u64 * 2_654_435_761 + seed * 97) % 1_000) as f32 / 1_000.0;
            if task == Task::Contact {
                (x < 0.5) as u8 as f32
            } else {
                4.0 * x - 2.0
            }
        })
        .collect();
    (v, width)
}

struct Case {
    ad: burn::tensor::Device,
    model: MsHgnn,
    host: HostBatch,
    targets: Vec<f32>,
    width: usize,
}

fn case(s: &ModelSpec, batch: usize, seed: u64, device: &burn::tensor::Device) -> Case {
    let r = common::shipped_robot(&s.robot);
    device.seed(seed);
    let ad = device.clone().autodiff();
    let net = Network::new(s, &r).unwrap_or_else(|e| panic!("{e}"));
    // The same weights whichever tests run beside this one (see `Redraw`).
    let model: MsHgnn = net.init(&ad).unwrap().map(&mut common::Redraw::new(seed));
    let windows = random_windows(&net, batch, seed);
    let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();
    let host = encode_host(&net.encoder, &refs);
    let [_, n_out] = model
        .forward(host.clone().into_tensors(&ad))
        .prediction
        .dims();
    let (targets, width) = targets(s.task, batch, n_out, seed);
    Case {
        ad,
        model,
        host,
        targets,
        width,
    }
}

/// Burn's loss and gradients of a case.
fn autodiff(c: &Case, task: Task) -> (f32, GradientsParams) {
    let ad = c.ad.clone();
    let batch = c.targets.len() / c.width;
    let out = c.model.forward(c.host.clone().into_tensors(&ad));
    let t = Tensor::<2>::from_data(TensorData::new(c.targets.clone(), [batch, c.width]), &ad);
    let loss = task_loss(task, &out, t);
    let value = loss.clone().into_scalar::<f32>();
    (
        value,
        GradientsParams::from_grads(loss.backward(), &c.model),
    )
}

/// Largest loss and gradient differences between the two paths, relative: the loss to itself,
/// each parameter's gradient to its largest entry (at least 1 % of the largest of all).
fn backprop_vs_autodiff(s: &ModelSpec, batch: usize, seed: u64, threads: usize) -> (f64, f64) {
    let device = mshgnn_model::backend::ndarray();
    let c = case(s, batch, seed, &device);
    let (burn_loss, burn) = autodiff(&c, s.task);
    let mut pass = Backprop::new(&c.model, threads).unwrap();
    let loss = pass.loss_and_grads(s.task, &c.host, &c.targets).unwrap();
    let ours = pass.gradients(&device);
    let loss_err = f64::from((loss - burn_loss).abs()) / f64::from(burn_loss.abs()).max(1e-6);
    let mut all: Vec<(Vec<f32>, Vec<f32>)> = Vec::new();
    for (id, dims) in params(&c.model) {
        match (grad(&burn, id, dims.len()), grad(&ours, id, dims.len())) {
            (Some(b), Some(o)) => all.push((b, o)),
            (None, None) => {}
            (b, o) => panic!(
                "parameter {id} {dims:?}: autodiff gives a gradient: {}, the pass: {}",
                b.is_some(),
                o.is_some()
            ),
        }
    }
    assert!(all.len() > 4, "too few gradients compared");
    let global = all
        .iter()
        .flat_map(|(b, _)| b.iter())
        .fold(1e-12f64, |m, v| m.max(f64::from(v.abs())));
    let grad_err = all.iter().fold(0.0f64, |worst, (b, o)| {
        assert_eq!(b.len(), o.len());
        let scale = b
            .iter()
            .fold(1e-2 * global, |m, v| m.max(f64::from(v.abs())));
        let e = b
            .iter()
            .zip(o)
            .fold(0.0f64, |m, (x, y)| m.max(f64::from((x - y).abs())));
        worst.max(e / scale)
    });
    (loss_err, grad_err)
}

fn every_head_agrees(robot: &str, group: &str) {
    for (task, dims) in HEADS {
        // Batch 3 on two threads: shares of 1 and 2 samples; batch 4 on three: 1, 1 and 2.
        for (hidden, batch, threads) in [(16, 1, 1), (20, 3, 1), (20, 3, 2), (20, 4, 3)] {
            let s = common::small_spec(robot, group, (task, dims), hidden, 4);
            let (l, g) = backprop_vs_autodiff(&s, batch, 11, threads);
            assert!(
                l < 1e-5 && g < 1e-5,
                "{robot} {group} {task:?} {dims} hidden {hidden} batch {batch} threads {threads}: loss {l:e} grads {g:e}"
            );
        }
    }
}

#[test]
fn gradients_match_autodiff_on_every_head_under_mini_cheetah_k4() {
    every_head_agrees("mini_cheetah", "k4");
}

#[test]
fn gradients_match_autodiff_on_every_head_under_mini_cheetah_c2_and_a1_c2() {
    every_head_agrees("mini_cheetah", "c2");
    every_head_agrees("a1", "c2");
}

#[test]
fn gradients_match_autodiff_on_every_head_under_solo_k4_and_tripod_c3() {
    every_head_agrees("solo", "k4");
    every_head_agrees("tripod", "c3");
}

#[test]
fn gradients_match_autodiff_for_mi_hgnn() {
    for (task, dims) in HEADS {
        let mut s = common::small_spec("mini_cheetah", "k4", (task, dims), 16, 4);
        s.kind = ModelKind::MiHgnn;
        s.group = None;
        let (l, g) = backprop_vs_autodiff(&s, 3, 5, 2);
        assert!(
            l < 1e-5 && g < 1e-5,
            "MI-HGNN {task:?} {dims}: loss {l:e} grads {g:e}"
        );
    }
}

#[test]
fn gradients_match_autodiff_at_the_paper_size_of_the_k4_contact_net() {
    for threads in [1, 2] {
        let (l, g) = backprop_vs_autodiff(&common::paper_contact_spec("k4"), 4, 3, threads);
        assert!(
            l < 1e-5 && g < 1e-5,
            "threads {threads}: loss {l:e} grads {g:e}"
        );
    }
}

/// One Adam step from each path's gradients, on `device`: the largest weight difference.
fn adam_steps_agree_on(device: burn::tensor::Device) -> f64 {
    let s = common::small_spec("mini_cheetah", "k4", (Task::Grf, 3), 16, 4);
    let c = case(&s, 4, 2, &device);
    let before = weights(&c.model);
    let (_, burn) = autodiff(&c, s.task);
    let mut pass = Backprop::new(&c.model, 2).unwrap();
    pass.loss_and_grads(s.task, &c.host, &c.targets).unwrap();
    let ours = pass.gradients(&device);
    let a = AdamConfig::new().init().step(1e-3, c.model.clone(), burn);
    let b = AdamConfig::new().init().step(1e-3, c.model.clone(), ours);
    let (wa, wb) = (weights(&a), weights(&b));
    let moved = before
        .iter()
        .zip(&wa)
        .fold(0.0f32, |m, (x, y)| m.max((x - y).abs()));
    assert!(moved > 1e-4, "the step moved no weight ({moved})");
    pass.refresh(&b).unwrap();
    wa.iter()
        .zip(&wb)
        .fold(0.0f64, |m, (x, y)| m.max(f64::from((x - y).abs())))
}

#[test]
fn its_gradients_drive_burns_adam_like_autodiff_on_ndarray_and_flex() {
    for (name, device) in [
        ("ndarray", mshgnn_model::backend::ndarray()),
        ("flex", mshgnn_model::backend::flex()),
    ] {
        let e = adam_steps_agree_on(device);
        assert!(e < 1e-6, "{name}: weights differ by {e:e} after one step");
    }
}

#[test]
fn training_with_it_lowers_the_loss() {
    let device = mshgnn_model::backend::ndarray();
    let s = common::small_spec("a1", "c2", (Task::Contact, 3), 16, 4);
    let c = case(&s, 16, 4, &device);
    let mut model = c.model.clone();
    let mut optim = AdamConfig::new().init();
    let mut pass = Backprop::new(&model, 2).unwrap();
    let first = pass.loss_and_grads(s.task, &c.host, &c.targets).unwrap();
    let mut last = first;
    for _ in 0..30 {
        model = optim.step(1e-2, model, pass.gradients(&device));
        pass.refresh(&model).unwrap();
        last = pass.loss_and_grads(s.task, &c.host, &c.targets).unwrap();
    }
    assert!(last < 0.5 * first, "loss went from {first} to {last}");
}

#[test]
fn it_refuses_targets_and_inputs_that_do_not_fit() {
    let device = mshgnn_model::backend::ndarray();
    let s = common::small_spec("mini_cheetah", "k4", (Task::Grf, 1), 16, 4);
    let c = case(&s, 3, 1, &device);
    let mut pass = Backprop::new(&c.model, 1).unwrap();
    let short = &c.targets[1..];
    assert!(matches!(
        pass.loss_and_grads(s.task, &c.host, short),
        Err(ModelError::TargetLength { expected, actual }) if expected == c.targets.len() && actual == expected - 1
    ));
    let mut bad = c.host.clone();
    bad.shapes[1][2] += 1;
    assert!(matches!(
        pass.loss_and_grads(s.task, &bad, &c.targets),
        Err(ModelError::InputShape { .. })
    ));
    let mut empty = c.host.clone();
    for (d, sh) in empty.data.iter_mut().zip(empty.shapes.iter_mut()) {
        d.clear();
        sh[0] = 0;
    }
    assert!(matches!(
        pass.loss_and_grads(s.task, &empty, &[]),
        Err(ModelError::EmptyBatch)
    ));
}

const LR: f64 = 1e-3;

/// Three steps on one batch of the contact net (whose last layer leaves parameters unreached):
/// Burn's Adam on the pass's gradients, and the pass's own Adam; the largest weight difference
/// and the largest distance moved.
fn host_adam_vs_burns_on(device: burn::tensor::Device, threads: usize) -> (f64, f64) {
    host_adam_vs_burns_with(device, threads, AdamSettings::default())
}

/// [`host_adam_vs_burns_on`] with Adam's hyperparameters `settings` on both sides.
fn host_adam_vs_burns_with(
    device: burn::tensor::Device,
    threads: usize,
    settings: AdamSettings,
) -> (f64, f64) {
    let s = common::small_spec("mini_cheetah", "k4", (Task::Contact, 3), 16, 4);
    let c = case(&s, 4, 3, &device);
    let mut burn_model = c.model.clone();
    let mut optim = settings.burn_config().init();
    let mut a = Backprop::new(&c.model, threads).unwrap();
    let mut b = Backprop::new(&c.model, threads)
        .unwrap()
        .with_adam(settings);
    for _ in 0..3 {
        a.loss_and_grads(s.task, &c.host, &c.targets).unwrap();
        burn_model = optim.step(LR, burn_model, a.gradients(&device));
        a.refresh(&burn_model).unwrap();
        b.loss_and_grads(s.task, &c.host, &c.targets).unwrap();
        b.adam_step(LR);
    }
    let (ours, _) = b.export(c.model.clone(), &device);
    let (wa, wb, w0) = (weights(&burn_model), weights(&ours), weights(&c.model));
    assert_eq!(wa.len(), wb.len());
    let diff = wa
        .iter()
        .zip(&wb)
        .fold(0.0f64, |m, (x, y)| m.max(f64::from((x - y).abs())));
    let moved = w0
        .iter()
        .zip(&wa)
        .fold(0.0f64, |m, (x, y)| m.max(f64::from((x - y).abs())));
    (diff, moved)
}

#[test]
fn its_own_adam_steps_like_burns_adam_on_ndarray_and_flex() {
    // Two workers (the shares' gradients summed inside the step's loop) and three (summed first).
    for (name, device, threads) in [
        ("ndarray", mshgnn_model::backend::ndarray(), 2),
        ("flex", mshgnn_model::backend::flex(), 2),
        ("ndarray", mshgnn_model::backend::ndarray(), 3),
    ] {
        let (diff, moved) = host_adam_vs_burns_on(device, threads);
        assert!(
            moved > 1e-3,
            "{name}: three steps moved no weight ({moved})"
        );
        assert!(
            diff < 1e-6,
            "{name}: weights differ by {diff:e} after three steps"
        );
    }
}

#[test]
fn its_own_adam_steps_like_burns_adam_with_other_settings_and_weight_decay() {
    // A larger epsilon and other betas change every step; the weight decay is large enough to
    // move the weights on its own.
    let settings = AdamSettings {
        beta1: 0.8,
        beta2: 0.99,
        epsilon: 1e-3,
        weight_decay: 0.5,
    };
    for (name, device, threads) in [
        ("ndarray", mshgnn_model::backend::ndarray(), 1),
        ("ndarray", mshgnn_model::backend::ndarray(), 2),
        ("flex", mshgnn_model::backend::flex(), 3),
    ] {
        let (diff, moved) = host_adam_vs_burns_with(device, threads, settings);
        assert!(
            moved > 1e-3,
            "{name}: three steps moved no weight ({moved})"
        );
        assert!(
            diff < 1e-6,
            "{name} {threads}: weights differ by {diff:e} after three steps"
        );
    }
    // The settings matter: the same three steps with the defaults end elsewhere.
    let device = mshgnn_model::backend::ndarray();
    let s = common::small_spec("mini_cheetah", "k4", (Task::Contact, 3), 16, 4);
    let c = case(&s, 4, 3, &device);
    let stepped = |settings: AdamSettings| {
        let mut pass = Backprop::new(&c.model, 1).unwrap().with_adam(settings);
        for _ in 0..3 {
            pass.loss_and_grads(s.task, &c.host, &c.targets).unwrap();
            pass.adam_step(LR);
        }
        pass.export(c.model.clone(), &device).0
    };
    let e = max_diff(&stepped(settings), &stepped(AdamSettings::default()));
    assert!(e > 1e-5, "other settings, same weights ({e:e})");
}

fn max_diff(a: &MsHgnn, b: &MsHgnn) -> f64 {
    weights(a)
        .iter()
        .zip(&weights(b))
        .fold(0.0f64, |m, (x, y)| m.max(f64::from((x - y).abs())))
}

#[test]
fn its_adam_state_crosses_to_and_from_burns_optimiser_record() {
    let device = mshgnn_model::backend::ndarray();
    let s = common::small_spec("a1", "c2", (Task::Grf, 3), 16, 4);
    let c = case(&s, 3, 5, &device);
    let step = |pass: &mut Backprop| {
        pass.loss_and_grads(s.task, &c.host, &c.targets).unwrap();
    };

    // Two steps here, the third by Burn's Adam from the exported record ...
    let mut host = Backprop::new(&c.model, 1).unwrap();
    for _ in 0..2 {
        step(&mut host);
        host.adam_step(LR);
    }
    let (two, record) = host.export(c.model.clone(), &device);
    let mut optim = AdamConfig::new().init().load_record(record);
    let mut other = Backprop::new(&two, 1).unwrap();
    step(&mut other);
    let burn_third = optim.step(LR, two, other.gradients(&device));
    // ... is the third step here.
    step(&mut host);
    host.adam_step(LR);
    let (host_third, _) = host.export(c.model.clone(), &device);
    let e = max_diff(&burn_third, &host_third);
    assert!(e < 1e-6, "record to Burn: weights differ by {e:e}");

    // Two steps by Burn's Adam, the third here from its record, against Burn's third.
    let mut optim = AdamConfig::new().init();
    let mut model = c.model.clone();
    let mut burn = Backprop::new(&model, 1).unwrap();
    for _ in 0..2 {
        step(&mut burn);
        model = optim.step(LR, model, burn.gradients(&device));
        burn.refresh(&model).unwrap();
    }
    let mut resumed = Backprop::new(&model, 1).unwrap();
    resumed
        .import_adam(&model, optim.to_record(), &device)
        .unwrap();
    step(&mut resumed);
    resumed.adam_step(LR);
    let (ours, _) = resumed.export(model.clone(), &device);
    step(&mut burn);
    let theirs = optim.step(LR, model, burn.gradients(&device));
    let e = max_diff(&theirs, &ours);
    assert!(e < 1e-6, "record from Burn: weights differ by {e:e}");
    // A fresh record carries no state: the first step is Adam's first.
    let mut fresh = Backprop::new(&c.model, 1).unwrap();
    fresh
        .import_adam(&c.model, AdamConfig::new().init().to_record(), &device)
        .unwrap();
    step(&mut fresh);
    fresh.adam_step(LR);
    let mut plain = Backprop::new(&c.model, 1).unwrap();
    step(&mut plain);
    plain.adam_step(LR);
    let e = max_diff(
        &fresh.export(c.model.clone(), &device).0,
        &plain.export(c.model.clone(), &device).0,
    );
    assert_eq!(e, 0.0);
}

#[test]
fn fused_gradients_match_autodiff_on_the_momentum_graph_without_feet() {
    let r = common::shipped_robot("solo");
    for (kind, group) in [
        (ModelKind::MsHgnn, "c2"),
        (ModelKind::MsHgnn, "k4"),
        (ModelKind::MiHgnn, "k4"),
    ] {
        let mut s = common::small_spec("solo", group, (Task::Com, 3), 16, 1);
        s.kind = kind;
        let net = Network::new(&s, &r).unwrap();
        assert!(
            net.graph.feet.is_empty(),
            "{kind:?} {group}: the graph has feet"
        );
        for (batch, threads) in [(1, 1), (3, 2)] {
            let (l, g) = backprop_vs_autodiff(&s, batch, 13, threads);
            assert!(
                l < 1e-5 && g < 1e-5,
                "{kind:?} {group} batch {batch} threads {threads}: loss {l:e} grads {g:e}"
            );
        }
    }
}
