//! The equivariant baselines (EMLP, ECNN) built from the symmetry files: `f(g . x) = g . f(x)`
//! for every group element on random inputs through random weights, their free-parameter counts
//! against counts derived here from characters alone, a wrong representation that breaks
//! equivariance, gradients through the assembled weights, and their training-step times.

use burn::tensor::{Device, Tensor, TensorData};
use mshgnn_model::baselines::equivariant::{GroupRep, NetworkReps};
use mshgnn_model::{Channel, Ecnn, Emlp, ModelKind, ModelSpec, Network, Task, WindowNorm};
use mshgnn_morphology::Robot;
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;
use std::time::Instant;

fn robot(name: &str) -> Robot {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../configs/robots")
        .join(name)
        .join("symmetry.toml");
    Robot::from_symmetry_file(&p, None).unwrap_or_else(|e| panic!("{e}"))
}

/// The momentum net of a robot: joint positions and velocities of one step (the MS-HGNN spec
/// stands in for the `emlp` kind; the baselines read only its layout, decoder and symmetries).
fn com_net(robot_name: &str, group: &str) -> Network {
    let spec = ModelSpec {
        task: Task::Com,
        robot: robot_name.into(),
        kind: ModelKind::MsHgnn,
        group: Some(group.into()),
        inputs: vec![Channel::JointPos, Channel::JointVel],
        history: 1,
        hidden: 16,
        layers: 2,
        grf_dims: 3,
        window_norm: WindowNorm::None,
        paper_literal_encoder: false,
    };
    Network::new(&spec, &robot(robot_name)).unwrap_or_else(|e| panic!("{e}"))
}

/// The contact net of `configs/experiments/sim-contact-mini_cheetah-k4.toml` (IMU, joints,
/// feet) over `history` steps.
fn contact_net(robot_name: &str, group: &str, history: usize) -> Network {
    let spec = ModelSpec {
        task: Task::Contact,
        robot: robot_name.into(),
        kind: ModelKind::MsHgnn,
        group: Some(group.into()),
        inputs: vec![
            Channel::ImuAcc,
            Channel::ImuOmega,
            Channel::JointPos,
            Channel::JointVel,
            Channel::FootPos,
            Channel::FootVel,
        ],
        history,
        hidden: 16,
        layers: 2,
        grf_dims: 3,
        window_norm: WindowNorm::PerVector,
        paper_literal_encoder: false,
    };
    Network::new(&spec, &robot(robot_name)).unwrap_or_else(|e| panic!("{e}"))
}

fn device() -> Device {
    let d = mshgnn_model::backend::ndarray();
    d.seed(7);
    d
}

fn random(n: usize, seed: u64) -> Vec<f32> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| rng.gen_range(-2.0f32..2.0)).collect()
}

/// `rows` rows of width `m.ncols()`, each multiplied by `m`.
fn act(m: &DMatrix<f64>, x: &[f32]) -> Vec<f32> {
    let n = m.ncols();
    x.chunks(n)
        .flat_map(|row| {
            (0..m.nrows())
                .map(move |r| (0..n).map(|c| m[(r, c)] * f64::from(row[c])).sum::<f64>() as f32)
        })
        .collect()
}

fn max_abs(x: &[f32]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(f64::from(v.abs())))
}

fn to_vec<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.try_into_vec_as::<f32>().unwrap()
}

/// Largest `max |f(g.x) - g.f(x)| / max |f(x)|` over the elements; `f` maps rows of the input
/// representation's width (stacked `steps` per sample) to rows of the output's.
fn equivariance_error(
    input: &GroupRep,
    output: &GroupRep,
    samples: usize,
    steps: usize,
    f: impl Fn(&[f32]) -> Vec<f32>,
) -> f64 {
    let x = random(samples * steps * input.dim, 11);
    let fx = f(&x);
    assert!(fx.iter().all(|v| v.is_finite()));
    let scale = max_abs(&fx).max(1e-12);
    assert!(scale > 1e-3, "the outputs are all (nearly) zero: {scale:e}");
    input
        .matrices
        .iter()
        .zip(&output.matrices)
        .map(|(a, b)| {
            let fgx = f(&act(a, &x));
            let gfx = act(b, &fx);
            fgx.iter()
                .zip(&gfx)
                .fold(0.0f64, |m, (p, q)| m.max(f64::from((p - q).abs())))
                / scale
        })
        .fold(0.0, f64::max)
}

