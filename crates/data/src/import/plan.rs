//! The mapping checked against the robot before any data is read: each signal's shape (how many
//! elements, joints or feet, and components), the rename table, the joint corrections and every
//! element list matched to URDF names, each joint and foot exactly once.

use super::error::ImportError;
use super::mapping::{Align, Mapping, SignalSpec, DEFAULT_TOLERANCE_S};
use mshgnn_morphology::Robot;
use std::collections::BTreeMap;

/// What a signal's elements are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Elem {
    /// One element: the base.
    Base,
    /// One element per robot joint, robot order.
    Joint,
    /// One element per robot foot, robot order.
    Foot,
}

impl Elem {
    /// `joint` / `foot` / `base`, as the placeholders and messages say.
    pub fn word(self) -> &'static str {
        match self {
            Elem::Base => "base",
            Elem::Joint => "joint",
            Elem::Foot => "foot",
        }
    }
}

/// The shape of a store signal: its elements and the components of each.
pub fn shape(name: &str) -> (Elem, usize) {
    match name {
        "imu_acc" | "imu_omega" => (Elem::Base, 3),
        "orientation" => (Elem::Base, 4),
        "q" | "dq" | "tau" => (Elem::Joint, 1),
        "p" | "v" | "force" => (Elem::Foot, 3),
        _ => (Elem::Foot, 1), // foot_force, contact
    }
}

/// One mapped signal, read from the log or CSV file.
#[derive(Debug, Clone)]
pub struct PlannedSignal {
    /// The store name (`q`, `imu_acc`, ...).
    pub name: &'static str,
    /// Its mapping entry.
    pub spec: SignalSpec,
    /// Its elements.
    pub elem: Elem,
    /// How many elements.
    pub elements: usize,
    /// Components per element.
    pub comps: usize,
    /// How it is aligned.
    pub align: Align,
    /// Its tolerance, ns.
    pub tolerance_ns: i64,
    /// For an `elements` list: log position -> robot element (`None`: skipped).
    pub listed: Option<Vec<Option<usize>>>,
}

impl PlannedSignal {
    /// Values per tick.
    pub fn width(&self) -> usize {
        self.elements * self.comps
    }
}

/// The mapping on one robot.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The signals read from files (not computed), in [`Mapping::signals`] order.
    pub signals: Vec<PlannedSignal>,
    /// URDF joint names, robot order.
    pub joints: Vec<String>,
    /// URDF foot link names, robot order.
    pub feet: Vec<String>,
    /// Log name -> URDF name.
    pub rename: BTreeMap<String, String>,
    /// Per robot joint: (sign * scale, offset).
    pub adjust: Vec<(f64, f64)>,
}

impl Plan {
    /// Checks `mapping` against `robot`.
    ///
    /// # Errors
    /// [`ImportError::Names`] listing every name that is unknown, missing or matched twice;
    /// [`ImportError::Mapping`] for a signal whose options do not fit its shape.
    pub fn new(mapping: &Mapping, robot: &Robot) -> Result<Plan, ImportError> {
        let joints: Vec<String> = robot
            .tree
            .joint_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
        let feet: Vec<String> = robot
            .tree
            .foot_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
        let names_err = |what: String, problem: String| ImportError::Names {
            file: mapping.path.clone(),
            what,
            problem,
        };
        let unknown: Vec<String> = mapping
            .rename
            .iter()
            .filter(|(_, to)| !joints.contains(to) && !feet.contains(to))
            .map(|(from, to)| format!("{from} -> {to}"))
            .collect();
        if !unknown.is_empty() {
            return Err(names_err(
                "[rename]".into(),
                format!(
                    "not URDF joint or foot names: {}; the robot's joints: {}; its feet: {}",
                    unknown.join(", "),
                    joints.join(", "),
                    feet.join(", ")
                ),
            ));
        }
        let mut adjust = vec![(1.0, 0.0); joints.len()];
        let unknown: Vec<&str> = mapping
            .joints
            .keys()
            .filter(|j| !joints.contains(j))
            .map(String::as_str)
            .collect();
        if !unknown.is_empty() {
            return Err(names_err(
                "[joints]".into(),
                format!(
                    "not URDF joint names: {}; the robot's joints: {}",
                    unknown.join(", "),
                    joints.join(", ")
                ),
            ));
        }
        for (j, a) in &mapping.joints {
            if let Some(i) = joints.iter().position(|n| n == j) {
                adjust[i] = (a.sign * a.scale, a.offset);
            }
        }
        let mut plan = Plan {
            signals: Vec::new(),
            joints,
            feet,
            rename: mapping.rename.clone(),
            adjust,
        };
        for (name, spec) in mapping.signals() {
            if spec.compute.is_some() || spec.threshold_n.is_some() {
                continue;
            }
            let (elem, comps) = shape(name);
            let elements = plan.names(elem).len();
            let align = spec.align.unwrap_or(if name == "contact" {
                Align::Nearest
            } else {
                Align::Linear
            });
            if name == "contact" && align == Align::Linear {
                return Err(ImportError::Mapping {
                    path: mapping.path.clone(),
                    problem: "[signals.contact]: align = \"linear\" would make labels between 0 and 1; use \"hold\" or \"nearest\"".into(),
                });
            }
            let tolerance_s = spec.tolerance_s.unwrap_or(DEFAULT_TOLERANCE_S);
            let listed = match &spec.elements {
                None => None,
                Some(list) => Some(plan.match_list(
                    elem,
                    list.iter().map(String::as_str),
                    &mapping.path,
                    &format!("[signals.{name}] elements"),
                )?),
            };
            plan.signals.push(PlannedSignal {
                name,
                spec: spec.clone(),
                elem,
                elements,
                comps,
                align,
                tolerance_ns: (tolerance_s * 1e9).round() as i64,
                listed,
            });
        }
        Ok(plan)
    }

