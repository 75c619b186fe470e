//! The typed heterogeneous graph of an MS-HGNN or MI-HGNN (paper, Methodology steps 2-5).

use crate::cayley::cayley_edge_types;
use crate::edges::EdgeType;
use crate::error::GraphError;
use crate::nodes::{BaseNode, BranchClass, FootNode, JointNode};
use crate::types::{Aggregation, NodeType};
use mshgnn_morphology::{Group, KinematicTree};

/// Which construction a graph follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GraphKind {
    /// MS-HGNN: |G| base nodes, instances `(p, q)` with orbit completion, Cayley edges.
    MsHgnn,
    /// MI-HGNN: one base node, every leg one class, no reflections.
    MiHgnn,
}

impl GraphKind {
    /// Lower-case name, as used in configs and JSON.
    pub fn name(self) -> &'static str {
        match self {
            GraphKind::MsHgnn => "ms-hgnn",
            GraphKind::MiHgnn => "mi-hgnn",
        }
    }
}

/// Construction options that do not depend on the group.
///
/// The graph does not know the learning task; whoever builds it (the model's network builder)
/// decides from what the task reads and predicts whether the feet are needed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GraphOptions {
    /// Build a foot node per branch instance, with the `foot->joint` and `joint->foot` edge
    /// types. Without them the graph has base and joint nodes only, as the reference's momentum
    /// graph (docs/reference.md#parameter-counts).
    pub feet: bool,
}

impl Default for GraphOptions {
    /// Base, joint and foot nodes (paper, Methodology, step 2).
    fn default() -> Self {
        Self { feet: true }
    }
}

/// A typed heterogeneous graph with fixed node instances and edge types.
#[derive(Debug, Clone)]
pub struct HeteroGraph {
    /// The construction.
    pub kind: GraphKind,
    /// The group the graph is built for (trivial for MI-HGNN).
    pub group: Group,
    /// Branch classes `q`.
    pub classes: Vec<BranchClass>,
    /// Base nodes, index = element `p`.
    pub base: Vec<BaseNode>,
    /// Joint nodes, ordered by class, element, then DOF.
    pub joints: Vec<JointNode>,
    /// Foot nodes, ordered by class, then element; empty when built without feet
    /// ([`GraphOptions::feet`]).
    pub feet: Vec<FootNode>,
    /// Edge types: Cayley types first, then base<->joint per class, then the shared kinematic types.
    pub edge_types: Vec<EdgeType>,
}

/// First and last joint-node index of every instance, used to wire the kinematic edges.
struct Instance {
    element: usize,
    class: usize,
    joints: Vec<usize>,
    foot: Option<usize>,
}

impl HeteroGraph {
    /// The MS-HGNN graph of `tree` under `group`.
    ///
    /// Classes `q` are the branch orbits; instance `(p, q)` is branch `g_p . b_q` for every `p`, so
    /// an orbit smaller than |G| repeats physical branches (orbit completion, step 4).
    pub fn ms_hgnn(tree: &KinematicTree, group: &Group) -> Result<Self, GraphError> {
        Self::ms_hgnn_with(tree, group, GraphOptions::default())
    }

    /// [`ms_hgnn`](Self::ms_hgnn) with construction `options` (e.g. without foot nodes).
    pub fn ms_hgnn_with(
        tree: &KinematicTree,
        group: &Group,
        options: GraphOptions,
    ) -> Result<Self, GraphError> {
        let classes: Vec<BranchClass> = group
            .branch_orbits()
            .into_iter()
            .map(|orbit| BranchClass {
                name: tree.branches[orbit[0]].name.clone(),
                representative: orbit[0],
                orbit,
            })
            .collect();
        let elements: Vec<usize> = (0..group.order()).collect();
        Self::assemble(
            GraphKind::MsHgnn,
            tree,
            group.clone(),
            classes,
            |class, p| group.elements[p].action.perm[class.representative],
            &elements,
            options,
        )
    }

