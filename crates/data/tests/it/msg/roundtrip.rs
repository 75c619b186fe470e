//! encode -> decode gives the value back, for the standard messages the importer reads and a
//! vendor message, in both wire formats, with their ROS 1 and ROS 2 definitions.

use super::defs::*;
use super::sample;
use mshgnn_data::msg::{self, cdr, ros1, MessageEncoding, Schema, SchemaEncoding, Value};

fn round_trips(schema: &Schema) {
    for encoding in [MessageEncoding::Ros1, MessageEncoding::Cdr] {
        for seed in 0..20 {
            let value = sample(schema, seed);
            let bytes = msg::encode(schema, encoding, &value).unwrap();
            let back = msg::decode(schema, encoding, &bytes)
                .unwrap_or_else(|e| panic!("{} {encoding:?} seed {seed}: {e}", schema.name()));
            assert_eq!(back, value, "{} {encoding:?} seed {seed}", schema.name());
        }
    }
}

#[test]
fn joint_state_round_trips_with_its_ros1_and_ros2_definitions() {
    round_trips(&joint_state_ros1());
    round_trips(&joint_state_ros2());
}

#[test]
fn imu_round_trips_with_its_ros1_and_ros2_definitions() {
    round_trips(&imu_ros1());
    round_trips(&imu_ros2());
}

#[test]
fn wrench_stamped_round_trips_with_its_ros1_and_ros2_definitions() {
    round_trips(&wrench_stamped_ros1());
    round_trips(&wrench_stamped_ros2());
}

#[test]
fn unitree_low_state_round_trips_with_no_code_for_its_type() {
    round_trips(&low_state(SchemaEncoding::Ros1Msg));
    round_trips(&low_state(SchemaEncoding::Ros2Msg));
}

fn joint_state_value(stamp_fields: bool) -> Value {
    let header = if stamp_fields {
        vec![
            ("seq".to_string(), Value::U64(7)),
            (
                "stamp".to_string(),
                Value::Time {
                    sec: 12,
                    nsec: 500_000_000,
                },
            ),
            ("frame_id".to_string(), Value::String("base".into())),
        ]
    } else {
        vec![
            (
                "stamp".to_string(),
                Value::Time {
                    sec: 12,
                    nsec: 500_000_000,
                },
            ),
            ("frame_id".to_string(), Value::String("base".into())),
        ]
    };
    let names = ["FL_hip", "FL_thigh", "FL_calf", "FR_hip"];
    Value::Struct(vec![
        ("header".into(), Value::Struct(header)),
        (
            "name".into(),
            Value::Array(names.iter().map(|n| Value::String(n.to_string())).collect()),
        ),
        (
            "position".into(),
            Value::Array((0..4).map(|i| Value::F64(0.25 * f64::from(i))).collect()),
        ),
        ("velocity".into(), Value::Array(vec![])),
        (
            "effort".into(),
            Value::Array((0..4).map(|i| Value::F64(-f64::from(i))).collect()),
        ),
    ])
}

#[test]
fn joint_state_reads_by_field_path_the_same_from_a_bag_and_from_cdr() {
    let v1 = ros1::decode(
        &joint_state_ros1(),
        &ros1::encode(&joint_state_ros1(), &joint_state_value(true)).unwrap(),
    )
    .unwrap();
    let v2 = cdr::decode(
        &joint_state_ros2(),
        &cdr::encode(&joint_state_ros2(), &joint_state_value(false)).unwrap(),
    )
    .unwrap();
    for v in [&v1, &v2] {
        assert_eq!(v.get("position[3]").and_then(Value::as_f64), Some(0.75));
        assert_eq!(v.get("effort[2]").and_then(Value::as_f64), Some(-2.0));
        assert_eq!(v.get("header.stamp").and_then(Value::as_f64), Some(12.5));
        assert_eq!(
            v.get("header.stamp").and_then(Value::as_nanos),
            Some(12_500_000_000)
        );
        assert_eq!(v.get("name[1]").and_then(Value::as_str), Some("FL_thigh"));
        assert_eq!(v.get("position[4]"), None);
        assert_eq!(
            v.get("velocity").and_then(Value::as_array).map(<[_]>::len),
            Some(0)
        );
    }
    assert_eq!(v1.get("header.seq").and_then(Value::as_f64), Some(7.0));
}

