//! A run folder written the way the trainer writes one loads back through the model crate alone:
//! the same weights, the robot from the folder's own copy, the standardisation; and every
//! missing or broken file is a typed error naming it.

use crate::common;

use burn::module::Module;
use mshgnn_model::checkpoint::{
    files, load_checkpoint, load_checkpoint_with, manifest, robot_copy, save_robot,
    CheckpointError, RobotSource, RunManifest, Verify,
};
use mshgnn_model::kinds::equivariance::random_windows;
use mshgnn_model::standardize::{SavedStandardization, Standardizer};
use mshgnn_model::{FrozenNet, ModelSpec, MsHgnn, Network, Task, Workspace};
use serde::Serialize;
use std::path::Path;

/// A whole experiment file as the trainer saves it: `[model]` and tables this crate ignores.
#[derive(Serialize)]
struct Saved<'a> {
    name: &'a str,
    model: &'a ModelSpec,
    data: toml::Table,
    train: toml::Table,
}

fn spec() -> ModelSpec {
    common::small_spec("mini_cheetah", "k4", (Task::Contact, 3), 8, 2)
}

/// Writes a tiny model's run folder into `dir` (config, best weights, standardisation, robot
/// copy) and returns the model and the network it was built with.
fn write_run(dir: &Path) -> (Network, MsHgnn) {
    let robot = common::shipped_robot("mini_cheetah");
    let spec = spec();
    let net = Network::new(&spec, &robot).unwrap();
    let device = mshgnn_model::backend::ndarray();
    device.seed(5);
    let model = net.init(&device).unwrap();
    let mut data = toml::Table::new();
    data.insert("store".into(), "datasets/nowhere".into());
    let config = Saved {
        name: "tiny",
        model: &spec,
        data,
        train: toml::Table::new(),
    };
    std::fs::write(dir.join(files::CONFIG), toml::to_string(&config).unwrap()).unwrap();
    let bytes = model.clone().into_record().into_bytes().unwrap();
    std::fs::write(dir.join(files::BEST), &bytes[..]).unwrap();
    std::fs::write(
        dir.join(files::STANDARDIZATION),
        serde_json::to_string(&standardization()).unwrap(),
    )
    .unwrap();
    save_robot(&robot, dir).unwrap();
    (net, model)
}

fn standardization() -> SavedStandardization {
    SavedStandardization {
        inputs: Some(Standardizer {
            mean: vec![0.5, -1.0],
            scale: vec![2.0, 3.0],
        }),
        targets: None,
    }
}

fn predictions(frozen: &FrozenNet, windows: &[Vec<f32>]) -> Vec<f32> {
    let refs: Vec<&[f32]> = windows.iter().map(|w| w.as_slice()).collect();
    frozen
        .predict(&refs, &mut Workspace::default())
        .unwrap()
        .to_vec()
}

#[test]
fn a_saved_run_folder_loads_and_predicts_as_the_trained_model() {
    let dir = tempfile::tempdir().unwrap();
    let (net, model) = write_run(dir.path());
    // The copy is self-contained: its symmetry file names the copied URDF beside it.
    let copy = robot_copy(dir.path());
    assert!(copy.is_file());
    assert!(copy.with_file_name(files::ROBOT_URDF).is_file());

    let device = mshgnn_model::backend::ndarray();
    let c = load_checkpoint(dir.path(), RobotSource::RunFolder, &device).unwrap();
    assert_eq!(c.spec, spec());
    assert_eq!(c.weights, dir.path().join(files::BEST));
    assert_eq!(c.run_dir, dir.path());
    assert_eq!(c.standardization, standardization());
    assert_eq!(c.net.num_params().unwrap(), net.num_params().unwrap());

    let windows = random_windows(&net, 3, 9);
    let frozen = c.frozen().unwrap();
    let trained = FrozenNet::new(&model, &net.encoder).unwrap();
    let got = predictions(&frozen, &windows);
    assert_eq!(got.len(), 3 * frozen.n_out());
    assert_eq!(got, predictions(&trained, &windows));

    // A weights file given by path, and a robot given by the caller, load the same model.
    let robot = common::shipped_robot("mini_cheetah");
    let by_file = load_checkpoint(
        &dir.path().join(files::BEST),
        RobotSource::Given(&robot),
        &device,
    )
    .unwrap();
    assert_eq!(by_file.run_dir, dir.path());
    assert_eq!(predictions(&by_file.frozen().unwrap(), &windows), got);
}

/// The error of loading `dir`'s run folder.
fn load_error(dir: &Path, robot: RobotSource<'_>) -> CheckpointError {
    let device = mshgnn_model::backend::ndarray();
    match load_checkpoint(dir, robot, &device) {
        Ok(_) => panic!("{}: loaded", dir.display()),
        Err(e) => e,
    }
}

