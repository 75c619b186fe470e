//! The ONNX export (`mshgnn_model::export`) run by tract computes the frozen path's function:
//! on random weights and windows, MS-HGNN on every shipped robot and group and MI-HGNN on every
//! shipped robot, every head, batch sizes 1 and 5, to 1e-5 max abs (with the run's
//! standardisation built in); the exported graph is equivariant by itself, C3 included; its
//! batch is dynamic and its metadata says what it holds; every baseline kind exports too, and
//! tract computes its host path's outputs (a CNN's as per-foot log-marginals).

use crate::common::{self, HEADS};

use mshgnn_model::checkpoint::Checkpoint;
use mshgnn_model::export::{to_onnx, Dim, ExportError, ExportSource};
use mshgnn_model::kinds::equivariance::random_windows;
use mshgnn_model::standardize::{SavedStandardization, Standardizer};
use mshgnn_model::{
    check_equivariance_with, FrozenNet, ModelKind, ModelSpec, Network, Task, Workspace,
};
use mshgnn_morphology::Robot;
use tract_onnx::prelude::*;

type Runnable = Arc<TypedRunnableModel>;

/// Every shipped robot with each of its groups.
const ROBOT_GROUPS: [(&str, &[&str]); 5] = [
    ("a1", &["c2"]),
    ("mini_cheetah", &["c2", "k4"]),
    ("solo", &["c2", "k4"]),
    ("hexapod", &["c2", "c2-gt", "c2-r2z", "k4"]),
    ("tripod", &["c3"]),
];

fn spec(robot: &str, group: &str, (task, dims): (Task, usize), kind: ModelKind) -> ModelSpec {
    let mut s = common::small_spec(robot, group, (task, dims), 8, 3);
    s.layers = 2;
    s.kind = kind;
    s
}

/// A momentum run's standardisation, fitted on random rows extended by their group orbit as
/// training fits it (so it commutes with the group); none for the other heads.
fn standardization(net: &Network, seed: u64) -> SavedStandardization {
    if net.spec.task != Task::Com {
        return SavedStandardization::default();
    }
    let layout = &net.encoder.layout;
    let rows: Vec<f32> = random_windows(net, 16, seed).concat();
    let in_acts: Vec<Vec<f64>> = net
        .symmetries
        .iter()
        .map(|(_, r)| layout.action(r))
        .collect();
    let targets: Vec<f32> = (0..16 * 6)
        .map(|i| ((i * 37 % 23) as f32 - 11.0) * 0.3 + (i % 6) as f32)
        .collect();
    let out_acts: Vec<Vec<f64>> = net
        .symmetries
        .iter()
        .map(|(_, r)| net.decoder.action(r))
        .collect();
    SavedStandardization {
        inputs: Some(Standardizer::fit(&rows, layout.width, &in_acts, None)),
        targets: Some(Standardizer::fit(
            &targets,
            6,
            &out_acts,
            Some(&[(0, false), (3, false)][..]),
        )),
    }
}

/// The frozen path with the run's standardisation around it: what the graph must compute.
fn expected(frozen: &FrozenNet, std: &SavedStandardization, windows: &[Vec<f32>]) -> Vec<f32> {
    let mut owned = windows.to_vec();
    if let Some(s) = &std.inputs {
        owned.iter_mut().for_each(|w| s.apply(w));
    }
    let refs: Vec<&[f32]> = owned.iter().map(|w| w.as_slice()).collect();
    let mut out = frozen
        .predict(&refs, &mut Workspace::default())
        .unwrap()
        .to_vec();
    if let Some(s) = &std.targets {
        s.invert(&mut out);
    }
    out
}

fn load(bytes: &[u8]) -> Runnable {
    tract_onnx::onnx()
        .model_for_read(&mut &bytes[..])
        .and_then(|m| m.into_optimized())
        .and_then(|m| m.into_runnable())
        .unwrap_or_else(|e| panic!("tract cannot load the export: {e:?}"))
}

fn run(model: &Runnable, windows: &[Vec<f32>], history: usize, width: usize) -> Vec<f32> {
    let data = windows.concat();
    let x = Tensor::from_shape(&[windows.len(), history, width], &data).unwrap();
    let out = model.run(tvec!(x.into())).unwrap();
    out[0]
        .to_plain_array_view::<f32>()
        .unwrap()
        .iter()
        .copied()
        .collect()
}

struct Exported {
    net: Network,
    frozen: FrozenNet,
    std: SavedStandardization,
    bytes: Vec<u8>,
}

