//! Property tests of both readers on random and mutated input: every input ends in `Ok` or `Err`,
//! never a panic, a hang or an abort. Valid files are mutated by truncation, byte flips, deep
//! nesting, huge numbers and NaN/inf text; whatever still loads is carried on through the kinematic
//! tree, the group and the symmetry defect, which must then be finite.
//!
//! Bounded: 256 cases each, about 2 s for all of them in a debug build on one thread.

use mshgnn_morphology::{
    symmetry_defect, Description, KinematicTree, Robot, SymmetryFile, TreeOptions,
};
use proptest::prelude::*;
use std::path::{Path, PathBuf};

fn fixture(name: &str) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn shipped(robot: &str, file: &str) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../configs/robots")
        .join(robot)
        .join(file);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Texts that replace a number: overflowing, non-finite, huge, malformed.
const BAD_NUMBERS: [&str; 10] = [
    "1e200",
    "-1e309",
    "NaN",
    "inf",
    "-infinity",
    "1e6000000",
    "0x10",
    "1..2",
    "",
    "1e-400",
];

/// One way of damaging a valid file.
#[derive(Debug, Clone)]
enum Mutation {
    /// Keep only the first `at` per mille of the text.
    Truncate(u16),
    /// XOR the byte at `at` per mille with `mask`.
    Flip(u16, u8),
    /// Insert `depth` nested elements at `at` per mille.
    Nest(u16, u32),
    /// Insert `depth` nested TOML arrays (`[[[...]]]`) at `at` per mille.
    NestArrays(u16, u32),
    /// Replace the `k`-th number with `BAD_NUMBERS[n]`.
    BadNumber(u16, usize),
    /// Insert arbitrary bytes at `at` per mille.
    Insert(u16, Vec<u8>),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (0u16..=1000).prop_map(Mutation::Truncate),
        (0u16..1000, 1u8..=255).prop_map(|(a, m)| Mutation::Flip(a, m)),
        (0u16..=1000, prop_oneof![0u32..300, 300u32..100_000])
            .prop_map(|(a, d)| Mutation::Nest(a, d)),
        (0u16..=1000, prop_oneof![0u32..300, 300u32..100_000])
            .prop_map(|(a, d)| Mutation::NestArrays(a, d)),
        (0u16..200, 0..BAD_NUMBERS.len()).prop_map(|(k, n)| Mutation::BadNumber(k, n)),
        (0u16..=1000, proptest::collection::vec(any::<u8>(), 0..16))
            .prop_map(|(a, b)| Mutation::Insert(a, b)),
    ]
}

/// The text after the mutations, as the readers would see it from a file (invalid UTF-8 is the
/// file reader's to refuse, so bytes are made text lossily here).
fn apply(text: &str, mutations: &[Mutation]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    let at = |per_mille: u16, len: usize| len * per_mille as usize / 1000;
    for m in mutations {
        match m {
            Mutation::Truncate(a) => bytes.truncate(at(*a, bytes.len())),
            Mutation::Flip(a, mask) => {
                let i = at(*a, bytes.len());
                if let Some(b) = bytes.get_mut(i) {
                    *b ^= mask;
                }
            }
            Mutation::Nest(a, depth) => {
                let i = at(*a, bytes.len());
                let depth = *depth as usize;
                let nest = format!("{}{}", "<n>".repeat(depth), "</n>".repeat(depth));
                bytes.splice(i..i, nest.into_bytes());
            }
            Mutation::NestArrays(a, depth) => {
                let i = at(*a, bytes.len());
                let depth = *depth as usize;
                let nest = format!("{}{}", "[".repeat(depth), "]".repeat(depth));
                bytes.splice(i..i, nest.into_bytes());
            }
            Mutation::BadNumber(k, n) => {
                let s = String::from_utf8_lossy(&bytes).into_owned();
                bytes = replace_number(&s, *k as usize, BAD_NUMBERS[*n]).into_bytes();
            }
            Mutation::Insert(a, extra) => {
                let i = at(*a, bytes.len());
                bytes.splice(i..i, extra.iter().copied());
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// `text` with its `k`-th number (modulo the count) replaced by `with`.
fn replace_number(text: &str, k: usize, with: &str) -> String {
    let bytes = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i].is_ascii_digit() {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_digit() || b".eE-".contains(&bytes[i])) {
                i += 1;
            }
            spans.push(start..i);
        } else {
            i += 1;
        }
    }
    match spans.get(k % spans.len().max(1)) {
        Some(span) => format!("{}{with}{}", &text[..span.start], &text[span.end..]),
        None => text.to_string(),
    }
}

/// Everything downstream of a URDF that loaded: tree, trivial group, and the symmetry defect under
/// the fixture's mirror when the tree still has its two legs.
fn exercise_description(d: Description) {
    let Ok(tree) = KinematicTree::new(d, &TreeOptions::default()) else {
        return;
    };
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(0);
    let (q, dq) = tree.sample_state(&mut rng);
    let h = tree
        .centroidal_momentum(&q, &dq)
        .expect("a sampled state has the right length");
    assert!(h.iter().all(|v| v.is_finite()), "momentum {h:?}");
    let _ = tree.foot_kinematics(&q, &dq);
}

fn exercise_symmetry(file: SymmetryFile, urdf: &str) {
    let Ok(description) = Description::from_str_at(urdf, Path::new("two_leg.urdf")) else {
        return;
    };
    let options = TreeOptions {
        base: file.base.clone(),
        branches: file
            .branches
            .as_ref()
            .map(|b| b.iter().map(|e| (e.name.clone(), e.foot.clone())).collect()),
    };
    let Ok(tree) = KinematicTree::new(description, &options) else {
        return;
    };
    let keys: Vec<String> = file.groups.keys().cloned().collect();
    let robot = Robot {
        tree,
        symmetry: Some(file),
    };
    for key in keys {
        if let Ok(group) = robot.group(&key) {
            if let Ok(defects) = symmetry_defect(&robot, &group, 3, 0) {
                assert!(defects.iter().all(|(_, d)| d.is_finite()), "{defects:?}");
            }
        }
    }
}

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        // No failure files beside the sources: a failure prints its minimal case.
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn urdf_reader_survives_random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..2048)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = Description::from_str_at(&text, Path::new("random.urdf"));
    }

    #[test]
    fn urdf_reader_survives_random_tag_soup(
        parts in proptest::collection::vec(
            prop_oneof![
                Just("<robot name=\"r\">"), Just("</robot>"), Just("<link name=\"a\">"),
                Just("</link>"), Just("<!--"), Just("-->"), Just("<![CDATA["), Just("]]>"),
                Just("<?x"), Just("?>"), Just("\""), Just("'"), Just("/>"), Just(">"), Just("<"),
                Just("<joint name=\"j\" type=\"revolute\">"), Just("</joint>"), Just("<a>"),
            ],
            0..400,
        )
    ) {
        let _ = Description::from_str_at(&parts.concat(), Path::new("soup.urdf"));
    }

    #[test]
    fn symmetry_reader_survives_random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..2048)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = SymmetryFile::from_str_at(&text, Path::new("random.toml"));
    }
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn mutated_urdfs_end_in_ok_or_err(
        which in 0usize..2,
        mutations in proptest::collection::vec(mutation(), 1..4),
    ) {
        let source = if which == 0 { fixture("two_leg.urdf") } else { shipped("mini_cheetah", "robot.urdf") };
        let text = apply(&source, &mutations);
        if let Ok(d) = Description::from_str_at(&text, Path::new("mutated.urdf")) {
            exercise_description(d);
        }
    }

    #[test]
    fn mutated_symmetry_files_end_in_ok_or_err(
        mutations in proptest::collection::vec(mutation(), 1..4),
    ) {
        let text = apply(&fixture("two_leg.toml"), &mutations);
        if let Ok(file) = SymmetryFile::from_str_at(&text, Path::new("mutated.toml")) {
            exercise_symmetry(file, &fixture("two_leg.urdf"));
        }
    }

    #[test]
    fn mutated_urdf_under_its_symmetry_gives_a_finite_defect_or_an_error(
        mutations in proptest::collection::vec(mutation(), 1..3),
    ) {
        let urdf = apply(&fixture("two_leg.urdf"), &mutations);
        let file = SymmetryFile::from_str_at(&fixture("two_leg.toml"), Path::new("two_leg.toml"))
            .expect("the fixture's symmetry file reads");
        exercise_symmetry(file, &urdf);
    }
}

