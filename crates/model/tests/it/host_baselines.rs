//! The baselines on the host ([`HostBaseline`], [`BaselinePass`]) against Burn, for every kind
//! (MLP, EMLP, CNN, ECNN; MLP-Aug and CNN-Aug are the same models on augmented batches) under
//! every shipped group, C3 included, on random weights, windows and targets:
//!
//! - inference computes the Burn model's outputs to 1e-5;
//! - the training pass's loss and every parameter's gradient equal Burn autodiff's to 1e-5
//!   (dropout off on both sides: Burn's masks come from its own generator), on one thread and
//!   two;
//! - with dropout on, the same seed gives the same loss and gradients whatever the threads,
//!   another seed other masks;
//! - a run exported and resumed mid-way ends with the bytes of a run that never stopped;
//! - the EMLP's and ECNN's host path is equivariant under every element of every group, and the
//!   MLP's and CNN's is not.

use crate::common::{contact_inputs, shipped_robot, small_spec, Redraw, Rng};
use burn::module::{Module, ModuleVisitor, Param, ParamId};
use burn::optim::GradientsParams;
use burn::tensor::{Tensor, TensorData};
use mshgnn_model::kinds::equivariance::random_windows;
use mshgnn_model::{
    normalize_host, task_loss, AdamSettings, AnyModel, HostInputs, ModelKind, ModelSpec, Network,
    Task,
};

/// The kinds and groups checked: each baseline under each shipped group (the hexapod's four and
/// A1's for the EMLP, whose layers are the ECNN's fully connected ones).
const CASES: [(ModelKind, &str, &str); 14] = [
    (ModelKind::Mlp, "solo", "k4"),
    (ModelKind::Emlp, "solo", "c2"),
    (ModelKind::Emlp, "solo", "k4"),
    (ModelKind::Emlp, "tripod", "c3"),
    (ModelKind::Emlp, "a1", "c2"),
    (ModelKind::Emlp, "hexapod", "c2"),
    (ModelKind::Emlp, "hexapod", "c2-gt"),
    (ModelKind::Emlp, "hexapod", "c2-r2z"),
    (ModelKind::Emlp, "hexapod", "k4"),
    (ModelKind::Cnn, "mini_cheetah", "k4"),
    (ModelKind::Ecnn, "mini_cheetah", "c2"),
    (ModelKind::Ecnn, "mini_cheetah", "k4"),
    (ModelKind::Ecnn, "tripod", "c3"),
    (ModelKind::Cnn, "tripod", "c3"),
];

fn spec(kind: ModelKind, robot: &str, group: &str) -> ModelSpec {
    let mut s = if matches!(kind, ModelKind::Cnn | ModelKind::Ecnn) {
        // The reference's sizes, which the CNNs insist on.
        let mut s = small_spec(robot, group, (Task::Contact, 3), 128, 8);
        s.layers = 8;
        s.inputs = contact_inputs();
        s
    } else {
        small_spec(robot, group, (Task::Com, 3), 48, 1)
    };
    s.kind = kind;
    s
}

struct Case {
    net: Network,
    model: AnyModel,
    windows: Vec<f32>,
    targets: Vec<f32>,
    batch: usize,
    ad: burn::tensor::Device,
}

