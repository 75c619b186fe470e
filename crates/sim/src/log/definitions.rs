//! The message definitions the simulator's logs carry, in the ROS 1 `message_definition` form
//! that `gendeps --cat` prints (the message's own text, then each dependency after a line of 80
//! `=` and `MSG: pkg/Type`), and their ROS 1 MD5 sums computed as genmsg does.
//!
//! The texts are those of ROS common_msgs (`sensor_msgs/JointState.msg`, `sensor_msgs/Imu.msg`,
//! `geometry_msgs/WrenchStamped.msg`, `geometry_msgs/Wrench.msg`, `geometry_msgs/Vector3.msg`,
//! `geometry_msgs/Quaternion.msg`) and std_msgs (`std_msgs/Header.msg`), with their comments
//! shortened; `mshgnn_msgs/FootContact` is the simulator's own type (`/work/sim-topics.md`
//! layout: a header, the foot names and one bool per foot).
//!
//! [`definition_ros2`] gives the ROS 2 texts of the same types (`ros2msg`, the layout MCAP's
//! ROS 2 profile stores): ROS 2's `std_msgs/Header` has no `seq` and stamps with
//! `builtin_interfaces/Time` (`int32 sec`, `uint32 nanosec`), and the type names take `/msg/`
//! (`sensor_msgs/msg/JointState`); the fields are those of ROS 2's common_interfaces, without
//! their comments and default values.

use mshgnn_data::msg::{FieldType, MsgType, Schema};

/// ROS 1 message types: `sensor_msgs/JointState`.
pub const JOINT_STATE: &str = "sensor_msgs/JointState";
/// `sensor_msgs/Imu`.
pub const IMU: &str = "sensor_msgs/Imu";
/// `geometry_msgs/WrenchStamped`.
pub const WRENCH_STAMPED: &str = "geometry_msgs/WrenchStamped";
/// `mshgnn_msgs/FootContact`.
pub const FOOT_CONTACT: &str = "mshgnn_msgs/FootContact";

const SEPARATOR: &str =
    "================================================================================\n";

/// std_msgs/Header.msg (ROS 1).
const HEADER_MSG: &str = "\
# Standard metadata for higher-level stamped data types.
# This is generally used to communicate timestamped data
# in a particular coordinate frame.
#
# sequence ID: consecutively increasing ID
uint32 seq
#Two-integer timestamp that is expressed as:
# * stamp.sec: seconds (stamp_secs) since epoch (in Python the variable is called 'secs')
# * stamp.nsec: nanoseconds since stamp_secs (in Python the variable is called 'nsecs')
# time-handling sugar is provided by the client library
time stamp
#Frame this data is associated with
string frame_id
";

/// sensor_msgs/JointState.msg (ROS common_msgs).
const JOINT_STATE_MSG: &str = "\
# This is a message that holds data to describe the state of a set of torque controlled joints.
#
# The state of each joint (revolute or prismatic) is defined by:
#  * the position of the joint (rad or m),
#  * the velocity of the joint (rad/s or m/s) and
#  * the effort that is applied in the joint (Nm or N).
#
# Each joint is uniquely identified by its name
# The header specifies the time at which the joint states were recorded. All the joint states
# in one message have to be recorded at the same time.
#
# All arrays in this message should have the same size, or be empty.

Header header

string[] name
float64[] position
float64[] velocity
float64[] effort
";

/// sensor_msgs/Imu.msg (ROS common_msgs).
const IMU_MSG: &str = "\
# This is a message to hold data from an IMU (Inertial Measurement Unit)
#
# Accelerations should be in m/s^2 (not in g's), and rotational velocity should be in rad/sec
#
# If the covariance of the measurement is known, it should be filled in (if all you know is the
# variance of each measurement, e.g. from the datasheet, just put those along the diagonal)
# A covariance matrix of all zeros will be interpreted as \"covariance unknown\", and to use the
# data a covariance will have to be assumed or gotten from some other source

Header header

geometry_msgs/Quaternion orientation
float64[9] orientation_covariance # Row major about x, y, z axes

