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
        .map(|c| {
            format!(
                "{} [{}] {}: {}",
                c.words,
                c.candidate.sources.join("; "),
                c.verdict.name(),
                c.reason
            )
        })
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
            &root()
                .join("configs/robots")
                .join(name)
                .join("symmetry.toml"),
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
                d.group
                    .elements
                    .iter()
                    .any(|e| same_action(&e.action, &want)),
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

/// The text of the `<{tag} name="{name}" ...> ... </{tag}>` element, edited by `f`.
fn edit(text: &str, tag: &str, name: &str, f: impl Fn(&str) -> String) -> String {
    let open = format!("<{tag} name=\"{name}\"");
    let start = text.find(&open).unwrap_or_else(|| panic!("no {open}"));
    let close = format!("</{tag}>");
    let end = start + text[start..].find(&close).expect("closing tag") + close.len();
    format!("{}{}{}", &text[..start], f(&text[start..end]), &text[end..])
}

/// `block` with the numbers of the first attribute written `{attr}="` (e.g. ` ixx`, `<axis xyz`;
/// one or several numbers, space separated) mapped by `f`.
fn map_attr(block: &str, attr: &str, f: impl Fn(f64) -> f64) -> String {
    let key = format!("{attr}=\"");
    let at = block
        .find(&key)
        .unwrap_or_else(|| panic!("no {attr} in {block}"))
        + key.len();
    let len = block[at..].find('"').expect("closing quote");
    let values: Vec<String> = block[at..at + len]
        .split_whitespace()
        .map(|v| format!("{:?}", f(v.parse::<f64>().expect("a number"))))
        .collect();
    format!("{}{}{}", &block[..at], values.join(" "), &block[at + len..])
}

/// One leg 20 % heavier: every link whose name starts with `leg` gets 1.2 times its mass and
/// inertia.
fn heavier_leg(text: &str, links: &[&str]) -> String {
    links.iter().fold(text.to_string(), |t, link| {
        edit(&t, "link", link, |block| {
            [" value", " ixx", " ixy", " ixz", " iyy", " iyz", " izz"]
                .iter()
                .fold(block.to_string(), |b, a| map_attr(&b, a, |v| 1.2 * v))
        })
    })
}

fn read(name: &str) -> String {
    std::fs::read_to_string(urdf(name)).expect("shipped URDF")
}

fn accepted_words(d: &Detection) -> Vec<String> {
    d.candidates
        .iter()
        .filter(|c| c.verdict.accepted())
        .map(|c| c.words.clone())
        .collect()
}

/// The candidates accepted on `original` and rejected on `mutated`, each with its reason.
fn broken_by(original: &Detection, mutated: &Detection) -> Vec<(String, String)> {
    let before = accepted_words(original);
    mutated
        .candidates
        .iter()
        .filter(|c| before.contains(&c.words) && !c.verdict.accepted())
        .map(|c| (c.words.clone(), c.reason.clone()))
        .collect()
}

const MC_FL: [&str; 4] = ["FL_hip", "FL_thigh", "FL_calf", "FL_foot"];
const HEX_LM: [&str; 4] = ["LM_coxa", "LM_femur", "LM_tibia", "LM_foot"];

#[test]
fn a_heavier_quadruped_leg_removes_every_symmetry_that_moves_it_naming_the_leg() {
    let original = detect_file(&urdf("mini_cheetah"), None);
    let mutated = detect_text(&heavier_leg(&read("mini_cheetah"), &MC_FL), None);
    // Every non-identity element of K4 moves FL, so nothing is left.
    assert_eq!(mutated.group.order(), 1, "{}", summary(&mutated));
    let broken = broken_by(&original, &mutated);
    assert_eq!(broken.len(), 3, "{broken:?}");
    for (what, reason) in &broken {
        assert!(reason.contains("above the tolerance"), "{what}: {reason}");
        assert!(reason.contains("FL"), "{what}: {reason}");
    }
}

