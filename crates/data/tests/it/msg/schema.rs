//! Reading schema text: constants, ROS 2 defaults and bounds, type name forms, name resolution.

use mshgnn_data::msg::{
    ros1, ArrayLen, FieldType, Primitive, Schema, SchemaEncoding, TimeKind, Value,
};

#[test]
fn constants_are_kept_and_not_serialised() {
    let text =
        "uint8 DEBUG=1 # a level\nstring NAME=a # not a comment\nint32 X = -5\nuint8 level\n";
    let s = Schema::parse("p/Log", text, SchemaEncoding::Ros1Msg).unwrap();
    let c = &s.top().constants;
    assert_eq!(c.len(), 3);
    assert_eq!((c[0].name.as_str(), c[0].value.as_str()), ("DEBUG", "1"));
    assert_eq!(c[1].value, "a # not a comment");
    assert_eq!(
        (c[2].name.as_str(), c[2].value.as_str(), c[2].ty),
        ("X", "-5", Primitive::Int32)
    );
    assert_eq!(s.top().fields.len(), 1);
    let v = Value::Struct(vec![("level".into(), Value::U64(2))]);
    assert_eq!(ros1::encode(&s, &v).unwrap(), vec![2]);
}

#[test]
fn ros2_default_values_and_bounds_do_not_change_the_fields() {
    let text = "float64 w 1.0\nstring<=8 label \"a=b\"\nint32[<=3] few\nstring<=4[<=2] tags\nbyte b\nchar c\n";
    let s = Schema::parse("p/msg/D", text, SchemaEncoding::Ros2Msg).unwrap();
    assert_eq!(s.name(), "p/D");
    let f = &s.top().fields;
    let names: Vec<&str> = f.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["w", "label", "few", "tags", "b", "c"]);
    assert_eq!(f[1].ty, FieldType::Primitive(Primitive::String));
    assert_eq!(f[2].array, Some(ArrayLen::Bounded(3)));
    assert_eq!(f[3].array, Some(ArrayLen::Bounded(2)));
    // ROS 2's byte is an octet; ROS 1's is int8.
    assert_eq!(f[4].ty, FieldType::Primitive(Primitive::UInt8));
    let r1 = Schema::parse("p/B", "byte b\nchar c", SchemaEncoding::Ros1Msg).unwrap();
    assert_eq!(r1.top().fields[0].ty, FieldType::Primitive(Primitive::Int8));
    assert_eq!(
        r1.top().fields[1].ty,
        FieldType::Primitive(Primitive::UInt8)
    );
}

#[test]
fn nested_types_resolve_in_the_same_package_first_then_by_full_name() {
    let text = "Leg[4] legs\nother/Leg spare\n\
                ===\nMSG: mine/Leg\nfloat64 q\n\
                ===\nMSG: other/msg/Leg\nuint8 id\n";
    let s = Schema::parse("mine/Robot", text, SchemaEncoding::Ros2Msg).unwrap();
    let f = &s.top().fields;
    let name = |ty: FieldType| match ty {
        FieldType::Nested(id) => s.ty(id).name.clone(),
        FieldType::Primitive(p) => format!("{p:?}"),
    };
    assert_eq!(name(f[0].ty), "mine/Leg");
    assert_eq!(f[0].array, Some(ArrayLen::Fixed(4)));
    assert_eq!(name(f[1].ty), "other/Leg");
}

#[test]
fn a_top_type_named_without_a_package_finds_its_one_dependency_of_a_bare_name() {
    let text = "MotorState[2] m\n===\nMSG: unitree_legged_msgs/MotorState\nfloat32 q\n";
    let s = Schema::parse("LowState", text, SchemaEncoding::Ros1Msg).unwrap();
    assert_eq!(s.types()[1].name, "unitree_legged_msgs/MotorState");
}

#[test]
fn ros1_time_and_duration_are_primitives_and_ros2_stamps_are_built_in() {
    let s = Schema::parse("p/T", "time t\nduration d", SchemaEncoding::Ros1Msg).unwrap();
    assert_eq!(
        s.top().fields[0].ty,
        FieldType::Primitive(Primitive::Time(TimeKind::Ros1Time))
    );
    assert_eq!(
        s.top().fields[1].ty,
        FieldType::Primitive(Primitive::Time(TimeKind::Ros1Duration))
    );
    let s = Schema::parse(
        "p/T",
        "builtin_interfaces/msg/Time t\nbuiltin_interfaces/Duration d\nstd_msgs/Header h",
        SchemaEncoding::Ros2Msg,
    )
    .unwrap();
    assert_eq!(
        s.top().fields[0].ty,
        FieldType::Primitive(Primitive::Time(TimeKind::Ros2Time))
    );
    assert_eq!(
        s.top().fields[1].ty,
        FieldType::Primitive(Primitive::Time(TimeKind::Ros2Duration))
    );
    let FieldType::Nested(h) = s.top().fields[2].ty else {
        panic!("std_msgs/Header is a message");
    };
    let header: Vec<&str> = s.ty(h).fields.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(header, ["stamp", "frame_id"]);
}

#[test]
fn a_builtin_interfaces_time_given_with_other_fields_is_an_ordinary_message() {
    let text = "builtin_interfaces/Time t\n===\nMSG: builtin_interfaces/Time\nint64 nanoseconds\n";
    let s = Schema::parse("p/T", text, SchemaEncoding::Ros2Msg).unwrap();
    assert!(matches!(s.top().fields[0].ty, FieldType::Nested(_)));
}

#[test]
fn min_size_bounds_each_type_from_below() {
    let text = "uint8 a\nfloat64[3] b\nstring c\nint32[] d\nIn e\n===\nMSG: p/In\ntime t\nbool x\n";
    let s = Schema::parse("p/M", text, SchemaEncoding::Ros1Msg).unwrap();
    assert_eq!(s.types()[1].min_size, 9);
    assert_eq!(s.top().min_size, 1 + 24 + 4 + 4 + 9);
}
