//! Property tests of the readers of user files: random bytes and mutated valid files (bit flips,
//! truncations, overwritten length fields) given to the `.mat` parser, the store's `.npz` reader
//! and the manifest parser must give `Ok` or `Err`, never a panic or a hang.
//!
//! Bounded to a few hundred cases each so that all of them together take well under a second in a
//! debug test build; `FUZZ_SCALE=N` multiplies the cases for a deeper run by hand.

use crate::matbytes::{compressed, LE};
use mshgnn_data::mat::{parse_mat_with, MatContents, MatLimits};
use mshgnn_data::mat_writer::{mat_bytes, MatArray};
use mshgnn_data::store::{npz_bytes, parse_manifest, read_npz};
use proptest::prelude::*;
use std::path::Path;

/// A small limit keeps a mutated compressed element from decompressing much.
const LIMITS: MatLimits = MatLimits {
    max_decompressed_bytes: 1 << 20,
};

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases: cases
            * std::env::var("FUZZ_SCALE")
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(1),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// Everything a caller may ask of parsed contents, to reach the conversion code too.
fn exercise(m: &MatContents) {
    for name in m.names() {
        for cols in [1, 3, 12] {
            let _ = m.matrix(name, cols, "fuzz", "");
        }
    }
    let _ = m.matrix("absent", 3, "fuzz", "");
}

/// A mutation of a valid file.
#[derive(Debug, Clone)]
enum Mutation {
    /// XOR one byte.
    Flip(usize, u8),
    /// Keep only a prefix.
    Truncate(usize),
    /// Overwrite the 4 bytes at an offset (rounded to a multiple of 4, where tags' fields are).
    Word(usize, u32),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1u8..=255).prop_map(|(i, x)| Mutation::Flip(i, x)),
        any::<usize>().prop_map(Mutation::Truncate),
        (
            any::<usize>(),
            prop_oneof![
                Just(0u32),
                Just(u32::MAX),
                Just(0x7FFF_FFFF),
                Just(0xFFFF_FFF8),
                0u32..64,
                any::<u32>()
            ]
        )
            .prop_map(|(i, v)| Mutation::Word(i, v)),
    ]
}

fn apply(bytes: &mut Vec<u8>, mutations: &[Mutation], keep_header: bool) {
    let start = if keep_header { 128 } else { 0 };
    for m in mutations {
        let len = bytes.len();
        if len <= start {
            return;
        }
        match *m {
            Mutation::Flip(i, x) => bytes[start + i % (len - start)] ^= x,
            Mutation::Truncate(n) => bytes.truncate(start + n % (len - start + 1)),
            Mutation::Word(i, v) => {
                let at = (start + i % (len - start)) / 4 * 4;
                if at + 4 <= len {
                    bytes[at..at + 4].copy_from_slice(&v.to_le_bytes());
                }
            }
        }
    }
}

/// A valid `.mat` file of a few small arrays, some in compressed elements.
fn valid_mat() -> impl Strategy<Value = Vec<u8>> {
    (
        1usize..4,
        1usize..5,
        any::<bool>(),
        prop::collection::vec(-1e6f64..1e6, 16),
    )
        .prop_map(|(rows, cols, compress, pool)| {
            let values: Vec<f64> = (0..rows * cols).map(|i| pool[i % pool.len()]).collect();
            let singles: Vec<f32> = values.iter().map(|&v| v as f32).collect();
            let plain = mat_bytes(&[
                MatArray::double("q", rows, cols, &values),
                MatArray::single("imu_acc", rows, cols, &singles),
            ])
            .expect("valid arrays");
            if !compress {
                return plain;
            }
            let mut out = plain[..128].to_vec();
            out.extend(compressed(LE, &plain[128..]));
            out.extend(LE.numeric(6, 5, &[1, 2], "tail", &[1.0, 2.0]));
            out
        })
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn random_bytes_never_panic_the_mat_parser(bytes in prop::collection::vec(any::<u8>(), 0..1024)) {
        let p = Path::new("fuzz.mat");
        if let Ok(m) = parse_mat_with(p, &bytes, &LIMITS) {
            exercise(&m);
        }
        // The same bytes behind a valid header reach the element parser.
        let mut headed = LE.header();
        headed.extend_from_slice(&bytes);
        if let Ok(m) = parse_mat_with(p, &headed, &LIMITS) {
            exercise(&m);
        }
    }

    #[test]
    fn mutated_mat_files_never_panic_the_parser(
        file in valid_mat(),
        mutations in prop::collection::vec(mutation(), 1..4),
        keep_header in any::<bool>(),
    ) {
        let mut bytes = file;
        apply(&mut bytes, &mutations, keep_header);
        if let Ok(m) = parse_mat_with(Path::new("fuzz.mat"), &bytes, &LIMITS) {
            exercise(&m);
        }
    }

    #[test]
    fn mutated_elements_inside_compressed_ones_never_panic_the_parser(
        file in valid_mat(),
        mutations in prop::collection::vec(mutation(), 1..4),
    ) {
        // Mutate the plain elements, then compress them: the zlib stream is valid, its content not.
        let mut body = file[128..].to_vec();
        apply(&mut body, &mutations, false);
        let mut bytes = file[..128].to_vec();
        bytes.extend(compressed(LE, &body));
        if let Ok(m) = parse_mat_with(Path::new("fuzz.mat"), &bytes, &LIMITS) {
            exercise(&m);
        }
    }
}