#[test]
fn a_heavier_middle_leg_keeps_only_the_reflection_that_maps_it_onto_itself() {
    let original = detect_file(&urdf("hexapod"), None);
    assert_eq!(original.group.name, "K4");
    let mutated = detect_text(&heavier_leg(&read("hexapod"), &HEX_LM), None);
    assert_eq!(mutated.group.order(), 2, "{}", summary(&mutated));
    assert_eq!(mutated.generators[0].entry.name, "gt");
    let broken = broken_by(&original, &mutated);
    let words: Vec<&str> = broken.iter().map(|(w, _)| w.as_str()).collect();
    assert_eq!(
        words,
        [
            "sagittal reflection (y -> -y)",
            "rotation by 180 degrees about the base z axis"
        ],
        "{broken:?}"
    );
    for (what, reason) in &broken {
        assert!(reason.contains("LM"), "{what}: {reason}");
    }
}

#[test]
fn a_shorter_link_breaks_the_kinematic_match_of_its_leg_only() {
    // Mini-Cheetah: FL's thigh 10 % shorter; no element keeps FL, so the group is trivial.
    let short = edit(&read("mini_cheetah"), "joint", "FL_calf_joint", |b| {
        map_attr(b, "<origin xyz", |v| 0.9 * v)
    });
    let original = detect_file(&urdf("mini_cheetah"), None);
    let mutated = detect_text(&short, None);
    assert_eq!(mutated.group.order(), 1, "{}", summary(&mutated));
    let broken = broken_by(&original, &mutated);
    assert_eq!(broken.len(), 3, "{broken:?}");
    for (what, reason) in &broken {
        assert!(reason.contains("has no image"), "{what}: {reason}");
        assert!(reason.contains("FL"), "{what}: {reason}");
    }
    // Hexapod: LM's femur shorter; the transversal reflection still carries LM onto itself.
    let short = edit(&read("hexapod"), "joint", "LM_tibia_joint", |b| {
        map_attr(b, "<origin xyz", |v| 0.9 * v)
    });
    let original = detect_file(&urdf("hexapod"), None);
    let mutated = detect_text(&short, None);
    assert_eq!(mutated.group.order(), 2, "{}", summary(&mutated));
    assert_eq!(mutated.generators[0].entry.name, "gt");
    let broken = broken_by(&original, &mutated);
    assert_eq!(broken.len(), 2, "{broken:?}");
    for (what, reason) in &broken {
        assert!(
            reason.contains("branch LM has no image") || reason.contains("branch RM has no image"),
            "{what}: {reason}"
        );
        assert!(reason.contains("LM"), "{what}: {reason}");
    }
}

