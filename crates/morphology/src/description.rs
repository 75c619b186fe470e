//! A URDF parsed into domain types: links and joints in index arenas, every number checked.
//!
//! urdf-rs types stay inside this module; the rest of the crate sees [`Description`].

use crate::error::{MorphologyError, Result};
use crate::inertia::{check_inertia, inertia_matrix, Inertia, InertiaDefect};
use crate::input::read_text;
use crate::limits::{MAX_ABS_VALUE, MAX_XML_DEPTH};
use crate::xml_depth::first_too_deep;
use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Index of a link in [`Description::links`].
pub type LinkId = usize;
/// Index of a joint in [`Description::joints`].
pub type JointId = usize;

/// How a joint moves.
#[derive(Debug, Clone, PartialEq)]
pub enum JointKind {
    /// Rigid connection; bodies on both sides are merged for dynamics.
    Fixed,
    /// Rotation about a unit axis (revolute and continuous joints).
    Revolute {
        /// Axis in the joint frame.
        axis: Unit<Vector3<f64>>,
    },
    /// Translation along a unit axis.
    Prismatic {
        /// Axis in the joint frame.
        axis: Unit<Vector3<f64>>,
    },
}

impl JointKind {
    /// Whether the joint is an actuated degree of freedom.
    pub fn is_actuated(&self) -> bool {
        !matches!(self, JointKind::Fixed)
    }
}

/// Position and velocity limits of an actuated joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Lower position limit (rad or m); `-inf` for continuous joints.
    pub lower: f64,
    /// Upper position limit.
    pub upper: f64,
    /// Effort limit (N m or N).
    pub effort: f64,
    /// Velocity limit (rad/s or m/s).
    pub velocity: f64,
}

/// A link: a name and its inertial properties in the link frame.
#[derive(Debug, Clone)]
pub struct Link {
    /// URDF name.
    pub name: String,
    /// Inertia in the link frame.
    pub inertia: Inertia,
}

/// A joint between two links.
#[derive(Debug, Clone)]
pub struct Joint {
    /// URDF name.
    pub name: String,
    /// Motion type.
    pub kind: JointKind,
    /// Parent link.
    pub parent: LinkId,
    /// Child link.
    pub child: LinkId,
    /// Pose of the joint frame (= child link frame at q = 0) in the parent link frame.
    pub origin: Isometry3<f64>,
    /// Limits (meaningful for actuated joints).
    pub limits: Limits,
}

/// A validated URDF: a tree of links joined by joints, with a single root.
#[derive(Debug, Clone)]
pub struct Description {
    /// Robot name.
    pub name: String,
    /// File it came from (`<string>` when parsed from text).
    pub path: PathBuf,
    /// Links, in file order.
    pub links: Vec<Link>,
    /// Joints, in file order.
    pub joints: Vec<Joint>,
    /// The root link (no parent joint).
    pub root: LinkId,
    /// For each link, the joint whose child it is (`None` for the root).
    pub parent_joint: Vec<Option<JointId>>,
    /// For each link, the joints whose parent it is, in file order.
    pub child_joints: Vec<Vec<JointId>>,
    /// Harmless oddities found while reading (e.g. inertias breaking the triangle inequality).
    pub warnings: Vec<String>,
}

