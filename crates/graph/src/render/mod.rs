//! Pictures of a [`HeteroGraph`]: Graphviz DOT text ([`to_dot`]) and a standalone SVG drawn with
//! our own layout ([`to_svg`]), no Graphviz needed.
//!
//! Both name every node by its type letter and index within its type (`b0`, `j5`, `f2`, see
//! [`node_id`]), fill nodes by their group element `p` and colour edges by their edge type.

mod dot;
mod layout;
mod svg;

pub use dot::to_dot;
pub use svg::to_svg;

use crate::hetero::{GraphKind, HeteroGraph};
use crate::types::NodeType;
use mshgnn_morphology::KinematicTree;
use std::collections::HashSet;

/// Identifier of a node in both pictures: `b`, `j` or `f` followed by its index within its type.
pub fn node_id(t: NodeType, index: usize) -> String {
    let letter = match t {
        NodeType::Base => 'b',
        NodeType::Joint => 'j',
        NodeType::Foot => 'f',
    };
    format!("{letter}{index}")
}

/// Escapes text for XML/SVG/HTML character data and attribute values (`&`, `<`, `>`, `"`, `'`).
pub fn escape_xml(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Control characters other than tab and newline are not allowed in XML 1.0.
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' && c != '\r' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// Escapes text for the inside of a double-quoted DOT string: `\` and `"` are backslashed and line
/// breaks become `\n`, so the text is shown literally.
pub fn escape_dot(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '"' => out.push_str("\\\""),
            '\n' => out.push_str("\\n"),
            '\r' => {}
            c => out.push(c),
        }
    }
    out
}

/// Fill colours of group elements: light, mutually distinct, dark text stays legible on them.
const ELEMENT_FILLS: [&str; 12] = [
    "#a6cee3", "#fdbf6f", "#b2df8a", "#fb9a99", "#cab2d6", "#ffff99", "#8dd3c7", "#fccde5",
    "#d9d9d9", "#bebada", "#ccebc5", "#ffed6f",
];

/// Stroke colours of the Cayley edge types, in generator order.
const CAYLEY_COLOURS: [&str; 4] = ["#1f77b4", "#d62728", "#bcbd22", "#393b79"];
/// Stroke colours of the `base->joint` edge types, in class order.
const DOWN_COLOURS: [&str; 4] = ["#2ca02c", "#17becf", "#637939", "#6baed6"];
/// Stroke colours of the `joint->base` edge types, in class order.
const UP_COLOURS: [&str; 4] = ["#9467bd", "#636363", "#a55194", "#e6550d"];
/// Stroke colours of the shared kinematic edge types: the same in every picture.
const KINEMATIC_COLOURS: [(&str, &str); 3] = [
    ("joint->joint", "#ff7f0e"),
    ("foot->joint", "#8c564b"),
    ("joint->foot", "#e377c2"),
];

/// `#rrggbb` of an HSL colour (hue in degrees, saturation and lightness in `[0, 1]`).
fn hsl_hex(h: f64, s: f64, l: f64) -> String {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let hp = (h.rem_euclid(360.0)) / 60.0;
    let x = c * (1.0 - (hp % 2.0 - 1.0).abs());
    let (r, g, b) = match hp as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = l - c / 2.0;
    let byte = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    format!("#{:02x}{:02x}{:02x}", byte(r), byte(g), byte(b))
}

/// Fill colour of group element `p`.
pub(crate) fn element_fill(p: usize) -> String {
    match ELEMENT_FILLS.get(p) {
        Some(c) => (*c).to_string(),
        None => hsl_hex(p as f64 * 137.508, 0.65, 0.78),
    }
}

/// Spare colours tried for one edge type before one already in use is taken again.
///
/// The spare colours share a saturation and lightness, so only about 870 of them differ as
/// `#rrggbb` (one channel at its top, one at its bottom, the third between); a graph with more
/// edge types than that (about 435 branch classes, two edge types each) would search forever
/// for an unused one. Past the bound colours repeat; the legend still names every edge type.
const SPARE_TRIES: usize = 64;

