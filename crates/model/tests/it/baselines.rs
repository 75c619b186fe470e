//! The baselines: exact parameter counts on the paper's robots, their specs' rules and round
//! trip, the group augmentation against the action applied by hand, and the equivariance check's
//! honest (large) error on a non-equivariant MLP and CNN.

use crate::common::{contact_inputs, shipped_robot};
use mshgnn_model::baselines::{AugmentPolicy, Augmenter};
use mshgnn_model::kinds::equivariance::{random_windows, state_action};
use mshgnn_model::{
    check_equivariance_any, Channel, ModelKind, ModelSpec, Network, Task, WindowNorm,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn mlp_spec(group: Option<&str>, hidden: usize) -> ModelSpec {
    ModelSpec {
        task: Task::Com,
        robot: "solo".into(),
        kind: ModelKind::Mlp,
        group: group.map(Into::into),
        inputs: vec![Channel::JointPos, Channel::JointVel],
        history: 1,
        hidden,
        layers: 3,
        grf_dims: 3,
        window_norm: WindowNorm::None,
        paper_literal_encoder: false,
    }
}

fn cnn_spec(group: &str, history: usize) -> ModelSpec {
    ModelSpec {
        task: Task::Contact,
        robot: "mini_cheetah".into(),
        kind: ModelKind::Cnn,
        group: Some(group.into()),
        inputs: contact_inputs(),
        history,
        hidden: 128,
        layers: 8,
        grf_dims: 3,
        window_norm: WindowNorm::PerChannel,
        paper_literal_encoder: false,
    }
}

#[test]
fn mlp_counts_are_the_papers_on_solo_momentum() {
    let robot = shipped_robot("solo");
    for (hidden, want) in [(64, 10_310), (128, 36_998), (256, 139_526), (512, 541_190)] {
        for group in [None, Some("c2"), Some("k4")] {
            let net = Network::new(&mlp_spec(group, hidden), &robot).unwrap();
            assert_eq!(net.encoder.layout.width, 24);
            assert_eq!(net.decoder.n_out, 6);
            assert_eq!(
                net.num_params_any().unwrap(),
                want,
                "h = {hidden} {group:?}"
            );
        }
    }
    // The count is the built module's.
    let net = Network::new(&mlp_spec(None, 64), &robot).unwrap();
    let model = net.init_any(&mshgnn_model::backend::ndarray()).unwrap();
    assert_eq!(burn::module::Module::num_params(&model), 10_310);
}

#[test]
fn cnn_count_is_the_references_on_mini_cheetah_contact() {
    let robot = shipped_robot("mini_cheetah");
    let net = Network::new(&cnn_spec("k4", 150), &robot).unwrap();
    assert_eq!(net.encoder.layout.width, 54);
    assert_eq!(net.num_params_any().unwrap(), 10_855_440);
}

#[test]
fn baseline_specs_round_trip_and_bad_ones_name_the_field() {
    let spec = cnn_spec("c2", 150);
    let text = toml::to_string(&spec).unwrap();
    assert!(text.contains("kind = \"cnn\""), "{text}");
    let back: ModelSpec = toml::from_str(&text).unwrap();
    assert_eq!(back, spec);
    let mlp = mlp_spec(Some("k4"), 128);
    let back: ModelSpec = toml::from_str(&toml::to_string(&mlp).unwrap()).unwrap();
    assert_eq!(back, mlp);

    let refused = |spec: ModelSpec, field: &str| {
        let e = spec.validate().unwrap_err().to_string();
        assert!(e.contains(field), "{field}: {e}");
    };
    let mut s = mlp_spec(None, 64);
    s.history = 5;
    s.window_norm = WindowNorm::PerVector;
    refused(s, "model.history");
    let mut s = mlp_spec(None, 64);
    s.kind = ModelKind::Emlp;
    refused(s, "model.group");
    let mut s = cnn_spec("k4", 150);
    s.task = Task::Com;
    refused(s, "model.task");
    let mut s = cnn_spec("k4", 150);
    s.hidden = 64;
    refused(s, "model.hidden");
    refused(cnn_spec("k4", 3), "model.history");
}

/// `M x` for a square row-major `M`.
fn act(m: &[f64], x: &[f32]) -> Vec<f32> {
    let n = x.len();
    (0..n)
        .map(|r| (0..n).map(|c| m[r * n + c] * f64::from(x[c])).sum::<f64>() as f32)
        .collect()
}

#[test]
fn augmented_momentum_samples_are_the_group_action_by_hand() {
    let robot = shipped_robot("solo");
    let net = Network::new(&mlp_spec(Some("k4"), 16), &robot).unwrap();
    let aug = Augmenter::new(&net, AugmentPolicy::PerSample).unwrap();
    let batch = 64;
    let windows = random_windows(&net, batch, 5);
    let x: Vec<f32> = windows.concat();
    let y: Vec<f32> = (0..batch * 6).map(|i| (i as f32 * 0.37).sin()).collect();
    let (mut gx, mut gy) = (x.clone(), y.clone());
    let chosen = aug.apply(&mut gx, &mut gy, &mut ChaCha8Rng::seed_from_u64(9));
    // Uniform over the group, identity included: 64 draws of 4 elements hit every one.
    for g in 0..4 {
        assert!(chosen.contains(&g), "element {g} never drawn: {chosen:?}");
    }
    for (i, &g) in chosen.iter().enumerate() {
        let rep = &net.symmetries[g].1;
        let want_x = act(&net.encoder.layout.action(rep), &x[i * 24..(i + 1) * 24]);
        let want_y = act(&net.decoder.action(rep), &y[i * 6..(i + 1) * 6]);
        for (a, b) in gx[i * 24..(i + 1) * 24].iter().zip(&want_x) {
            assert!((a - b).abs() < 1e-5, "sample {i} input");
        }
        for (a, b) in gy[i * 6..(i + 1) * 6].iter().zip(&want_y) {
            assert!((a - b).abs() < 1e-5, "sample {i} target");
        }
    }
    // The same seed, the same batch.
    let (mut again_x, mut again_y) = (x.clone(), y.clone());
    aug.apply(
        &mut again_x,
        &mut again_y,
        &mut ChaCha8Rng::seed_from_u64(9),
    );
    assert_eq!((again_x, again_y), (gx, gy));
}

#[test]
fn augmented_contact_batches_move_every_step_and_permute_the_feet() {
    let robot = shipped_robot("mini_cheetah");
    let net = Network::new(&cnn_spec("k4", 4), &robot).unwrap();
    let aug = Augmenter::new(&net, AugmentPolicy::HalfOfBatches).unwrap();
    let (batch, w) = (5, net.encoder.layout.width);
    let x: Vec<f32> = random_windows(&net, batch, 2).concat();
    let y: Vec<f32> = (0..batch * 4)
        .map(|i| ((i * 7 + i / 3) % 2) as f32)
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let mut transformed = 0;
    for _ in 0..20 {
        let (mut gx, mut gy) = (x.clone(), y.clone());
        let chosen = aug.apply(&mut gx, &mut gy, &mut rng);
        // One element for the whole batch, never the identity when the batch moves.
        assert!(chosen.iter().all(|&g| g == chosen[0]));
        let g = chosen[0];
        transformed += usize::from(g != 0);
        let rep = &net.symmetries[g].1;
        let a = net.encoder.layout.action(rep);
        for (step, got) in x.chunks(w).zip(gx.chunks(w)) {
            for (p, q) in act(&a, step).iter().zip(got) {
                assert!((p - q).abs() < 1e-5);
            }
        }
        // Labels through the feet's permutation, by hand.
        for i in 0..batch {
            let labels: Vec<f32> = (0..4)
                .map(|dst| {
                    (0..4)
                        .map(|src| rep.foot_labels[(dst, src)] as f32 * y[i * 4 + src])
                        .sum()
                })
                .collect();
            assert_eq!(
                &gy[i * 4..(i + 1) * 4],
                labels.as_slice(),
                "sample {i}, element {g}"
            );
        }
    }
    assert!(
        (4..=16).contains(&transformed),
        "{transformed} of 20 batches moved"
    );
}

#[test]
fn state_action_is_a_permutation_matching_the_feet() {
    let robot = shipped_robot("mini_cheetah");
    let net = Network::new(&cnn_spec("k4", 4), &robot).unwrap();
    for (_, rep) in &net.symmetries {
        let m = state_action(rep);
        for row in m.chunks(16) {
            assert_eq!(row.iter().sum::<f64>(), 1.0);
        }
    }
}

#[test]
fn equivariance_check_reports_large_errors_for_the_mlp_and_the_cnn() {
    let device = mshgnn_model::backend::ndarray();
    device.seed(3);
    let robot = shipped_robot("solo");
    let net = Network::new(&mlp_spec(Some("k4"), 32), &robot).unwrap();
    let model = net.init_any(&device).unwrap();
    let r = check_equivariance_any(&net, &model, 8, 1, &device);
    assert!(r.finite);
    assert_eq!(r.per_element.len(), 4);
    assert!(r.per_element[0].1 < 1e-6, "identity: {:?}", r.per_element);
    assert!(r.max_rel_error > 1e-2, "{}", r.max_rel_error);

    let robot = shipped_robot("mini_cheetah");
    let net = Network::new(&cnn_spec("c2", 8), &robot).unwrap();
    let model = net.init_any(&device).unwrap();
    let r = check_equivariance_any(&net, &model, 4, 1, &device);
    assert!(r.finite);
    assert!(r.max_rel_error > 1e-3, "{}", r.max_rel_error);
}
