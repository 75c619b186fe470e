//! Message definitions as logs carry them: ROS 1 `message_definition` text (`gendeps --cat`
//! layout, comments kept as the standard files have them) and the ROS 2 `ros2msg` equivalents
//! MCAP writers store.

use mshgnn_data::msg::{Schema, SchemaEncoding};

const SEP: &str =
    "================================================================================";

/// Joins a top definition and its dependencies in the log layout.
pub fn join(top: &str, deps: &[(&str, &str)]) -> String {
    let mut s = top.to_string();
    for (name, text) in deps {
        s.push_str(&format!("\n{SEP}\nMSG: {name}\n{text}"));
    }
    s
}

pub const ROS1_HEADER: &str = "# Standard metadata for higher-level stamped data types.
# sequence ID: consecutively increasing ID
uint32 seq
#Two-integer timestamp that is expressed as:
# * stamp.sec: seconds (stamp_secs) since epoch (in Python the variable is called 'secs')
time stamp
#Frame this data is associated with
string frame_id
";

pub const ROS2_HEADER: &str = "# Standard metadata for higher-level stamped data types.
builtin_interfaces/Time stamp
string frame_id
";

pub const ROS2_TIME: &str = "# This message communicates ROS Time defined here:
int32 sec
uint32 nanosec
";

pub const JOINT_STATE: &str = "# This is a message that holds data to describe the state of a set of torque controlled joints.
Header header

string[] name
float64[] position
float64[] velocity
float64[] effort
";

pub const JOINT_STATE_ROS2: &str = "std_msgs/Header header

string[] name
float64[] position
float64[] velocity
float64[] effort
";

pub const IMU: &str = "# This is a message to hold data from an IMU (Inertial Measurement Unit)
Header header

geometry_msgs/Quaternion orientation
float64[9] orientation_covariance # Row major about x, y, z axes

geometry_msgs/Vector3 angular_velocity
float64[9] angular_velocity_covariance # Row major about x, y, z axes

geometry_msgs/Vector3 linear_acceleration
float64[9] linear_acceleration_covariance # Row major x, y z
";

pub const IMU_ROS2: &str = "std_msgs/Header header

geometry_msgs/Quaternion orientation
float64[9] orientation_covariance # Row major about x, y, z axes

geometry_msgs/Vector3 angular_velocity
float64[9] angular_velocity_covariance

geometry_msgs/Vector3 linear_acceleration
float64[9] linear_acceleration_covariance
";

pub const QUATERNION: &str = "# This represents an orientation in free space in quaternion form.

float64 x
float64 y
float64 z
float64 w
";

/// ROS 2's Quaternion has default values, which do not change the wire format.
pub const QUATERNION_ROS2: &str = "float64 x 0
float64 y 0
float64 z 0
float64 w 1
";

pub const VECTOR3: &str = "# This represents a vector in free space.
float64 x
float64 y
float64 z
";

pub const WRENCH_STAMPED: &str = "# A wrench with reference coordinate frame and timestamp
Header header
Wrench wrench
";

pub const WRENCH_STAMPED_ROS2: &str = "std_msgs/Header header
Wrench wrench
";

pub const WRENCH: &str = "# This represents force in free space, separated into
# its linear and angular parts.
Vector3  force
Vector3  torque
";

/// A Unitree-style low-level state (after `unitree_legged_msgs/LowState`): a nested IMU, twenty
/// motor states and four foot forces.
pub const LOW_STATE: &str = "uint8 levelFlag
uint16 commVersion
uint16 robotID
uint32 SN
uint8 bandWidth
IMU imu
MotorState[20] motorState
float32[4] foot_force
float32[4] foot_force_est
uint32 tick
uint8[40] wirelessRemote
uint32 reserve
uint32 crc
";

pub const UNITREE_IMU: &str = "float32[4] quaternion
float32[3] gyroscope
float32[3] accelerometer
float32[3] rpy
int8 temperature
";

pub const MOTOR_STATE: &str = "uint8 mode           # motor current mode
float32 q            # motor current position (rad)
float32 dq           # motor current speed (rad/s)
float32 ddq
float32 tauEst       # current estimated output torque (N*m)
float32 q_raw
float32 dq_raw
float32 ddq_raw
int8 temperature     # motor temperature
uint32[2] reserve
";

pub fn joint_state_ros1() -> Schema {
    let text = join(JOINT_STATE, &[("std_msgs/Header", ROS1_HEADER)]);
    Schema::parse("sensor_msgs/JointState", &text, SchemaEncoding::Ros1Msg).unwrap()
}

pub fn joint_state_ros2() -> Schema {
    let text = join(
        JOINT_STATE_ROS2,
        &[
            ("std_msgs/Header", ROS2_HEADER),
            ("builtin_interfaces/Time", ROS2_TIME),
        ],
    );
    Schema::parse("sensor_msgs/msg/JointState", &text, SchemaEncoding::Ros2Msg).unwrap()
}

pub fn imu_ros1() -> Schema {
    let text = join(
        IMU,
        &[
            ("std_msgs/Header", ROS1_HEADER),
            ("geometry_msgs/Quaternion", QUATERNION),
            ("geometry_msgs/Vector3", VECTOR3),
        ],
    );
    Schema::parse("sensor_msgs/Imu", &text, SchemaEncoding::Ros1Msg).unwrap()
}

pub fn imu_ros2() -> Schema {
    // `pkg/msg/Type` section names, as some ROS 2 writers give them.
    let text = join(
        IMU_ROS2,
        &[
            ("std_msgs/msg/Header", ROS2_HEADER),
            ("builtin_interfaces/msg/Time", ROS2_TIME),
            ("geometry_msgs/msg/Quaternion", QUATERNION_ROS2),
            ("geometry_msgs/msg/Vector3", VECTOR3),
        ],
    );
    Schema::parse("sensor_msgs/msg/Imu", &text, SchemaEncoding::Ros2Msg).unwrap()
}

pub fn wrench_stamped_ros1() -> Schema {
    let text = join(
        WRENCH_STAMPED,
        &[
            ("std_msgs/Header", ROS1_HEADER),
            ("geometry_msgs/Wrench", WRENCH),
            ("geometry_msgs/Vector3", VECTOR3),
        ],
    );
    Schema::parse(
        "geometry_msgs/WrenchStamped",
        &text,
        SchemaEncoding::Ros1Msg,
    )
    .unwrap()
}

pub fn wrench_stamped_ros2() -> Schema {
    // builtin_interfaces/Time left out: it is built in.
    let text = join(
        WRENCH_STAMPED_ROS2,
        &[
            ("std_msgs/Header", ROS2_HEADER),
            ("geometry_msgs/Wrench", WRENCH),
            ("geometry_msgs/Vector3", VECTOR3),
        ],
    );
    Schema::parse(
        "geometry_msgs/WrenchStamped",
        &text,
        SchemaEncoding::Ros2Msg,
    )
    .unwrap()
}

pub fn low_state(encoding: SchemaEncoding) -> Schema {
    let text = join(
        LOW_STATE,
        &[
            ("unitree_legged_msgs/IMU", UNITREE_IMU),
            ("unitree_legged_msgs/MotorState", MOTOR_STATE),
        ],
    );
    Schema::parse("unitree_legged_msgs/LowState", &text, encoding).unwrap()
}
