//! Symmetry detection from a URDF alone: find a robot's morphological symmetry group, prove each
//! generator with the dynamics, and write the symmetry file the rest of the project reads (the
//! paper's Methodology step 1 done by the tool instead of by hand).
//!
//! 1. [`candidates`]: isometries of the base frame from its axes, the base inertia's principal
//!    axes and the hips.
//! 2. [`matching`]: for each, the branch permutation and the joint signs it induces.
//! 3. The proof: a matched candidate is accepted when its [`symmetry_defect`] (the momentum check)
//!    is at most the tolerance.
//! 4. The group is the closure of the accepted candidates; a few of them generate it; it and each
//!    of its order-2 subgroups get a name ([`naming`]).
//! 5. [`write`]: the `symmetry.toml` text, read back by [`SymmetryFile::from_str_at`].
//!
//! Results are in the frame of the base link: the same frame the symmetry file's `R_g` uses.

pub mod candidates;
mod exact;
mod geometry;
pub mod matching;
pub mod naming;
pub mod write;

use crate::defect::symmetry_defect;
use crate::description::Description;
use crate::error::{MorphologyError, Result};
use crate::group::{Action, Group};
use crate::robot::Robot;
use crate::symmetry_file::{BranchEntry, GeneratorEntry, SymmetryFile};
use crate::tree::{KinematicTree, TreeOptions};
use candidates::{Candidate, IsometryKind};
use geometry::RobotGeometry;
use matching::{match_candidate, Matching, Mismatch};
use nalgebra::Matrix3;
use naming::Shape;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The default tolerance on a generator's momentum defect.
///
/// Measured with 200 states, seed 0 (docs/adding-a-robot.md, "Symmetry detection on the published
/// descriptions"): exact descriptions
/// give about 1e-15; the published files' near-symmetries give 1.6e-3 (Solo-12 sagittal), 4.1e-3
/// (A1 sagittal) and 2.2e-2 (Solo-12 transversal, from one link's product of inertia); a wrong
/// symmetry or a real change is far larger: 0.29 for A1's front-hind reflection (its legs are not
/// mirror images), 0.69 to 1.05 for one leg 20 % heavier, 0.13 to 0.15 for one link 10 % shorter.
/// 5e-2 accepts the first group, with its defect reported, and rejects the second.
pub const DEFAULT_TOLERANCE: f64 = 5e-2;

/// A defect at most this is exact up to round-off.
pub const EXACT: f64 = 1e-9;

/// Settings of a detection.
#[derive(Debug, Clone)]
pub struct DetectOptions {
    /// The base link (default: the URDF's root).
    pub base: Option<String>,
    /// Largest momentum defect accepted.
    pub tolerance: f64,
    /// Random states the defect is measured on.
    pub samples: usize,
    /// Their seed.
    pub seed: u64,
}

impl Default for DetectOptions {
    fn default() -> Self {
        Self {
            base: None,
            tolerance: DEFAULT_TOLERANCE,
            samples: 200,
            seed: 0,
        }
    }
}

/// What became of a candidate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Accepted: defect at most [`EXACT`].
    Exact,
    /// Accepted: defect above [`EXACT`], at most the tolerance (a near-symmetry).
    AcceptedWithDefect,
    /// Rejected: no branch permutation, or a defect above the tolerance.
    Rejected,
}

impl Verdict {
    /// `exact`, `accepted-with-defect` or `rejected`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Exact => "exact",
            Verdict::AcceptedWithDefect => "accepted-with-defect",
            Verdict::Rejected => "rejected",
        }
    }

    /// Whether the candidate is part of the group.
    pub fn accepted(self) -> bool {
        !matches!(self, Verdict::Rejected)
    }
}

/// One candidate as it was tried.
#[derive(Debug, Clone)]
pub struct CandidateReport {
    /// The candidate.
    pub candidate: Candidate,
    /// What it is, in words.
    pub words: String,
    /// Its branch permutation and joint signs, when every branch has an image.
    pub action: Option<Action>,
    /// Its momentum defect, when it has an action.
    pub defect: Option<f64>,
    /// The verdict.
    pub verdict: Verdict,
    /// Why, in one sentence naming the branches involved.
    pub reason: String,
    /// Inertial differences between bodies and their images, largest first.
    pub mismatches: Vec<Mismatch>,
}

/// A generator of the detected group as the file writes it.
#[derive(Debug, Clone)]
pub struct DetectedGenerator {
    /// The entry.
    pub entry: GeneratorEntry,
    /// Its action on the robot.
    pub action: Action,
    /// What it does, in words (the file's comment).
    pub words: String,
    /// Its momentum defect.
    pub defect: f64,
}