/// `None` where the network itself is refused (a 1-D force head under a group that moves z).
fn export(robot: &Robot, s: &ModelSpec, seed: u64) -> Option<Exported> {
    let net = match Network::new(s, robot) {
        Ok(net) => net,
        Err(e) if s.task == Task::Grf && s.grf_dims == 1 => {
            eprintln!("{} {:?}: refused ({e})", s.robot, s.group);
            return None;
        }
        Err(e) => panic!("{} {:?}: {e}", s.robot, s.group),
    };
    let device = mshgnn_model::backend::ndarray();
    device.seed(seed);
    let frozen = FrozenNet::new(&net.init(&device).unwrap(), &net.encoder).unwrap();
    let std = standardization(&net, seed);
    let e = to_onnx(&ExportSource {
        frozen: &frozen,
        spec: s,
        robot,
        standardization: &std,
        weights_sha256: "0123",
    })
    .unwrap();
    Some(Exported {
        net,
        frozen,
        std,
        bytes: e.bytes,
    })
}

/// With `MSHGNN_ONNX_REFERENCE=DIR`, writes the model and a JSON of its windows and the frozen
/// path's predictions into DIR, for `scripts/check-onnx.py` (onnxruntime) to compare.
fn write_reference(
    s: &ModelSpec,
    bytes: &[u8],
    windows: &[Vec<f32>],
    want: &[f32],
    shape: [usize; 3],
) {
    let Some(dir) = std::env::var_os("MSHGNN_ONNX_REFERENCE") else {
        return;
    };
    let dir = std::path::PathBuf::from(dir);
    std::fs::create_dir_all(&dir).unwrap();
    let name = format!(
        "{}-{}-{}-{}{}",
        s.robot,
        s.group.as_deref().unwrap_or("none"),
        s.kind.name(),
        s.task.name(),
        if s.task == Task::Grf {
            s.grf_dims.to_string()
        } else {
            String::new()
        }
    );
    std::fs::write(dir.join(format!("{name}.onnx")), bytes).unwrap();
    let json = serde_json::json!({
        "shape": shape,
        "windows": windows.concat(),
        "prediction": want,
    });
    std::fs::write(dir.join(format!("{name}.json")), json.to_string()).unwrap();
}

/// Max abs `|onnx - frozen|` at batch 1 and 5, and the equivariance error of the graph alone.
fn check(robot: &Robot, s: &ModelSpec, seed: u64) -> Option<(f64, f64)> {
    let x = export(robot, s, seed)?;
    let model = load(&x.bytes);
    let (h, w) = (x.net.encoder.history, x.net.encoder.layout.width);
    let mut worst = 0.0f64;
    for batch in [1, 5] {
        let windows = random_windows(&x.net, batch, seed + batch as u64);
        let got = run(&model, &windows, h, w);
        let want = expected(&x.frozen, &x.std, &windows);
        assert_eq!(got.len(), want.len());
        assert_eq!(got.len(), batch * x.frozen.n_out());
        for (a, b) in got.iter().zip(&want) {
            worst = worst.max(f64::from((a - b).abs()));
        }
        if batch == 5 {
            write_reference(s, &x.bytes, &windows, &want, [batch, h, w]);
        }
    }
    let report = check_equivariance_with(&x.net, 3, seed, |windows| run(&model, windows, h, w));
    assert_eq!(report.per_element.len(), x.net.symmetries.len());
    Some((worst, report.max_rel_error))
}

fn every_head(robot_name: &str, group: &str, kind: ModelKind) {
    let robot = common::shipped_robot(robot_name);
    for head in HEADS {
        let s = spec(robot_name, group, head, kind);
        let Some((diff, equi)) = check(&robot, &s, 3) else {
            continue;
        };
        // The figures docs/export.md quotes (`cargo test -p mshgnn-model onnx -- --nocapture`).
        eprintln!(
            "onnx parity {robot_name} {group} {} {:?} {}: max abs {diff:.2e}, equivariance {equi:.2e}",
            kind.name(),
            head.0,
            head.1
        );
        assert!(
            diff <= 1e-5,
            "{robot_name} {group} {kind:?} {head:?}: onnx vs frozen max abs {diff:e}"
        );
        assert!(
            equi < 1e-4,
            "{robot_name} {group} {kind:?} {head:?}: equivariance error {equi:e}"
        );
    }
}

#[test]
fn onnx_graph_matches_the_frozen_path_and_is_equivariant_for_ms_hgnn_on_every_robot_and_group() {
    for (robot, groups) in ROBOT_GROUPS {
        for group in groups {
            every_head(robot, group, ModelKind::MsHgnn);
        }
    }
}

