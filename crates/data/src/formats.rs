//! The data formats and, for each raw format, the ONE table that maps its arrays and columns onto
//! store channels and robot names. Readers follow these tables; nothing else knows a column order.
//!
//! Columns are reordered onto the robot by NAME: data leg `L`, per-leg joint `k` is the robot joint
//! named `{L}_{joint_suffixes[k]}`, data leg `L`'s foot is the robot foot named `{L}_{foot_suffix}`.

use super::error::DataError;
use mshgnn_morphology::Robot;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::PathBuf;

/// A data format: what a command line names and a store's manifest records ([`Format::name`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Format {
    /// Mini-Cheetah contact detection (real robot, 1000 Hz `.mat` sequences).
    UmichContact,
    /// A1 ground reaction forces (Quad-SDK/Gazebo, 500 Hz `.mat` sequences).
    QuadsdkGrf,
    /// Centroidal momentum generated from any robot's description (the paper's Solo set is this
    /// format on Solo). `solo-com`, its earlier name, is still read, so existing configs, stores
    /// and run folders keep working.
    #[serde(alias = "solo-com")]
    GeneratedCom,
}

impl Format {
    /// Every format, in the order a command line lists them.
    pub const ALL: [Format; 3] = [
        Format::UmichContact,
        Format::QuadsdkGrf,
        Format::GeneratedCom,
    ];

    /// One line on what the format holds (for a command line's help).
    pub fn description(self) -> &'static str {
        match self {
            Format::UmichContact => {
                "Mini-Cheetah contact detection (real robot, 1000 Hz `.mat` sequences)"
            }
            Format::QuadsdkGrf => {
                "A1 ground reaction forces (Quad-SDK/Gazebo, 500 Hz `.mat` sequences)"
            }
            Format::GeneratedCom => {
                "centroidal momentum generated from a robot description (any robot; the paper's Solo set on solo)"
            }
        }
    }

    /// The name used on the command line and in manifests.
    pub fn name(self) -> &'static str {
        match self {
            Format::UmichContact => "umich-contact",
            Format::QuadsdkGrf => "quadsdk-grf",
            Format::GeneratedCom => "generated-com",
        }
    }

    /// The table of a `.mat` format (`None` for the generated `generated-com`).
    pub fn layout(self) -> Option<&'static MatLayout> {
        match self {
            Format::UmichContact => Some(&UMICH_CONTACT),
            Format::QuadsdkGrf => Some(&QUADSDK_GRF),
            Format::GeneratedCom => None,
        }
    }

    /// The task its targets serve.
    pub fn target_kind(self) -> TargetKind {
        match self {
            Format::UmichContact => TargetKind::Contact,
            Format::QuadsdkGrf => TargetKind::Grf,
            Format::GeneratedCom => TargetKind::Com,
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Format {
    type Err = DataError;
    fn from_str(s: &str) -> Result<Self, DataError> {
        Format::ALL
            .into_iter()
            .find(|f| f.name() == s || (*f == Format::GeneratedCom && s == OLD_GENERATED_COM))
            .ok_or_else(|| DataError::Invalid {
                what: format!("format \"{s}\""),
                problem: "unknown (formats: umich-contact, quadsdk-grf, generated-com)".into(),
            })
    }
}

/// The earlier name of [`Format::GeneratedCom`], still accepted on the command line and in
/// manifests.
pub const OLD_GENERATED_COM: &str = "solo-com";

/// What a store's targets are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TargetKind {
    /// Per-foot contact state 0/1, robot foot order.
    Contact,
    /// Per-foot 3-D ground reaction force, base frame, x, y, z per foot in robot foot order.
    Grf,
    /// Centroidal momentum: linear (kg m/s) then angular (kg m^2/s).
    Com,
}

impl TargetKind {
    /// The name used in manifests: `contact`, `grf` or `com`.
    pub fn name(self) -> &'static str {
        match self {
            TargetKind::Contact => "contact",
            TargetKind::Grf => "grf",
            TargetKind::Com => "com",
        }
    }
}

