//! A seeded init is deterministic. A test binary of its own with one test: the NdArray RNG is
//! process-wide, so tests drawing random numbers concurrently (the rest of `tests/it`) would
//! interleave with it.

#[path = "it/common/mod.rs"]
mod common;

use common::reference::ReferenceModel;

#[test]
fn same_seed_gives_same_weights_different_seed_different_weights() {
    let device = mshgnn_model::backend::ndarray();
    for (name, topology, config) in common::variants([6, 4, 5], 16, 2) {
        let weights = |seed: u64| {
            device.seed(seed);
            let model = config.init(&topology, &device).unwrap();
            ReferenceModel::from_core(&model, &topology).unwrap()
        };
        let a = weights(7);
        let b = weights(7);
        let c = weights(8);
        assert_eq!(a, b, "{name}: same seed, different weights");
        assert_ne!(a, c, "{name}: different seeds, same weights");
    }
}