/// A detected group and everything that went into it.
#[derive(Debug, Clone)]
pub struct Detection {
    /// The robot's tree, branches named and ordered as the file lists them.
    pub tree: KinematicTree,
    /// The base link; `R_g` acts on vectors in its frame.
    pub base: String,
    /// The tolerance used.
    pub tolerance: f64,
    /// Settings of the defect.
    pub samples: usize,
    /// Seed of the defect's states.
    pub seed: u64,
    /// Every candidate tried.
    pub candidates: Vec<CandidateReport>,
    /// The whole group (key and name as the file writes them).
    pub group: Group,
    /// Generators written to the file: those that generate the group first, then one for each
    /// order-2 subgroup not already generated by one of them.
    pub generators: Vec<DetectedGenerator>,
    /// How many of [`Detection::generators`] generate the whole group.
    pub group_generators: usize,
    /// Named groups: key, generator names, comment.
    pub groups: Vec<(String, Vec<String>, String)>,
    /// Momentum defect of every non-identity element of the group, by element name.
    pub element_defects: Vec<(String, f64)>,
}

/// Detects the symmetry group of a description.
///
/// # Errors
/// A tolerance that is not a positive finite number, a base link that does not exist or hangs
/// below an actuated joint, a robot with no branches or whose base carries fewer than two (no
/// detectable base), or a defect that cannot be measured.
pub fn detect(description: Description, options: &DetectOptions) -> Result<Detection> {
    let path = description.path.clone();
    if !(options.tolerance.is_finite() && options.tolerance > 0.0) {
        return Err(MorphologyError::Detection {
            path,
            problem: format!(
                "the tolerance must be a positive number, not {}",
                options.tolerance
            ),
        });
    }
    let found = KinematicTree::new(
        description.clone(),
        &TreeOptions {
            base: options.base.clone(),
            branches: None,
        },
    )?;
    check_base(&found)?;
    let feet: Vec<String> = found.foot_names().iter().map(|s| s.to_string()).collect();
    let names = branch_names(&feet);
    let tree = KinematicTree::new(
        description,
        &TreeOptions {
            base: options.base.clone(),
            branches: Some(names.iter().cloned().zip(feet.iter().cloned()).collect()),
        },
    )?;
    let base = tree.description.links[tree.bodies[0].frame_link]
        .name
        .clone();
    let geometry = RobotGeometry::of(&tree)?;
    let max_class = (0..tree.branches.len())
        .map(|c| tree.branches.iter().filter(|b| b.class == c).count())
        .max()
        .unwrap_or(1);
    let robot = Robot {
        tree,
        symmetry: None,
    };
    let reports = candidates::candidates(&geometry, &names, max_class)
        .into_iter()
        .map(|c| try_candidate(c, &geometry, &robot, options))
        .collect::<Result<Vec<_>>>()?;
    assemble(robot.tree, base, reports, options)
}

/// Refuses a tree whose base does not carry at least two branches: there is nothing a symmetry
/// could permute, or the URDF is rooted somewhere other than the body its legs meet at.
fn check_base(tree: &KinematicTree) -> Result<()> {
    let base_joints: Vec<&str> = tree
        .joints
        .iter()
        .filter(|j| j.parent == 0)
        .map(|j| j.name.as_str())
        .collect();
    if base_joints.len() >= 2 {
        return Ok(());
    }
    let base = &tree.description.links[tree.bodies[0].frame_link].name;
    Err(MorphologyError::NoBase {
        path: tree.description.path.clone(),
        problem: format!(
            "the base link \"{base}\" (the URDF's root unless one is named) carries {} actuated \
             joint{}{}, so no body is where two or more branches meet; a symmetry permutes branches \
             that leave one base",
            base_joints.len(),
            if base_joints.len() == 1 { "" } else { "s" },
            match base_joints.first() {
                Some(j) => format!(" (\"{j}\")"),
                None => String::new(),
            }
        ),
    })
}

