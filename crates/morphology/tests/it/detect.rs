//! Symmetry detection from a URDF alone: the shipped robots, mutated descriptions, the file it
//! writes and the errors it refuses with.

use mshgnn_morphology::detect::{detect, DetectOptions, Detection, Verdict, EXACT};
use mshgnn_morphology::{Action, Description, Robot, SymmetryFile};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn urdf(name: &str) -> PathBuf {
    root().join("configs/robots").join(name).join("robot.urdf")
}

fn detect_file(path: &Path, base: Option<&str>) -> Detection {
    let description = Description::from_file(path).unwrap_or_else(|e| panic!("{e}"));
    detect(
        description,
        &DetectOptions {
            base: base.map(str::to_string),
            ..DetectOptions::default()
        },
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

fn detect_text(text: &str, base: Option<&str>) -> Detection {
    let description =
        Description::from_str_at(text, Path::new("mutated.urdf")).unwrap_or_else(|e| panic!("{e}"));
    detect(
        description,
        &DetectOptions {
            base: base.map(str::to_string),
            ..DetectOptions::default()
        },
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// A shipped action written in the detected tree's branch order (branches matched by foot link).
fn in_detected_order(action: &Action, shipped: &Robot, detection: &Detection) -> Action {
    let map: Vec<usize> = shipped
        .tree
        .branches
        .iter()
        .map(|b| {
            let foot = shipped.tree.feet[b.foot].link;
            detection
                .tree
                .branches
                .iter()
                .position(|d| detection.tree.feet[d.foot].link == foot)
                .unwrap_or_else(|| panic!("foot of branch {} not detected", b.name))
        })
        .collect();
    let n = map.len();
    let mut perm = vec![0; n];
    let mut signs = vec![Vec::new(); n];
    for i in 0..n {
        perm[map[i]] = map[action.perm[i]];
        signs[map[i]] = action.signs[i].clone();
    }
    Action {
        perm,
        rotation: action.rotation,
        signs,
    }
}

fn same_action(a: &Action, b: &Action) -> bool {
    a.perm == b.perm && (a.rotation - b.rotation).abs().max() < 1e-9 && a.signs == b.signs
}

fn summary(d: &Detection) -> String {
    d.candidates
        .iter()
        .map(|c| format!("{} [{}] {}: {}", c.words, c.candidate.sources.join("; "), c.verdict.name(), c.reason))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn detection_contains_each_shipped_robots_largest_group_as_the_same_actions() {
    for (name, key, expect) in [
        ("mini_cheetah", "k4", "K4"),
        ("a1", "c2", "C2"),
        ("solo", "k4", "K4"),
        ("tripod", "c3", "C3"),
    ] {
        let shipped = Robot::from_symmetry_file(
            &root().join("configs/robots").join(name).join("symmetry.toml"),
            None,
        )
        .unwrap_or_else(|e| panic!("{e}"));
        let group = shipped.group(key).unwrap_or_else(|e| panic!("{e}"));
        let base = shipped.symmetry.as_ref().and_then(|s| s.base.clone());
        let d = detect_file(&urdf(name), base.as_deref());
        assert_eq!(d.group.name, expect, "{name}:\n{}", summary(&d));
        for element in &group.elements {
            let want = in_detected_order(&element.action, &shipped, &d);
            assert!(
                d.group.elements.iter().any(|e| same_action(&e.action, &want)),
                "{name}: shipped element {} is not detected:\n{}",
                element.name,
                summary(&d)
            );
        }
        assert_eq!(d.element_defects.len(), d.group.order() - 1);
        for (element, defect) in &d.element_defects {
            assert!(*defect < EXACT, "{name} {element}: defect {defect:e}");
        }
    }
}