impl fmt::Display for TargetKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How an array's columns are laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Columns {
    /// A base-frame 3-vector: x, y, z.
    Base3,
    /// One column per joint, leg-major in the table's leg order, joints in `joint_suffixes` order.
    PerJoint,
    /// A 3-vector per foot, foot-major x, y, z, in the table's leg order.
    PerFoot3,
    /// One column per foot, in the table's leg order.
    PerFoot,
    /// A fixed number of columns with no per-leg structure.
    Fixed(usize),
}

/// What an array becomes in the store.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Role {
    /// An input channel of this name (`imu_acc`, `imu_omega`, `q`, `dq`, `tau`, `p`, `v`).
    Input(&'static str),
    /// The contact target (per-foot 0/1).
    ContactTarget,
    /// The force target, given in the world frame: the 3-D targets are it rotated into the base
    /// frame with the inverse of the base orientation (where the symmetry group's `R_g` act on a
    /// per-foot vector), and its z component as recorded, not rotated, is the vertical label (the
    /// reference's 1-D label, `F[..., [2, 5, 8, 11]]`); see `docs/reference.md#data-formats`.
    WorldForceTarget,
    /// The base orientation quaternion `(x, y, z, w)`, base to world.
    Orientation,
    /// Checked (shape, rows, finite) but not stored.
    Unused,
}

/// One array of a `.mat` format.
#[derive(Debug, Clone, Copy)]
pub struct ArraySpec {
    /// The array's name in the file.
    pub key: &'static str,
    /// Its column layout.
    pub columns: Columns,
    /// What it becomes.
    pub role: Role,
    /// Whether a file may lack it; a store of files without it has no channel for it.
    pub optional: bool,
}

impl ArraySpec {
    /// An array every file of the format holds.
    pub const fn required(key: &'static str, columns: Columns, role: Role) -> Self {
        Self {
            key,
            columns,
            role,
            optional: false,
        }
    }
}

/// The table of one `.mat` format.
#[derive(Debug, Clone, Copy)]
pub struct MatLayout {
    /// The format.
    pub format: Format,
    /// The robot used when none is named.
    pub default_robot: &'static str,
    /// Sample rate of the recordings.
    pub rate_hz: f64,
    /// The data's leg order, as robot (URDF) name prefixes.
    pub legs: &'static [&'static str],
    /// Per-leg joint name suffixes, in the data's per-leg column order (abduction, hip, knee).
    pub joint_suffixes: &'static [&'static str],
    /// Foot link name suffix.
    pub foot_suffix: &'static str,
    /// The arrays, in the order they are read; the first one is the row-count reference.
    pub arrays: &'static [ArraySpec],
}

/// Store channel order: base (imu_acc, imu_omega), joints (q, dq, tau), feet (p, v).
pub const CHANNEL_ORDER: [&str; 7] = ["imu_acc", "imu_omega", "q", "dq", "tau", "p", "v"];

/// Mini-Cheetah contact data (the real-robot contact-detection set of the paper's experiments): legs FR, FL, RR, RL; per leg abduction, hip, knee.
pub const UMICH_CONTACT: MatLayout = MatLayout {
    format: Format::UmichContact,
    default_robot: "mini_cheetah",
    rate_hz: 1000.0,
    legs: &["FR", "FL", "RR", "RL"],
    joint_suffixes: &["hip_joint", "thigh_joint", "calf_joint"],
    foot_suffix: "foot",
    arrays: &[
        ArraySpec::required("imu_acc", Columns::Base3, Role::Input("imu_acc")),
        ArraySpec::required("imu_omega", Columns::Base3, Role::Input("imu_omega")),
        ArraySpec::required("q", Columns::PerJoint, Role::Input("q")),
        ArraySpec::required("qd", Columns::PerJoint, Role::Input("dq")),
        ArraySpec {
            key: "tau_est",
            columns: Columns::PerJoint,
            role: Role::Input("tau"),
            // The UMich files do not all hold it, and the paper's contact inputs never use it.
            optional: true,
        },
        ArraySpec::required("p", Columns::PerFoot3, Role::Input("p")),
        ArraySpec::required("v", Columns::PerFoot3, Role::Input("v")),
        ArraySpec::required("contacts", Columns::PerFoot, Role::ContactTarget),
    ],
};

