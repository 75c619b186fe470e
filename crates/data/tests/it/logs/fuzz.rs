//! Property tests of the bag and MCAP readers: random bytes behind either magic, and valid files
//! mutated (bit flips, truncations, overwritten length words), must give messages or one error,
//! never a panic, a hang or a huge allocation (a small record limit keeps a corrupt length from
//! allocating much). `FUZZ_SCALE=N` multiplies the cases for a deeper run by hand.

use super::{signals, write_bag, write_mcap};
use mshgnn_data::logs::{
    open_log_with_limit, BagCompression, McapCompression, BAG_MAGIC, MCAP_MAGIC,
};
use proptest::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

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

/// Opens and reads everything, ignoring the outcome; an error must name the file.
fn exercise(path: &Path) {
    match open_log_with_limit(path, 1 << 20) {
        Ok(log) => {
            let _ = log.channels();
            let _ = log.message_count_of(Some(&["/imu"]));
            for topics in [None, Some(&["/imu"][..])] {
                if let Ok(messages) = log.messages(topics) {
                    for m in messages {
                        if let Err(e) = m {
                            assert_eq!(e.path(), path, "{e}");
                        }
                    }
                }
            }
        }
        Err(e) => assert_eq!(e.path(), path, "{e}"),
    }
}

/// Valid files, written once: a bz2 bag, an lz4 bag, a zstd MCAP and an lz4 MCAP.
fn valid() -> &'static [Vec<u8>] {
    static FILES: OnceLock<Vec<Vec<u8>>> = OnceLock::new();
    FILES.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let msgs = signals(20);
        let mut out = Vec::new();
        for (i, c) in [BagCompression::Bz2, BagCompression::Lz4]
            .into_iter()
            .enumerate()
        {
            let p = dir.path().join(format!("{i}.bag"));
            write_bag(&p, c, 300, &msgs);
            out.push(std::fs::read(&p).unwrap());
        }
        for (i, c) in [McapCompression::Zstd, McapCompression::Lz4]
            .into_iter()
            .enumerate()
        {
            let p = dir.path().join(format!("{i}.mcap"));
            write_mcap(&p, c, 300, &msgs);
            out.push(std::fs::read(&p).unwrap());
        }
        out
    })
}

#[derive(Debug, Clone)]
enum Mutation {
    Flip(usize, u8),
    Truncate(usize),
    Word(usize, u32),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1u8..=255).prop_map(|(i, x)| Mutation::Flip(i, x)),
        any::<usize>().prop_map(Mutation::Truncate),
        (
            any::<usize>(),
            prop_oneof![Just(0u32), Just(u32::MAX), Just(0x7fff_ffff), any::<u32>()]
        )
            .prop_map(|(i, w)| Mutation::Word(i, w)),
    ]
}

fn apply(bytes: &mut Vec<u8>, m: &Mutation) {
    let n = bytes.len();
    match *m {
        Mutation::Flip(i, x) => bytes[i % n] ^= x,
        Mutation::Truncate(i) => bytes.truncate(i % n),
        Mutation::Word(i, w) => {
            let i = (i % n).min(n.saturating_sub(4));
            let end = (i + 4).min(n);
            bytes[i..end].copy_from_slice(&w.to_le_bytes()[..end - i]);
        }
    }
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn random_bytes_behind_either_magic_never_panic(
        mcap in any::<bool>(),
        body in proptest::collection::vec(any::<u8>(), 0..600),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("random.log");
        let magic = if mcap { MCAP_MAGIC } else { BAG_MAGIC };
        std::fs::write(&path, [magic, &body[..]].concat()).unwrap();
        exercise(&path);
    }

    #[test]
    fn mutated_bags_and_mcap_files_never_panic(
        which in 0usize..4,
        mutations in proptest::collection::vec(mutation(), 1..4),
    ) {
        let mut bytes = valid()[which].clone();
        for m in &mutations {
            if !bytes.is_empty() {
                apply(&mut bytes, m);
            }
        }
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("mutated.log");
        std::fs::write(&path, &bytes).unwrap();
        exercise(&path);
    }
}
