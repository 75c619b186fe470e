//! Bad URDFs end in a clear error naming the element; harmless oddities still load.

use mshgnn_morphology::limits::MAX_XML_DEPTH;
use mshgnn_morphology::{Description, KinematicTree, MorphologyError, TreeOptions};
use std::path::Path;

fn parse(text: &str) -> Result<Description, MorphologyError> {
    Description::from_str_at(text, Path::new("test.urdf"))
}

fn leg(extra_links: &str, extra_joints: &str) -> String {
    format!(
        r#"<robot name="r">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="thigh"><inertial><mass value="0.5"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="foot"/>
  {extra_links}
  <joint name="hip" type="revolute"><parent link="base"/><child link="thigh"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="foot_fixed" type="fixed"><parent link="thigh"/><child link="foot"/><origin xyz="0 0 -0.2"/></joint>
  {extra_joints}
</robot>"#
    )
}

fn message(text: &str) -> String {
    match parse(text) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn well_formed_leg_loads_with_one_branch() {
    let d = parse(&leg("", "")).expect("loads");
    let tree = KinematicTree::new(d, &TreeOptions::default()).expect("tree");
    assert_eq!(tree.joint_names(), vec!["hip"]);
    assert_eq!(tree.foot_names(), vec!["foot"]);
    assert!((tree.total_mass() - 1.5).abs() < 1e-12);
}

#[test]
fn malformed_xml_is_refused_with_the_file_name() {
    let m = message("<robot name=\"r\"><link name=\"a\"></robot>");
    assert!(m.contains("test.urdf") && m.contains("malformed"), "{m}");
}

#[test]
fn missing_link_names_the_joint_and_the_link() {
    let m = message(&leg(
        "",
        r#"<joint name="bad" type="fixed"><parent link="thigh"/><child link="ghost"/></joint>"#,
    ));
    assert!(m.contains("joint \"bad\"") && m.contains("ghost"), "{m}");
}

#[test]
fn two_parents_are_refused() {
    let m = message(&leg(
        "",
        r#"<joint name="second" type="fixed"><parent link="base"/><child link="foot"/></joint>"#,
    ));
    assert!(m.contains("two parents"), "{m}");
}

#[test]
fn a_cycle_is_refused() {
    let text = r#"<robot name="r"><link name="base"/><link name="a"/><link name="b"/>
      <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
      <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint></robot>"#;
    let m = message(text);
    assert!(m.contains("cycle"), "{m}");
}

#[test]
fn two_roots_are_refused() {
    let m = message(&leg(r#"<link name="stray"/>"#, ""));
    assert!(m.contains("no single root") && m.contains("stray"), "{m}");
}

#[test]
fn floating_joint_is_unsupported() {
    let m = message(&leg(
        r#"<link name="extra"/>"#,
        r#"<joint name="free" type="floating"><parent link="base"/><child link="extra"/></joint>"#,
    ));
    assert!(
        m.contains("joint \"free\"") && m.contains("unsupported"),
        "{m}"
    );
}

#[test]
fn nan_origin_is_refused() {
    let m = message(&leg(
        r#"<link name="extra"/>"#,
        r#"<joint name="nan_joint" type="fixed"><parent link="base"/><child link="extra"/><origin xyz="0 NaN 0"/></joint>"#,
    ));
    assert!(m.contains("nan_joint") && m.contains("non-finite"), "{m}");
}

#[test]
fn negative_mass_is_refused() {
    let m = message(&leg(
        r#"<link name="heavy"><inertial><mass value="-1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>"#,
        r#"<joint name="j" type="fixed"><parent link="base"/><child link="heavy"/></joint>"#,
    ));
    assert!(
        m.contains("link \"heavy\"") && m.contains("negative"),
        "{m}"
    );
}

#[test]
fn clearly_negative_inertia_eigenvalue_is_refused() {
    let m = message(&leg(
        r#"<link name="odd"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="-0.5"/></inertial></link>"#,
        r#"<joint name="j" type="fixed"><parent link="base"/><child link="odd"/></joint>"#,
    ));
    assert!(
        m.contains("link \"odd\"") && m.contains("positive semi-definite"),
        "{m}"
    );
}

#[test]
fn harmless_oddities_still_load() {
    // A rank-1 inertia with a -1e-22 eigenvalue, a massless frame and a triangle-inequality breach.
    let text = leg(
        r#"<link name="rank1"><inertial><mass value="0.1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="0" iyz="0" izz="-1e-22"/></inertial></link>
           <link name="flat"><inertial><mass value="0.1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="5e-3"/></inertial></link>
           <link name="frame"/>"#,
        r#"<joint name="j1" type="fixed"><parent link="base"/><child link="rank1"/></joint>
           <joint name="j2" type="fixed"><parent link="base"/><child link="flat"/></joint>
           <joint name="j3" type="fixed"><parent link="base"/><child link="frame"/></joint>"#,
    );
    let d = parse(&text).expect("loads");
    // Both the rank-1 and the "flat" inertia break the triangle inequality: warned, not refused.
    assert_eq!(d.warnings.len(), 2, "{:?}", d.warnings);
    assert!(d.warnings.iter().any(|w| w.contains("flat")));
    assert!(d.warnings.iter().any(|w| w.contains("rank1")));
    let tree = KinematicTree::new(d, &TreeOptions::default()).expect("tree");
    assert_eq!(tree.dropped_frames.len(), 3);
}

#[test]
fn file_that_does_not_exist_names_the_path() {
    let e = Description::from_file(Path::new("/nonexistent/robot.urdf")).unwrap_err();
    assert!(e.to_string().contains("/nonexistent/robot.urdf"));
}

#[test]
fn xml_nested_50000_deep_is_refused() {
    let text = format!(
        "<robot name=\"r\">\n{}{}</robot>",
        "<a>".repeat(50_000),
        "</a>".repeat(50_000)
    );
    let e = parse(&text).unwrap_err();
    let m = e.to_string();
    assert!(matches!(e, MorphologyError::TooDeep { .. }), "{m}");
    assert!(
        m.contains("test.urdf: line 2") && m.contains("deeper than the maximum of 64"),
        "{m}"
    );
}

#[test]
fn nesting_at_the_maximum_depth_loads() {
    // `robot` > `gazebo` > x > x ...: exactly the maximum depth, inside an element URDF ignores.
    let text = leg(
        "",
        &format!(
            "<gazebo>{}{}</gazebo>",
            "<x>".repeat(MAX_XML_DEPTH - 2),
            "</x>".repeat(MAX_XML_DEPTH - 2)
        ),
    );
    let d = parse(&text).expect("the maximum depth loads");
    assert_eq!(d.joints.len(), 2);
}

#[test]
fn origin_of_1e200_is_refused_naming_the_joint_and_the_field() {
    let m = message(&leg(
        r#"<link name="far"/>"#,
        r#"<joint name="far_joint" type="fixed"><parent link="base"/><child link="far"/><origin xyz="0 1e200 0"/></joint>"#,
    ));
    assert!(
        m.contains("joint \"far_joint\"") && m.contains("origin xyz[1] is 1e200"),
        "{m}"
    );
    assert!(m.contains("beyond the bound of 1e6"), "{m}");
}

#[test]
fn absurd_values_are_refused_naming_the_element_and_the_field() {
    let link =
        |inertial: &str| format!(r#"<link name="odd"><inertial>{inertial}</inertial></link>"#);
    let fixed = r#"<joint name="j" type="fixed"><parent link="base"/><child link="odd"/></joint>"#;
    let inertia = r#"<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>"#;
    let cases = [
        (
            link(&format!(r#"<mass value="2e6"/>{inertia}"#)),
            fixed.to_string(),
            "link \"odd\": mass is 2e6",
        ),
        (
            link(r#"<mass value="1"/><inertia ixx="1e300" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>"#),
            fixed.to_string(),
            "link \"odd\": inertia ixx is 1e300",
        ),
        (
            link(&format!(r#"<origin xyz="0 0 inf"/><mass value="1"/>{inertia}"#)),
            fixed.to_string(),
            "link \"odd\": inertial origin xyz[2] is non-finite (inf)",
        ),
        (
            r#"<link name="odd"/>"#.to_string(),
            r#"<joint name="j" type="revolute"><parent link="base"/><child link="odd"/><axis xyz="0 1e9 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#.to_string(),
            "joint \"j\": axis xyz[1] is 1e9",
        ),
        (
            r#"<link name="odd"/>"#.to_string(),
            r#"<joint name="j" type="revolute"><parent link="base"/><child link="odd"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1e7" velocity="1"/></joint>"#.to_string(),
            "joint \"j\": limit effort is 1e7",
        ),
        (
            r#"<link name="odd"/>"#.to_string(),
            r#"<joint name="j" type="fixed"><parent link="base"/><child link="odd"/><origin rpy="0 -1e300 0"/></joint>"#.to_string(),
            "joint \"j\": origin rpy[1] is -1e300",
        ),
    ];
    for (links, joints, expect) in cases {
        let m = message(&leg(&links, &joints));
        assert!(m.contains(expect), "expected {expect:?} in {m}");
    }
}

#[test]
fn values_at_the_bound_still_load() {
    let text = leg(
        r#"<link name="big"><inertial><mass value="1e6"/><inertia ixx="1e6" ixy="0" ixz="0" iyy="1e6" iyz="0" izz="1e6"/></inertial></link>"#,
        r#"<joint name="j" type="fixed"><parent link="base"/><child link="big"/><origin xyz="-1e6 0 0"/></joint>"#,
    );
    parse(&text).expect("values of magnitude 1e6 are allowed");
}

#[test]
fn nesting_at_the_maximum_depth_inside_every_element_loads_on_a_test_thread() {
    // Test threads have 2 MiB of stack, the least any caller gives: the deepest accepted nesting
    // must parse there wherever it is put (the parser's cost per level depends on the element
    // around it).
    let nest = |levels: usize| format!("{}{}", "<x>".repeat(levels), "</x>".repeat(levels));
    let places = [
        ("<link name=\"base\">", 2),
        ("<inertial>", 3),
        ("<mass value=\"1\"/>", 3),
        ("<joint name=\"hip\" type=\"revolute\">", 2),
        ("<axis xyz=\"0 1 0\"/>", 2),
    ];
    for (after, depth) in places {
        let text =
            leg("", "").replacen(after, &format!("{after}{}", nest(MAX_XML_DEPTH - depth)), 1);
        let r = parse(&text);
        assert!(
            r.is_ok() || !matches!(r, Err(MorphologyError::TooDeep { .. })),
            "{after}"
        );
    }
}

#[test]
fn a_mimic_joint_is_refused_naming_it_and_the_joint_it_follows() {
    let text = leg(
        r#"<link name="toe"><inertial><mass value="0.1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>"#,
        r#"<joint name="toe_joint" type="revolute"><parent link="thigh"/><child link="toe"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="hip" multiplier="0.5"/></joint>"#,
    );
    let e = message(&text);
    assert!(
        e.contains("test.urdf") && e.contains("toe_joint") && e.contains("mimics joint \"hip\""),
        "{e}"
    );
}