/// A1 ground reaction force data (the Quad-SDK/Gazebo set of the paper's experiments): legs FL, RL, FR, RR; per leg abduction, hip, knee;
/// `F` foot-major in the world frame; `r_o` the base orientation (x, y, z, w).
pub const QUADSDK_GRF: MatLayout = MatLayout {
    format: Format::QuadsdkGrf,
    default_robot: "a1",
    rate_hz: 500.0,
    legs: &["FL", "RL", "FR", "RR"],
    joint_suffixes: &["hip_joint", "thigh_joint", "calf_joint"],
    foot_suffix: "foot",
    arrays: &[
        ArraySpec::required("imu_acc", Columns::Base3, Role::Input("imu_acc")),
        ArraySpec::required("imu_omega", Columns::Base3, Role::Input("imu_omega")),
        ArraySpec::required("q", Columns::PerJoint, Role::Input("q")),
        ArraySpec::required("qd", Columns::PerJoint, Role::Input("dq")),
        ArraySpec::required("tau", Columns::PerJoint, Role::Input("tau")),
        ArraySpec::required("F", Columns::PerFoot3, Role::WorldForceTarget),
        ArraySpec {
            key: "r_p",
            columns: Columns::Fixed(3),
            role: Role::Unused,
            optional: false,
        },
        ArraySpec {
            key: "r_o",
            columns: Columns::Fixed(4),
            role: Role::Orientation,
            optional: false,
        },
        ArraySpec {
            key: "timestamps",
            columns: Columns::Fixed(3),
            role: Role::Unused,
            optional: false,
        },
    ],
};

/// Where each data column lands on the robot.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ColumnMap {
    /// `joints[c]` = robot joint index of data joint column `c`.
    pub joints: Vec<usize>,
    /// `feet[l]` = robot foot index of data leg `l`.
    pub feet: Vec<usize>,
}

/// The file a robot was loaded from (its symmetry file, else its URDF), for messages.
pub fn robot_file(robot: &Robot) -> PathBuf {
    robot
        .symmetry
        .as_ref()
        .map(|s| s.path.clone())
        .unwrap_or_else(|| robot.tree.description.path.clone())
}

impl MatLayout {
    /// Number of columns of an array with layout `c`.
    pub fn width(&self, c: Columns) -> usize {
        match c {
            Columns::Base3 => 3,
            Columns::PerJoint => self.legs.len() * self.joint_suffixes.len(),
            Columns::PerFoot3 => 3 * self.legs.len(),
            Columns::PerFoot => self.legs.len(),
            Columns::Fixed(n) => n,
        }
    }