/// Stroke colour of every edge type: saturated and distinct within a graph where the palettes and
/// [`SPARE_TRIES`] allow, picked by the type's role (Cayley, base to joint, joint to base,
/// kinematic) so that pictures of different graphs agree where they can.
pub(crate) fn edge_colours(graph: &HeteroGraph) -> Vec<String> {
    let mut used: Vec<String> = Vec::new();
    let mut taken: HashSet<String> = HashSet::new();
    let mut counters = [0usize; 4];
    let mut spare = 0usize;
    for et in &graph.edge_types {
        let fixed = KINEMATIC_COLOURS
            .iter()
            .find(|(n, _)| *n == et.name)
            .map(|(_, c)| *c);
        let family: Option<(usize, &[&str])> = match (et.src, et.dst) {
            (NodeType::Base, NodeType::Base) => Some((0, &CAYLEY_COLOURS)),
            (NodeType::Base, NodeType::Joint) => Some((1, &DOWN_COLOURS)),
            (NodeType::Joint, NodeType::Base) => Some((2, &UP_COLOURS)),
            _ => None,
        };
        let preferred = fixed.or_else(|| {
            family.and_then(|(f, colours)| {
                counters[f] += 1;
                colours.get(counters[f] - 1).copied()
            })
        });
        let colour = match preferred {
            Some(c) if !taken.contains(c) => c.to_string(),
            _ => spare_colour(&mut spare, &taken),
        };
        taken.insert(colour.clone());
        used.push(colour);
    }
    used
}

/// The next spare colour not in `taken`, along a golden-angle walk of hues from `*next`; after
/// [`SPARE_TRIES`] misses, the last one tried even though it is taken.
fn spare_colour(next: &mut usize, taken: &HashSet<String>) -> String {
    let mut colour = String::new();
    for _ in 0..SPARE_TRIES {
        colour = hsl_hex(*next as f64 * 137.508 + 20.0, 0.75, 0.38);
        *next += 1;
        if !taken.contains(&colour) {
            break;
        }
    }
    colour
}

/// Physical names of the nodes' joints and feet, with fallbacks for a tree that does not match.
pub(crate) struct Names<'a> {
    graph: &'a HeteroGraph,
    tree: &'a KinematicTree,
}

impl<'a> Names<'a> {
    pub(crate) fn new(graph: &'a HeteroGraph, tree: &'a KinematicTree) -> Self {
        Self { graph, tree }
    }

    /// The base link's name.
    pub(crate) fn base(&self) -> &'a str {
        let tree = self.tree;
        tree.bodies
            .first()
            .and_then(|b| tree.description.links.get(b.frame_link))
            .map_or("base", |l| l.name.as_str())
    }

    /// Name of group element `p`.
    pub(crate) fn element(&self, p: usize) -> &'a str {
        self.graph
            .group
            .elements
            .get(p)
            .map_or("?", |e| e.name.as_str())
    }

    /// Name of the physical branch `b`.
    pub(crate) fn branch(&self, b: usize) -> &'a str {
        self.tree.branches.get(b).map_or("?", |b| b.name.as_str())
    }

    /// Name of the physical thing node `(t, i)` reads: base link, joint or foot link.
    pub(crate) fn physical(&self, t: NodeType, i: usize) -> &'a str {
        let tree = self.tree;
        match t {
            NodeType::Base => self.base(),
            NodeType::Joint => self
                .graph
                .joints
                .get(i)
                .and_then(|j| tree.joints.get(j.joint))
                .map_or("?", |j| j.name.as_str()),
            NodeType::Foot => self
                .graph
                .feet
                .get(i)
                .and_then(|f| tree.feet.get(f.foot))
                .and_then(|f| tree.description.links.get(f.link))
                .map_or("?", |l| l.name.as_str()),
        }
    }

    /// Group element of node `(t, i)`.
    pub(crate) fn element_of(&self, t: NodeType, i: usize) -> usize {
        let g = self.graph;
        match t {
            NodeType::Base => g.base.get(i).map_or(0, |b| b.element),
            NodeType::Joint => g.joints.get(i).map_or(0, |j| j.element),
            NodeType::Foot => g.feet.get(i).map_or(0, |f| f.element),
        }
    }

    /// One-line description of node `(t, i)` for tooltips.
    pub(crate) fn describe(&self, t: NodeType, i: usize) -> String {
        let g = self.graph;
        let id = node_id(t, i);
        let class = |q: usize| g.classes.get(q).map_or("?", |c| c.name.as_str());
        match t {
            NodeType::Base => format!(
                "{id}: base node, element {}, link {}",
                self.element(self.element_of(t, i)),
                self.base()
            ),
            NodeType::Joint => match g.joints.get(i) {
                Some(j) => format!(
                    "{id}: joint node of instance ({}, {}) = branch {}, DOF {}, joint {}",
                    self.element(j.element),
                    class(j.class),
                    self.branch(j.branch),
                    j.dof,
                    self.physical(t, i)
                ),
                None => id,
            },
            NodeType::Foot => match g.feet.get(i) {
                Some(f) => format!(
                    "{id}: foot node of instance ({}, {}) = branch {}, foot {}",
                    self.element(f.element),
                    class(f.class),
                    self.branch(f.branch),
                    self.physical(t, i)
                ),
                None => id,
            },
        }
    }
}