#[test]
fn onnx_graph_matches_the_frozen_path_and_is_equivariant_for_mi_hgnn_on_every_robot() {
    for (robot, groups) in ROBOT_GROUPS {
        every_head(robot, groups[0], ModelKind::MiHgnn);
    }
}

#[test]
fn onnx_file_declares_a_dynamic_batch_and_its_metadata() {
    let robot = common::shipped_robot("solo");
    let s = spec("solo", "k4", (Task::Com, 3), ModelKind::MsHgnn);
    let net = Network::new(&s, &robot).unwrap();
    let device = mshgnn_model::backend::ndarray();
    let frozen = FrozenNet::new(&net.init(&device).unwrap(), &net.encoder).unwrap();
    let std = standardization(&net, 1);
    let e = to_onnx(&ExportSource {
        frozen: &frozen,
        spec: &s,
        robot: &robot,
        standardization: &std,
        weights_sha256: "abcd",
    })
    .unwrap();
    let width = net.encoder.layout.width;
    assert_eq!(e.input.name, "windows");
    assert_eq!(
        e.input.shape,
        [Dim::Named("batch".into()), Dim::Fixed(1), Dim::Fixed(width)]
    );
    assert_eq!(e.output.shape, [Dim::Named("batch".into()), Dim::Fixed(6)]);
    let proto = tract_onnx::onnx()
        .proto_model_for_read(&mut &e.bytes[..])
        .unwrap();
    let meta: std::collections::BTreeMap<&str, &str> = proto
        .metadata_props
        .iter()
        .map(|p| (p.key.as_str(), p.value.as_str()))
        .collect();
    assert_eq!(meta["robot"], robot.name());
    assert_eq!(meta["group"], "k4");
    assert_eq!(meta["task"], "com");
    assert_eq!(meta["model"], "ms-hgnn");
    assert_eq!(meta["history"], "1");
    assert_eq!(meta["weights_sha256"], "abcd");
    assert_eq!(meta["mshgnn_version"], env!("CARGO_PKG_VERSION"));
    let columns: Vec<String> = serde_json::from_str(meta["input_columns"]).unwrap();
    assert_eq!(columns.len(), width);
    let joints = robot.tree.joint_names();
    assert_eq!(columns[0], format!("q.{}", joints[0]));
    assert_eq!(columns[joints.len()], format!("dq.{}", joints[0]));
    let units: Vec<String> = serde_json::from_str(meta["output_units"]).unwrap();
    assert_eq!(
        units,
        ["kg m/s", "kg m/s", "kg m/s", "kg m^2/s", "kg m^2/s", "kg m^2/s"]
    );
    let outputs: Vec<String> = serde_json::from_str(meta["outputs"]).unwrap();
    assert_eq!(outputs[0], "linear_momentum.x");
    let graph = proto.graph.unwrap();
    let dims = &graph.input[0].r#type.as_ref().unwrap();
    assert!(format!("{dims:?}").contains("\"batch\""), "{dims:?}");
}

#[test]
fn a_standardisation_of_the_wrong_width_is_refused() {
    let robot = common::shipped_robot("solo");
    let s = spec("solo", "k4", (Task::Com, 3), ModelKind::MsHgnn);
    let net = Network::new(&s, &robot).unwrap();
    let device = mshgnn_model::backend::ndarray();
    let frozen = FrozenNet::new(&net.init(&device).unwrap(), &net.encoder).unwrap();
    let std = SavedStandardization {
        inputs: None,
        targets: Some(Standardizer {
            mean: vec![0.0; 5],
            scale: vec![1.0; 5],
        }),
    };
    let e = to_onnx(&ExportSource {
        frozen: &frozen,
        spec: &s,
        robot: &robot,
        standardization: &std,
        weights_sha256: "",
    })
    .unwrap_err();
    assert!(
        matches!(
            e,
            ExportError::StandardizationWidth {
                which: "target",
                expected: 6,
                actual: 5
            }
        ),
        "{e}"
    );
}