geometry_msgs/Vector3 angular_velocity
float64[9] angular_velocity_covariance # Row major about x, y, z axes

geometry_msgs/Vector3 linear_acceleration
float64[9] linear_acceleration_covariance # Row major x, y z
";

/// geometry_msgs/WrenchStamped.msg (ROS common_msgs).
const WRENCH_STAMPED_MSG: &str = "\
# A wrench with reference coordinate frame and timestamp
Header header
Wrench wrench
";

/// geometry_msgs/Wrench.msg (ROS common_msgs).
const WRENCH_MSG: &str = "\
# This represents force in free space, separated into
# its linear and angular parts.
Vector3  force
Vector3  torque
";

/// geometry_msgs/Vector3.msg (ROS common_msgs).
const VECTOR3_MSG: &str = "\
# This represents a vector in free space.
# It is only meant to represent a direction. Therefore, it does not
# make sense to apply a translation to it (e.g., when applying a
# generic rigid transformation to a Vector3, tf2 will only apply the
# rotation).

float64 x
float64 y
float64 z
";

/// geometry_msgs/Quaternion.msg (ROS common_msgs).
const QUATERNION_MSG: &str = "\
# This represents an orientation in free space in quaternion form.

float64 x
float64 y
float64 z
float64 w
";

/// mshgnn_msgs/FootContact.msg: the simulator's contact flags.
const FOOT_CONTACT_MSG: &str = "\
# Which feet touch the ground, as the simulator's contact solver found them.
std_msgs/Header header
string[] name     # foot link names, robot order
bool[] contact    # 1 when the foot is in contact
";

/// The full `message_definition` of `type_name` (one of this module's four types), with its
/// dependencies in the order `gendeps --cat` prints them (depth first, each once).
pub fn definition(type_name: &str) -> Option<String> {
    let (top, deps): (&str, &[(&str, &str)]) = match type_name {
        JOINT_STATE => (JOINT_STATE_MSG, &[("std_msgs/Header", HEADER_MSG)]),
        IMU => (
            IMU_MSG,
            &[
                ("std_msgs/Header", HEADER_MSG),
                ("geometry_msgs/Quaternion", QUATERNION_MSG),
                ("geometry_msgs/Vector3", VECTOR3_MSG),
            ],
        ),
        WRENCH_STAMPED => (
            WRENCH_STAMPED_MSG,
            &[
                ("std_msgs/Header", HEADER_MSG),
                ("geometry_msgs/Wrench", WRENCH_MSG),
                ("geometry_msgs/Vector3", VECTOR3_MSG),
            ],
        ),
        FOOT_CONTACT => (FOOT_CONTACT_MSG, &[("std_msgs/Header", HEADER_MSG)]),
        _ => return None,
    };
    let mut text = top.to_string();
    for (name, body) in deps {
        text.push_str(SEPARATOR);
        text.push_str("MSG: ");
        text.push_str(name);
        text.push('\n');
        text.push_str(body);
    }
    Some(text)
}

/// ROS 2 std_msgs/msg/Header.msg.
const HEADER_MSG_ROS2: &str = "\
builtin_interfaces/Time stamp
string frame_id
";

/// ROS 2 builtin_interfaces/msg/Time.msg.
const TIME_MSG_ROS2: &str = "\
int32 sec
uint32 nanosec
";

/// The ROS 2 type name of one of this module's (ROS 1) type names: `pkg/msg/Type`.
pub fn ros2_type_name(type_name: &str) -> String {
    match type_name.split_once('/') {
        Some((pkg, ty)) => format!("{pkg}/msg/{ty}"),
        None => type_name.to_string(),
    }
}

