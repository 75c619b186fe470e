//! The kinematic tree of a robot: bodies merged across fixed joints, actuated joints, feet and
//! branches (the chains from the base to each foot).

use crate::description::{Description, JointKind, Limits, LinkId};
use crate::error::{MorphologyError, Result};
use crate::inertia::Inertia;
use nalgebra::{Isometry3, Unit, Vector3};

/// Index of a body in [`KinematicTree::bodies`].
pub type BodyId = usize;

/// One rigid body: links joined by fixed joints, merged for dynamics.
#[derive(Debug, Clone)]
pub struct Body {
    /// The link whose frame is the body frame (the child link of the parent joint, or the base link).
    pub frame_link: LinkId,
    /// Links merged into this body, with their poses in the body frame.
    pub links: Vec<(LinkId, Isometry3<f64>)>,
    /// Combined inertia in the body frame.
    pub inertia: Inertia,
    /// The actuated joint above this body (`None` for the base).
    pub parent_joint: Option<usize>,
}

/// Motion of an actuated joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    /// Rotation about an axis of the joint frame.
    Revolute(Unit<Vector3<f64>>),
    /// Translation along an axis of the joint frame.
    Prismatic(Unit<Vector3<f64>>),
}

/// One actuated degree of freedom.
#[derive(Debug, Clone)]
pub struct ActuatedJoint {
    /// URDF name.
    pub name: String,
    /// Body the joint hangs from.
    pub parent: BodyId,
    /// Body the joint moves.
    pub child: BodyId,
    /// Joint frame (= child body frame at q = 0) in the parent body frame.
    pub origin: Isometry3<f64>,
    /// Axis and motion type.
    pub motion: Motion,
    /// Limits from the URDF.
    pub limits: Limits,
}

/// A foot: the end frame of a branch.
#[derive(Debug, Clone)]
pub struct Foot {
    /// The link naming the foot frame.
    pub link: LinkId,
    /// The body the foot frame is rigidly attached to.
    pub body: BodyId,
    /// Pose of the foot frame in that body's frame.
    pub pose: Isometry3<f64>,
}

/// A branch: the chain of actuated joints from the base to one foot.
#[derive(Debug, Clone)]
pub struct Branch {
    /// Name (from the symmetry file, or the foot link's name).
    pub name: String,
    /// Actuated joints, base to foot, as indices into [`KinematicTree::joints`].
    pub joints: Vec<usize>,
    /// Index into [`KinematicTree::feet`].
    pub foot: usize,
    /// Structural class: branches with the same number and types of joints share it.
    pub class: usize,
}

/// A robot's kinematic tree in the order the rest of the project uses.
///
/// Joints are ordered branch by branch, base to foot: this is the joint order of every state
/// vector, data-set column mapping and representation in the project.
#[derive(Debug, Clone)]
pub struct KinematicTree {
    /// The parsed description.
    pub description: Description,
    /// Merged bodies; body 0 is the base.
    pub bodies: Vec<Body>,
    /// Actuated joints, in branch order.
    pub joints: Vec<ActuatedJoint>,
    /// Feet, one per branch, in branch order.
    pub feet: Vec<Foot>,
    /// Branches, in order.
    pub branches: Vec<Branch>,
    /// Fixed frames that are neither body frames nor feet (sensors, rotors, side frames): merged for
    /// dynamics, not part of the graph.
    pub dropped_frames: Vec<String>,
}

/// What the caller may prescribe about the tree.
#[derive(Debug, Clone, Default)]
pub struct TreeOptions {
    /// Link whose body is the base and whose frame is the base frame (default: the URDF root).
    pub base: Option<String>,
    /// Branches as `(name, foot link)`, in order; overrides foot detection.
    pub branches: Option<Vec<(String, String)>>,
}