impl Description {
    /// Reads and validates a URDF file: a regular file of at most
    /// [`MAX_FILE_BYTES`](crate::limits::MAX_FILE_BYTES).
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = read_text(path)?;
        Self::from_str_at(&text, path)
    }

    /// Parses and validates URDF text; `path` is only used in messages.
    ///
    /// Text nested deeper than [`MAX_XML_DEPTH`] is refused before it reaches the XML parser, and
    /// every number must be finite and at most [`MAX_ABS_VALUE`] in magnitude.
    pub fn from_str_at(text: &str, path: &Path) -> Result<Self> {
        if let Some(line) = first_too_deep(text, MAX_XML_DEPTH) {
            return Err(MorphologyError::TooDeep {
                path: path.to_path_buf(),
                line,
                limit: MAX_XML_DEPTH,
            });
        }
        let robot = parse_urdf(text).map_err(|message| MorphologyError::UrdfSyntax {
            path: path.to_path_buf(),
            message,
        })?;
        Self::try_from_urdf(robot, path)
    }

    /// Index of the link with this name.
    pub fn link_id(&self, name: &str) -> Option<LinkId> {
        self.links.iter().position(|l| l.name == name)
    }

    fn try_from_urdf(robot: urdf_rs::Robot, path: &Path) -> Result<Self> {
        let err = |element: String, problem: String| MorphologyError::Urdf {
            path: path.to_path_buf(),
            element,
            problem,
        };
        let mut warnings = Vec::new();
        let mut index: HashMap<&str, LinkId> = HashMap::new();
        let mut links = Vec::with_capacity(robot.links.len());
        for link in &robot.links {
            let element = format!("link \"{}\"", link.name);
            if index.insert(link.name.as_str(), links.len()).is_some() {
                return Err(err(element, "defined twice".into()));
            }
            let inertia = parse_inertial(&link.inertial, &element, &mut warnings)
                .map_err(|problem| err(element.clone(), problem))?;
            links.push(Link {
                name: link.name.clone(),
                inertia,
            });
        }
        if links.is_empty() {
            return Err(err("robot".into(), "has no links".into()));
        }
        let mut joints = Vec::with_capacity(robot.joints.len());
        let mut parent_joint: Vec<Option<JointId>> = vec![None; links.len()];
        let mut child_joints: Vec<Vec<JointId>> = vec![Vec::new(); links.len()];
        let mut names: HashMap<&str, ()> = HashMap::new();
        for joint in &robot.joints {
            let element = format!("joint \"{}\"", joint.name);
            if names.insert(joint.name.as_str(), ()).is_some() {
                return Err(err(element, "defined twice".into()));
            }
            let lookup = |name: &str, role: &str| {
                index.get(name).copied().ok_or_else(|| {
                    err(
                        element.clone(),
                        format!("{role} link \"{name}\" does not exist"),
                    )
                })
            };
            let parent = lookup(&joint.parent.link, "parent")?;
            let child = lookup(&joint.child.link, "child")?;
            if parent == child {
                return Err(err(element, "is its own parent".into()));
            }
            if let Some(other) = parent_joint[child] {
                let other: &Joint = &joints[other];
                return Err(err(
                    element,
                    format!(
                        "link \"{}\" has two parents (also joint \"{}\")",
                        joint.child.link, other.name
                    ),
                ));
            }
            let origin =
                parse_pose(&joint.origin, "origin").map_err(|p| err(element.clone(), p))?;
            // A mimic joint moves with the joint it names: it is no degree of freedom of its own,
            // and a graph node, an input channel and a representation row for it would each claim
            // one. Refused rather than taken for an independent joint.
            if let Some(mimic) = &joint.mimic {
                if joint.joint_type != urdf_rs::JointType::Fixed {
                    return Err(err(
                        element,
                        format!(
                            "mimics joint \"{}\": mimic joints are not supported (describe the \
                             robot by its independent joints, or make this one fixed)",
                            mimic.joint
                        ),
                    ));
                }
            }
            let axis_vec = Vector3::from(joint.axis.xyz.0);
            let kind = match joint.joint_type {
                urdf_rs::JointType::Fixed => JointKind::Fixed,
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => JointKind::Revolute {
                    axis: parse_axis(axis_vec).map_err(|p| err(element.clone(), p))?,
                },
                urdf_rs::JointType::Prismatic => JointKind::Prismatic {
                    axis: parse_axis(axis_vec).map_err(|p| err(element.clone(), p))?,
                },
                ref other => {
                    return Err(err(
                        element,
                        format!("unsupported joint type {other:?} (fixed, revolute, continuous and prismatic are)"),
                    ))
                }
            };
            let l = &joint.limit;
            let continuous = matches!(joint.joint_type, urdf_rs::JointType::Continuous);
            for (what, v) in [
                ("lower", l.lower),
                ("upper", l.upper),
                ("effort", l.effort),
                ("velocity", l.velocity),
            ] {
                check_value(&format!("limit {what}"), v).map_err(|p| err(element.clone(), p))?;
            }
            let limits = if continuous || (l.lower == 0.0 && l.upper == 0.0) {
                Limits {
                    lower: f64::NEG_INFINITY,
                    upper: f64::INFINITY,
                    effort: l.effort,
                    velocity: l.velocity,
                }
            } else {
                if l.lower > l.upper {
                    return Err(err(
                        element,
                        format!("limit lower {} exceeds upper {}", l.lower, l.upper),
                    ));
                }
                Limits {
                    lower: l.lower,
                    upper: l.upper,
                    effort: l.effort,
                    velocity: l.velocity,
                }
            };
            parent_joint[child] = Some(joints.len());
            child_joints[parent].push(joints.len());
            joints.push(Joint {
                name: joint.name.clone(),
                kind,
                parent,
                child,
                origin,
                limits,
            });
        }
        let roots: Vec<LinkId> = (0..links.len())
            .filter(|&i| parent_joint[i].is_none())
            .collect();
        let root = match roots.as_slice() {
            [root] => *root,
            [] => {
                return Err(err(
                    "robot".into(),
                    "has no root link (the joints form a cycle)".into(),
                ))
            }
            many => {
                let names: Vec<&str> = many.iter().map(|&i| links[i].name.as_str()).collect();
                return Err(err(
                    "robot".into(),
                    format!(
                        "has no single root: links without a parent: {}",
                        names.join(", ")
                    ),
                ));
            }
        };
        // Every link must be reachable from the root, otherwise a cycle hides somewhere.
        let mut seen = vec![false; links.len()];
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            seen[l] = true;
            stack.extend(child_joints[l].iter().map(|&j| joints[j].child));
        }
        if let Some(l) = seen.iter().position(|s| !s) {
            return Err(err(
                format!("link \"{}\"", links[l].name),
                "is part of a cycle of joints (not reachable from the root)".into(),
            ));
        }
        Ok(Self {
            name: robot.name,
            path: path.to_path_buf(),
            links,
            joints,
            root,
            parent_joint,
            child_joints,
            warnings,
        })
    }
}