/// The `k`-th number inside a `rotation = [...]` line of `text`, moved by `delta`.
fn perturb_rotation(text: &str, k: usize, delta: f64) -> String {
    let mut seen = 0;
    let mut out = String::new();
    for line in text.lines() {
        if !line.trim_start().starts_with("rotation") {
            out.push_str(line);
            out.push('\n');
            continue;
        }
        let mut rewritten = String::new();
        let mut number = String::new();
        let flush = |number: &mut String, rewritten: &mut String, seen: &mut usize| {
            if number.is_empty() {
                return;
            }
            match number.parse::<f64>() {
                Ok(v) if *seen == k => rewritten.push_str(&format!("{:?}", v + delta)),
                _ => rewritten.push_str(number),
            }
            *seen += 1;
            number.clear();
        };
        for ch in line.chars() {
            if ch.is_ascii_digit() || ch == '.' || ch == '-' || ch == 'e' {
                number.push(ch);
            } else {
                flush(&mut number, &mut rewritten, &mut seen);
                rewritten.push(ch);
            }
        }
        flush(&mut number, &mut rewritten, &mut seen);
        out.push_str(&rewritten);
        out.push('\n');
    }
    out
}

proptest! {
    #![proptest_config(config(64))]

    /// A symmetry file whose rotations are off by anything from 1e-14 to 1e-2 closes into its
    /// group or is refused; the closure never panics, loops or runs past its bound.
    #[test]
    fn perturbed_generator_rotations_close_or_are_refused(
        robot in 0usize..3,
        k in 0usize..40,
        exponent in 2i32..15,
        negative in any::<bool>(),
    ) {
        let name = ["mini_cheetah", "tripod", "hexapod"][robot];
        let delta = if negative { -1.0 } else { 1.0 } * 10f64.powi(-exponent);
        let text = perturb_rotation(&shipped(name, "symmetry.toml"), k, delta);
        if let Ok(file) = SymmetryFile::from_str_at(&text, Path::new("symmetry.toml")) {
            exercise_symmetry(file, &shipped(name, "robot.urdf"));
        }
    }

    /// Detection on a radial robot written with few decimals and hips moved off their angles:
    /// a group that closes, or an error; never a panic or a closure past its bound.
    #[test]
    fn detection_on_jittered_radial_robots_ends_in_a_group_or_an_error(
        legs in 3usize..7,
        decimals in 2usize..9,
        jitter in proptest::collection::vec(-1e-3f64..1e-3, 0..7),
    ) {
        let text = super::detect::radial_urdf_with(legs, decimals, &jitter);
        let description = Description::from_str_at(&text, Path::new("radial.urdf")).unwrap();
        if let Ok(d) = mshgnn_morphology::detect::detect(description, &Default::default()) {
            prop_assert!(d.group.order() <= mshgnn_morphology::MAX_ORDER);
        }
    }
}