fn emlp_error(net: &Network, model: &Emlp, input: &GroupRep, dev: &Device) -> f64 {
    let reps = NetworkReps::new(net).unwrap();
    let w = net.encoder.layout.width;
    equivariance_error(input, &reps.output, 8, 1, |x| {
        let t = Tensor::<2>::from_data(TensorData::new(x.to_vec(), [x.len() / w, w]), dev);
        to_vec(model.forward(t))
    })
}

fn assert_emlp_equivariant(robot_name: &str, group: &str, hidden: usize) {
    let dev = device();
    let net = com_net(robot_name, group);
    let model = Emlp::new(&net, hidden, 3, &dev).unwrap();
    let reps = NetworkReps::new(&net).unwrap();
    assert_eq!(reps.input.order(), net.symmetries.len());
    let e = emlp_error(&net, &model, &reps.input, &dev);
    assert!(e < 1e-5, "{robot_name} {group}: relative error {e:e}");
}

#[test]
fn emlp_is_equivariant_under_solo_c2() {
    assert_emlp_equivariant("solo", "c2", 64);
}

#[test]
fn emlp_is_equivariant_under_solo_k4() {
    assert_emlp_equivariant("solo", "k4", 64);
}

#[test]
fn emlp_is_equivariant_under_tripod_c3() {
    // C3 rotates the momentum by 120 degrees: the output layer takes the general (SVD) path.
    assert_emlp_equivariant("tripod", "c3", 48);
}

#[test]
fn emlp_refuses_a_hidden_width_that_is_not_a_multiple_of_the_order() {
    let net = com_net("solo", "k4");
    let err = Emlp::new(&net, 126, 3, &device()).unwrap_err().to_string();
    assert!(err.contains("126") && err.contains("multiple"), "{err}");
}

/// `(1/|G|) sum_g chi_a(g) chi_b(g)` from traces alone.
fn char_dim(a: &[f64], b: &[f64]) -> usize {
    let s: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>() / a.len() as f64;
    assert!((s - s.round()).abs() < 1e-9);
    s.round() as usize
}

/// Traces of the input and output actions read straight from the network's layout and decoder.
fn traces(net: &Network) -> (Vec<f64>, Vec<f64>) {
    let trace = |m: Vec<f64>, n: usize| (0..n).map(|i| m[i * n + i]).sum::<f64>();
    let w = net.encoder.layout.width;
    let n = net.decoder.n_out;
    net.symmetries
        .iter()
        .map(|(_, r)| {
            (
                trace(net.encoder.layout.action(r), w),
                trace(net.decoder.action(r), n),
            )
        })
        .unzip()
}

/// The regular character of `copies` copies: `copies |G|` at the identity, 0 elsewhere.
fn regular_char(order: usize, width: usize) -> Vec<f64> {
    (0..order)
        .map(|g| if g == 0 { width as f64 } else { 0.0 })
        .collect()
}

/// Free parameters of the EMLP by characters: weights `in -> h`, `(L-1) h -> h`, `h -> out`, and
/// the biases in the invariants of `h` (L of them) and of the output.
fn emlp_expected(net: &Network, h: usize, layers: usize) -> usize {
    let (tin, tout) = traces(net);
    let order = tin.len();
    let reg = regular_char(order, h);
    let one = vec![1.0; order];
    char_dim(&reg, &tin)
        + (layers - 1) * char_dim(&reg, &reg)
        + char_dim(&tout, &reg)
        + layers * char_dim(&reg, &one)
        + char_dim(&tout, &one)
}

