//! `HostAdam`, the optimiser of every model Burn's autodiff trains: the same steps as Burn's Adam,
//! and records either optimiser reads.

use crate::common::{weights, Rng};
use burn::module::{Module, ModuleVisitor, Param};
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::tensor::{Device, Distribution, Tensor, TensorData};
use mshgnn_model::baselines::{Cnn, CnnConfig, Mlp, MlpConfig};
use mshgnn_model::AdamSettings;

const LR: f64 = 1e-2;

fn largest_difference(a: &[f32], b: &[f32]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max(f64::from((x - y).abs())))
}

/// Where a step's gradients come from.
#[derive(Clone, Copy)]
enum Grads {
    /// The MLP's own loss (no random draws in its forward pass).
    Loss,
    /// Fixed pseudo-random values per parameter and step. The CNN's loss would draw dropout
    /// masks from the backend's one generator, which the other tests of this binary reseed
    /// from their own threads.
    Fixed,
}

/// The MLP's loss: the mean square of its outputs.
fn mlp_loss(model: &Mlp, x: &Tensor<3>) -> Tensor<1> {
    model.forward(x.clone()).powf_scalar(2.0).mean()
}

/// A gradient of fixed values for every float parameter of a module, on `device`.
struct FixedGrads<'a> {
    grads: GradientsParams,
    device: &'a Device,
    seed: u64,
}

impl ModuleVisitor for FixedGrads<'_> {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        let dims = param.val().dims();
        let n = dims.iter().product();
        self.seed += 1;
        let values = Rng::new(self.seed).vec(n);
        self.grads.register(
            param.id,
            Tensor::<D>::from_data(TensorData::new(values, dims), self.device),
        );
    }
}

/// `steps` steps of `optim` on `model`, its gradients from `source` (the loss on `x` for
/// [`Grads::Loss`]).
fn run<M: Module + Clone>(
    model: M,
    optim: &mut ModuleOptimizer,
    source: Grads,
    loss: impl Fn(&M) -> Tensor<1>,
    base: &Device,
    steps: usize,
) -> M {
    let mut model = model;
    for step in 0..steps {
        let grads = match source {
            Grads::Loss => GradientsParams::from_grads(loss(&model).backward(), &model),
            Grads::Fixed => {
                let mut fixed = FixedGrads {
                    grads: GradientsParams::new(),
                    device: base,
                    seed: 1000 * step as u64,
                };
                model.visit(&mut fixed);
                fixed.grads
            }
        };
        model = optim.step(LR, model, grads);
    }
    model
}

fn devices() -> [(&'static str, Device); 2] {
    [
        ("ndarray", mshgnn_model::backend::ndarray()),
        ("flex", mshgnn_model::backend::flex()),
    ]
}

/// Small baselines and an input for the MLP, on `base` with autodiff.
fn models(base: &Device) -> (Mlp, Cnn, Tensor<3>) {
    base.seed(7);
    let device = &base.clone().autodiff();
    let mlp = Mlp::new(
        &MlpConfig {
            inputs: 6,
            hidden: 16,
            layers: 2,
            outputs: 3,
        },
        device,
    );
    let cnn = Cnn::new(
        &CnnConfig {
            channels: 5,
            history: 8,
            feet: 2,
        },
        device,
    );
    let x_mlp = Tensor::<3>::random([4, 1, 6], Distribution::Normal(0.0, 1.0), device);
    (mlp, cnn, x_mlp)
}

/// The largest weight difference between Burn's Adam and `HostAdam` after four steps, and
/// the largest distance a weight moved.
fn against_burn<M: Module + Clone>(
    model: &M,
    source: Grads,
    loss: impl Fn(&M) -> Tensor<1> + Copy,
    base: &Device,
    settings: AdamSettings,
) -> (f64, f64) {
    let burn = run(
        model.clone(),
        &mut settings.burn_config().init(),
        source,
        loss,
        base,
        4,
    );
    let ours = run(
        model.clone(),
        &mut settings.optimizer(),
        source,
        loss,
        base,
        4,
    );
    (
        largest_difference(&weights(&burn), &weights(&ours)),
        largest_difference(&weights(model), &weights(&burn)),
    )
}

#[test]
fn host_adam_steps_like_burns_adam_on_the_mlp_and_the_cnn() {
    let decayed = AdamSettings {
        beta1: 0.8,
        beta2: 0.99,
        epsilon: 1e-3,
        weight_decay: 0.5,
    };
    for (name, base) in devices() {
        let (mlp, cnn, x_mlp) = models(&base);
        for settings in [AdamSettings::default(), decayed] {
            for (kind, (diff, moved)) in [
                (
                    "mlp",
                    against_burn(&mlp, Grads::Loss, |m| mlp_loss(m, &x_mlp), &base, settings),
                ),
                (
                    "cnn",
                    against_burn(&cnn, Grads::Fixed, |_| unreachable!(), &base, settings),
                ),
            ] {
                assert!(moved > 1e-3, "{name} {kind}: four steps moved no weight");
                assert!(
                    diff < 1e-6,
                    "{name} {kind} {settings:?}: weights differ by {diff:e} after four steps"
                );
            }
        }
    }
}

#[test]
fn host_adam_and_burns_adam_continue_from_each_others_records() {
    for (name, base) in devices() {
        let (mlp, _, x) = models(&base);
        let loss = |m: &Mlp| mlp_loss(m, &x);
        let settings = AdamSettings::default();
        let straight = run(
            mlp.clone(),
            &mut settings.optimizer(),
            Grads::Loss,
            loss,
            &base,
            5,
        );
        // Two steps of one optimiser, then three of the other from its record.
        for (first, second) in [
            (settings.optimizer(), settings.burn_config().init()),
            (settings.burn_config().init(), settings.optimizer()),
        ] {
            let mut first = first;
            let half = run(mlp.clone(), &mut first, Grads::Loss, loss, &base, 2);
            let mut second = second.load_record(first.to_record());
            let resumed = run(half, &mut second, Grads::Loss, loss, &base, 3);
            let diff = largest_difference(&weights(&straight), &weights(&resumed));
            assert!(diff < 1e-6, "{name}: the resumed steps differ by {diff:e}");
        }
    }
}