/// A model of `kind` on the autodiff device with weights redrawn from `seed` (the same whichever
/// tests run beside it), dropout set to `dropout`, and `batch` random windows and targets.
fn case(kind: ModelKind, robot: &str, group: &str, batch: usize, seed: u64, dropout: f64) -> Case {
    let s = spec(kind, robot, group);
    let net = Network::new(&s, &shipped_robot(robot)).unwrap_or_else(|e| panic!("{e}"));
    let ad = mshgnn_model::backend::ndarray().autodiff();
    ad.seed(seed);
    let model = net.init_any(&ad).unwrap().map(&mut Redraw::new(seed));
    let model = match model {
        AnyModel::Cnn(m) => AnyModel::Cnn(m.with_dropout(dropout)),
        AnyModel::Ecnn(mut m) => {
            m.dropout.prob = dropout;
            AnyModel::Ecnn(m)
        }
        other => other,
    };
    let raw = random_windows(&net, batch, seed);
    let refs: Vec<&[f32]> = raw.iter().map(Vec::as_slice).collect();
    let windows = normalize_host(&net.encoder, &refs).data;
    let mut rng = Rng::new(seed + 100);
    let targets = match s.task {
        Task::Contact => (0..batch * net.encoder.layout.n_feet)
            .map(|_| f32::from(u8::from(rng.vec(1)[0] > 0.0)))
            .collect(),
        _ => rng.vec(batch * net.decoder.n_out),
    };
    Case {
        net,
        model,
        windows,
        targets,
        batch,
        ad,
    }
}

impl Case {
    fn inputs(&self) -> mshgnn_model::ModelInputs {
        let [h, w] = [self.net.spec.history, self.net.encoder.layout.width];
        HostInputs::Windows(mshgnn_model::HostWindows {
            data: self.windows.clone(),
            shape: [self.batch, h, w],
        })
        .into_tensors(&self.ad)
    }

    fn target_tensor(&self) -> Tensor<2> {
        let width = self.targets.len() / self.batch;
        Tensor::<2>::from_data(
            TensorData::new(self.targets.clone(), [self.batch, width]),
            &self.ad,
        )
    }
}

/// Every float parameter's id and rank.
#[derive(Default)]
struct Ranks(Vec<(ParamId, usize)>);

impl ModuleVisitor for Ranks {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        self.0.push((param.id, D));
    }
}

fn burn_grad(grads: &GradientsParams, id: ParamId, rank: usize) -> Option<Vec<f32>> {
    let v = match rank {
        1 => grads.get::<1>(id).map(|t| t.try_into_vec_as::<f32>()),
        2 => grads.get::<2>(id).map(|t| t.try_into_vec_as::<f32>()),
        _ => grads.get::<3>(id).map(|t| t.try_into_vec_as::<f32>()),
    };
    v.map(|v| v.unwrap())
}

/// The largest difference relative to the larger of the two's scale (at least `floor`).
fn rel_err(a: &[f32], b: &[f32], floor: f32) -> f32 {
    assert_eq!(a.len(), b.len());
    let scale = a.iter().chain(b).fold(floor, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / scale)
        .fold(0.0, f32::max)
}

#[test]
fn host_inference_computes_every_burn_baseline_under_every_group() {
    // 7 rows run every fully connected layer on its packed weight, 70 the small ones on `gemm`.
    for ((kind, robot, group), batch) in CASES.into_iter().flat_map(|c| [(c, 7), (c, 70)]) {
        let c = case(kind, robot, group, batch, 11, 0.5);
        let valid = c.model.valid();
        let out = valid.forward(
            HostInputs::Windows(mshgnn_model::HostWindows {
                data: c.windows.clone(),
                shape: [c.batch, c.net.spec.history, c.net.encoder.layout.width],
            })
            .into_tensors(&mshgnn_model::backend::ndarray()),
        );
        let burn = out
            .states
            .unwrap_or(out.prediction)
            .try_into_vec_as::<f32>()
            .unwrap();
        let mut host = valid.host_baseline(&c.net).unwrap().expect("a baseline");
        let ours = host.forward(&c.windows, c.batch).to_vec();
        let err = rel_err(&ours, &burn, 1e-3);
        assert!(
            err < 1e-5,
            "{kind:?} {robot} {group}, {batch} rows: {err:e}"
        );
    }
}