/// Refuses a URDF number that is not finite or exceeds [`MAX_ABS_VALUE`] in magnitude; `field`
/// names it in the message (`origin xyz[2]`, `limit effort`, `inertia ixx`).
fn check_value(field: &str, v: f64) -> std::result::Result<(), String> {
    if !v.is_finite() {
        Err(format!("{field} is non-finite ({v})"))
    } else if v.abs() > MAX_ABS_VALUE {
        Err(format!(
            "{field} is {v:e}, beyond the bound of {MAX_ABS_VALUE:e} on URDF values"
        ))
    } else {
        Ok(())
    }
}

/// [`check_value`] on each entry of a vector, named `field[k]`.
fn check_values(field: &str, values: &[f64]) -> std::result::Result<(), String> {
    values
        .iter()
        .enumerate()
        .try_for_each(|(k, &v)| check_value(&format!("{field}[{k}]"), v))
}

/// Stack of the thread the XML parsers run on: they recurse once per nesting level (building and
/// dropping their element tree), and the depth scan bounds the nesting, but a caller's thread may
/// have as little as 2 MiB (a test thread); this leaves a wide margin whoever calls. Only the pages
/// used are committed.
const PARSER_STACK_BYTES: usize = 64 << 20;

/// `urdf-rs` on its own thread with [`PARSER_STACK_BYTES`] of stack.
fn parse_urdf(text: &str) -> std::result::Result<urdf_rs::Robot, String> {
    std::thread::scope(|scope| {
        let parser = std::thread::Builder::new()
            .name("urdf-parser".into())
            .stack_size(PARSER_STACK_BYTES)
            .spawn_scoped(scope, || {
                urdf_rs::read_from_string(text).map_err(|e| e.to_string())
            })
            .map_err(|e| format!("cannot start the URDF parser: {e}"))?;
        parser
            .join()
            .unwrap_or_else(|_| Err("the URDF parser failed on malformed content".into()))
    })
}

fn parse_pose(pose: &urdf_rs::Pose, what: &str) -> std::result::Result<Isometry3<f64>, String> {
    check_values(&format!("{what} xyz"), &pose.xyz.0)?;
    check_values(&format!("{what} rpy"), &pose.rpy.0)?;
    let [x, y, z] = pose.xyz.0;
    let [r, p, yaw] = pose.rpy.0;
    // URDF: R = Rz(yaw) * Ry(pitch) * Rx(roll), nalgebra's from_euler_angles convention.
    Ok(Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, p, yaw),
    ))
}

fn parse_axis(axis: Vector3<f64>) -> std::result::Result<Unit<Vector3<f64>>, String> {
    check_values("axis xyz", axis.as_slice())?;
    Unit::try_new(axis, 1e-12).ok_or_else(|| "axis is the zero vector".to_string())
}

fn parse_inertial(
    inertial: &urdf_rs::Inertial,
    element: &str,
    warnings: &mut Vec<String>,
) -> std::result::Result<Inertia, String> {
    let mass = inertial.mass.value;
    check_value("mass", mass)?;
    if mass < 0.0 {
        return Err(format!("mass is negative ({mass})"));
    }
    let i = &inertial.inertia;
    for (name, v) in [
        ("ixx", i.ixx),
        ("ixy", i.ixy),
        ("ixz", i.ixz),
        ("iyy", i.iyy),
        ("iyz", i.iyz),
        ("izz", i.izz),
    ] {
        check_value(&format!("inertia {name}"), v)?;
    }
    let pose = parse_pose(&inertial.origin, "inertial origin")?;
    let local = inertia_matrix(i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz);
    match check_inertia(&local) {
        Some(InertiaDefect::NegativeEigenvalue(v)) => {
            return Err(format!(
                "inertia is not positive semi-definite (eigenvalue {v:e})"
            ))
        }
        Some(InertiaDefect::TriangleInequality) => warnings.push(format!(
            "{element}: principal moments of inertia break the triangle inequality"
        )),
        None => {}
    }
    let body = Inertia {
        mass,
        com: Point3::origin(),
        inertia: local,
    };
    Ok(body.transformed(&pose))
}