/// Branch names from foot names: the longest common suffix that starts at a separator
/// (`_foot`, `_FOOT`) is dropped when that leaves distinct, non-empty names.
pub fn branch_names(feet: &[String]) -> Vec<String> {
    if feet.len() < 2 {
        return feet.to_vec();
    }
    let first = &feet[0];
    let mut len = first.len();
    for f in &feet[1..] {
        let common = first
            .bytes()
            .rev()
            .zip(f.bytes().rev())
            .take_while(|(a, b)| a == b)
            .count();
        len = len.min(common);
    }
    let suffix = &first[first.len() - len..];
    let cut = match suffix.find(['_', '-', '.']) {
        Some(k) => &suffix[k..],
        None => return feet.to_vec(),
    };
    let names: Vec<String> = feet
        .iter()
        .map(|f| f[..f.len() - cut.len()].to_string())
        .collect();
    let mut sorted = names.clone();
    sorted.sort();
    sorted.dedup();
    if names.iter().any(|n| n.is_empty()) || sorted.len() != names.len() {
        feet.to_vec()
    } else {
        names
    }
}

/// Matches one candidate and measures its defect.
fn try_candidate(
    candidate: Candidate,
    geometry: &RobotGeometry,
    robot: &Robot,
    options: &DetectOptions,
) -> Result<CandidateReport> {
    let words = naming::isometry_words(&naming::shape(&candidate.rotation));
    let (perm, signs, mismatches) =
        match match_candidate(&candidate.rotation, geometry, &robot.tree) {
            Matching::Unmatched(reason) => {
                return Ok(CandidateReport {
                    candidate,
                    words,
                    action: None,
                    defect: None,
                    verdict: Verdict::Rejected,
                    reason,
                    mismatches: Vec::new(),
                })
            }
            Matching::Matched {
                perm,
                signs,
                mismatches,
            } => (perm, signs, mismatches),
        };
    let action = Action {
        perm,
        rotation: candidate.rotation,
        signs,
    };
    let entry = entry("candidate", &action, &robot.tree);
    let path = robot.tree.description.path.clone();
    let group = match Group::generate("candidate", &[&entry], &robot.tree, &path) {
        Ok(g) => g,
        Err(e) => {
            return Ok(CandidateReport {
                candidate,
                words,
                action: Some(action),
                defect: None,
                verdict: Verdict::Rejected,
                reason: format!("its action does not generate a group: {e}"),
                mismatches,
            })
        }
    };
    let defect = symmetry_defect(robot, &group, options.samples, options.seed)?
        .first()
        .map(|(_, d)| *d)
        .unwrap_or(f64::INFINITY);
    let worst = || match mismatches.first() {
        Some(m) => format!("; largest difference: {}", m.what),
        None => String::new(),
    };
    let (verdict, reason) = if defect <= EXACT {
        (Verdict::Exact, format!("defect {defect:.3e}: exact"))
    } else if defect <= options.tolerance {
        (
            Verdict::AcceptedWithDefect,
            format!(
                "defect {defect:.3e} within the tolerance {:e}: a near-symmetry{}",
                options.tolerance,
                worst()
            ),
        )
    } else {
        (
            Verdict::Rejected,
            format!(
                "defect {defect:.3e} above the tolerance {:e}{}",
                options.tolerance,
                worst()
            ),
        )
    };
    Ok(CandidateReport {
        candidate,
        words,
        action: Some(action),
        defect: Some(defect),
        verdict,
        reason,
        mismatches,
    })
}

/// The file's entry for an action.
fn entry(name: &str, action: &Action, tree: &KinematicTree) -> GeneratorEntry {
    let r: Matrix3<f64> = action.rotation;
    GeneratorEntry {
        name: name.to_string(),
        permutation: action
            .perm
            .iter()
            .map(|&j| tree.branches[j].name.clone())
            .collect(),
        rotation: [0, 1, 2].map(|i| [0, 1, 2].map(|j| r[(i, j)])),
        joint_signs: action.signs.clone(),
    }
}

/// Order in which accepted candidates are tried as generators: reflections before rotations
/// before the rest; the sagittal, then the transversal mirror first; rotations about z first and
/// of the highest order first (one generator for C6, not two).
fn preference(c: &Candidate) -> (usize, usize, usize) {
    let axis_rank = |v: &nalgebra::Vector3<f64>, order: [usize; 3]| {
        (0..3)
            .find(|&k| (v.abs() - nalgebra::Vector3::ith(k, 1.0)).abs().max() < 1e-9)
            .map(|k| order[k])
            .unwrap_or(3)
    };
    match c.kind {
        IsometryKind::Reflection { normal } => (0, axis_rank(&normal, [1, 0, 2]), 0),
        IsometryKind::Rotation { axis, order } => {
            (1, axis_rank(&axis, [1, 2, 0]), usize::MAX - order)
        }
        IsometryKind::RotoReflection { axis, order } => {
            (2, axis_rank(&axis, [1, 2, 0]), usize::MAX - order)
        }
        IsometryKind::Inversion => (3, 0, 0),
    }
}