/// `MS-HGNN` or `MI-HGNN`.
pub(crate) fn kind_label(kind: GraphKind) -> &'static str {
    match kind {
        GraphKind::MsHgnn => "MS-HGNN",
        GraphKind::MiHgnn => "MI-HGNN",
    }
}

/// Title line: robot, graph kind, group name, key and order.
pub(crate) fn title(graph: &HeteroGraph, tree: &KinematicTree) -> String {
    let g = &graph.group;
    match graph.kind {
        GraphKind::MsHgnn => format!(
            "{} \u{2014} {}, group {} ({}), order {}",
            tree.description.name,
            kind_label(graph.kind),
            g.name,
            g.key,
            g.order()
        ),
        GraphKind::MiHgnn => format!(
            "{} \u{2014} {} (one base node, every leg one class)",
            tree.description.name,
            kind_label(graph.kind)
        ),
    }
}

/// Second title line: node and edge counts.
pub(crate) fn subtitle(graph: &HeteroGraph) -> String {
    let [b, j, f] = graph.counts();
    let edges: usize = graph.edge_types.iter().map(|e| e.edges.len()).sum();
    format!(
        "{b} base + {j} joint + {f} foot nodes, {}, {}, {}",
        plural(graph.classes.len(), "class", "classes"),
        plural(graph.edge_types.len(), "edge type", "edge types"),
        plural(edges, "edge", "edges")
    )
}

/// `n thing` or `n things`.
pub(crate) fn plural(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// Whether every edge of a same-type edge type comes with its reverse (drawn without arrowheads).
pub(crate) fn is_symmetric(et: &crate::edges::EdgeType) -> bool {
    et.src == et.dst && et.edges.iter().all(|&(s, d)| et.edges.contains(&(d, s)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hsl_gives_known_colours() {
        assert_eq!(hsl_hex(0.0, 1.0, 0.5), "#ff0000");
        assert_eq!(hsl_hex(120.0, 1.0, 0.5), "#00ff00");
        assert_eq!(hsl_hex(240.0, 1.0, 0.5), "#0000ff");
    }

    #[test]
    fn spare_colours_end_when_every_one_is_taken() {
        // Every spare colour the walk can reach, taken: the search must still end, with a reuse.
        let mut next = 0;
        let all: HashSet<String> = (0..100_000)
            .map(|k| hsl_hex(k as f64 * 137.508 + 20.0, 0.75, 0.38))
            .collect();
        assert!(all.len() < 1000, "{} spare colours", all.len());
        let c = spare_colour(&mut next, &all);
        assert!(all.contains(&c));
        assert_eq!(next, SPARE_TRIES);
    }

    #[test]
    fn colours_are_distinct_well_past_the_palettes() {
        let fills: std::collections::HashSet<_> = (0..40).map(element_fill).collect();
        assert_eq!(fills.len(), 40);
    }
}