#[test]
fn unitree_foot_force_and_motor_state_read_by_index() {
    let schema = low_state(SchemaEncoding::Ros1Msg);
    let mut value = sample(&schema, 3);
    if let Value::Struct(fields) = &mut value {
        for (name, v) in fields.iter_mut() {
            if name == "foot_force" {
                *v = Value::Array(vec![
                    Value::F64(10.0),
                    Value::F64(20.5),
                    Value::F64(30.25),
                    Value::F64(0.0),
                ]);
            }
        }
    }
    let back = ros1::decode(&schema, &ros1::encode(&schema, &value).unwrap()).unwrap();
    assert_eq!(
        back.get("foot_force[2]").and_then(Value::as_f64),
        Some(30.25)
    );
    assert_eq!(back.get("motorState[19].q"), value.get("motorState[19].q"),);
    assert!(back.get("motorState[19].q").is_some());
    assert!(back.get("motorState[20]").is_none());
    assert_eq!(
        back.get("imu.quaternion[0]").and_then(Value::as_f64),
        value.get("imu.quaternion[0]").and_then(Value::as_f64),
    );
}

#[test]
fn ros1_wire_size_of_a_unitree_low_state_is_the_sum_of_its_fields() {
    let schema = low_state(SchemaEncoding::Ros1Msg);
    let bytes = ros1::encode(&schema, &sample(&schema, 0)).unwrap();
    let imu = 4 * 4 + 3 * 4 * 3 + 1;
    let motor = 1 + 7 * 4 + 1 + 2 * 4;
    let expected = 1 + 2 + 2 + 4 + 1 + imu + 20 * motor + 4 * 4 * 2 + 4 + 40 + 4 + 4;
    assert_eq!(bytes.len(), expected);
}

#[test]
fn ros1_negative_duration_normalises_to_a_nonnegative_nanosecond_part() {
    let schema = Schema::parse("test/D", "duration d", SchemaEncoding::Ros1Msg).unwrap();
    let mut bytes = (-1i32).to_le_bytes().to_vec();
    bytes.extend_from_slice(&(-250_000_000i32).to_le_bytes());
    let v = ros1::decode(&schema, &bytes).unwrap();
    assert_eq!(
        v.get("d"),
        Some(&Value::Time {
            sec: -2,
            nsec: 750_000_000
        })
    );
    assert_eq!(v.get("d").and_then(Value::as_f64), Some(-1.25));
}

#[test]
fn ros2_stamp_reads_the_same_whether_the_schema_gives_builtin_interfaces_time_or_not() {
    let given = joint_state_ros2();
    let text = msg_text_without_time();
    let built_in =
        Schema::parse("sensor_msgs/msg/JointState", &text, SchemaEncoding::Ros2Msg).unwrap();
    let value = joint_state_value(false);
    let a = cdr::encode(&given, &value).unwrap();
    let b = cdr::encode(&built_in, &value).unwrap();
    assert_eq!(a, b);
    assert_eq!(cdr::decode(&built_in, &a).unwrap(), value);
}

fn msg_text_without_time() -> String {
    join(JOINT_STATE_ROS2, &[("std_msgs/Header", ROS2_HEADER)])
}

#[test]
fn ros1_bare_header_means_std_msgs_header_even_when_the_text_leaves_it_out() {
    let schema = Schema::parse(
        "sensor_msgs/JointState",
        JOINT_STATE,
        SchemaEncoding::Ros1Msg,
    )
    .unwrap();
    let value = joint_state_value(true);
    assert_eq!(
        ros1::encode(&schema, &value).unwrap(),
        ros1::encode(&joint_state_ros1(), &value).unwrap()
    );
}