/// The group, its generators, its named subgroups and every element's defect.
fn assemble(
    tree: KinematicTree,
    base: String,
    reports: Vec<CandidateReport>,
    options: &DetectOptions,
) -> Result<Detection> {
    let path = tree.description.path.clone();
    let names: Vec<String> = tree.branches.iter().map(|b| b.name.clone()).collect();
    let mut accepted: Vec<&CandidateReport> = reports
        .iter()
        .filter(|r| r.verdict.accepted() && r.action.is_some())
        .collect();
    accepted.sort_by_key(|r| preference(&r.candidate));

    // Greedy generators: a candidate joins when the group so far does not hold it.
    let mut generators: Vec<DetectedGenerator> = Vec::new();
    let mut taken: Vec<String> = Vec::new();
    let mut group = Group::trivial(&tree);
    // The candidates' rotations, made exact where they close into a finite group within
    // tolerance (a description written with few decimals leaves them near, not on, the group).
    let approximate: Vec<Action> = accepted.iter().filter_map(|r| r.action.clone()).collect();
    let actions = exact::exact_actions(&approximate).unwrap_or(approximate);
    for (report, action) in accepted.iter().zip(&actions) {
        if group.elements.iter().any(|e| same(&e.action, action)) {
            continue;
        }
        let shape = naming::shape(&action.rotation);
        let name = unique(naming::generator_name(&shape), &taken);
        taken.push(name.clone());
        generators.push(DetectedGenerator {
            entry: entry(&name, action, &tree),
            action: action.clone(),
            words: describe(&shape, action, &names),
            defect: report.defect.unwrap_or(f64::INFINITY),
        });
        let entries: Vec<&GeneratorEntry> = generators.iter().map(|g| &g.entry).collect();
        group = Group::generate("detected", &entries, &tree, &path)?;
    }
    let group_generators = generators.len();
    let key = group.name.to_lowercase();
    group.key = key.clone();

    // Every element's defect, measured as a generator of its own.
    let robot = Robot {
        tree,
        symmetry: None,
    };
    let mut all = group.clone();
    all.generators = (1..group.order()).collect();
    all.generator_names = group.elements[1..].iter().map(|e| e.name.clone()).collect();
    let element_defects = if all.generators.is_empty() {
        Vec::new()
    } else {
        symmetry_defect(&robot, &all, options.samples, options.seed)?
    };
    // A generator's defect as written: measured on the rotation the file holds (the exact one,
    // where the candidates' were made exact), not on the candidate's.
    for (g, &element) in generators.iter_mut().zip(&group.generators) {
        if let Some((_, d)) = element.checked_sub(1).and_then(|i| element_defects.get(i)) {
            g.defect = *d;
        }
    }
    let tree = robot.tree;

    // Named groups: the whole group, then each order-2 subgroup (`c2` the sagittal one).
    let mut groups: Vec<(String, Vec<String>, String)> = Vec::new();
    if group.order() > 1 {
        groups.push((
            key.clone(),
            generators.iter().map(|g| g.entry.name.clone()).collect(),
            format!(
                "{} (order {}): the whole group found",
                group.name,
                group.order()
            ),
        ));
    }
    if group.order() > 2 {
        for (a, element) in group.elements.iter().enumerate().skip(1) {
            if group.element_order(a) != 2 {
                continue;
            }
            let shape = naming::shape(&element.action.rotation);
            let name = match generators.iter().find(|g| same(&g.action, &element.action)) {
                Some(g) => g.entry.name.clone(),
                None => {
                    let name = unique(naming::generator_name(&shape), &taken);
                    taken.push(name.clone());
                    let defect = element_defects
                        .iter()
                        .find(|(n, _)| *n == element.name)
                        .map(|(_, d)| *d)
                        .unwrap_or(f64::INFINITY);
                    generators.push(DetectedGenerator {
                        entry: entry(&name, &element.action, &tree),
                        action: element.action.clone(),
                        words: format!(
                            "{} (= {})",
                            describe(&shape, &element.action, &names),
                            element.name
                        ),
                        defect,
                    });
                    name
                }
            };
            let sagittal = matches!(naming::generator_name(&shape).as_str(), "gs");
            let sub_key = if sagittal && !groups.iter().any(|(k, _, _)| k == "c2") {
                "c2".to_string()
            } else {
                format!("c2-{name}")
            };
            groups.push((
                sub_key,
                vec![name.clone()],
                format!("C2 {{e, {name}}}: {}", naming::isometry_words(&shape)),
            ));
        }
    }
    Ok(Detection {
        tree,
        base,
        tolerance: options.tolerance,
        samples: options.samples,
        seed: options.seed,
        candidates: reports,
        group,
        generators,
        group_generators,
        groups,
        element_defects,
    })
}