#[test]
fn host_gradients_equal_autodiff_for_every_baseline_and_group() {
    for (kind, robot, group) in CASES {
        let c = case(kind, robot, group, 6, 5, 0.0);
        let loss = task_loss(
            c.net.spec.task,
            &c.model.forward(c.inputs()),
            c.target_tensor(),
        );
        let burn_loss = loss.clone().into_scalar::<f32>();
        let grads = GradientsParams::from_grads(loss.backward(), &c.model);
        let mut ranks = Ranks::default();
        c.model.visit(&mut ranks);
        for threads in [1, 2] {
            let mut pass = c
                .model
                .host_pass(&c.net, threads, 1)
                .unwrap()
                .expect("a baseline");
            let ours = pass
                .loss_and_grads(c.net.spec.task, &c.windows, &c.targets)
                .unwrap();
            let loss_err = (ours - burn_loss).abs() / burn_loss.abs().max(1e-6);
            assert!(
                loss_err < 1e-5,
                "{kind:?} {group}: loss {ours} vs {burn_loss}"
            );
            let host = pass.param_gradients();
            assert_eq!(
                host.len(),
                ranks.0.len(),
                "{kind:?} {group}: every parameter"
            );
            // Gradients at least 1 % of the largest of all are compared to their own scale.
            let top = host
                .iter()
                .flat_map(|(_, g)| g.iter())
                .fold(0f32, |m, v| m.max(v.abs()));
            for (id, g) in &host {
                let rank = ranks.0.iter().find(|(i, _)| i == id).map(|r| r.1).unwrap();
                let want = burn_grad(&grads, *id, rank).expect("Burn has a gradient");
                let err = rel_err(g, &want, 0.01 * top);
                assert!(
                    err < 1e-5,
                    "{kind:?} {robot} {group} threads {threads}: parameter {id:?} off by {err:e}"
                );
            }
        }
    }
}

#[test]
fn dropout_masks_repeat_per_seed_whatever_the_threads() {
    for kind in [ModelKind::Cnn, ModelKind::Ecnn] {
        let c = case(kind, "mini_cheetah", "k4", 5, 3, 0.5);
        let run = |threads: usize, seed: u64| {
            let mut pass = c.model.host_pass(&c.net, threads, seed).unwrap().unwrap();
            let loss = pass
                .loss_and_grads(Task::Contact, &c.windows, &c.targets)
                .unwrap();
            (loss, pass.param_gradients())
        };
        let (one, g1) = run(1, 7);
        let (two, g2) = run(2, 7);
        assert!(
            (one - two).abs() < 1e-6 * one.abs().max(1.0),
            "{one} vs {two}"
        );
        for ((_, a), (_, b)) in g1.iter().zip(&g2) {
            assert!(rel_err(a, b, 1e-6) < 1e-5);
        }
        assert_eq!(run(1, 7).0.to_bits(), one.to_bits(), "same seed, same loss");
        let (other, _) = run(1, 8);
        assert_ne!(
            other.to_bits(),
            one.to_bits(),
            "another seed draws other masks"
        );
        // Dropout on changes the loss from the dropout-free one.
        let mut plain = c.model.clone();
        if let AnyModel::Cnn(m) = plain {
            plain = AnyModel::Cnn(m.with_dropout(0.0));
        } else if let AnyModel::Ecnn(mut m) = plain {
            m.dropout.prob = 0.0;
            plain = AnyModel::Ecnn(m);
        }
        let mut pass = plain.host_pass(&c.net, 1, 7).unwrap().unwrap();
        let off = pass
            .loss_and_grads(Task::Contact, &c.windows, &c.targets)
            .unwrap();
        assert_ne!(off.to_bits(), one.to_bits());
    }
}

