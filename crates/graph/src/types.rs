//! The graph's vocabulary: node types and aggregation kinds.

use serde::{Deserialize, Serialize};
use std::fmt;

/// The three node types of a morphology-informed graph (MI-HGNN): base, joint, foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NodeType {
    /// A base (trunk) node; MS-HGNN has one per group element.
    Base,
    /// An actuated degree of freedom of one branch instance.
    Joint,
    /// The end frame of one branch instance.
    Foot,
}

impl NodeType {
    /// All node types, in the order used for per-type arrays (`[base, joint, foot]`).
    pub const ALL: [NodeType; 3] = [NodeType::Base, NodeType::Joint, NodeType::Foot];

    /// Position of this type in per-type arrays.
    pub fn index(self) -> usize {
        match self {
            NodeType::Base => 0,
            NodeType::Joint => 1,
            NodeType::Foot => 2,
        }
    }

    /// Lower-case name, as used in edge-type names and JSON.
    pub fn name(self) -> &'static str {
        match self {
            NodeType::Base => "base",
            NodeType::Joint => "joint",
            NodeType::Foot => "foot",
        }
    }
}

impl fmt::Display for NodeType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How an edge type combines the messages arriving at one node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Aggregation {
    /// Sum of the neighbours' features (kinematic edges, as the reference).
    Add,
    /// Mean of the neighbours' features (Cayley edges, as the reference).
    Mean,
}

impl Aggregation {
    /// Lower-case name, as used in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Aggregation::Add => "add",
            Aggregation::Mean => "mean",
        }
    }
}
