//! Saving and loading a record (burnpack) restores the exact network.

use crate::common;

use crate::common::{random_inputs, to_vec, Rng};
use burn::module::Module;
use burn::store::ModuleRecord;

const IN: [usize; 3] = [6, 4, 5];

#[test]
fn record_file_round_trip_gives_identical_outputs() {
    let device = mshgnn_model::backend::ndarray();
    let mut rng = Rng::new(11);
    for (name, topology, config) in common::variants(IN, 16, 2) {
        let model = config.init(&topology, &device).unwrap();
        let (_, inputs) = random_inputs(&mut rng, &topology, IN, 3, &device);
        let before = to_vec(model.forward(inputs.clone()));

        let path = std::env::temp_dir().join(format!(
            "mshgnn-model-record-{}-{name}.bpk",
            std::process::id()
        ));
        model.clone().save_file(&path).unwrap();
        // The record reads the file lazily: keep it until the record has been applied.
        let record = ModuleRecord::load(&path).unwrap();

        // Redrawn from a seed of its own: a second init from NdArray's shared stream may repeat
        // the first when a test beside this one reseeds it.
        let fresh = model.clone().map(&mut common::Redraw::new(99));
        assert_ne!(
            to_vec(fresh.forward(inputs.clone())),
            before,
            "{name}: fresh init differs"
        );
        let loaded = fresh.try_load_record(record).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(to_vec(loaded.forward(inputs)), before, "{name}");
    }
}

#[test]
fn record_bytes_round_trip_gives_identical_outputs() {
    let device = mshgnn_model::backend::ndarray();
    let mut rng = Rng::new(12);
    let (_, topology, config) = common::variants(IN, 16, 2).remove(1);
    let model = config.init(&topology, &device).unwrap();
    let (_, inputs) = random_inputs(&mut rng, &topology, IN, 2, &device);
    let bytes = model.clone().into_record().into_bytes().unwrap();
    let loaded = config
        .init(&topology, &device)
        .unwrap()
        .try_load_record(ModuleRecord::from_bytes(bytes).unwrap())
        .unwrap();
    assert_eq!(
        to_vec(loaded.forward(inputs.clone())),
        to_vec(model.forward(inputs))
    );
}

#[test]
fn record_holds_parameters_only_not_adjacency() {
    let device = mshgnn_model::backend::ndarray();
    for (name, topology, config) in common::variants(IN, 16, 2) {
        let model = config.init(&topology, &device).unwrap();
        let relations = topology.relations.len();
        let mlp = if config.base_mlp { 4 } else { 0 };
        // 3 encoders (weight + bias), layers x relations x (rel weight, rel bias, root weight),
        // base MLP, decoder.
        let expected = 3 * 2 + config.layers * relations * 3 + mlp + 2;
        assert_eq!(model.into_record().len(), expected, "{name}");
    }
}

#[test]
fn record_of_another_topology_is_refused() {
    let device = mshgnn_model::backend::ndarray();
    let mut variants = common::variants(IN, 16, 2);
    let (_, k4, k4_config) = variants.remove(1);
    let (_, mi, mi_config) = variants.remove(0);
    let record = k4_config.init(&k4, &device).unwrap().into_record();
    assert!(mi_config
        .init(&mi, &device)
        .unwrap()
        .try_load_record(record)
        .is_err());
}