/// The record bytes of `model` after `steps` host steps, stopping (export, rebuild, import)
/// after each step in `stops`.
fn train_bytes(c: &Case, steps: usize, stops: &[usize]) -> Vec<u8> {
    let device = mshgnn_model::backend::ndarray();
    let settings = AdamSettings::default();
    // Burn's optimisers (the records' way in and out) step autodiff modules.
    let mut model = c.model.clone();
    let mut record = Some(settings.optimizer().to_record());
    let mut pass: Option<mshgnn_model::BaselinePass> = None;
    for step in 0..steps {
        let p = pass.get_or_insert_with(|| {
            let mut p = model
                .host_pass(&c.net, 2, 9)
                .unwrap()
                .unwrap()
                .with_adam(settings);
            let r = record.take().expect("a record at every start");
            p.import_adam(&model, r, &device).unwrap();
            p
        });
        p.loss_and_grads(c.net.spec.task, &c.windows, &c.targets)
            .unwrap();
        p.adam_step(1e-3);
        if stops.contains(&step) || step + 1 == steps {
            let (m, r) = p.export(model, &device);
            model = m;
            record = Some(r);
            pass = None;
        }
    }
    model.record_bytes().unwrap()
}

#[test]
fn a_resumed_host_run_ends_with_the_bytes_of_one_that_never_stopped() {
    for (kind, robot, group) in [
        (ModelKind::Mlp, "solo", "k4"),
        (ModelKind::Emlp, "tripod", "c3"),
        (ModelKind::Cnn, "mini_cheetah", "k4"),
        (ModelKind::Ecnn, "mini_cheetah", "k4"),
    ] {
        let c = case(kind, robot, group, 4, 2, 0.5);
        let straight = train_bytes(&c, 4, &[]);
        let resumed = train_bytes(&c, 4, &[0, 2]);
        assert!(straight == resumed, "{kind:?}: resumed bytes differ");
        let before = c.model.record_bytes().unwrap();
        assert!(
            straight != before,
            "{kind:?}: the steps changed the weights"
        );
    }
}

#[test]
fn host_adam_steps_the_weights_as_burns_optimiser_does() {
    // One host step against Burn's optimiser stepping the model with Burn's own gradients. Adam's
    // first step is about `lr` times the gradient's sign, so where a gradient is near zero the
    // two gradients' round-off shows at `lr` scale: the bound is 1e-5 of the weights' scale.
    for (kind, robot, group) in [
        (ModelKind::Emlp, "solo", "k4"),
        (ModelKind::Cnn, "mini_cheetah", "k4"),
    ] {
        let c = case(kind, robot, group, 4, 6, 0.0);
        let settings = AdamSettings::default();
        let loss = task_loss(
            c.net.spec.task,
            &c.model.forward(c.inputs()),
            c.target_tensor(),
        );
        let grads = GradientsParams::from_grads(loss.backward(), &c.model);
        let mut optim = settings.optimizer();
        let burn = optim.step(1e-3, c.model.clone(), grads).valid();
        let device = mshgnn_model::backend::ndarray();
        let mut pass = c.model.host_pass(&c.net, 1, 1).unwrap().unwrap();
        pass.loss_and_grads(c.net.spec.task, &c.windows, &c.targets)
            .unwrap();
        pass.adam_step(1e-3);
        let (ours, _) = pass.export(c.model.clone(), &device);
        let flat = |m: &AnyModel| {
            let mut v = Values::default();
            m.visit(&mut v);
            v.0
        };
        let err = rel_err(&flat(&ours), &flat(&burn), 1e-3);
        assert!(err < 1e-5, "{kind:?}: {err:e}");
    }
}

/// Every float parameter's values, in visiting order.
#[derive(Default)]
struct Values(Vec<f32>);

impl ModuleVisitor for Values {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        self.0.extend(param.val().try_into_vec_as::<f32>().unwrap());
    }
}

#[test]
fn a_second_host_call_reuses_the_buffers_and_gives_the_same_rows() {
    let c = case(ModelKind::Ecnn, "mini_cheetah", "k4", 5, 4, 0.5);
    let mut host = c.model.valid().host_baseline(&c.net).unwrap().unwrap();
    let first = host.forward(&c.windows, 5).to_vec();
    // A smaller batch in between, then the first again.
    host.forward(&c.windows[..host.d_in()], 1);
    assert_eq!(host.forward(&c.windows, 5), &first[..]);
    assert_eq!(first.len(), 5 * host.d_out());
    assert!(host.predicts_states());
}

