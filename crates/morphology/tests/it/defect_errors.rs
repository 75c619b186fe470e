//! A symmetry defect that overflows is an error naming the generator, never a silent zero; the
//! reader refuses the values that would overflow, so the test goes past it by hand.

use mshgnn_morphology::{
    symmetry_defect, Description, GeneratorEntry, Group, KinematicTree, MorphologyError, Result,
    Robot, TreeOptions,
};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use std::path::Path;

/// A base with two mirrored one-joint legs, read through the reader (which refuses 1e200).
fn two_legs() -> Description {
    let leg = |side: &str, y: &str| {
        format!(
            r#"<link name="{side}"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
            <link name="{side}_foot"/>
            <joint name="{side}_j" type="revolute"><parent link="base"/><child link="{side}"/><origin xyz="0 {y} 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
            <joint name="{side}_f" type="fixed"><parent link="{side}"/><child link="{side}_foot"/><origin xyz="0 0 -1"/></joint>"#
        )
    };
    let text = format!(
        r#"<robot name="two"><link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>{}{}</robot>"#,
        leg("L", "0.1"),
        leg("R", "-0.1")
    );
    Description::from_str_at(&text, Path::new("two.urdf")).expect("the fixture loads")
}

fn mirror() -> GeneratorEntry {
    GeneratorEntry {
        name: "gs".into(),
        permutation: vec!["R_foot".into(), "L_foot".into()],
        rotation: [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]],
        joint_signs: vec![vec![1.0], vec![1.0]],
    }
}

fn defect_of(description: Description) -> Result<Vec<(String, f64)>> {
    let tree = KinematicTree::new(description, &TreeOptions::default())?;
    let robot = Robot {
        tree,
        symmetry: None,
    };
    let group = Group::generate("c2", &[&mirror()], &robot.tree, Path::new("two.toml"))?;
    symmetry_defect(&robot, &group, 20, 1)
}

#[test]
fn mirrored_legs_have_no_defect() {
    let d = defect_of(two_legs()).expect("measured");
    assert_eq!(d.len(), 1);
    assert!(d[0].1 < 1e-9, "{d:?}");
}

#[test]
fn an_origin_of_1e200_is_a_non_finite_defect_error_not_zero() {
    // Past the reader's bound, as a caller building a Description by hand could do.
    let mut d = two_legs();
    let j = d.joints.iter().position(|j| j.name == "L_j").expect("L_j");
    d.joints[j].origin = Isometry3::from_parts(
        Translation3::new(0.0, 1e200, 0.0),
        UnitQuaternion::identity(),
    );
    let e = defect_of(d).expect_err("overflow must not pass as symmetric");
    let m = e.to_string();
    assert!(matches!(e, MorphologyError::NonFiniteDefect { .. }), "{m}");
    assert!(
        m.contains("two.urdf") && m.contains("generator \"gs\""),
        "{m}"
    );
    assert!(m.contains("not finite"), "{m}");
}

#[test]
fn a_defect_over_no_samples_is_an_error_not_a_perfect_symmetry() {
    let tree = KinematicTree::new(two_legs(), &TreeOptions::default()).unwrap();
    let robot = Robot {
        tree,
        symmetry: None,
    };
    let group = Group::generate("c2", &[&mirror()], &robot.tree, Path::new("two.toml")).unwrap();
    let e = symmetry_defect(&robot, &group, 0, 1).unwrap_err();
    assert!(matches!(e, MorphologyError::NoSamples), "{e}");
}
