//! The two ways a log names how its schemas and its messages are written.

/// How a schema's text is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SchemaEncoding {
    /// A ROS 1 `.msg` definition with its dependencies appended, each after a line of `=`
    /// and `MSG: pkg/Type` (the `message_definition` of a bag connection, MCAP `ros1msg`).
    Ros1Msg,
    /// A ROS 2 `.msg` definition with its dependencies, in the same layout (MCAP `ros2msg`).
    Ros2Msg,
}

/// How a message's bytes are laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MessageEncoding {
    /// ROS 1 serialisation: little-endian, no padding, `u32` lengths (bags, MCAP `ros1`).
    Ros1,
    /// OMG CDR with its 4-byte encapsulation header, as ROS 2 writes it (MCAP `cdr`).
    Cdr,
}