#[test]
fn missing_or_corrupt_files_are_typed_errors_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path();
    write_run(run);
    let robot = common::shipped_robot("mini_cheetah");

    let nowhere = run.join("nowhere");
    match load_error(&nowhere, RobotSource::RunFolder) {
        CheckpointError::NotFound { path } => assert_eq!(path, nowhere),
        e => panic!("{e:?}"),
    }

    std::fs::write(run.join(files::BEST), b"not a checkpoint").unwrap();
    let e = load_error(run, RobotSource::RunFolder);
    assert!(e.to_string().contains(files::BEST), "{e}");
    match e {
        CheckpointError::CorruptWeights { path, .. } => assert_eq!(path, run.join(files::BEST)),
        e => panic!("{e:?}"),
    }
    std::fs::remove_file(run.join(files::BEST)).unwrap();
    match load_error(run, RobotSource::RunFolder) {
        CheckpointError::Read { path, .. } => assert_eq!(path, run.join(files::BEST)),
        e => panic!("{e:?}"),
    }

    write_run(run);
    std::fs::write(run.join(files::STANDARDIZATION), "{ nope").unwrap();
    match load_error(run, RobotSource::RunFolder) {
        CheckpointError::Standardization { path, source } => {
            assert_eq!(path, run.join(files::STANDARDIZATION));
            assert!(source.is_syntax());
        }
        e => panic!("{e:?}"),
    }

    // An older run folder without the robot copy needs the robot from the caller.
    write_run(run);
    std::fs::remove_dir_all(run.join(files::ROBOT_DIR)).unwrap();
    match load_error(run, RobotSource::RunFolder) {
        CheckpointError::NoRobot { dir } => assert_eq!(dir, run),
        e => panic!("{e:?}"),
    }
    let device = mshgnn_model::backend::ndarray();
    assert!(load_checkpoint(run, RobotSource::Given(&robot), &device).is_ok());

    std::fs::write(run.join(files::CONFIG), "name = \"no model\"\n").unwrap();
    match load_error(run, RobotSource::Given(&robot)) {
        CheckpointError::Config { path, .. } => assert_eq!(path, run.join(files::CONFIG)),
        e => panic!("{e:?}"),
    }
    std::fs::remove_file(run.join(files::CONFIG)).unwrap();
    match load_error(run, RobotSource::Given(&robot)) {
        CheckpointError::NotRunFolder { dir } => assert_eq!(dir, run),
        e => panic!("{e:?}"),
    }
}

#[test]
fn weights_of_another_model_are_refused_naming_both_files() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path();
    write_run(run);
    let robot = common::shipped_robot("mini_cheetah");
    let mut other = spec();
    other.hidden = 12;
    let net = Network::new(&other, &robot).unwrap();
    let model = net.init(&mshgnn_model::backend::ndarray()).unwrap();
    let bytes = model.into_record().into_bytes().unwrap();
    std::fs::write(run.join(files::BEST), &bytes[..]).unwrap();
    match load_error(run, RobotSource::RunFolder) {
        CheckpointError::WeightsMismatch { path, config, .. } => {
            assert_eq!(path, run.join(files::BEST));
            assert_eq!(config, run.join(files::CONFIG));
        }
        e => panic!("{e:?}"),
    }
}

/// Commits `run`'s files into a manifest, as the trainer does at the start of a run.
fn commit_manifest(run: &Path) -> RunManifest {
    let mut m = RunManifest::default();
    for name in [
        files::CONFIG,
        files::BEST,
        files::STANDARDIZATION,
        files::ROBOT_SYMMETRY_PATH,
        files::ROBOT_URDF_PATH,
    ] {
        m.record(name, &std::fs::read(run.join(name)).unwrap());
    }
    manifest::commit(run, &mut m, 1, &[]).unwrap();
    m
}

#[test]
fn a_run_edited_after_training_is_refused_or_loaded_with_its_changes_named() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path();
    write_run(run);
    commit_manifest(run);
    let device = mshgnn_model::backend::ndarray();
    assert!(load_checkpoint(run, RobotSource::RunFolder, &device).is_ok());
    let config = std::fs::read_to_string(run.join(files::CONFIG)).unwrap();
    std::fs::write(run.join(files::CONFIG), format!("{config}\n# edited\n")).unwrap();
    match load_error(run, RobotSource::RunFolder) {
        CheckpointError::Changed { dir, changed } => {
            assert_eq!(dir, run);
            assert_eq!(changed, [files::CONFIG]);
        }
        e => panic!("{e:?}"),
    }
    let c =
        load_checkpoint_with(run, RobotSource::RunFolder, &device, Verify::AllowChanged).unwrap();
    assert_eq!(c.changed, [files::CONFIG]);
}

#[test]
fn a_flipped_bit_in_listed_weights_is_refused_whatever_the_verification() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path();
    write_run(run);
    commit_manifest(run);
    let mut bytes = std::fs::read(run.join(files::BEST)).unwrap();
    let at = bytes.len() - 3;
    bytes[at] ^= 1;
    std::fs::write(run.join(files::BEST), &bytes).unwrap();
    let device = mshgnn_model::backend::ndarray();
    for verify in [Verify::Strict, Verify::AllowChanged] {
        match load_checkpoint_with(run, RobotSource::RunFolder, &device, verify) {
            Err(CheckpointError::Damaged { path, epoch }) => {
                assert_eq!((path, epoch), (run.join(files::BEST), 1));
            }
            other => panic!("{:?}", other.map(|c| c.weights)),
        }
    }
}