#[test]
fn two_thread_host_inference_gives_the_one_thread_rows() {
    // History 64 gives the CNN a first fully connected layer of 128 x 16 x 2048 = 2^22 weights,
    // large enough to run on the whole batch with both threads; the ECNN's stays on shares. The
    // fully connected layers run on their packed weights here (fewer than 64 rows).
    for (kind, history) in [
        (ModelKind::Cnn, 64),
        (ModelKind::Ecnn, 8),
        (ModelKind::Mlp, 1),
    ] {
        let robot = if kind == ModelKind::Mlp {
            "solo"
        } else {
            "mini_cheetah"
        };
        let mut s = spec(kind, robot, "k4");
        s.history = history;
        let net = Network::new(&s, &shipped_robot(robot)).unwrap();
        let device = mshgnn_model::backend::ndarray();
        let model = net.init_any(&device).unwrap().map(&mut Redraw::new(8));
        let raw = random_windows(&net, 7, 8);
        let refs: Vec<&[f32]> = raw.iter().map(Vec::as_slice).collect();
        let x = normalize_host(&net.encoder, &refs).data;
        let mut one = model.host_baseline(&net).unwrap().unwrap();
        let mut two = model.host_baseline(&net).unwrap().unwrap().with_threads(2);
        let a = one.forward(&x, 7).to_vec();
        let b = two.forward(&x, 7).to_vec();
        assert!(rel_err(&a, &b, 1e-3) < 1e-6, "{kind:?}");
        // A batch of one is one share, its large products still split over the two threads.
        let a = one.forward(&x, 1).to_vec();
        let b = two.forward(&x, 1).to_vec();
        assert_eq!(b.len(), one.d_out());
        assert!(rel_err(&a, &b, 1e-3) < 1e-6, "{kind:?}, one window");
    }
}

/// The equivariant baselines' host path is equivariant by itself: `f(g x) = g f(x)` for every
/// group element on random windows and weights, the ECNN on its contact-state logits; the plain
/// MLP and CNN fail the same check.
#[test]
fn the_host_path_of_the_emlp_and_ecnn_is_equivariant_under_every_group_element() {
    use mshgnn_model::kinds::equivariance::{check_equivariance_with, check_outputs, state_action};
    for (kind, robot, group) in CASES {
        let c = case(kind, robot, group, 2, 13, 0.5);
        let mut host = c.model.valid().host_baseline(&c.net).unwrap().unwrap();
        let net = &c.net;
        let run = |windows: &[Vec<f32>]| {
            let refs: Vec<&[f32]> = windows.iter().map(Vec::as_slice).collect();
            let x = normalize_host(&net.encoder, &refs).data;
            host.forward(&x, windows.len()).to_vec()
        };
        let report = if matches!(kind, ModelKind::Ecnn | ModelKind::Cnn) {
            let n = 1usize << net.encoder.layout.n_feet;
            check_outputs(net, 4, 21, n, state_action, run)
        } else {
            check_equivariance_with(net, 4, 21, run)
        };
        assert_eq!(
            report.per_element.len(),
            net.symmetries.len(),
            "{kind:?} {group}"
        );
        if matches!(kind, ModelKind::Emlp | ModelKind::Ecnn) {
            assert!(
                report.max_rel_error < 1e-4,
                "{kind:?} {robot} {group}: {:?}",
                report.per_element
            );
        } else {
            // The plain MLP and CNN are not equivariant, and the check says so.
            assert!(
                report.max_rel_error > 1e-2,
                "{kind:?} {group}: {}",
                report.max_rel_error
            );
        }
    }
}
