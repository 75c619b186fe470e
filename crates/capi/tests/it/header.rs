//! The committed header is what cbindgen generates from the sources now.

use std::path::Path;

#[test]
fn the_committed_header_is_what_cbindgen_generates() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_config(config)
        .with_src(dir.join("src/lib.rs"))
        .generate()
        .expect("cbindgen reads src/lib.rs")
        .write(&mut generated);
    let path = dir.join("include/mshgnn.h");
    let committed = std::fs::read(&path).unwrap_or_default();
    if committed != generated && std::env::var_os("MSHGNN_BLESS_HEADER").is_some() {
        std::fs::write(&path, &generated).expect("header written");
        return;
    }
    assert!(
        committed == generated,
        "{} is not what cbindgen generates from src/lib.rs; regenerate it with \
         MSHGNN_BLESS_HEADER=1 cargo test -p mshgnn-capi the_committed_header",
        path.display()
    );
}