#[test]
fn emlp_free_parameters_match_the_character_count_at_the_paper_widths() {
    let dev = device();
    for group in ["c2", "k4"] {
        let net = com_net("solo", group);
        for h in [128, 256, 512] {
            let model = Emlp::new(&net, h, 3, &dev).unwrap();
            let free = model.num_params();
            assert_eq!(free, emlp_expected(&net, h, 3), "solo {group} h {h}");
            // The MLP of the same widths: 24 -> h -> h -> h -> 6 with biases.
            assert_eq!(model.dense_params(), 2 * h * h + 33 * h + 6);
            println!(
                "EMLP solo {group} h={h}: {free} free parameters; dense equivalent {}; \
                 |G| x (free - output-bias coefficients) = {}",
                model.dense_params(),
                net.symmetries.len() * (free - emlp_expected_out_bias(&net))
            );
        }
    }
}

fn emlp_expected_out_bias(net: &Network) -> usize {
    let (_, tout) = traces(net);
    char_dim(&tout, &vec![1.0; tout.len()])
}

#[test]
fn emlp_of_a_wrong_input_sign_is_not_equivariant() {
    let dev = device();
    let net = com_net("solo", "c2");
    let reps = NetworkReps::new(&net).unwrap();
    let wrong = one_sign_flipped(&reps.input, &reps);
    let model = Emlp::from_reps(&wrong, &reps.output, &reps.cayley, 64, 3, &dev).unwrap();
    assert!(emlp_error(&net, &model, &wrong, &dev) < 1e-5);
    let e = emlp_error(&net, &model, &reps.input, &dev);
    assert!(e > 1e-2, "the wrong representation passed: {e:e}");
}

/// The contact-state permutation representation of a net.
fn states_rep(net: &Network, reps: &NetworkReps) -> GroupRep {
    let perms: Vec<Vec<usize>> = net
        .symmetries
        .iter()
        .map(|(_, r)| r.contact_states())
        .collect();
    GroupRep::new(
        "states",
        1 << net.encoder.layout.n_feet,
        GroupRep::permutation(&perms).matrices,
        &reps.cayley,
    )
    .unwrap()
}

fn assert_ecnn_equivariant(robot_name: &str, group: &str, history: usize) {
    let dev = device();
    let net = contact_net(robot_name, group, history);
    let model = Ecnn::new(&net, &dev).unwrap();
    let reps = NetworkReps::new(&net).unwrap();
    let out = states_rep(&net, &reps);
    let w = net.encoder.layout.width;
    // The plain device: dropout is off, as in evaluation.
    let e = equivariance_error(&reps.input, &out, 3, history, |x| {
        let b = x.len() / (history * w);
        let t = Tensor::<3>::from_data(TensorData::new(x.to_vec(), [b, history, w]), &dev);
        let y = model.forward(t);
        assert_eq!(y.dims(), [b, 1 << net.encoder.layout.n_feet]);
        to_vec(y)
    });
    assert!(e < 1e-5, "{robot_name} {group}: relative error {e:e}");
}

/// `rho` with the sign convention of one coordinate flipped: `D rho(g) D`, still a
/// representation (so it is not refused) but a different one. The coordinate is the first one
/// the group moves onto another (a coordinate only ever mapped to itself would give `rho` back).
fn one_sign_flipped(rho: &GroupRep, reps: &NetworkReps) -> GroupRep {
    let moved = (0..rho.dim)
        .find(|&c| {
            rho.matrices
                .iter()
                .any(|m| (0..rho.dim).any(|r| r != c && m[(r, c)] != 0.0))
        })
        .expect("the group moves some coordinate");
    let mut d = DMatrix::<f64>::identity(rho.dim, rho.dim);
    d[(moved, moved)] = -1.0;
    GroupRep::new(
        "wrong",
        rho.dim,
        rho.matrices.iter().map(|m| &d * m * &d).collect(),
        &reps.cayley,
    )
    .unwrap()
}

