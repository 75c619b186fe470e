//! The few definitions a schema may use without giving them: ROS 1 `Header` (a bare `Header`
//! means `std_msgs/Header`, per the ROS wiki's "msg" page) and ROS 2's `std_msgs/Header`,
//! `builtin_interfaces/Time` and `builtin_interfaces/Duration`, which ROS 2 treats as ordinary
//! nested messages that some writers leave out of the schema text.

use super::encoding::SchemaEncoding;

/// ROS 1 `std_msgs/Header`.
const ROS1_HEADER: &str = "uint32 seq\ntime stamp\nstring frame_id\n";
/// ROS 2 `std_msgs/Header` (no `seq`).
const ROS2_HEADER: &str = "builtin_interfaces/Time stamp\nstring frame_id\n";
/// ROS 2 `builtin_interfaces/Time` and `Duration` (decoded as stamps, see
/// [`TimeKind`](super::TimeKind)).
const ROS2_STAMP: &str = "int32 sec\nuint32 nanosec\n";

/// The definition of a built-in type `name` (full, `pkg/Type`), if it is one.
pub(crate) fn definition(name: &str, encoding: SchemaEncoding) -> Option<&'static str> {
    match (name, encoding) {
        ("std_msgs/Header", SchemaEncoding::Ros1Msg) => Some(ROS1_HEADER),
        ("std_msgs/Header", SchemaEncoding::Ros2Msg) => Some(ROS2_HEADER),
        ("builtin_interfaces/Time" | "builtin_interfaces/Duration", _) => Some(ROS2_STAMP),
        _ => None,
    }
}