/// The full ROS 2 `ros2msg` definition of `type_name` (one of this module's four types, named
/// as in ROS 1): the same fields, ROS 2's header, each dependency once after a line of `=` and
/// `MSG: pkg/Type`.
pub fn definition_ros2(type_name: &str) -> Option<String> {
    let header = [
        ("std_msgs/Header", HEADER_MSG_ROS2),
        ("builtin_interfaces/Time", TIME_MSG_ROS2),
    ];
    let strip = |text: &str| -> String {
        text.lines()
            .map(|l| l.split('#').next().unwrap_or_default().trim_end())
            .filter(|l| !l.is_empty())
            .map(|l| {
                let l = l.split_whitespace().collect::<Vec<_>>().join(" ");
                let l = match l.split_once(' ') {
                    Some(("Header", rest)) => format!("std_msgs/Header {rest}"),
                    Some(("Wrench", rest)) => format!("geometry_msgs/Wrench {rest}"),
                    Some(("Vector3", rest)) => format!("geometry_msgs/Vector3 {rest}"),
                    _ => l,
                };
                l + "\n"
            })
            .collect()
    };
    let (top, deps): (&str, Vec<(&str, &str)>) = match type_name {
        JOINT_STATE => (JOINT_STATE_MSG, header.to_vec()),
        IMU => (
            IMU_MSG,
            [
                &header[..],
                &[
                    ("geometry_msgs/Quaternion", QUATERNION_MSG),
                    ("geometry_msgs/Vector3", VECTOR3_MSG),
                ],
            ]
            .concat(),
        ),
        WRENCH_STAMPED => (
            WRENCH_STAMPED_MSG,
            [
                &header[..],
                &[
                    ("geometry_msgs/Wrench", WRENCH_MSG),
                    ("geometry_msgs/Vector3", VECTOR3_MSG),
                ],
            ]
            .concat(),
        ),
        FOOT_CONTACT => (FOOT_CONTACT_MSG, header.to_vec()),
        _ => return None,
    };
    let mut text = strip(top);
    for (name, body) in deps {
        text.push_str(SEPARATOR);
        text.push_str("MSG: ");
        text.push_str(name);
        text.push('\n');
        text.push_str(&strip(body));
    }
    Some(text)
}

/// The ROS 1 MD5 sum of a schema's top type, as genmsg computes it: the MD5 of the type's
/// "MD5 text" (constants `type NAME=value` first, then each field `type name`, a nested type
/// written as its own MD5 sum without array brackets), lines joined by `\n`.
pub fn md5sum(schema: &Schema) -> String {
    hex(&md5(md5_text(schema, schema.top()).as_bytes()))
}

fn md5_text(schema: &Schema, ty: &MsgType) -> String {
    let mut lines = Vec::new();
    for c in &ty.constants {
        lines.push(format!("{} {}={}", primitive_name(&c.ty), c.name, c.value));
    }
    for f in &ty.fields {
        match f.ty {
            FieldType::Primitive(_) => lines.push(format!("{} {}", f.type_text.trim(), f.name)),
            FieldType::Nested(id) => {
                let sum = hex(&md5(md5_text(schema, schema.ty(id)).as_bytes()));
                lines.push(format!("{sum} {}", f.name));
            }
        }
    }
    lines.join("\n")
}

fn primitive_name(p: &mshgnn_data::msg::Primitive) -> String {
    format!("{p:?}").to_ascii_lowercase()
}