#[test]
fn ecnn_of_a_wrong_input_sign_is_not_equivariant() {
    let dev = device();
    let history = 8;
    let net = contact_net("mini_cheetah", "c2", history);
    let reps = NetworkReps::new(&net).unwrap();
    let out = states_rep(&net, &reps);
    let wrong = one_sign_flipped(&reps.input, &reps);
    let model = Ecnn::from_reps(&wrong, &out, &reps.cayley, history, &dev).unwrap();
    let w = net.encoder.layout.width;
    let error = |input: &GroupRep| {
        equivariance_error(input, &out, 3, history, |x| {
            let b = x.len() / (history * w);
            let t = Tensor::<3>::from_data(TensorData::new(x.to_vec(), [b, history, w]), &dev);
            to_vec(model.forward(t))
        })
    };
    assert!(error(&wrong) < 1e-5);
    let e = error(&reps.input);
    assert!(e > 1e-3, "the wrong representation passed: {e:e}");
}

#[test]
fn ecnn_is_equivariant_under_mini_cheetah_c2() {
    assert_ecnn_equivariant("mini_cheetah", "c2", 16);
}

#[test]
fn ecnn_is_equivariant_under_mini_cheetah_k4() {
    assert_ecnn_equivariant("mini_cheetah", "k4", 16);
}

#[test]
fn ecnn_is_equivariant_under_tripod_c3() {
    // 3 feet, 8 contact states; C3's rotations of the IMU and foot vectors take the general path.
    assert_ecnn_equivariant("tripod", "c3", 8);
}

/// Free parameters of the ECNN by characters, for widths that are multiples of `|G|`.
fn ecnn_expected(net: &Network, history: usize) -> usize {
    let (tin, _) = traces(net);
    let order = tin.len();
    let one = vec![1.0; order];
    let fixed: Vec<f64> = net
        .symmetries
        .iter()
        .map(|(_, r)| {
            let p = r.contact_states();
            p.iter().enumerate().filter(|(s, gs)| s == *gs).count() as f64
        })
        .collect();
    let reg = |w: usize| regular_char(order, w);
    let conv = |a: &[f64], b: &[f64]| 3 * char_dim(b, a) + char_dim(b, &one);
    let fc = |a: &[f64], b: &[f64]| char_dim(b, a) + char_dim(b, &one);
    let time = history / 4;
    conv(&tin, &reg(64))
        + conv(&reg(64), &reg(64))
        + conv(&reg(64), &reg(128))
        + conv(&reg(128), &reg(128))
        + fc(&reg(time * 128), &reg(2048))
        + fc(&reg(2048), &reg(512))
        + fc(&reg(512), &fixed)
}

#[test]
fn ecnn_free_parameters_match_the_character_count() {
    let dev = device();
    for (group, history) in [("c2", 150), ("k4", 16)] {
        let net = contact_net("mini_cheetah", group, history);
        let model = Ecnn::new(&net, &dev).unwrap();
        assert_eq!(model.num_params(), ecnn_expected(&net, history), "{group}");
        if history == 150 {
            // The CNN of the same widths (the exact count).
            assert_eq!(model.dense_params(), 10_855_440);
        }
        println!(
            "ECNN mini_cheetah {group} history {history}: {} free parameters, dense equivalent {}",
            model.num_params(),
            model.dense_params()
        );
    }
}

#[test]
fn gradients_reach_every_coefficient_through_the_assembled_weights() {
    let dev = device().autodiff();
    let net = com_net("solo", "k4");
    let model = Emlp::new(&net, 32, 2, &dev).unwrap();
    let w = net.encoder.layout.width;
    let x = Tensor::<2>::from_data(TensorData::new(random(4 * w, 3), [4, w]), &dev);
    let grads = model.forward(x).powi_scalar(2).sum().backward();
    let mut checked = 0;
    for (i, l) in model.linears.iter().enumerate() {
        // Gathered weights (input and output layers) and products between copies (hidden).
        let g = match (&l.weight, &l.copies) {
            (Some(m), _) => m
                .coefficients
                .grad(&grads)
                .unwrap()
                .try_into_vec_as::<f32>(),
            (None, Some(c)) => c
                .coefficients
                .grad(&grads)
                .unwrap()
                .try_into_vec_as::<f32>(),
            (None, None) => panic!("layer {i} has no weight"),
        }
        .unwrap();
        assert!(g.iter().any(|v| *v != 0.0), "layer {i} got no gradient");
        checked += 1;
    }
    assert_eq!(checked, 3);
    assert!(model.linears[1].copies.is_some());
}