/// A baseline checkpoint of `kind` (random weights) with the run's standardisation.
fn baseline_checkpoint(kind: ModelKind, robot: &str, group: &str, seed: u64) -> Checkpoint {
    let r = common::shipped_robot(robot);
    let s = if matches!(kind, ModelKind::Cnn | ModelKind::Ecnn) {
        let mut s = common::small_spec(robot, group, (Task::Contact, 3), 128, 8);
        s.layers = 8;
        s.inputs = common::contact_inputs();
        s.kind = kind;
        s
    } else {
        let mut s = common::small_spec(robot, group, (Task::Com, 3), 48, 1);
        s.kind = kind;
        s
    };
    let net = Network::new(&s, &r).unwrap();
    let device = mshgnn_model::backend::ndarray();
    device.seed(seed);
    let model = net.init_any(&device).unwrap();
    let standardization = standardization(&net, seed);
    Checkpoint {
        run_dir: "runs/baseline".into(),
        weights: "runs/baseline/best.bpk".into(),
        spec: s,
        robot: r,
        net,
        model,
        standardization,
        changed: Vec::new(),
    }
}

/// What the exported baseline must compute: the host path with the run's standardisation
/// around it, a CNN's contact states as per-foot log-marginals.
fn baseline_expected(c: &Checkpoint, windows: &[Vec<f32>]) -> Vec<f32> {
    let mut owned = windows.to_vec();
    if let Some(s) = &c.standardization.inputs {
        owned.iter_mut().for_each(|w| s.apply(w));
    }
    let refs: Vec<&[f32]> = owned.iter().map(|w| w.as_slice()).collect();
    let x = mshgnn_model::normalize_host(&c.net.encoder, &refs).data;
    let mut host = c.model.host_baseline(&c.net).unwrap().unwrap();
    let raw = host.forward(&x, windows.len()).to_vec();
    if host.predicts_states() {
        let feet = c.net.encoder.layout.n_feet;
        let mut out = Vec::new();
        for z in raw.chunks(1 << feet) {
            let m = z.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            let e: Vec<f64> = z.iter().map(|&v| f64::from(v - m).exp()).collect();
            let total: f64 = e.iter().sum();
            for f in 0..feet {
                let on: f64 = (0..z.len()).filter(|s| s >> f & 1 == 1).map(|s| e[s]).sum();
                out.push(((total - on) / total).max(1e-30).ln() as f32);
                out.push((on / total).max(1e-30).ln() as f32);
            }
        }
        return out;
    }
    let mut out = raw;
    if let Some(s) = &c.standardization.targets {
        s.invert(&mut out);
    }
    out
}

#[test]
fn every_baseline_exports_and_tract_computes_its_host_path() {
    for (kind, robot, group) in [
        (ModelKind::Mlp, "solo", "k4"),
        (ModelKind::Emlp, "solo", "k4"),
        (ModelKind::Emlp, "tripod", "c3"),
        (ModelKind::Cnn, "mini_cheetah", "k4"),
        (ModelKind::Ecnn, "mini_cheetah", "c2"),
        (ModelKind::Ecnn, "tripod", "c3"),
    ] {
        let c = baseline_checkpoint(kind, robot, group, 3);
        let e = mshgnn_model::export::baseline_to_onnx(&mshgnn_model::export::BaselineSource {
            model: &c.model,
            net: &c.net,
            robot: &c.robot,
            standardization: &c.standardization,
            weights_sha256: "0123",
        })
        .unwrap_or_else(|e| panic!("{kind:?}: {e}"));
        assert_eq!(e.meta("model"), Some(kind.name()));
        let (history, width) = (c.net.spec.history, c.net.encoder.layout.width);
        let n_out = match e.output.shape[1] {
            Dim::Fixed(n) => n,
            ref d => panic!("{d:?}"),
        };
        let model = load(&e.bytes);
        for batch in [1, 5] {
            let windows = random_windows(&c.net, batch, 7);
            let got = run(&model, &windows, history, width);
            let want = baseline_expected(&c, &windows);
            assert_eq!(got.len(), batch * n_out, "{kind:?}");
            let err = got
                .iter()
                .zip(&want)
                .fold(0f32, |m, (a, b)| m.max((a - b).abs()));
            assert!(
                err < 1e-4,
                "{kind:?} {robot} {group} batch {batch}: {err:e}"
            );
        }
    }
}

#[test]
fn a_graph_network_given_to_the_baseline_export_is_refused() {
    let robot = common::shipped_robot("solo");
    let s = spec("solo", "k4", (Task::Com, 3), ModelKind::MsHgnn);
    let net = Network::new(&s, &robot).unwrap();
    let model = net.init_any(&mshgnn_model::backend::ndarray()).unwrap();
    let e = mshgnn_model::export::baseline_to_onnx(&mshgnn_model::export::BaselineSource {
        model: &model,
        net: &net,
        robot: &robot,
        standardization: &SavedStandardization::default(),
        weights_sha256: "0",
    })
    .unwrap_err();
    assert!(matches!(e, ExportError::NotBaseline), "{e}");
}
