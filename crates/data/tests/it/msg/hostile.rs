//! Hostile bytes and schemas end in errors naming the message type and the field where reading
//! stopped, without allocating what a corrupt count asks for.

use super::defs::*;
use super::sample;
use mshgnn_data::msg::{cdr, ros1, MsgError, Schema, SchemaEncoding, MAX_DEPTH};

#[test]
fn ros1_truncated_message_is_an_error_naming_the_field_at_every_cut() {
    let schema = imu_ros1();
    let bytes = ros1::encode(&schema, &sample(&schema, 1)).unwrap();
    for cut in 0..bytes.len() {
        let e = ros1::decode(&schema, &bytes[..cut]).unwrap_err();
        let m = e.to_string();
        assert!(
            m.starts_with("message type sensor_msgs/Imu: field "),
            "cut {cut}: {m}"
        );
        assert!(
            matches!(e, MsgError::Decode { offset, .. } if offset <= cut),
            "{m}"
        );
    }
    let e = ros1::decode(&schema, &bytes[..bytes.len() - 3]).unwrap_err();
    assert!(
        e.to_string().contains(
            "field linear_acceleration_covariance: 9 elements need at least 72 bytes, 69 left"
        ),
        "{e}"
    );
}

#[test]
fn cdr_truncated_message_is_an_error_at_every_cut() {
    let schema = low_state(SchemaEncoding::Ros2Msg);
    let bytes = cdr::encode(&schema, &sample(&schema, 2)).unwrap();
    for cut in 0..bytes.len() - 3 {
        let e = cdr::decode(&schema, &bytes[..cut]).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("message type unitree_legged_msgs/LowState: "),
            "{e}"
        );
    }
}

#[test]
fn ros1_huge_array_count_in_a_short_message_is_an_error_not_an_allocation() {
    let schema = joint_state_ros1();
    // Header (seq, stamp, empty frame_id), then `name` claims 0xFFFF_FFFF strings.
    let mut bytes = vec![0u8; 4 + 8 + 4];
    bytes.extend_from_slice(&u32::MAX.to_le_bytes());
    bytes.extend_from_slice(&[0; 4]);
    let e = ros1::decode(&schema, &bytes).unwrap_err();
    let m = e.to_string();
    assert!(m.contains("sensor_msgs/JointState: field name:"), "{m}");
    assert!(m.contains("4294967295 elements need at least"), "{m}");
}

#[test]
fn ros1_huge_string_length_is_an_error_naming_the_string() {
    let schema = joint_state_ros1();
    let mut bytes = vec![0u8; 12];
    bytes.extend_from_slice(&4_000_000_000u32.to_le_bytes());
    let e = ros1::decode(&schema, &bytes).unwrap_err();
    assert!(
        e.to_string()
            .contains("field header.frame_id: a string of 4000000000 bytes"),
        "{e}"
    );
}

#[test]
fn cdr_huge_sequence_count_is_an_error_naming_the_sequence() {
    let schema = Schema::parse("t/Big", "float64[] data", SchemaEncoding::Ros2Msg).unwrap();
    let mut bytes = vec![0, 1, 0, 0];
    bytes.extend_from_slice(&4_000_000_000u32.to_le_bytes());
    bytes.extend_from_slice(&[0; 12]);
    let e = cdr::decode(&schema, &bytes).unwrap_err();
    assert!(
        e.to_string()
            .contains("t/Big: field data: 4000000000 elements need at least 32000000000 bytes"),
        "{e}"
    );
}

#[test]
fn huge_fixed_array_in_the_schema_is_refused_when_the_bytes_cannot_hold_it() {
    let schema = Schema::parse("t/F", "uint8[4000000000] x", SchemaEncoding::Ros1Msg).unwrap();
    let e = ros1::decode(&schema, &[0; 16]).unwrap_err();
    assert!(
        e.to_string().contains("field x: 4000000000 elements"),
        "{e}"
    );
}

#[test]
fn counts_of_empty_messages_are_bounded_by_the_bytes_left() {
    let schema = Schema::parse(
        "t/E",
        "Empty[] many\n===\nMSG: t/Empty\n",
        SchemaEncoding::Ros1Msg,
    )
    .unwrap();
    let e = ros1::decode(&schema, &u32::MAX.to_le_bytes()).unwrap_err();
    assert!(e.to_string().contains("field many"), "{e}");
}

#[test]
fn bytes_left_after_the_last_field_are_an_error_in_ros1() {
    let schema = Schema::parse("t/One", "uint8 a", SchemaEncoding::Ros1Msg).unwrap();
    let e = ros1::decode(&schema, &[1, 2]).unwrap_err();
    assert!(
        e.to_string()
            .contains("1 bytes are left after the last field"),
        "{e}"
    );
}

#[test]
fn cdr_header_that_is_not_plain_cdr_is_named() {
    let schema = Schema::parse("t/One", "uint8 a", SchemaEncoding::Ros2Msg).unwrap();
    let e = cdr::decode(&schema, &[0, 7, 0, 0, 1]).unwrap_err();
    assert!(
        e.to_string().contains("encapsulation header 0x00 0x07"),
        "{e}"
    );
    let e = cdr::decode(&schema, &[0, 1]).unwrap_err();
    assert!(
        e.to_string()
            .contains("shorter than the 4-byte CDR encapsulation header"),
        "{e}"
    );
}