/// Variance of a tensor's entries about zero.
fn mean_square(t: Tensor<2>) -> f64 {
    let v = to_vec(t);
    v.iter().map(|x| f64::from(*x).powi(2)).sum::<f64>() / v.len() as f64
}

#[test]
fn assembled_weights_have_the_fan_in_scale_of_a_pytorch_linear() {
    // U(-1/sqrt(fan_in), 1/sqrt(fan_in)) has variance 1 / (3 fan_in).
    let dev = device();
    let net = com_net("solo", "c2");
    let model = Emlp::new(&net, 256, 3, &dev).unwrap();
    for l in &model.linears {
        let got = mean_square(l.weight_t(&dev));
        let want = 1.0 / (3.0 * l.n_in as f64);
        assert!(
            (0.75..1.33).contains(&(got / want)),
            "{} -> {}: entry variance {got:e}, PyTorch's {want:e}",
            l.n_in,
            l.n_out
        );
    }
}

#[test]
fn parameters_are_numbered_in_declaration_order() {
    use burn::module::{Module, ModuleVisitor, Param};
    struct Ids(Vec<String>);
    impl ModuleVisitor for Ids {
        fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
            self.0.push(param.id.to_string());
        }
    }
    let net = com_net("solo", "k4");
    let mut ids = Ids(Vec::new());
    Emlp::new(&net, 32, 3, &device()).unwrap().visit(&mut ids);
    let want: Vec<String> = (0..ids.0.len() as u64)
        .map(|i| burn::module::ParamId::from(i).to_string())
        .collect();
    assert_eq!(ids.0.len(), 8);
    assert_eq!(ids.0, want);
}

#[test]
fn a_hidden_layer_between_copies_applies_its_assembled_weight() {
    use burn::module::Module;
    use mshgnn_model::EquivariantLinear;
    let dev = device();
    let net = com_net("solo", "k4");
    let reps = NetworkReps::new(&net).unwrap();
    let reg = GroupRep::regular(&reps.cayley);
    let layer = EquivariantLinear::between_copies(&reg, 3, &reg, 5, true, &dev);
    let x = Tensor::<2>::from_data(TensorData::new(random(2 * 20, 5), [2, 20]), &dev);
    let direct = to_vec(layer.forward(x.clone()));
    let bias = layer.bias.as_ref().unwrap().assemble().unsqueeze::<2>();
    let assembled = to_vec(x.matmul(layer.weight_t(&dev)) + bias);
    let err = direct
        .iter()
        .zip(&assembled)
        .fold(0.0f32, |m, (p, q)| m.max((p - q).abs()));
    assert!(err < 1e-5, "{err:e}");
    // The assembled weight commutes with the regular action.
    let wt: Vec<f64> = to_vec(layer.weight_t(&dev))
        .into_iter()
        .map(f64::from)
        .collect();
    let w = DMatrix::from_row_slice(20, 12, &wt).transpose();
    let (a, b) = (reg.copies(3), reg.copies(5));
    for (ga, gb) in a.matrices.iter().zip(&b.matrices) {
        let e = (ga * &w - &w * gb).abs().max();
        assert!(e < 1e-6, "{e:e}");
    }
    assert_eq!(layer.num_params(), 3 * 5 * 4 + 3);
}

/// Forward + backward time of one training batch; `cargo test --workspace --test
/// equivariant_baselines -- --ignored --nocapture training_step_times`.
#[test]
#[ignore = "a measurement, not a check"]
fn training_step_times() {
    for backend in mshgnn_model::Backend::ALL {
        step_times(backend);
    }
}

