//! Field paths checked against a schema before any data is read: what they end at, and errors
//! naming the missing field and the fields there are.

use super::defs::*;
use mshgnn_data::msg::{
    ArrayLen, FieldKind, FieldPath, MsgError, Primitive, SchemaEncoding, TimeKind,
};

fn resolve(schema: &mshgnn_data::msg::Schema, path: &str) -> Result<FieldKind, MsgError> {
    schema.resolve(&FieldPath::parse(path).unwrap())
}

#[test]
fn paths_into_standard_messages_end_at_numbers() {
    let imu = imu_ros1();
    assert_eq!(
        resolve(&imu, "orientation.w").unwrap(),
        FieldKind::Primitive(Primitive::Float64)
    );
    assert!(resolve(&imu, "angular_velocity_covariance[8]")
        .unwrap()
        .is_number());
    assert_eq!(
        resolve(&imu, "header.stamp").unwrap(),
        FieldKind::Primitive(Primitive::Time(TimeKind::Ros1Time))
    );
    assert_eq!(
        resolve(&imu_ros2(), "header.stamp").unwrap(),
        FieldKind::Primitive(Primitive::Time(TimeKind::Ros2Time))
    );
    assert!(resolve(&imu, "header.stamp").unwrap().is_number());
    assert!(!resolve(&imu, "header.frame_id").unwrap().is_number());
    assert_eq!(
        resolve(&imu, "orientation").unwrap(),
        FieldKind::Struct {
            type_name: "geometry_msgs/Quaternion".into()
        }
    );
    assert_eq!(
        resolve(&joint_state_ros1(), "position").unwrap(),
        FieldKind::Array {
            len: ArrayLen::Dynamic,
            element: "float64".into()
        }
    );
    assert!(resolve(&joint_state_ros1(), "position[11]")
        .unwrap()
        .is_number());
    assert!(resolve(&wrench_stamped_ros2(), "wrench.force.z")
        .unwrap()
        .is_number());
    let low = low_state(SchemaEncoding::Ros1Msg);
    assert!(resolve(&low, "foot_force[3]").unwrap().is_number());
    assert!(resolve(&low, "motorState[11].tauEst").unwrap().is_number());
}

#[test]
fn missing_field_names_the_field_and_lists_the_fields_there_are() {
    let e = resolve(&joint_state_ros1(), "positon[3]").unwrap_err();
    let m = e.to_string();
    assert!(
        m.contains("field path positon[3]: sensor_msgs/JointState has no field positon"),
        "{m}"
    );
    assert!(
        m.contains("(it has header (Header), name (string[]), position (float64[]), velocity (float64[]), effort (float64[]))"),
        "{m}"
    );
    let e = resolve(&wrench_stamped_ros1(), "wrench.forces.x").unwrap_err();
    assert!(
        e.to_string()
            .contains("wrench has no field forces (it has force (Vector3), torque (Vector3))"),
        "{e}"
    );
    let e = resolve(&low_state(SchemaEncoding::Ros1Msg), "motorState[2].tau").unwrap_err();
    assert!(
        e.to_string().contains("motorState[2] has no field tau"),
        "{e}"
    );
    assert!(e.to_string().contains("tauEst (float32)"), "{e}");
}

#[test]
fn index_past_a_fixed_array_is_an_error_before_reading_data() {
    let e = resolve(&low_state(SchemaEncoding::Ros1Msg), "foot_force[4]").unwrap_err();
    assert!(
        e.to_string()
            .contains("index 4 is past the end of foot_force, which holds exactly 4"),
        "{e}"
    );
}

#[test]
fn paths_that_go_past_a_number_or_skip_an_index_are_errors() {
    let js = joint_state_ros1();
    let e = resolve(&js, "position.x").unwrap_err();
    assert!(
        e.to_string()
            .contains("position is an array: index it (position[0].x)"),
        "{e}"
    );
    let e = resolve(&js, "header[0]").unwrap_err();
    assert!(
        e.to_string()
            .contains("header is a std_msgs/Header message, not an array"),
        "{e}"
    );
    let e = resolve(&js, "header.seq.x").unwrap_err();
    assert!(
        e.to_string()
            .contains("header.seq is a number and has no field x"),
        "{e}"
    );
    let e = resolve(&imu_ros2(), "header.stamp.sec").unwrap_err();
    assert!(e.to_string().contains("header.stamp is a time"), "{e}");
}

#[test]
fn malformed_paths_are_refused_at_parse() {
    for bad in ["a..b", ".a", "a.", "a[", "a[x]", "a]", "[0]", "a b"] {
        let e = FieldPath::parse(bad).unwrap_err();
        assert!(matches!(e, MsgError::PathSyntax { .. }), "{bad}: {e}");
    }
    let p = FieldPath::parse("motorState[3].q").unwrap();
    assert_eq!(p.to_string(), "motorState[3].q");
    assert_eq!(p.segments().len(), 3);
}