    /// The array names, comma-separated (for messages); optional ones are marked so.
    pub fn array_list(&self) -> String {
        self.arrays
            .iter()
            .map(|a| {
                if a.optional {
                    format!("{} (optional)", a.key)
                } else {
                    a.key.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Joint name of data joint column `c`.
    pub fn joint_name(&self, c: usize) -> String {
        let n = self.joint_suffixes.len();
        format!("{}_{}", self.legs[c / n], self.joint_suffixes[c % n])
    }

    /// Foot name of data leg `l`.
    pub fn foot_name(&self, l: usize) -> String {
        format!("{}_{}", self.legs[l], self.foot_suffix)
    }

    /// Looks every data joint and foot up in `robot` by name.
    pub fn column_map(&self, robot: &Robot) -> Result<ColumnMap, DataError> {
        let joint_names = robot.tree.joint_names();
        let foot_names = robot.tree.foot_names();
        let n_per_leg = self.joint_suffixes.len();
        let n_data_joints = self.legs.len() * n_per_leg;
        let mut joints = Vec::with_capacity(n_data_joints);
        for c in 0..n_data_joints {
            let name = self.joint_name(c);
            let j = joint_names.iter().position(|n| *n == name).ok_or_else(|| {
                DataError::UnknownName {
                    format: self.format.to_string(),
                    entry: format!(
                        "joint {name} (data leg {}, per-leg column {}, joint column {c})",
                        self.legs[c / n_per_leg],
                        c % n_per_leg
                    ),
                    robot_file: robot_file(robot),
                    known: format!("its joints: {}", joint_names.join(", ")),
                }
            })?;
            joints.push(j);
        }
        let mut feet = Vec::with_capacity(self.legs.len());
        for l in 0..self.legs.len() {
            let name = self.foot_name(l);
            let f = foot_names.iter().position(|n| *n == name).ok_or_else(|| {
                DataError::UnknownName {
                    format: self.format.to_string(),
                    entry: format!("foot {name} (data leg {l})"),
                    robot_file: robot_file(robot),
                    known: format!("its feet: {}", foot_names.join(", ")),
                }
            })?;
            feet.push(f);
        }
        if joint_names.len() != n_data_joints || foot_names.len() != self.legs.len() {
            return Err(DataError::RobotMismatch {
                format: self.format.to_string(),
                robot_file: robot_file(robot),
                problem: format!(
                    "the robot has {} joints and {} feet, the data {} joints and {} feet",
                    joint_names.len(),
                    foot_names.len(),
                    n_data_joints,
                    self.legs.len()
                ),
            });
        }
        Ok(ColumnMap { joints, feet })
    }
}

/// Names of the vertical-label columns of a format whose table has a world-frame force
/// ([`Role::WorldForceTarget`]): `{foot}_z` per robot foot; empty for the other formats.
pub fn vertical_names(layout: &MatLayout, robot: &Robot) -> Vec<String> {
    if layout
        .arrays
        .iter()
        .any(|a| a.role == Role::WorldForceTarget)
    {
        vertical_label_names(robot)
    } else {
        Vec::new()
    }
}

/// The names of a force store's `vertical` columns: one per foot, robot foot order (`FL_foot_z`).
/// The `.mat` converter and the log importer both name them here.
pub fn vertical_label_names(robot: &Robot) -> Vec<String> {
    robot
        .tree
        .foot_names()
        .iter()
        .map(|f| format!("{f}_z"))
        .collect()
}

/// Names of the target columns of `kind` on `robot`.
pub fn target_names(kind: TargetKind, robot: &Robot) -> Vec<String> {
    let feet = robot.tree.foot_names();
    match kind {
        TargetKind::Contact => feet.iter().map(|f| f.to_string()).collect(),
        TargetKind::Grf => feet
            .iter()
            .flat_map(|f| ["x", "y", "z"].map(|a| format!("{f}_{a}")))
            .collect(),
        TargetKind::Com => ["lin_x", "lin_y", "lin_z", "ang_x", "ang_y", "ang_z"]
            .map(String::from)
            .to_vec(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_generated_format_reads_its_earlier_name_and_writes_its_new_one() {
        assert_eq!(
            "solo-com".parse::<Format>().ok(),
            Some(Format::GeneratedCom)
        );
        assert_eq!(
            "generated-com".parse::<Format>().ok(),
            Some(Format::GeneratedCom)
        );
        let old: Format = serde_json::from_str("\"solo-com\"").expect("old manifest name");
        assert_eq!(old, Format::GeneratedCom);
        assert_eq!(
            serde_json::to_string(&Format::GeneratedCom).expect("serialises"),
            "\"generated-com\""
        );
        assert!("solo-comm".parse::<Format>().is_err());
    }
}
