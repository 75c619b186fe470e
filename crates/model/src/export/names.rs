//! Names of an exported graph's input columns and outputs, and the outputs' units: what a user
//! of the file needs to feed it and read it without this crate.

use crate::channels::ChannelKind;
use crate::hgnn::encoder::InputLayout;
use crate::spec::{ModelSpec, Task};
use mshgnn_morphology::KinematicTree;

const AXES: [&str; 3] = ["x", "y", "z"];

fn name_or(names: &[&str], i: usize, fallback: &str) -> String {
    names
        .get(i)
        .map_or_else(|| format!("{fallback}{i}"), |s| s.to_string())
}

/// The column names of one time step, in the window's column order: `imu_acc.x`,
/// `q.<joint>`, `p.<foot>.x`, ... (channel names as in configs, joints and feet as in the URDF).
pub(crate) fn input_columns(layout: &InputLayout, tree: &KinematicTree) -> Vec<String> {
    let (joints, feet) = (tree.joint_names(), tree.foot_names());
    let mut out = Vec::with_capacity(layout.width);
    for &(c, _) in &layout.channels {
        let name = c.name();
        match c.kind() {
            ChannelKind::BaseVector | ChannelKind::BasePseudoVector => {
                out.extend(AXES.iter().map(|a| format!("{name}.{a}")));
            }
            ChannelKind::JointScalar => {
                out.extend(
                    (0..layout.n_joints)
                        .map(|j| format!("{name}.{}", name_or(&joints, j, "joint"))),
                );
            }
            ChannelKind::FootVector => {
                for f in 0..layout.n_feet {
                    let foot = name_or(&feet, f, "foot");
                    out.extend(AXES.iter().map(|a| format!("{name}.{foot}.{a}")));
                }
            }
        }
    }
    out
}

/// The output names and their units, in the prediction's order: per foot the two contact logits
/// `[no contact, contact]`, or its force (N; `z` alone for a 1-D head), or the momentum
/// `[linear 3 (kg m/s), angular 3 (kg m^2/s)]`.
pub(crate) fn outputs(spec: &ModelSpec, tree: &KinematicTree) -> Vec<(String, &'static str)> {
    let feet = tree.foot_names();
    let per_foot = |f: usize| name_or(&feet, f, "foot");
    match spec.task {
        Task::Contact => (0..tree.feet.len())
            .flat_map(|f| {
                let foot = per_foot(f);
                [
                    (format!("contact.{foot}.logit_no_contact"), "logit"),
                    (format!("contact.{foot}.logit_contact"), "logit"),
                ]
            })
            .collect(),
        Task::Grf => {
            let axes: &[&str] = if spec.grf_dims == 1 { &["z"] } else { &AXES };
            (0..tree.feet.len())
                .flat_map(|f| {
                    let foot = per_foot(f);
                    axes.iter().map(move |a| (format!("grf.{foot}.{a}"), "N"))
                })
                .collect()
        }
        Task::Com => AXES
            .iter()
            .map(|a| (format!("linear_momentum.{a}"), "kg m/s"))
            .chain(
                AXES.iter()
                    .map(|a| (format!("angular_momentum.{a}"), "kg m^2/s")),
            )
            .collect(),
    }
}
