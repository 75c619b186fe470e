//! A run folder written the way the trainer writes one loads back through the model crate alone:
//! the same weights, the robot from the folder's own copy, the standardisation; and every
//! missing or broken file is a typed error naming it.

use crate::common;

use burn::module::Module;
use mshgnn_model::checkpoint::{
    files, load_checkpoint, robot_copy, save_robot, CheckpointError, RobotSource,
};
use mshgnn_model::equivariance::random_windows;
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