    /// The MI-HGNN graph: one base node, every branch an instance of one class.
    pub fn mi_hgnn(tree: &KinematicTree) -> Result<Self, GraphError> {
        Self::mi_hgnn_with(tree, GraphOptions::default())
    }

    /// [`mi_hgnn`](Self::mi_hgnn) with construction `options` (e.g. without foot nodes).
    pub fn mi_hgnn_with(tree: &KinematicTree, options: GraphOptions) -> Result<Self, GraphError> {
        if let Some(b) = tree
            .branches
            .iter()
            .find(|b| b.class != tree.branches[0].class)
        {
            return Err(GraphError::Construction {
                kind: "mi-hgnn".into(),
                robot: tree.description.name.clone(),
                problem: format!(
                    "branch \"{}\" is not structurally identical to \"{}\"; MI-HGNN puts every leg in one class",
                    b.name, tree.branches[0].name
                ),
            });
        }
        let group = Group::trivial(tree);
        let class = BranchClass {
            name: "leg".into(),
            representative: 0,
            orbit: (0..tree.branches.len()).collect(),
        };
        // One "element" per physical branch: MI-HGNN instances are the branches themselves.
        let branches: Vec<usize> = (0..tree.branches.len()).collect();
        let mut graph = Self::assemble(
            GraphKind::MiHgnn,
            tree,
            group,
            vec![class],
            |_, b| b,
            &branches,
            options,
        )?;
        for j in graph.joints.iter_mut() {
            j.element = 0;
        }
        for f in graph.feet.iter_mut() {
            f.element = 0;
        }
        Ok(graph)
    }

    fn assemble(
        kind: GraphKind,
        tree: &KinematicTree,
        group: Group,
        classes: Vec<BranchClass>,
        branch_of: impl Fn(&BranchClass, usize) -> usize,
        instances_per_class: &[usize],
        options: GraphOptions,
    ) -> Result<Self, GraphError> {
        let mut joints = Vec::new();
        let mut feet = Vec::new();
        let mut instances = Vec::new();
        for (q, class) in classes.iter().enumerate() {
            for &p in instances_per_class {
                let branch = branch_of(class, p);
                let b = &tree.branches[branch];
                let first = joints.len();
                for (dof, &joint) in b.joints.iter().enumerate() {
                    joints.push(JointNode {
                        element: p,
                        class: q,
                        branch,
                        dof,
                        joint,
                    });
                }
                instances.push(Instance {
                    element: p,
                    class: q,
                    joints: (first..joints.len()).collect(),
                    foot: options.feet.then_some(feet.len()),
                });
                if options.feet {
                    feet.push(FootNode {
                        element: p,
                        class: q,
                        branch,
                        foot: b.foot,
                    });
                }
            }
        }
        let n_base = group.order();
        let mut edge_types = if kind == GraphKind::MsHgnn {
            cayley_edge_types(&group)
        } else {
            Vec::new()
        };
        let suffix = |q: usize| {
            if classes.len() > 1 {
                format!("/{}", classes[q].name)
            } else {
                String::new()
            }
        };
        for q in 0..classes.len() {
            let down: Vec<(usize, usize)> = instances
                .iter()
                .filter(|i| i.class == q)
                .filter_map(|i| i.joints.first().map(|&j| (i.element.min(n_base - 1), j)))
                .collect();
            edge_types.push(EdgeType {
                name: format!("base->joint{}", suffix(q)),
                src: NodeType::Base,
                dst: NodeType::Joint,
                edges: down.clone(),
                aggregation: Aggregation::Add,
            });
            edge_types.push(EdgeType {
                name: format!("joint->base{}", suffix(q)),
                src: NodeType::Joint,
                dst: NodeType::Base,
                edges: down.iter().map(|&(b, j)| (j, b)).collect(),
                aggregation: Aggregation::Add,
            });
        }
        let mut jj = Vec::new();
        let mut fj = Vec::new();
        for inst in &instances {
            for w in inst.joints.windows(2) {
                jj.push((w[0], w[1]));
                jj.push((w[1], w[0]));
            }
            if let (Some(foot), Some(&last)) = (inst.foot, inst.joints.last()) {
                fj.push((foot, last));
            }
        }
        edge_types.push(EdgeType {
            name: "joint->joint".into(),
            src: NodeType::Joint,
            dst: NodeType::Joint,
            edges: jj,
            aggregation: Aggregation::Add,
        });
        // The foot relations exist with the foot nodes: a graph without feet has no edge type
        // into or out of an empty node set.
        if options.feet {
            edge_types.push(EdgeType {
                name: "foot->joint".into(),
                src: NodeType::Foot,
                dst: NodeType::Joint,
                edges: fj.clone(),
                aggregation: Aggregation::Add,
            });
            edge_types.push(EdgeType {
                name: "joint->foot".into(),
                src: NodeType::Joint,
                dst: NodeType::Foot,
                edges: fj.iter().map(|&(f, j)| (j, f)).collect(),
                aggregation: Aggregation::Add,
            });
        }
        let graph = Self {
            kind,
            group,
            classes,
            base: (0..n_base).map(|element| BaseNode { element }).collect(),
            joints,
            feet,
            edge_types,
        };
        graph.validate()?;
        Ok(graph)
    }