#[test]
fn unknown_field_type_names_the_type_and_the_field() {
    let text = join(
        "Header header\nFootContact[4] contacts\n",
        &[("std_msgs/Header", ROS1_HEADER)],
    );
    let e = Schema::parse("quad_msgs/GRFArray", &text, SchemaEncoding::Ros1Msg).unwrap_err();
    let m = e.to_string();
    assert!(
        m.contains("message type quad_msgs/GRFArray: field quad_msgs/GRFArray.contacts has type FootContact[4]"),
        "{m}"
    );
    assert!(
        m.contains("it defines quad_msgs/GRFArray, std_msgs/Header"),
        "{m}"
    );
}

#[test]
fn unknown_type_in_a_dependency_names_the_dependency_field() {
    let text = join(
        "Leg[4] legs\n",
        &[("anymal_msgs/Leg", "float64 q\nJointThing j\n")],
    );
    let e = Schema::parse("anymal_msgs/State", &text, SchemaEncoding::Ros1Msg).unwrap_err();
    assert!(
        e.to_string()
            .contains("field anymal_msgs/Leg.j has type JointThing"),
        "{e}"
    );
}

#[test]
fn recursive_definition_is_refused_at_parse() {
    let text = join("B b\n", &[("pkg/B", "A[] children\n"), ("pkg/A", "B b\n")]);
    let e = Schema::parse("pkg/A", &text, SchemaEncoding::Ros1Msg).unwrap_err();
    let m = e.to_string();
    assert!(m.contains("pkg/A.b -> pkg/B.children -> pkg/A"), "{m}");
    assert!(m.contains("contains itself"), "{m}");
}

#[test]
fn self_containing_type_is_refused_at_parse() {
    let e = Schema::parse(
        "pkg/Node",
        "float64 x\nNode[] next\n",
        SchemaEncoding::Ros2Msg,
    )
    .unwrap_err();
    assert!(e.to_string().contains("pkg/Node.next -> pkg/Node"), "{e}");
}

#[test]
fn nesting_deeper_than_the_bound_is_refused_at_parse() {
    let mut deps = Vec::new();
    for i in 0..MAX_DEPTH + 2 {
        deps.push((format!("p/T{i}"), format!("T{} next\n", i + 1)));
    }
    deps.push((format!("p/T{}", MAX_DEPTH + 2), "uint8 end\n".to_string()));
    let deps: Vec<(&str, &str)> = deps.iter().map(|(a, b)| (a.as_str(), b.as_str())).collect();
    let text = join("T0 first\n", &deps);
    let e = Schema::parse("p/Top", &text, SchemaEncoding::Ros1Msg).unwrap_err();
    assert!(
        e.to_string()
            .contains(&format!("deeper than {MAX_DEPTH} levels")),
        "{e}"
    );
}

#[test]
fn schema_syntax_errors_name_the_type_and_the_line() {
    let e = Schema::parse("p/T", "float64\n", SchemaEncoding::Ros1Msg).unwrap_err();
    assert!(
        e.to_string()
            .contains("message type p/T: schema line 1 (\"float64\")"),
        "{e}"
    );
    let e = Schema::parse("p/T", "float64[x] a\n", SchemaEncoding::Ros1Msg).unwrap_err();
    assert!(e.to_string().contains("bad length"), "{e}");
    let e = Schema::parse(
        "p/T",
        "uint8 a\n=====\nnot a header\n",
        SchemaEncoding::Ros1Msg,
    )
    .unwrap_err();
    assert!(e.to_string().contains("'MSG: pkg/Type'"), "{e}");
    let e = Schema::parse("p/T", "uint8 a\nuint8 a\n", SchemaEncoding::Ros1Msg).unwrap_err();
    assert!(
        e.to_string()
            .contains("field p/T.a: two fields of this name"),
        "{e}"
    );
    let e = Schema::parse("p/T", "float64[2][3] m\n", SchemaEncoding::Ros1Msg).unwrap_err();
    assert!(e.to_string().contains("arrays of arrays"), "{e}");
}

#[test]
fn value_that_does_not_fit_the_schema_is_an_encode_error_naming_the_field() {
    let schema = joint_state_ros1();
    let mut v = sample(&schema, 0);
    if let mshgnn_data::msg::Value::Struct(f) = &mut v {
        f.retain(|(n, _)| n != "effort");
    }
    let e = ros1::encode(&schema, &v).unwrap_err();
    assert!(
        e.to_string()
            .contains("field effort: missing from the value"),
        "{e}"
    );
}

#[test]
fn value_with_a_field_the_type_lacks_is_an_encode_error() {
    let schema = Schema::parse("t/One", "uint8 a", SchemaEncoding::Ros1Msg).unwrap();
    let v = mshgnn_data::msg::Value::Struct(vec![
        ("a".into(), mshgnn_data::msg::Value::U64(1)),
        ("b".into(), mshgnn_data::msg::Value::U64(2)),
    ]);
    let e = ros1::encode(&schema, &v).unwrap_err();
    assert!(
        e.to_string()
            .contains("the value has a field b that t/One does not"),
        "{e}"
    );
}