#[test]
fn a_device_given_as_weights_is_refused_before_reading() {
    let dir = tempfile::tempdir().unwrap();
    write_run(dir.path());
    let fifo = dir.path().join("weights.bpk");
    // A FIFO would block a reader forever; it is refused as not a regular file. Where mkfifo is
    // missing the case is skipped.
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    if made {
        let e = load_error(&fifo, RobotSource::RunFolder);
        assert!(e.to_string().contains("weights.bpk"), "{e}");
    }
}

/// The weights of a tiny model, written once for the fuzzing below.
fn fuzz_run() -> &'static Path {
    static DIR: std::sync::OnceLock<tempfile::TempDir> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        write_run(dir.path());
        dir
    })
    .path()
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 64, ..Default::default() })]

    /// The loader on a weights file truncated, with bytes flipped or with a length-like field
    /// overwritten by a huge value: a typed error or a model, never a panic or an abort.
    #[test]
    fn a_mutated_weights_file_loads_or_is_an_error(
        cut in 0.0f64..1.0,
        truncate in proptest::bool::ANY,
        flips in proptest::collection::vec((0.0f64..1.0, 1u8..=255), 0..6),
        huge in proptest::option::of(0.0f64..1.0),
    ) {
        let run = fuzz_run();
        let mut bytes = std::fs::read(run.join(files::BEST)).unwrap();
        for (at, mask) in flips {
            let i = ((at * bytes.len() as f64) as usize).min(bytes.len() - 1);
            bytes[i] ^= mask;
        }
        if let Some(at) = huge {
            let i = ((at * bytes.len() as f64) as usize).min(bytes.len().saturating_sub(8));
            bytes[i..i + 8].copy_from_slice(&u64::MAX.to_le_bytes());
        }
        if truncate {
            bytes.truncate((cut * bytes.len() as f64) as usize);
        }
        let case = run.join("case.bpk");
        std::fs::write(&case, &bytes).unwrap();
        let device = mshgnn_model::backend::ndarray();
        let _ = load_checkpoint(&case, RobotSource::RunFolder, &device);
    }
}

/// Multiplies every weight by NaN, as a diverged training leaves them.
struct Poison;

impl burn::module::ModuleMapper for Poison {
    fn map_float<const D: usize>(
        &mut self,
        param: burn::module::Param<burn::tensor::Tensor<D>>,
    ) -> burn::module::Param<burn::tensor::Tensor<D>> {
        param.map(|t| t.mul_scalar(f32::NAN))
    }
}

#[test]
fn nan_weights_are_refused_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path();
    let (_, model) = write_run(run);
    let bytes = model.map(&mut Poison).into_record().into_bytes().unwrap();
    std::fs::write(run.join(files::BEST), &bytes[..]).unwrap();
    match load_error(run, RobotSource::RunFolder) {
        CheckpointError::NonFiniteWeights { path } => assert_eq!(path, run.join(files::BEST)),
        e => panic!("{e:?}"),
    }
}

/// A file name a hostile manifest might hold: a plain name, a nested one, or one that climbs out,
/// is absolute, empty, or holds a separator or NUL.
fn hostile_name() -> impl proptest::strategy::Strategy<Value = String> {
    use proptest::prelude::*;
    prop_oneof![
        "[a-z]{1,8}(\\.bpk|\\.json)?",
        "[a-z]{1,4}/[a-z]{1,4}\\.toml",
        Just("..".to_string()),
        "\\.\\./[a-z]{1,6}",
        "[a-z]{1,3}/\\.\\./\\.\\./[a-z]{1,6}",
        "/[a-z]{1,6}/[a-z]{1,6}",
        Just(String::new()),
        "[a-z]{1,3}\\\\[a-z]{1,3}",
        "[a-z]{1,3}\u{0}[a-z]{1,3}",
        "[ -~]{0,12}",
    ]
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 128, ..Default::default() })]

    /// A manifest with any names: it is refused, or every name it holds stays inside the run
    /// folder (relative, no `..`, no root), so nothing read or renamed through it leaves the folder.
    #[test]
    fn a_manifest_with_hostile_names_is_refused_or_names_only_files_inside(
        names in proptest::collection::vec(hostile_name(), 0..6),
        epoch in 0usize..5,
    ) {
        let dir = tempfile::tempdir().unwrap();
        let files: serde_json::Map<String, serde_json::Value> = names
            .iter()
            .map(|n| (n.clone(), serde_json::json!("00")))
            .collect();
        let text = serde_json::json!({ "epoch": epoch, "files": files });
        std::fs::write(dir.path().join(files::MANIFEST), text.to_string()).unwrap();
        if let Ok(Some(m)) = mshgnn_model::checkpoint::RunManifest::read(dir.path()) {
            for name in m.files.keys() {
                let path = Path::new(name);
                proptest::prop_assert!(
                    !name.is_empty()
                        && path.components().all(|c| matches!(c, std::path::Component::Normal(_))),
                    "{name:?} passed"
                );
            }
        }
    }
}
