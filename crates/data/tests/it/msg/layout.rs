//! Byte layouts computed by hand from the ROS wiki's "roslib/Serialization" page and the CDR
//! rules (XCDR1 alignment from the end of the encapsulation header), for a small message
//! `{uint8 a; float64 b; string c; int32[] d}`.

use mshgnn_data::msg::{cdr, ros1, Schema, SchemaEncoding, Value};

fn small(encoding: SchemaEncoding) -> Schema {
    Schema::parse(
        "test_msgs/Small",
        "uint8 a\nfloat64 b\nstring c\nint32[] d\n",
        encoding,
    )
    .unwrap()
}

fn value() -> Value {
    Value::Struct(vec![
        ("a".into(), Value::U64(7)),
        ("b".into(), Value::F64(1.5)),
        ("c".into(), Value::String("hi".into())),
        (
            "d".into(),
            Value::Array(vec![Value::I64(-1), Value::I64(2)]),
        ),
    ])
}

/// 1.5 as a little-endian f64.
const ONE_AND_A_HALF: [u8; 8] = [0, 0, 0, 0, 0, 0, 0xF8, 0x3F];

#[test]
fn ros1_writes_fields_back_to_back_with_u32_lengths_and_no_padding() {
    let mut want = vec![7u8];
    want.extend_from_slice(&ONE_AND_A_HALF);
    want.extend_from_slice(&[2, 0, 0, 0, b'h', b'i']);
    want.extend_from_slice(&[2, 0, 0, 0, 0xFF, 0xFF, 0xFF, 0xFF, 2, 0, 0, 0]);
    let schema = small(SchemaEncoding::Ros1Msg);
    assert_eq!(ros1::encode(&schema, &value()).unwrap(), want);
    assert_eq!(ros1::decode(&schema, &want).unwrap(), value());
}

fn cdr_le() -> Vec<u8> {
    let mut want = vec![0x00, 0x01, 0x00, 0x00];
    want.push(7); // a at 0
    want.extend_from_slice(&[0; 7]); // padding to 8
    want.extend_from_slice(&ONE_AND_A_HALF); // b at 8..16
    want.extend_from_slice(&[3, 0, 0, 0, b'h', b'i', 0]); // c: length 3 counts the NUL, 16..23
    want.push(0); // padding to 24
    want.extend_from_slice(&[2, 0, 0, 0]); // d's count at 24
    want.extend_from_slice(&[0xFF, 0xFF, 0xFF, 0xFF, 2, 0, 0, 0]);
    want
}

#[test]
fn cdr_pads_a_float64_after_a_uint8_to_eight_bytes() {
    let bytes = cdr::encode(&small(SchemaEncoding::Ros2Msg), &value()).unwrap();
    assert_eq!(&bytes[4..12], &[7, 0, 0, 0, 0, 0, 0, 0]);
    assert_eq!(&bytes[12..20], &ONE_AND_A_HALF);
}

#[test]
fn cdr_counts_the_nul_in_a_string_length_and_aligns_the_next_count_to_four() {
    let schema = small(SchemaEncoding::Ros2Msg);
    assert_eq!(cdr::encode(&schema, &value()).unwrap(), cdr_le());
    assert_eq!(cdr::decode(&schema, &cdr_le()).unwrap(), value());
}

#[test]
fn cdr_reads_a_big_endian_message() {
    let mut be = vec![0x00, 0x00, 0x00, 0x00, 7, 0, 0, 0, 0, 0, 0, 0];
    be.extend_from_slice(&[0x3F, 0xF8, 0, 0, 0, 0, 0, 0]);
    be.extend_from_slice(&[0, 0, 0, 3, b'h', b'i', 0, 0]);
    be.extend_from_slice(&[0, 0, 0, 2, 0xFF, 0xFF, 0xFF, 0xFF, 0, 0, 0, 2]);
    assert_eq!(
        cdr::decode(&small(SchemaEncoding::Ros2Msg), &be).unwrap(),
        value()
    );
}

#[test]
fn cdr_aligns_from_the_end_of_the_header_not_from_the_start_of_the_buffer() {
    // uint16 then float64: b sits 8 bytes past the header (buffer offset 12); counted from the
    // buffer's start it would sit at buffer offset 8, and the message would be 16 bytes long.
    let schema = Schema::parse("t/A", "uint16 a\nfloat64 b", SchemaEncoding::Ros2Msg).unwrap();
    let v = Value::Struct(vec![
        ("a".into(), Value::U64(1)),
        ("b".into(), Value::F64(1.5)),
    ]);
    let bytes = cdr::encode(&schema, &v).unwrap();
    assert_eq!(bytes.len(), 4 + 8 + 8);
    assert_eq!(&bytes[4..12], &[1, 0, 0, 0, 0, 0, 0, 0]);
}

#[test]
fn cdr_writes_an_empty_message_as_one_byte_and_ros1_as_none() {
    let schema = Schema::parse("std_msgs/Empty", "", SchemaEncoding::Ros2Msg).unwrap();
    let v = Value::Struct(vec![]);
    assert_eq!(cdr::encode(&schema, &v).unwrap(), vec![0, 1, 0, 0, 0]);
    assert_eq!(ros1::encode(&schema, &v).unwrap(), Vec::<u8>::new());
    assert_eq!(cdr::decode(&schema, &[0, 1, 0, 0, 0]).unwrap(), v);
}

#[test]
fn cdr_accepts_up_to_three_bytes_of_final_padding() {
    let schema = Schema::parse("t/B", "uint8 a", SchemaEncoding::Ros2Msg).unwrap();
    let v = Value::Struct(vec![("a".into(), Value::U64(9))]);
    assert_eq!(cdr::decode(&schema, &[0, 1, 0, 0, 9, 0, 0, 0]).unwrap(), v);
    let e = cdr::decode(&schema, &[0, 1, 0, 0, 9, 0, 0, 0, 0]).unwrap_err();
    assert!(e.to_string().contains("4 bytes are left"), "{e}");
}

#[test]
fn ros2_stamp_is_two_four_byte_members_in_cdr() {
    let schema = Schema::parse(
        "t/S",
        "uint8 a\nbuiltin_interfaces/Time t",
        SchemaEncoding::Ros2Msg,
    )
    .unwrap();
    let v = Value::Struct(vec![
        ("a".into(), Value::U64(1)),
        ("t".into(), Value::Time { sec: -3, nsec: 5 }),
    ]);
    let bytes = cdr::encode(&schema, &v).unwrap();
    assert_eq!(
        bytes,
        vec![0, 1, 0, 0, 1, 0, 0, 0, 0xFD, 0xFF, 0xFF, 0xFF, 5, 0, 0, 0]
    );
}