#[test]
fn a_flipped_joint_axis_flips_that_joints_sign_and_the_hand_written_file_no_longer_fits() {
    let text = edit(&read("mini_cheetah"), "joint", "FL_calf_joint", |b| {
        map_attr(b, "<axis xyz", |v| -v)
    });
    let original = detect_file(&urdf("mini_cheetah"), None);
    let mutated = detect_text(&text, None);
    // q -> -q on one joint is a reparametrisation: the robot keeps its symmetry ...
    assert_eq!(mutated.group.name, "K4", "{}", summary(&mutated));
    for (element, defect) in &mutated.element_defects {
        assert!(*defect < EXACT, "{element}: {defect:e}");
    }
    // ... with the knee sign flipped wherever FL's knee is moved to or from another knee.
    let fl = 0;
    let knee = 2;
    for (a, b) in original.generators.iter().zip(&mutated.generators) {
        assert_eq!(a.entry.name, b.entry.name);
        assert_eq!(a.entry.permutation, b.entry.permutation);
        for (i, (sa, sb)) in a
            .entry
            .joint_signs
            .iter()
            .zip(&b.entry.joint_signs)
            .enumerate()
        {
            let onto_fl = a.entry.permutation[i] == "FL";
            let touches = (i == fl) != onto_fl;
            for k in 0..3 {
                let flipped = touches && k == knee;
                assert_eq!(
                    sb[k],
                    if flipped { -sa[k] } else { sa[k] },
                    "{} branch {i} joint {k}",
                    a.entry.name
                );
            }
        }
    }
    // The shipped (hand-written) signs now fail the momentum check on the mutated description.
    let dir = std::env::temp_dir().join(format!("mshgnn-detect-flip-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp folder");
    let path = dir.join("robot.urdf");
    std::fs::write(&path, &text).expect("write");
    let shipped = Robot::from_symmetry_file(
        &root().join("configs/robots/mini_cheetah/symmetry.toml"),
        Some(&path),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let group = shipped.group("k4").unwrap_or_else(|e| panic!("{e}"));
    let defects = mshgnn_morphology::symmetry_defect(&shipped, &group, 200, 0).expect("defect");
    let _ = std::fs::remove_dir_all(&dir);
    for (name, defect) in defects {
        assert!(
            defect > 0.1,
            "shipped {name} on the flipped description: {defect:e}"
        );
    }
}

#[test]
fn the_written_file_reads_back_as_the_detected_generators_and_groups() {
    for name in ["mini_cheetah", "a1", "solo", "tripod", "hexapod"] {
        let d = detect_file(&urdf(name), None);
        let at = root()
            .join("configs/robots")
            .join(name)
            .join("detected.toml");
        let text = d.render(Path::new("robot.urdf"), &at);
        let file =
            SymmetryFile::from_str_at(&text, &at).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        let expect = d.symmetry_file(Path::new("robot.urdf"), &at);
        assert_eq!(file.urdf, expect.urdf);
        assert_eq!(file.base, expect.base);
        let branches = |f: &SymmetryFile| {
            f.branches
                .iter()
                .flatten()
                .map(|b| (b.name.clone(), b.foot.clone()))
                .collect::<Vec<_>>()
        };
        assert_eq!(branches(&file), branches(&expect));
        assert_eq!(file.groups, expect.groups);
        assert_eq!(file.generators.len(), d.generators.len());
        for (read, written) in file.generators.iter().zip(&d.generators) {
            assert_eq!(read.name, written.entry.name);
            assert_eq!(read.permutation, written.entry.permutation);
            assert_eq!(
                read.rotation, written.entry.rotation,
                "{name}: exact numbers"
            );
            assert_eq!(read.joint_signs, written.entry.joint_signs);
        }
        // The reader's robot gives the detected group, element for element.
        let robot = Robot::from_symmetry_file(&urdf(name).with_file_name("symmetry.toml"), None)
            .unwrap_or_else(|e| panic!("{e}"));
        let generators = file
            .group_generators(&d.group.key)
            .unwrap_or_else(|e| panic!("{e}"));
        let g = mshgnn_morphology::Group::generate(&d.group.key, &generators, &d.tree, &at)
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(g.order(), d.group.order(), "{name}");
        assert!(robot.tree.joints.len() == d.tree.joints.len());
    }
}

#[test]
fn the_committed_detected_files_are_what_detection_writes() {
    for (name, file) in [
        ("hexapod", "symmetry.toml"),
        ("tripod", "symmetry.detected.toml"),
    ] {
        let d = detect_file(&urdf(name), None);
        let at = urdf(name).with_file_name(file);
        let text = d.render(Path::new("robot.urdf"), &at);
        let committed = std::fs::read_to_string(&at).expect("committed symmetry file");
        assert_eq!(
            text, committed,
            "rerun mshgnn detect-symmetry --urdf configs/robots/{name}/robot.urdf --out configs/robots/{name}/{file}"
        );
    }
    // The hexapod: K4 with the middle legs kept by gt, so the graph needs orbit completion.
    let d = detect_file(&urdf("hexapod"), None);
    assert_eq!(d.group.name, "K4");
    let gt = d
        .generators
        .iter()
        .find(|g| g.entry.name == "gt")
        .expect("gt");
    assert_eq!(gt.entry.permutation[1], "LM");
    assert_eq!(gt.entry.permutation[4], "RM");
    let orbits = d.group.branch_orbits();
    assert_eq!(orbits, [vec![0, 2, 3, 5], vec![1, 4]]);
}

#[test]
fn the_tripod_has_its_rotations_and_no_reflection() {
    let d = detect_file(&urdf("tripod"), None);
    assert_eq!(d.group.name, "C3");
    assert!((1..3).all(|a| d.group.element_order(a) == 3));
    let reflections: Vec<_> = d
        .candidates
        .iter()
        .filter(|c| c.candidate.rotation.determinant() < 0.0 && c.action.is_some())
        .collect();
    assert!(!reflections.is_empty());
    for c in reflections {
        assert_eq!(c.verdict, Verdict::Rejected, "{}: {}", c.words, c.reason);
    }
}

#[test]
fn detection_refuses_a_urdf_without_base_or_branches_and_a_bad_tolerance() {
    let single = r#"<robot name="arm">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="a"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"#;
    let run = |text: &str, tolerance: f64| {
        let description = Description::from_str_at(text, Path::new("arm.urdf")).expect("parses");
        detect(
            description,
            &DetectOptions {
                tolerance,
                ..DetectOptions::default()
            },
        )
        .map(|_| ())
        .expect_err("refused")
        .to_string()
    };
    let e = run(single, 5e-2);
    assert!(
        e.contains("arm.urdf") && e.contains("no detectable base") && e.contains("\"j\""),
        "{e}"
    );
    let rigid = r#"<robot name="rock">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
</robot>"#;
    let e = run(rigid, 5e-2);
    assert!(e.contains("rock") || e.contains("no branches"), "{e}");
    let e = run(&read("solo"), 0.0);
    assert!(e.contains("tolerance"), "{e}");
}

#[test]
fn branch_names_drop_the_common_foot_suffix_when_names_stay_distinct() {
    use mshgnn_morphology::detect::branch_names;
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    assert_eq!(branch_names(&s(&["FL_foot", "FR_foot"])), s(&["FL", "FR"]));
    assert_eq!(branch_names(&s(&["FL_FOOT", "HR_FOOT"])), s(&["FL", "HR"]));
    assert_eq!(
        branch_names(&s(&["foot", "left_foot"])),
        s(&["foot", "left_foot"])
    );
    assert_eq!(branch_names(&s(&["a1", "b1"])), s(&["a1", "b1"]));
}

#[test]
fn a_base_frame_turned_against_the_symmetry_planes_is_found_from_the_hips_and_inertia() {
    // The hexapod with its URDF base frame turned by -30 degrees about z: the body and legs are
    // where they were, but the symmetry planes are no longer the base frame's coordinate planes.
    let theta = std::f64::consts::PI / 6.0;
    let (c, s) = (theta.cos(), theta.sin());
    let (a, b) = (0.016, 0.0416);
    let mut text = read("hexapod").replace(
        r#"<inertia ixx="0.016" ixy="0" ixz="0" iyy="0.0416" iyz="0" izz="0.0544"/>"#,
        &format!(
            r#"<inertia ixx="{:?}" ixy="{:?}" ixz="0" iyy="{:?}" iyz="0" izz="0.0544"/>"#,
            c * c * a + s * s * b,
            c * s * (a - b),
            s * s * a + c * c * b
        ),
    );
    for leg in ["LF", "LM", "LH", "RF", "RM", "RH"] {
        text = edit(&text, "joint", &format!("{leg}_coxa_joint"), |block| {
            let xy = block
                .split("<origin xyz=\"")
                .nth(1)
                .and_then(|r| r.split('"').next())
                .expect("origin")
                .split_whitespace()
                .map(|v| v.parse::<f64>().expect("number"))
                .collect::<Vec<_>>();
            let (x, y) = (c * xy[0] - s * xy[1], s * xy[0] + c * xy[1]);
            let old = format!(
                "<origin xyz=\"{}\" rpy=\"0 0 0\"/>",
                block
                    .split("<origin xyz=\"")
                    .nth(1)
                    .and_then(|r| r.split('"').next())
                    .expect("origin")
            );
            block.replace(
                &old,
                &format!("<origin xyz=\"{x:?} {y:?} 0\" rpy=\"0 0 {theta:?}\"/>"),
            )
        });
    }
    let d = detect_text(&text, None);
    assert_eq!(d.group.name, "K4", "{}", summary(&d));
    for (element, defect) in &d.element_defects {
        assert!(*defect < 1e-9, "{element}: {defect:e}");
    }
    // The left-right mirror is the plane normal to the turned y axis, (-sin, cos, 0).
    let n = nalgebra::Vector3::new(-s, c, 0.0);
    let mirror = nalgebra::Matrix3::identity() - 2.0 * n * n.transpose();
    assert!(
        d.group
            .elements
            .iter()
            .any(|e| (e.action.rotation - mirror).abs().max() < 1e-9),
        "{}",
        summary(&d)
    );
    assert!(
        !d.generators.iter().any(|g| g.entry.name == "gs"),
        "no base-axis mirror holds"
    );
}

#[test]
fn the_published_descriptions_give_the_readmes_groups_and_near_symmetries() {
    let shared = root().join("../shared/robots");
    if !shared.is_dir() {
        return; // reference material, not part of the repository
    }
    for (file, group, verdict, worst) in [
        ("mini_cheetah.urdf", "K4", Verdict::Exact, 1e-15),
        ("a1.urdf", "C2", Verdict::AcceptedWithDefect, 5e-3),
        ("solo12.urdf", "K4", Verdict::AcceptedWithDefect, 2.3e-2),
    ] {
        let d = detect_file(&shared.join(file), None);
        assert_eq!(d.group.name, group, "{file}:\n{}", summary(&d));
        let max = d
            .element_defects
            .iter()
            .map(|(_, v)| *v)
            .fold(0.0, f64::max);
        assert!(max < worst, "{file}: {max:e}");
        assert!(
            d.candidates.iter().any(|c| c.verdict == verdict),
            "{file}: no {} candidate",
            verdict.name()
        );
        // At 1e-6 only exact symmetries stay.
        let strict = detect(
            Description::from_file(&shared.join(file)).expect("parses"),
            &DetectOptions {
                tolerance: 1e-6,
                ..DetectOptions::default()
            },
        )
        .expect("detects");
        let expect = if verdict == Verdict::Exact {
            group
        } else {
            "C1"
        };
        assert_eq!(strict.group.name, expect, "{file} at 1e-6");
    }
}

/// A radial robot of `legs` identical 3-DOF legs whose hips sit `360 / legs` degrees apart,
/// every number written with four decimals, as a hand-made description would have them.
fn radial_urdf(legs: usize) -> String {
    radial_urdf_with(legs, 4, &[])
}

/// [`radial_urdf`] with hip positions and angles written with `decimals` decimals, each hip's
/// angle moved by `jitter[k]` radians (missing entries: none).
pub(crate) fn radial_urdf_with(legs: usize, decimals: usize, jitter: &[f64]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<robot name=\"radial\">\n<link name=\"base\"><inertial>\
         <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><mass value=\"1.5\"/><inertia ixx=\"0.0056\" \
         ixy=\"0\" ixz=\"0\" iyy=\"0.0056\" iyz=\"0\" izz=\"0.0108\"/></inertial></link>\n",
    );
    let inertial = |xyz: &str, mass: f64, ixx: f64, iyy: f64, izz: f64| {
        format!(
            "<inertial><origin xyz=\"{xyz}\" rpy=\"0 0 0\"/><mass value=\"{mass}\"/><inertia \
             ixx=\"{ixx}\" ixy=\"0\" ixz=\"0\" iyy=\"{iyy}\" iyz=\"0\" izz=\"{izz}\"/></inertial>"
        )
    };
    let joint = |name: &str, xyz: &str, rpy: &str, parent: &str, child: &str, axis: &str| {
        format!(
            "<joint name=\"{name}\" type=\"revolute\"><origin xyz=\"{xyz}\" rpy=\"{rpy}\"/>\
             <parent link=\"{parent}\"/><child link=\"{child}\"/><axis xyz=\"{axis}\"/>\
             <limit lower=\"-1.6\" upper=\"1.6\" effort=\"6\" velocity=\"20\"/></joint>\n"
        )
    };
    for k in 0..legs {
        let t = 2.0 * std::f64::consts::PI * k as f64 / legs as f64
            + jitter.get(k).copied().unwrap_or(0.0);
        let l = format!("L{k}");
        let hip = format!(
            "{:.*} {:.*} 0",
            decimals,
            0.1 * t.cos(),
            decimals,
            0.1 * t.sin()
        );
        let rpy = format!("0 0 {t:.decimals$}");
        s += &joint(
            &format!("{l}_haa"),
            &hip,
            &rpy,
            "base",
            &format!("{l}_hip"),
            "1 0 0",
        );
        s += &format!(
            "<link name=\"{l}_hip\">{}</link>\n",
            inertial("0.025 0 0", 0.2, 1.2e-4, 1.6e-4, 1.5e-4)
        );
        s += &joint(
            &format!("{l}_hfe"),
            "0.05 0 0",
            "0 0 0",
            &format!("{l}_hip"),
            &format!("{l}_thigh"),
            "0 1 0",
        );
        s += &format!(
            "<link name=\"{l}_thigh\">{}</link>\n",
            inertial("0 0 -0.06", 0.18, 4.5e-4, 4.6e-4, 3e-5)
        );
        s += &joint(
            &format!("{l}_kfe"),
            "0 0 -0.15",
            "0 0 0",
            &format!("{l}_thigh"),
            &format!("{l}_shank"),
            "0 1 0",
        );
        s += &format!(
            "<link name=\"{l}_shank\">{}</link>\n",
            inertial("0 0 -0.07", 0.08, 1.5e-4, 1.5e-4, 4e-6)
        );
        s += &format!(
            "<joint name=\"{l}_foot_fixed\" type=\"fixed\"><origin xyz=\"0 0 -0.16\" \
             rpy=\"0 0 0\"/><parent link=\"{l}_shank\"/><child link=\"{l}_foot\"/></joint>\n\
             <link name=\"{l}_foot\">{}</link>\n",
            inertial("0 0 0", 0.01, 1e-6, 1e-6, 1e-6)
        );
    }
    s + "</robot>\n"
}

#[test]
fn a_radial_robot_written_with_four_decimals_closes_into_its_dihedral_group() {
    for (legs, name, order) in [(3, "D3", 6), (6, "D6", 12)] {
        let d = detect_text(&radial_urdf(legs), None);
        assert_eq!(d.group.name, name, "{legs} legs:\n{}", summary(&d));
        assert_eq!(d.group.order(), order);
        // The written file loads, and its generators close exactly (elements compared to 1e-9).
        let dir = std::env::temp_dir().join(format!("mshgnn-radial-{legs}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("robot.urdf"), radial_urdf(legs)).unwrap();
        let at = dir.join("symmetry.toml");
        std::fs::write(&at, d.render(Path::new("robot.urdf"), &at)).unwrap();
        let robot = Robot::from_symmetry_file(&at, None).unwrap_or_else(|e| panic!("{legs}: {e}"));
        let key = name.to_lowercase();
        assert_eq!(robot.group(&key).unwrap().order(), order);
        std::fs::remove_dir_all(&dir).unwrap();
        // Each generator's defect is measured on the exact rotation the file holds, and stays
        // a near-symmetry's (four decimals of geometry).
        for g in &d.generators {
            assert!(g.defect < 1e-2, "{legs} legs, {}: {}", g.words, g.defect);
        }
    }
}
