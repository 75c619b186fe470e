//! Named input channels and where they live in the graph (paper, Experiments: base gets the IMU,
//! joints their q, dq (and torque), feet their position and velocity).

use mshgnn_graph::NodeType;
use serde::{Deserialize, Serialize};

/// One named physical input channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Channel {
    /// IMU specific force (linear acceleration), base frame: a vector.
    #[serde(rename = "imu_acc")]
    ImuAcc,
    /// IMU angular velocity, base frame: a pseudo-vector.
    #[serde(rename = "imu_omega")]
    ImuOmega,
    /// Joint positions.
    #[serde(rename = "q")]
    JointPos,
    /// Joint velocities.
    #[serde(rename = "dq")]
    JointVel,
    /// Joint torques.
    #[serde(rename = "tau")]
    JointTorque,
    /// Foot positions in the base frame (vectors, one per foot).
    #[serde(rename = "p")]
    FootPos,
    /// Foot velocities in the base frame.
    #[serde(rename = "v")]
    FootVel,
}

/// How a channel transforms under the group (docs/architecture.md's derived representations).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChannelKind {
    /// A base-frame vector: `R_g`.
    BaseVector,
    /// A base-frame pseudo-vector: `det(R_g) R_g`.
    BasePseudoVector,
    /// One scalar per joint: `rho_Q(g)`.
    JointScalar,
    /// One vector per foot: branch permutation with `R_g` on each foot.
    FootVector,
}

impl Channel {
    /// The channel's transformation law.
    pub fn kind(self) -> ChannelKind {
        match self {
            Channel::ImuAcc => ChannelKind::BaseVector,
            Channel::ImuOmega => ChannelKind::BasePseudoVector,
            Channel::JointPos | Channel::JointVel | Channel::JointTorque => {
                ChannelKind::JointScalar
            }
            Channel::FootPos | Channel::FootVel => ChannelKind::FootVector,
        }
    }

    /// The node type that reads the channel.
    pub fn node_type(self) -> NodeType {
        match self.kind() {
            ChannelKind::BaseVector | ChannelKind::BasePseudoVector => NodeType::Base,
            ChannelKind::JointScalar => NodeType::Joint,
            ChannelKind::FootVector => NodeType::Foot,
        }
    }

    /// Name as in configs and data files.
    pub fn name(self) -> &'static str {
        match self {
            Channel::ImuAcc => "imu_acc",
            Channel::ImuOmega => "imu_omega",
            Channel::JointPos => "q",
            Channel::JointVel => "dq",
            Channel::JointTorque => "tau",
            Channel::FootPos => "p",
            Channel::FootVel => "v",
        }
    }

    /// Scalar values each node of its type reads from this channel at one time step.
    pub fn per_node(self) -> usize {
        match self.kind() {
            ChannelKind::JointScalar => 1,
            _ => 3,
        }
    }

    /// Physical columns of this channel at one time step.
    pub fn columns(self, n_joints: usize, n_feet: usize) -> usize {
        match self.kind() {
            ChannelKind::BaseVector | ChannelKind::BasePseudoVector => 3,
            ChannelKind::JointScalar => n_joints,
            ChannelKind::FootVector => 3 * n_feet,
        }
    }
}