fn step_times(backend: mshgnn_model::Backend) {
    let dev = backend.device().autodiff();
    dev.seed(7);
    let time = |name: &str, step: &dyn Fn()| {
        step(); // warm-up
        let reps = 5;
        let t = Instant::now();
        for _ in 0..reps {
            step();
        }
        println!(
            "{backend} {name}: {:.1} ms per forward+backward",
            t.elapsed().as_secs_f64() * 1e3 / reps as f64
        );
    };
    for group in ["c2", "k4"] {
        let net = com_net("solo", group);
        let model = Emlp::new(&net, 128, 3, &dev).unwrap();
        let w = net.encoder.layout.width;
        time(&format!("EMLP solo {group} h=128 batch 256"), &|| {
            let x = Tensor::<2>::from_data(TensorData::new(random(256 * w, 1), [256, w]), &dev);
            let _ = model.forward(x).powi_scalar(2).mean().backward();
        });
    }
    for group in ["c2", "k4"] {
        let net = contact_net("mini_cheetah", group, 150);
        let model = Ecnn::new(&net, &dev).unwrap();
        let w = net.encoder.layout.width;
        time(
            &format!("ECNN mini_cheetah {group} history 150 batch 30"),
            &|| {
                let x = Tensor::<3>::from_data(
                    TensorData::new(random(30 * 150 * w, 1), [30, 150, w]),
                    &dev,
                );
                let _ = model.forward(x).powi_scalar(2).mean().backward();
            },
        );
    }
}

#[test]
fn emlp_and_ecnn_are_equivariant_on_every_shipped_robot_and_group() {
    let mut checked = Vec::new();
    for name in ["a1", "mini_cheetah", "solo", "tripod"] {
        for group in robot(name).group_keys() {
            let order = com_net(name, &group).symmetries.len();
            // Twelve copies of the regular representation, whatever the order.
            assert_emlp_equivariant(name, &group, 12 * order);
            assert_ecnn_equivariant(name, &group, 8);
            checked.push(format!("{name}/{group}"));
        }
    }
    assert!(checked.len() >= 6, "{checked:?}");
}

/// Adds a constant to every float parameter: a module of the same shape whose outputs differ.
struct Shift(f32);

impl burn::module::ModuleMapper for Shift {
    fn map_float<const D: usize>(
        &mut self,
        param: burn::module::Param<Tensor<D>>,
    ) -> burn::module::Param<Tensor<D>> {
        let shift = self.0;
        param.map(|t| t.add_scalar(shift))
    }
}

#[test]
fn record_bytes_round_trip_restores_emlp_and_ecnn_outputs() {
    use burn::module::Module;
    use burn::store::ModuleRecord;
    let dev = device();
    let net = com_net("solo", "k4");
    let model = Emlp::new(&net, 32, 3, &dev).unwrap();
    let w = net.encoder.layout.width;
    let x = Tensor::<2>::from_data(TensorData::new(random(3 * w, 4), [3, w]), &dev);
    let bytes = model.clone().into_record().into_bytes().unwrap();
    // Shifted rather than drawn anew: NdArray's RNG is one process-wide stream that the tests
    // beside this one reseed, so a second draw may repeat the first.
    let fresh = model.clone().map(&mut Shift(0.25));
    assert_ne!(
        to_vec(fresh.forward(x.clone())),
        to_vec(model.forward(x.clone()))
    );
    let loaded = fresh
        .try_load_record(ModuleRecord::from_bytes(bytes).unwrap())
        .unwrap();
    assert_eq!(to_vec(loaded.forward(x.clone())), to_vec(model.forward(x)));

    let net = contact_net("mini_cheetah", "c2", 8);
    let model = Ecnn::new(&net, &dev).unwrap();
    let w = net.encoder.layout.width;
    let x = Tensor::<3>::from_data(TensorData::new(random(2 * 8 * w, 5), [2, 8, w]), &dev);
    let bytes = model.clone().into_record().into_bytes().unwrap();
    let fresh = model.clone().map(&mut Shift(0.25));
    assert_ne!(
        to_vec(fresh.forward(x.clone())),
        to_vec(model.forward(x.clone()))
    );
    let loaded = fresh
        .try_load_record(ModuleRecord::from_bytes(bytes).unwrap())
        .unwrap();
    assert_eq!(to_vec(loaded.forward(x.clone())), to_vec(model.forward(x)));
}