fn describe(shape: &Shape, action: &Action, names: &[String]) -> String {
    let branches = naming::branch_words(shape, &action.perm, names);
    if branches.is_empty() {
        naming::isometry_words(shape)
    } else {
        format!("{}: {branches}", naming::isometry_words(shape))
    }
}

fn same(a: &Action, b: &Action) -> bool {
    a.perm == b.perm && (a.rotation - b.rotation).abs().max() < 1e-9
}

fn unique(name: String, taken: &[String]) -> String {
    if !taken.contains(&name) {
        return name;
    }
    (2..)
        .map(|k| format!("{name}_{k}"))
        .find(|n| !taken.contains(n))
        .unwrap_or(name)
}

impl Detection {
    /// The symmetry file, with `urdf` as its description path (relative to where it is written).
    pub fn symmetry_file(&self, urdf: &Path, written_at: &Path) -> SymmetryFile {
        let mut groups = BTreeMap::new();
        for (key, names, _) in &self.groups {
            groups.insert(key.clone(), names.clone());
        }
        SymmetryFile {
            urdf: urdf.to_path_buf(),
            base: Some(self.base.clone()),
            branches: Some(
                self.tree
                    .branches
                    .iter()
                    .map(|b| BranchEntry {
                        name: b.name.clone(),
                        foot: self.tree.description.links[self.tree.feet[b.foot].link]
                            .name
                            .clone(),
                    })
                    .collect(),
            ),
            generators: self.generators.iter().map(|g| g.entry.clone()).collect(),
            groups,
            path: written_at.to_path_buf(),
        }
    }

    /// The `symmetry.toml` text: [`Detection::symmetry_file`] with comments.
    pub fn render(&self, urdf: &Path, written_at: &Path) -> String {
        let file = self.symmetry_file(urdf, written_at);
        let accepted = self
            .candidates
            .iter()
            .filter(|c| c.verdict.accepted())
            .count();
        let comments = write::Comments {
            header: vec![
                format!(
                    "Symmetry of \"{}\", detected by `mshgnn detect-symmetry` from its URDF alone.",
                    self.tree.description.name
                ),
                format!(
                    "{} candidates tried, {accepted} accepted (momentum defect at most {:e}, {} states, seed {}).",
                    self.candidates.len(),
                    self.tolerance,
                    self.samples,
                    self.seed
                ),
                format!(
                    "R_g acts on vectors in the frame of the base link \"{}\"; branches are named from their feet.",
                    self.base
                ),
                "joint_signs: q'[perm(i)][k] = joint_signs[i][k] * q[i][k] (pseudo-vector rule det(R) R on revolute axes).".into(),
            ],
            generators: self
                .generators
                .iter()
                .map(|g| {
                    let kind = if g.defect <= EXACT { "exact" } else { "near-symmetry" };
                    format!("{}; defect {:.3e} ({kind})", g.words, g.defect)
                })
                .collect(),
            groups: self
                .groups
                .iter()
                .map(|(k, _, c)| (k.clone(), c.clone()))
                .collect(),
        };
        write::render(&file, &comments)
    }
}

/// `target` relative to the folder `from` (both as given, made absolute against the current
/// folder): what a symmetry file in `from` writes as its `urdf`. The absolute path when the two
/// share nothing below the file system's root (a `../../..` chain would break when either moves).
pub fn relative_path(target: &Path, from: &Path) -> PathBuf {
    let absolute = |p: &Path| {
        std::fs::canonicalize(p).unwrap_or_else(|_| {
            std::env::current_dir()
                .map(|d| d.join(p))
                .unwrap_or_else(|_| p.to_path_buf())
        })
    };
    let (t, f) = (absolute(target), absolute(from));
    let tc: Vec<_> = t.components().collect();
    let fc: Vec<_> = f.components().collect();
    let common = tc.iter().zip(&fc).take_while(|(a, b)| a == b).count();
    if common <= 1 {
        return t;
    }
    let mut out = PathBuf::new();
    for _ in common..fc.len() {
        out.push("..");
    }
    for c in &tc[common..] {
        out.push(c.as_os_str());
    }
    out
}