    /// Number of nodes of a type.
    pub fn count(&self, t: NodeType) -> usize {
        match t {
            NodeType::Base => self.base.len(),
            NodeType::Joint => self.joints.len(),
            NodeType::Foot => self.feet.len(),
        }
    }

    /// Node counts per type, `[base, joint, foot]`.
    pub fn counts(&self) -> [usize; 3] {
        NodeType::ALL.map(|t| self.count(t))
    }

    /// Checks the invariants: index bounds, orbit completeness, Cayley closure, and that every node
    /// type with nodes receives at least one edge type.
    pub fn validate(&self) -> Result<(), GraphError> {
        let bad = |m: String| Err(GraphError::Invalid(m));
        for et in &self.edge_types {
            let (ns, nd) = (self.count(et.src), self.count(et.dst));
            if let Some(&(s, d)) = et.edges.iter().find(|&&(s, d)| s >= ns || d >= nd) {
                return bad(format!(
                    "edge type {} has edge {s}->{d} out of bounds ({ns} {} and {nd} {} nodes)",
                    et.name, et.src, et.dst
                ));
            }
        }
        for t in NodeType::ALL {
            if self.count(t) > 0
                && !self
                    .edge_types
                    .iter()
                    .any(|et| et.dst == t && !et.edges.is_empty())
            {
                return bad(format!("no edge type sends to the {t} nodes"));
            }
        }
        if self.kind == GraphKind::MsHgnn {
            let n = self.group.order();
            for q in 0..self.classes.len() {
                // An instance is seen by its foot or, in a graph without feet, its joints; a
                // class without any node (no feet and no joints) has nothing to complete.
                let mut seen = vec![false; n];
                let elements = self
                    .feet
                    .iter()
                    .filter(|f| f.class == q)
                    .map(|f| f.element)
                    .chain(
                        self.joints
                            .iter()
                            .filter(|j| j.class == q)
                            .map(|j| j.element),
                    );
                let mut any = false;
                for p in elements {
                    if p >= n {
                        return bad(format!(
                            "a node of class {} names element {p} of a group of order {n}",
                            self.classes[q].name
                        ));
                    }
                    seen[p] = true;
                    any = true;
                }
                if !any {
                    continue;
                }
                if let Some(p) = seen.iter().position(|s| !s) {
                    return bad(format!(
                        "orbit of class {} is incomplete: no instance for element {}",
                        self.classes[q].name, self.group.elements[p].name
                    ));
                }
            }
            for et in self
                .edge_types
                .iter()
                .filter(|et| et.src == NodeType::Base && et.dst == NodeType::Base)
            {
                let mut indeg = vec![0; n];
                for &(_, d) in &et.edges {
                    indeg[d] += 1;
                }
                if indeg.iter().any(|&d| d != 1) {
                    return bad(format!(
                        "Cayley edge type {} does not give every base node exactly one in-edge",
                        et.name
                    ));
                }
            }
        }
        Ok(())
    }
}