impl KinematicTree {
    /// Builds the tree of a validated description.
    pub fn new(description: Description, options: &TreeOptions) -> Result<Self> {
        let err = |element: String, problem: String| MorphologyError::Urdf {
            path: description.path.clone(),
            element,
            problem,
        };
        let base_link = match &options.base {
            Some(name) => description
                .link_id(name)
                .ok_or_else(|| err(format!("base link \"{name}\""), "does not exist".into()))?,
            None => description.root,
        };
        // The base must belong to the root's body: only fixed joints between it and the root.
        let mut l = base_link;
        while let Some(j) = description.parent_joint[l] {
            let joint = &description.joints[j];
            if joint.kind.is_actuated() {
                return Err(err(
                    format!("base link \"{}\"", description.links[base_link].name),
                    format!(
                        "hangs below actuated joint \"{}\"; the base must be fixed to the root",
                        joint.name
                    ),
                ));
            }
            l = joint.parent;
        }

        // Walk from the root; a body starts at the root and at every actuated joint's child.
        let mut bodies: Vec<Body> = Vec::new();
        let mut link_body: Vec<Option<(usize, Isometry3<f64>)>> =
            vec![None; description.links.len()];
        let mut joints_in_tree: Vec<(usize, usize)> = Vec::new(); // (urdf joint, parent body)
        let mut pending = vec![(description.root, None::<usize>)];
        while let Some((top, parent_joint)) = pending.pop() {
            let body = bodies.len();
            let mut links = Vec::new();
            let mut stack = vec![(top, Isometry3::identity())];
            while let Some((link, pose)) = stack.pop() {
                link_body[link] = Some((body, pose));
                links.push((link, pose));
                let children = &description.child_joints[link];
                for &j in children {
                    if description.joints[j].kind.is_actuated() {
                        joints_in_tree.push((j, body));
                    }
                }
                for &j in children.iter().rev() {
                    let joint = &description.joints[j];
                    if !joint.kind.is_actuated() {
                        stack.push((joint.child, pose * joint.origin));
                    }
                }
            }
            bodies.push(Body {
                frame_link: top,
                links,
                inertia: Inertia::zero(),
                parent_joint,
            });
            // Children bodies are created after this one (depth-first, file order).
            for &(j, _) in joints_in_tree.iter().filter(|(_, b)| *b == body).rev() {
                pending.push((description.joints[j].child, Some(j)));
            }
        }
        // Re-express the base body in the base link's frame.
        if base_link != description.root {
            let (_, base_pose) = link_body[base_link].unwrap_or((0, Isometry3::identity()));
            let inv = base_pose.inverse();
            for (link, pose) in bodies[0].links.iter_mut() {
                *pose = inv * *pose;
                link_body[*link] = Some((0, *pose));
            }
            bodies[0].frame_link = base_link;
        }
        for body in bodies.iter_mut() {
            body.inertia = body
                .links
                .iter()
                .fold(Inertia::zero(), |acc, (link, pose)| {
                    acc.merged(&description.links[*link].inertia.transformed(pose))
                });
        }

        // Actuated joints with their bodies (URDF joint index -> tree order later).
        let urdf_joint_body = |j: usize| -> (usize, usize, Isometry3<f64>) {
            let joint = &description.joints[j];
            let (pb, ppose) = link_body[joint.parent].unwrap_or((0, Isometry3::identity()));
            let cb = link_body[joint.child].map(|(b, _)| b).unwrap_or(0);
            (pb, cb, ppose * joint.origin)
        };
        let child_bodies = |body: usize| -> Vec<usize> {
            joints_in_tree
                .iter()
                .filter(|(j, _)| urdf_joint_body(*j).0 == body)
                .map(|(j, _)| urdf_joint_body(*j).1)
                .collect()
        };

        // Feet: prescribed, or detected below each actuated joint that has no actuated joint below it.
        let feet_links: Vec<(String, LinkId)> = match &options.branches {
            Some(list) => list
                .iter()
                .map(|(name, foot)| {
                    description
                        .link_id(foot)
                        .map(|id| (name.clone(), id))
                        .ok_or_else(|| {
                            err(format!("foot link \"{foot}\""), "does not exist".into())
                        })
                })
                .collect::<Result<_>>()?,
            None => {
                let mut found = Vec::new();
                for (b, body) in bodies.iter().enumerate() {
                    if body.parent_joint.is_none() || !child_bodies(b).is_empty() {
                        continue;
                    }
                    // The leaf frame farthest from the joint; the body frame itself if none.
                    let leaf = body
                        .links
                        .iter()
                        .filter(|(l, _)| {
                            description.child_joints[*l].is_empty() && *l != body.frame_link
                        })
                        .max_by(|a, b| {
                            a.1.translation
                                .vector
                                .norm()
                                .total_cmp(&b.1.translation.vector.norm())
                        })
                        .map(|(l, _)| *l)
                        .unwrap_or(body.frame_link);
                    found.push((description.links[leaf].name.clone(), leaf));
                }
                found
            }
        };

        let mut joints: Vec<ActuatedJoint> = Vec::new();
        let mut joint_of_urdf: Vec<Option<usize>> = vec![None; description.joints.len()];
        let mut feet = Vec::new();
        let mut branches = Vec::new();
        for (name, foot_link) in feet_links {
            let (foot_body, foot_pose) = link_body[foot_link].unwrap_or((0, Isometry3::identity()));
            if foot_body == 0 {
                return Err(err(
                    format!("foot link \"{}\"", description.links[foot_link].name),
                    "is rigidly attached to the base; a foot must hang below an actuated joint"
                        .into(),
                ));
            }
            let mut chain = Vec::new();
            let mut b = foot_body;
            while let Some(j) = bodies[b].parent_joint {
                chain.push(j);
                b = urdf_joint_body(j).0;
            }
            chain.reverse();
            let mut branch_joints = Vec::new();
            for j in chain {
                if let Some(shared) = joint_of_urdf[j] {
                    return Err(err(
                        format!("joint \"{}\"", joints[shared].name),
                        "is shared by two branches; branches must hang from the base separately"
                            .into(),
                    ));
                }
                let (parent, child, origin) = urdf_joint_body(j);
                let urdf = &description.joints[j];
                let motion = match urdf.kind {
                    JointKind::Revolute { axis } => Motion::Revolute(axis),
                    JointKind::Prismatic { axis } => Motion::Prismatic(axis),
                    JointKind::Fixed => continue,
                };
                joint_of_urdf[j] = Some(joints.len());
                branch_joints.push(joints.len());
                joints.push(ActuatedJoint {
                    name: urdf.name.clone(),
                    parent,
                    child,
                    origin,
                    motion,
                    limits: urdf.limits,
                });
            }
            branches.push(Branch {
                name,
                joints: branch_joints,
                foot: feet.len(),
                class: 0,
            });
            feet.push(Foot {
                link: foot_link,
                body: foot_body,
                pose: foot_pose,
            });
        }
        if branches.is_empty() {
            return Err(err(
                "robot".into(),
                "has no branches (no actuated joint ends in a foot)".into(),
            ));
        }
        if let Some((j, _)) = joints_in_tree
            .iter()
            .find(|(j, _)| joint_of_urdf[*j].is_none())
        {
            return Err(err(
                format!("joint \"{}\"", description.joints[*j].name),
                "is actuated but on no branch from the base to a foot".into(),
            ));
        }
        // Structural classes: same sequence of joint motion types.
        let mut signatures: Vec<Vec<bool>> = Vec::new();
        for branch in branches.iter_mut() {
            let sig: Vec<bool> = branch
                .joints
                .iter()
                .map(|&j| matches!(joints[j].motion, Motion::Revolute(_)))
                .collect();
            branch.class = match signatures.iter().position(|s| *s == sig) {
                Some(c) => c,
                None => {
                    signatures.push(sig);
                    signatures.len() - 1
                }
            };
        }
        let foot_set: Vec<LinkId> = feet.iter().map(|f| f.link).collect();
        let dropped_frames = bodies
            .iter()
            .flat_map(|b| b.links.iter().map(move |(l, _)| (*l, b.frame_link)))
            .filter(|(l, frame)| l != frame && !foot_set.contains(l))
            .map(|(l, _)| description.links[l].name.clone())
            .collect();
        Ok(Self {
            description,
            bodies,
            joints,
            feet,
            branches,
            dropped_frames,
        })
    }

    /// Names of the actuated joints, in project order.
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// Names of the feet, in branch order.
    pub fn foot_names(&self) -> Vec<&str> {
        self.feet
            .iter()
            .map(|f| self.description.links[f.link].name.as_str())
            .collect()
    }

    /// Total mass of the robot.
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.inertia.mass).sum()
    }

    /// Index of the first joint (in project order) of each branch.
    pub fn branch_offsets(&self) -> Vec<usize> {
        self.branches
            .iter()
            .map(|b| b.joints.first().copied().unwrap_or(0))
            .collect()
    }
}
