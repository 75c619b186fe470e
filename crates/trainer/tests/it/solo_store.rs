//! The trainer's Solo store on first use: generated once for an experiment's robot name, then
//! checked against the experiment's settings (the store itself is `mshgnn_data::solo`'s).

use mshgnn_trainer::solo::ensure_solo_store;

#[test]
fn ensure_generates_once_then_checks() {
    let dir = tempfile::tempdir().unwrap();
    let store = dir.path().join("solo-store");
    ensure_solo_store(&store, "solo", 100, 2).unwrap();
    let before = std::fs::read(store.join("manifest.json")).unwrap();
    ensure_solo_store(&store, "solo", 100, 2).unwrap();
    assert_eq!(std::fs::read(store.join("manifest.json")).unwrap(), before);
    let e = ensure_solo_store(&store, "solo", 100, 3)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("generator.seed") && e.contains("the store has 2, asked for 3"),
        "{e}"
    );
    let e = ensure_solo_store(&store, "solo", 200, 2)
        .unwrap_err()
        .to_string();
    assert!(e.contains("generator.samples"), "{e}");
    // A tampered store is caught on the check.
    let f = store.join("val.npz");
    let mut b = std::fs::read(&f).unwrap();
    let n = b.len();
    b[n - 100] ^= 0x10;
    std::fs::write(&f, b).unwrap();
    assert!(ensure_solo_store(&store, "solo", 100, 2).is_err());
}
