//! Names and units of a model's inputs (one time step's columns) and of its physical outputs.

use crate::hgnn::encoder::InputLayout;
use crate::spec::{ModelSpec, Task};
use crate::ChannelKind;
use serde::Serialize;

/// The unit of an output column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Unit {
    /// A probability in `[0, 1]`.
    #[serde(rename = "probability")]
    Probability,
    /// 0 or 1.
    #[serde(rename = "state")]
    State,
    /// Newton.
    #[serde(rename = "N")]
    Newton,
    /// Linear momentum, kg m/s.
    #[serde(rename = "kg m/s")]
    LinearMomentum,
    /// Angular momentum, kg m^2/s.
    #[serde(rename = "kg m^2/s")]
    AngularMomentum,
}

impl Unit {
    /// The unit as written in files and metadata.
    pub fn symbol(self) -> &'static str {
        match self {
            Self::Probability => "probability",
            Self::State => "state",
            Self::Newton => "N",
            Self::LinearMomentum => "kg m/s",
            Self::AngularMomentum => "kg m^2/s",
        }
    }
}

/// One number of a physical prediction.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct OutputColumn {
    /// `FL_foot.contact_prob`, `FL_foot.force_z`, `momentum.lin_x`, ...
    pub name: String,
    /// Its unit.
    pub unit: Unit,
    /// The frame a vector component is in, where it has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frame: Option<&'static str>,
}

const XYZ: [&str; 3] = ["x", "y", "z"];

/// The physical output columns of `spec`'s task on a robot with `feet` (names in robot foot
/// order).
///
/// - contact: per foot the probability of contact and the state (1 in contact), as the paper's
///   per-leg F1 and state accuracy read them;
/// - GRF: per foot the force in N; the 3-D head in the base frame (the frame the group's `R_g`
///   act in), the 1-D head the vertical component as recorded, in the world frame
///   (docs/reference.md, data formats);
/// - momentum: the centroidal linear then angular momentum, base frame (paper, Experiments).
pub fn output_columns(spec: &ModelSpec, feet: &[&str]) -> Vec<OutputColumn> {
    let col = |name: String, unit, frame| OutputColumn { name, unit, frame };
    match spec.task {
        Task::Contact => feet
            .iter()
            .flat_map(|f| {
                [
                    col(format!("{f}.contact_prob"), Unit::Probability, None),
                    col(format!("{f}.contact"), Unit::State, None),
                ]
            })
            .collect(),
        Task::Grf if spec.grf_dims == 1 => feet
            .iter()
            .map(|f| col(format!("{f}.force_z"), Unit::Newton, Some("world")))
            .collect(),
        Task::Grf => feet
            .iter()
            .flat_map(|f| XYZ.map(|a| col(format!("{f}.force_{a}"), Unit::Newton, Some("base"))))
            .collect(),
        Task::Com => XYZ
            .map(|a| {
                col(
                    format!("momentum.lin_{a}"),
                    Unit::LinearMomentum,
                    Some("base"),
                )
            })
            .into_iter()
            .chain(XYZ.map(|a| {
                col(
                    format!("momentum.ang_{a}"),
                    Unit::AngularMomentum,
                    Some("base"),
                )
            }))
            .collect(),
    }
}

/// The names of one time step's columns of `layout`, in column order: `imu_acc.x`,
/// `q.FL_hip_joint`, `p.FL_foot.x`, ...
pub fn input_columns(layout: &InputLayout, joints: &[&str], feet: &[&str]) -> Vec<String> {
    let mut names = Vec::with_capacity(layout.width);
    for (channel, _) in &layout.channels {
        let c = channel.name();
        match channel.kind() {
            ChannelKind::BaseVector | ChannelKind::BasePseudoVector => {
                names.extend(XYZ.map(|a| format!("{c}.{a}")));
            }
            ChannelKind::JointScalar => names.extend(joints.iter().map(|j| format!("{c}.{j}"))),
            ChannelKind::FootVector => {
                for f in feet {
                    names.extend(XYZ.map(|a| format!("{c}.{f}.{a}")));
                }
            }
        }
    }
    names
}