    /// The URDF names of `elem`'s elements (`["base"]` for the base).
    pub fn names(&self, elem: Elem) -> Vec<String> {
        match elem {
            Elem::Base => vec!["base".into()],
            Elem::Joint => self.joints.clone(),
            Elem::Foot => self.feet.clone(),
        }
    }

    /// The name a log uses for robot element `e`: the rename table read backwards, else the
    /// URDF name.
    pub fn log_name(&self, elem: Elem, e: usize) -> String {
        let urdf = &self.names(elem)[e];
        self.rename
            .iter()
            .find(|(_, to)| *to == urdf)
            .map(|(from, _)| from.clone())
            .unwrap_or_else(|| urdf.clone())
    }

    /// Matches log names (renamed) to robot elements: log position -> element, with an error
    /// listing the names that are unknown, the elements missing and those matched twice. An
    /// empty name skips its position.
    pub fn match_list<'a>(
        &self,
        elem: Elem,
        names: impl Iterator<Item = &'a str>,
        file: &std::path::Path,
        what: &str,
    ) -> Result<Vec<Option<usize>>, ImportError> {
        let urdf = self.names(elem);
        let mut out = Vec::new();
        let mut count = vec![0usize; urdf.len()];
        let mut unknown = Vec::new();
        for name in names {
            if name.is_empty() {
                out.push(None);
                continue;
            }
            let renamed = self.rename.get(name).map_or(name, String::as_str);
            match urdf.iter().position(|u| u == renamed) {
                Some(e) => {
                    count[e] += 1;
                    out.push(Some(e));
                }
                None => {
                    unknown.push(name.to_string());
                    out.push(None);
                }
            }
        }
        let missing: Vec<&str> = (0..urdf.len())
            .filter(|&e| count[e] == 0)
            .map(|e| urdf[e].as_str())
            .collect();
        let twice: Vec<&str> = (0..urdf.len())
            .filter(|&e| count[e] > 1)
            .map(|e| urdf[e].as_str())
            .collect();
        if missing.is_empty() && twice.is_empty() {
            return Ok(out);
        }
        let mut problem = Vec::new();
        if !missing.is_empty() {
            problem.push(format!(
                "missing URDF {}s: {}",
                elem.word(),
                missing.join(", ")
            ));
        }
        if !twice.is_empty() {
            problem.push(format!("matched twice: {}", twice.join(", ")));
        }
        if !unknown.is_empty() {
            problem.push(format!(
                "names not in the URDF (add them to [rename]): {}",
                unknown.join(", ")
            ));
        }
        problem.push(format!("the robot's {}s: {}", elem.word(), urdf.join(", ")));
        Err(ImportError::Names {
            file: file.to_path_buf(),
            what: what.to_string(),
            problem: problem.join("; "),
        })
    }
}