fn hex(bytes: &[u8; 16]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// MD5 (RFC 1321).
fn md5(input: &[u8]) -> [u8; 16] {
    const S: [u32; 64] = [
        7, 12, 17, 22, 7, 12, 17, 22, 7, 12, 17, 22, 7, 12, 17, 22, 5, 9, 14, 20, 5, 9, 14, 20, 5,
        9, 14, 20, 5, 9, 14, 20, 4, 11, 16, 23, 4, 11, 16, 23, 4, 11, 16, 23, 4, 11, 16, 23, 6, 10,
        15, 21, 6, 10, 15, 21, 6, 10, 15, 21, 6, 10, 15, 21,
    ];
    let k: Vec<u32> = (0..64)
        .map(|i| ((i as f64 + 1.0).sin().abs() * 4_294_967_296.0) as u32)
        .collect();
    let mut msg = input.to_vec();
    let bits = (input.len() as u64).wrapping_mul(8);
    msg.push(0x80);
    while msg.len() % 64 != 56 {
        msg.push(0);
    }
    msg.extend_from_slice(&bits.to_le_bytes());
    let mut h: [u32; 4] = [0x6745_2301, 0xefcd_ab89, 0x98ba_dcfe, 0x1032_5476];
    for block in msg.chunks(64) {
        let m: Vec<u32> = block
            .chunks(4)
            .map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]]))
            .collect();
        let [mut a, mut b, mut c, mut d] = h;
        for i in 0..64 {
            let (f, g) = match i / 16 {
                0 => ((b & c) | (!b & d), i),
                1 => ((d & b) | (!d & c), (5 * i + 1) % 16),
                2 => (b ^ c ^ d, (3 * i + 5) % 16),
                _ => (c ^ (b | !d), (7 * i) % 16),
            };
            let f = f.wrapping_add(a).wrapping_add(k[i]).wrapping_add(m[g]);
            a = d;
            d = c;
            c = b;
            b = b.wrapping_add(f.rotate_left(S[i]));
        }
        h[0] = h[0].wrapping_add(a);
        h[1] = h[1].wrapping_add(b);
        h[2] = h[2].wrapping_add(c);
        h[3] = h[3].wrapping_add(d);
    }
    let mut out = [0u8; 16];
    for (i, w) in h.iter().enumerate() {
        out[4 * i..4 * i + 4].copy_from_slice(&w.to_le_bytes());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use mshgnn_data::msg::SchemaEncoding;

    #[test]
    fn md5_matches_rfc_1321_test_suite() {
        assert_eq!(hex(&md5(b"")), "d41d8cd98f00b204e9800998ecf8427e");
        assert_eq!(
            hex(&md5(b"The quick brown fox jumps over the lazy dog")),
            "9e107d9d372bb6826bd81d3542a419d6"
        );
        let long =
            b"12345678901234567890123456789012345678901234567890123456789012345678901234567890";
        assert_eq!(hex(&md5(long)), "57edf4a22be3c955ac49da2e2107b67a");
    }

    #[test]
    fn md5sums_of_the_common_msgs_types_are_those_ros_publishes() {
        for (ty, want) in [
            (JOINT_STATE, "3066dcd76a6cfaef579bd0f34173e9fd"),
            (IMU, "6a62c6daae103f4ff57a132d6f95cec2"),
            (WRENCH_STAMPED, "d78d3cb249ce23087ade7e7d0c40cfa7"),
        ] {
            let schema = Schema::parse(ty, &definition(ty).unwrap(), SchemaEncoding::Ros1Msg)
                .unwrap_or_else(|e| panic!("{ty}: {e}"));
            assert_eq!(md5sum(&schema), want, "{ty}");
        }
        let fc = Schema::parse(
            FOOT_CONTACT,
            &definition(FOOT_CONTACT).unwrap(),
            SchemaEncoding::Ros1Msg,
        )
        .unwrap();
        assert_eq!(fc.top().fields.len(), 3);
    }

    #[test]
    fn the_ros2_definitions_parse_with_a_stamp_header_and_no_seq() {
        for ty in [JOINT_STATE, IMU, WRENCH_STAMPED, FOOT_CONTACT] {
            let text = definition_ros2(ty).unwrap();
            let schema = Schema::parse(&ros2_type_name(ty), &text, SchemaEncoding::Ros2Msg)
                .unwrap_or_else(|e| panic!("{ty}: {e}\n{text}"));
            let p = mshgnn_data::msg::FieldPath::parse("header.stamp").unwrap();
            assert!(
                matches!(
                    schema.resolve(&p),
                    Ok(mshgnn_data::msg::FieldKind::Primitive(
                        mshgnn_data::msg::Primitive::Time(_)
                    ))
                ),
                "{ty}"
            );
            assert!(!text.contains("seq"), "{ty}");
        }
        assert_eq!(ros2_type_name(IMU), "sensor_msgs/msg/Imu");
    }
}