fn valid_npz(rows: usize, cols: usize) -> Vec<u8> {
    let inputs: Vec<f32> = (0..rows * cols).map(|i| i as f32 * 0.25).collect();
    let targets: Vec<f32> = (0..rows).map(|i| (i % 2) as f32).collect();
    npz_bytes(
        Path::new("fuzz.npz"),
        &[
            ("inputs", rows, cols, &inputs),
            ("targets", rows, 1, &targets),
        ],
    )
    .expect("valid arrays")
}

fn read_both(bytes: &[u8]) {
    let p = Path::new("fuzz.npz");
    let _ = read_npz::<f32>(p, bytes, "inputs");
    let _ = read_npz::<f32>(p, bytes, "targets");
    let _ = read_npz::<f64>(p, bytes, "inputs");
}

proptest! {
    #![proptest_config(config(128))]

    #[test]
    fn random_bytes_never_panic_the_npz_reader(bytes in prop::collection::vec(any::<u8>(), 0..1024)) {
        read_both(&bytes);
    }

    #[test]
    fn mutated_npz_files_never_panic_the_reader(
        rows in 0usize..6,
        cols in 1usize..6,
        mutations in prop::collection::vec(mutation(), 1..4),
    ) {
        let mut bytes = valid_npz(rows, cols);
        apply(&mut bytes, &mutations, false);
        read_both(&bytes);
    }
}

const MANIFEST: &str = r#"{
  "format": "umich-contact",
  "robot": "mini_cheetah",
  "rate_hz": 1000.0,
  "channels": [{"name": "imu_acc", "offset": 0, "columns": 3}, {"name": "q", "offset": 3, "columns": 2}],
  "inputs_width": 5,
  "targets": {"kind": "contact", "columns": 2, "names": ["a", "b"]},
  "sequences": [{"name": "one", "file": "one.npz", "samples": 4, "source": "raw/one.mat", "split": null}],
  "checksum": "00"
}"#;

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn random_bytes_never_panic_the_manifest_parser(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        let _ = parse_manifest(Path::new("manifest.json"), &bytes);
    }

    #[test]
    fn mutated_manifests_never_panic_the_parser(mutations in prop::collection::vec(mutation(), 1..4)) {
        let mut bytes = MANIFEST.as_bytes().to_vec();
        apply(&mut bytes, &mutations, false);
        let _ = parse_manifest(Path::new("manifest.json"), &bytes);
    }
}

#[test]
fn the_unmutated_fuzz_inputs_are_valid() {
    // Otherwise the mutation properties would only ever see errors.
    assert!(parse_manifest(Path::new("manifest.json"), MANIFEST.as_bytes()).is_ok());
    let npz = valid_npz(3, 2);
    assert_eq!(
        read_npz::<f32>(Path::new("x.npz"), &npz, "inputs")
            .unwrap()
            .shape(),
        [3, 2]
    );
    let plain = mat_bytes(&[MatArray::double("q", 2, 2, &[1.0, 2.0, 3.0, 4.0])]).unwrap();
    let mut packed = plain[..128].to_vec();
    packed.extend(compressed(LE, &plain[128..]));
    let m = parse_mat_with(Path::new("x.mat"), &packed, &LIMITS).unwrap();
    assert_eq!(
        m.matrix("q", 2, "t", "").unwrap().data,
        vec![1.0, 2.0, 3.0, 4.0]
    );
}
