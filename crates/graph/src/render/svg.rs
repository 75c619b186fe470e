//! A standalone SVG picture of a graph, with our own radial layout (see [`super::layout`]).

use super::layout::{layout, Layout, Point};
use super::{
    edge_colours, element_fill, escape_xml, is_symmetric, kind_label, node_id, plural, subtitle,
    title, Names,
};
use crate::hetero::{GraphKind, HeteroGraph};
use crate::types::NodeType;
use mshgnn_morphology::KinematicTree;
use std::collections::BTreeMap;
use std::fmt::Write;

/// Canvas width: a square drawing area and a legend panel on its right.
const WIDTH: f64 = 1240.0;
/// Canvas height.
const HEIGHT: f64 = 900.0;
/// Left edge of the legend panel.
const PANEL_X: f64 = 930.0;
/// Centre of the drawing.
const CENTRE: Point = Point { x: 462.0, y: 492.0 };
/// Radius of the circle the feet lie on.
const OUTER: f64 = 330.0;
/// Half width and half height of a base box.
const BASE_HALF: (f64, f64) = (30.0, 19.0);
/// Radius of a joint circle.
const JOINT_R: f64 = 15.0;
/// Circumradius of a foot triangle.
const FOOT_R: f64 = 19.0;
/// Control-point spacing between parallel edges (lanes) joining the same two nodes.
const LANE: f64 = 18.0;

/// Outline colour and width of each node type.
fn outline(t: NodeType) -> (&'static str, f64) {
    match t {
        NodeType::Base => ("#000000", 3.0),
        NodeType::Joint => ("#4d4d4d", 1.5),
        NodeType::Foot => ("#8b4513", 2.0),
    }
}

/// Node position.
fn pos(lay: &Layout, t: NodeType, i: usize) -> Point {
    let v = match t {
        NodeType::Base => &lay.base,
        NodeType::Joint => &lay.joints,
        NodeType::Foot => &lay.feet,
    };
    v.get(i).copied().unwrap_or(lay.centre)
}

/// Where the ray from node `(t, at)` towards `towards` leaves the node's shape.
fn boundary(t: NodeType, at: Point, towards: Point) -> Point {
    let (dx, dy) = (towards.x - at.x, towards.y - at.y);
    let len = dx.hypot(dy);
    if len < 1e-9 {
        return at;
    }
    let r = match t {
        NodeType::Base => {
            let tx = if dx.abs() > 1e-9 {
                BASE_HALF.0 / dx.abs()
            } else {
                f64::INFINITY
            };
            let ty = if dy.abs() > 1e-9 {
                BASE_HALF.1 / dy.abs()
            } else {
                f64::INFINITY
            };
            tx.min(ty) * len
        }
        NodeType::Joint => JOINT_R,
        NodeType::Foot => FOOT_R * 0.75,
    } + 1.5;
    Point::new(at.x + dx / len * r, at.y + dy / len * r)
}

/// Triangle points of a foot at `p`, pointing along `angle`.
fn triangle(p: Point, angle: f64, r: f64) -> String {
    (0..3)
        .map(|k| {
            let a = angle + k as f64 * std::f64::consts::TAU / 3.0;
            format!("{:.1},{:.1}", p.x + r * a.cos(), p.y + r * a.sin())
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// `text-anchor` for a label placed in direction `(dx, _)` from its node.
fn anchor(dx: f64) -> &'static str {
    if dx > 0.25 {
        "start"
    } else if dx < -0.25 {
        "end"
    } else {
        "middle"
    }
}

/// A node of an edge end: its type and index; ordered to give every node pair one canonical order.
type End = (usize, usize);

fn end(t: NodeType, i: usize) -> End {
    (t.index(), i)
}

/// One drawn lane between two nodes: edges of one edge type (both directions if the type is
/// symmetric, one direction otherwise).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct LaneKey {
    a: End,
    b: End,
    edge_type: usize,
    /// 0: both directions drawn on one lane; 1: a -> b; 2: b -> a.
    direction: u8,
}

/// The SVG path of every edge, keyed by `(edge type, edge index)`.
fn edge_paths(graph: &HeteroGraph, lay: &Layout) -> Vec<Vec<String>> {
    let mut lanes: BTreeMap<LaneKey, Vec<(usize, usize)>> = BTreeMap::new();
    for (k, et) in graph.edge_types.iter().enumerate() {
        let symmetric = is_symmetric(et);
        for (e, &(s, d)) in et.edges.iter().enumerate() {
            let (x, y) = (end(et.src, s), end(et.dst, d));
            let (a, b) = if x <= y { (x, y) } else { (y, x) };
            let direction = match (symmetric, x <= y) {
                (true, _) => 0,
                (false, true) => 1,
                (false, false) => 2,
            };
            lanes
                .entry(LaneKey {
                    a,
                    b,
                    edge_type: k,
                    direction,
                })
                .or_default()
                .push((k, e));
        }
    }
    let mut bundles: BTreeMap<(End, End), Vec<LaneKey>> = BTreeMap::new();
    for key in lanes.keys() {
        bundles.entry((key.a, key.b)).or_default().push(*key);
    }
    let node_type = |e: End| NodeType::ALL[e.0];
    let mut out: Vec<Vec<String>> = graph
        .edge_types
        .iter()
        .map(|et| vec![String::new(); et.edges.len()])
        .collect();
    for ((a, b), keys) in &bundles {
        let (ta, tb) = (node_type(*a), node_type(*b));
        let (pa, pb) = (pos(lay, ta, a.1), pos(lay, tb, b.1));
        let n = keys.len() as f64;
        for (li, key) in keys.iter().enumerate() {
            let lane = li as f64 - (n - 1.0) / 2.0;
            for &(k, e) in &lanes[key] {
                let et = &graph.edge_types[k];
                let (s, d) = et.edges[e];
                let (ts, td) = (et.src, et.dst);
                let (ps, pd) = (pos(lay, ts, s), pos(lay, td, d));
                if a == b {
                    out[k][e] = self_loop(lay, ts, ps, lane + (n - 1.0) / 2.0);
                    continue;
                }
                let len = pa.dist(pb).max(1e-9);
                // Left normal of the canonical direction a -> b.
                let nrm = ((pa.y - pb.y) / len, (pb.x - pa.x) / len);
                let mid = Point::new((pa.x + pb.x) / 2.0, (pa.y + pb.y) / 2.0);
                let mut offset = lane * LANE;
                if ta == NodeType::Base && tb == NodeType::Base {
                    // Cayley edges bend away from the centre.
                    let out_dir = (mid.x - lay.centre.x) * nrm.0 + (mid.y - lay.centre.y) * nrm.1;
                    let sign = if out_dir < -1e-6 { -1.0 } else { 1.0 };
                    offset += sign * 0.28 * len;
                }
                let c = Point::new(mid.x + nrm.0 * offset, mid.y + nrm.1 * offset);
                let (p0, p1) = (boundary(ts, ps, c), boundary(td, pd, c));
                out[k][e] = format!(
                    "M {:.1} {:.1} Q {:.1} {:.1} {:.1} {:.1}",
                    p0.x, p0.y, c.x, c.y, p1.x, p1.y
                );
            }
        }
    }
    out
}

/// A loop from a node to itself, pointing away from the centre; `k` widens nested loops.
fn self_loop(lay: &Layout, t: NodeType, p: Point, k: f64) -> String {
    let d = p.dist(lay.centre);
    let base_angle = if d < 1e-6 {
        -std::f64::consts::FRAC_PI_2
    } else {
        (p.y - lay.centre.y).atan2(p.x - lay.centre.x)
    };
    let reach = 45.0 + 15.0 * k;
    let spread = 0.45;
    let ctrl = |s: f64| Point::polar(p, reach, base_angle + s * spread);
    let (c0, c1) = (ctrl(-1.0), ctrl(1.0));
    let (p0, p1) = (boundary(t, p, c0), boundary(t, p, c1));
    format!(
        "M {:.1} {:.1} C {:.1} {:.1} {:.1} {:.1} {:.1} {:.1}",
        p0.x, p0.y, c0.x, c0.y, c1.x, c1.y, p1.x, p1.y
    )
}

/// The graph as a standalone SVG document (about 1240 x 900 px), laid out by us.
///
/// Base nodes lie on a ring in the centre (one node at the centre for a single base). Every branch
/// instance `(p, q)` is a chain of joint nodes ending in its foot, radiating outward in the
/// direction of its physical foot seen from above (front up, left on the left); instances are
/// spread evenly around the circle in that order, and each base node sits where its instances
/// are. Nodes are filled by group element `p`; shape and outline give the node type (base: box,
/// joint: circle, foot: triangle); edges are coloured by edge type, with arrowheads for directed
/// edge types (a type holding every edge in both directions is drawn without). Joint and foot
/// nodes carry their id and physical name, the chain's end its instance `(p, q) = branch`. A title
/// gives the robot, graph kind, group and counts; a legend lists elements, node types and every edge
/// type.
///
/// Every node shape carries `class="node <type>"` and `data-id`, every edge path `class="edge"`,
/// every edge-type legend entry `class="legend-edge"` and `data-edge-type`; all text is escaped.
pub fn to_svg(graph: &HeteroGraph, tree: &KinematicTree) -> String {
    let names = Names::new(graph, tree);
    let lay = layout(graph, tree, CENTRE, OUTER);
    let mut s = String::new();
    // `write!` to a String cannot fail.
    let _ = writeln!(s, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH}\" height=\"{HEIGHT}\" viewBox=\"0 0 {WIDTH} {HEIGHT}\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">"
    );
    let heading = title(graph, tree);
    let _ = writeln!(s, "<title>{}</title>", escape_xml(&heading));
    let _ = writeln!(s, "<desc>{}</desc>", escape_xml(&subtitle(graph)));

    // Arrowheads, one marker per directed edge type, in its colour.
    let colours = edge_colours(graph);
    s.push_str("<defs>\n");
    for (k, et) in graph.edge_types.iter().enumerate() {
        if !is_symmetric(et) {
            let _ = writeln!(
                s,
                "<marker id=\"arrow{k}\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"5.5\" markerHeight=\"5.5\" orient=\"auto\"><path d=\"M 0 0 L 10 5 L 0 10 z\" fill=\"{}\"/></marker>",
                colours[k]
            );
        }
    }
    s.push_str("</defs>\n");
    let _ = writeln!(
        s,
        "<rect x=\"0\" y=\"0\" width=\"{WIDTH}\" height=\"{HEIGHT}\" fill=\"#ffffff\"/>"
    );
    let _ = writeln!(
        s,
        "<text x=\"24\" y=\"38\" font-size=\"21\" font-weight=\"bold\" fill=\"#111111\">{}</text>",
        escape_xml(&heading)
    );
    let _ = writeln!(
        s,
        "<text x=\"24\" y=\"62\" font-size=\"14\" fill=\"#333333\">{}</text>",
        escape_xml(&subtitle(graph))
    );

    // Edges under the nodes.
    s.push_str("<g class=\"edges\" fill=\"none\" stroke-width=\"1.8\">\n");
    let paths = edge_paths(graph, &lay);
    for (k, et) in graph.edge_types.iter().enumerate() {
        let colour = &colours[k];
        let marker = marker_attr(et, k);
        let name = escape_xml(&et.name);
        for (e, &(a, b)) in et.edges.iter().enumerate() {
            let (ia, ib) = (node_id(et.src, a), node_id(et.dst, b));
            let _ = writeln!(
                s,
                "<path class=\"edge\" data-edge-type=\"{name}\" data-src=\"{ia}\" data-dst=\"{ib}\" d=\"{}\" stroke=\"{colour}\"{marker}><title>{name}: {ia} -&gt; {ib}</title></path>",
                paths[k][e]
            );
        }
    }
    s.push_str("</g>\n");

    // Nodes and their labels.
    s.push_str("<g class=\"nodes\">\n");
    for (i, p) in lay.base.iter().enumerate() {
        let el = names.element_of(NodeType::Base, i);
        let (stroke, width) = outline(NodeType::Base);
        let _ = writeln!(
            s,
            "<rect class=\"node base\" data-id=\"b{i}\" x=\"{:.1}\" y=\"{:.1}\" width=\"{}\" height=\"{}\" rx=\"7\" fill=\"{}\" stroke=\"{stroke}\" stroke-width=\"{width}\"><title>{}</title></rect>",
            p.x - BASE_HALF.0,
            p.y - BASE_HALF.1,
            2.0 * BASE_HALF.0,
            2.0 * BASE_HALF.1,
            element_fill(el),
            escape_xml(&names.describe(NodeType::Base, i))
        );
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\" font-weight=\"bold\" text-anchor=\"middle\" fill=\"#000000\">{}</text>",
            p.x,
            p.y + 0.5,
            escape_xml(names.element(el))
        );
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"9.5\" text-anchor=\"middle\" fill=\"#333333\">b{i}</text>",
            p.x,
            p.y + 13.0
        );
    }
    for inst in &lay.instances {
        let (ca, sa) = (inst.angle.cos(), inst.angle.sin());
        // Labels beside the chain; near-horizontal chains alternate sides to keep labels apart.
        let alternate = sa.abs() < 0.3;
        let mut chain: Vec<(NodeType, usize)> =
            inst.joints.iter().map(|&j| (NodeType::Joint, j)).collect();
        chain.extend(inst.foot.map(|f| (NodeType::Foot, f)));
        for (k, &(t, i)) in chain.iter().enumerate() {
            let p = pos(&lay, t, i);
            let el = names.element_of(t, i);
            let (stroke, width) = outline(t);
            let tip = escape_xml(&names.describe(t, i));
            let id = node_id(t, i);
            match t {
                NodeType::Foot => {
                    let _ = writeln!(
                        s,
                        "<polygon class=\"node foot\" data-id=\"{id}\" points=\"{}\" fill=\"{}\" stroke=\"{stroke}\" stroke-width=\"{width}\" stroke-linejoin=\"round\"><title>{tip}</title></polygon>",
                        triangle(p, inst.angle, FOOT_R),
                        element_fill(el)
                    );
                }
                _ => {
                    let _ = writeln!(
                        s,
                        "<circle class=\"node joint\" data-id=\"{id}\" cx=\"{:.1}\" cy=\"{:.1}\" r=\"{JOINT_R}\" fill=\"{}\" stroke=\"{stroke}\" stroke-width=\"{width}\"><title>{tip}</title></circle>",
                        p.x,
                        p.y,
                        element_fill(el)
                    );
                }
            }
            // Centroid of the triangle is its centre: the id fits inside either shape.
            let _ = writeln!(
                s,
                "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"9.5\" text-anchor=\"middle\" fill=\"#000000\">{id}</text>",
                p.x,
                p.y + 3.4
            );
            let side = if alternate && k % 2 == 1 { -1.0 } else { 1.0 };
            let (nx, ny) = (-sa * side, ca * side);
            let gap = if t == NodeType::Foot { 22.0 } else { 20.0 };
            let _ = writeln!(
                s,
                "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"10.5\" text-anchor=\"{}\" fill=\"#222222\">{}</text>",
                p.x + nx * gap,
                p.y + ny * gap + 3.8,
                anchor(nx),
                escape_xml(names.physical(t, i))
            );
        }
        // The instance at the chain's end.
        let label = match graph.kind {
            GraphKind::MsHgnn => format!(
                "({}, {}) = {}",
                names.element(inst.element),
                graph
                    .classes
                    .get(inst.class)
                    .map_or("?", |c| c.name.as_str()),
                names.branch(inst.branch)
            ),
            GraphKind::MiHgnn => names.branch(inst.branch).to_string(),
        };
        let r = lay.outer + 36.0;
        let _ = writeln!(
            s,
            "<text class=\"instance\" x=\"{:.1}\" y=\"{:.1}\" font-size=\"13\" font-weight=\"bold\" text-anchor=\"{}\" fill=\"#111111\">{}</text>",
            lay.centre.x + r * ca,
            lay.centre.y + r * sa + 4.5,
            anchor(ca),
            escape_xml(&label)
        );
    }
    s.push_str("</g>\n");

    legend(&mut s, graph, &colours);
    s.push_str("</svg>\n");
    s
}

/// The legend panel: group elements, node types, edge types, reading notes.
fn legend(out: &mut String, graph: &HeteroGraph, colours: &[String]) {
    let x0 = PANEL_X;
    let w = WIDTH - PANEL_X - 16.0;
    let mut body = String::new();
    let s = &mut body;
    let x = x0 + 14.0;
    let mut y = 110.0;
    let heading = |s: &mut String, y: &mut f64, text: &str| {
        let _ = writeln!(
            s,
            "<text x=\"{x}\" y=\"{y}\" font-size=\"13\" font-weight=\"bold\" fill=\"#111111\">{}</text>",
            escape_xml(text)
        );
        *y += 20.0;
    };

    // Group elements, in columns if there are many.
    let n_el = graph.group.order();
    heading(
        s,
        &mut y,
        &format!(
            "Fill: group element p (|G| = {n_el}{})",
            if graph.kind == GraphKind::MiHgnn {
                ", trivial"
            } else {
                ""
            }
        ),
    );
    let cols = n_el.div_ceil(12).clamp(1, 4);
    let rows = n_el.div_ceil(cols);
    let col_w = (w - 28.0) / cols as f64;
    let shown = (rows * cols).min(n_el);
    for (p, e) in graph.group.elements.iter().enumerate().take(shown) {
        let (c, r) = (p / rows, p % rows);
        let (ex, ey) = (x + c as f64 * col_w, y + r as f64 * 19.0);
        let _ = writeln!(
            s,
            "<rect class=\"legend-element\" x=\"{ex}\" y=\"{}\" width=\"15\" height=\"15\" rx=\"3\" fill=\"{}\" stroke=\"#555555\"/><text x=\"{}\" y=\"{}\" font-size=\"12\" fill=\"#111111\">{}</text>",
            ey - 11.5,
            element_fill(p),
            ex + 21.0,
            ey + 1.0,
            escape_xml(&e.name)
        );
    }
    y += rows as f64 * 19.0 + 10.0;

    // Node types.
    heading(s, &mut y, "Shape and outline: node type");
    for t in NodeType::ALL {
        let (stroke, width) = outline(t);
        let c = Point::new(x + 14.0, y - 5.0);
        match t {
            NodeType::Base => {
                let _ = write!(
                    s,
                    "<rect class=\"legend-node\" x=\"{}\" y=\"{}\" width=\"26\" height=\"15\" rx=\"4\" fill=\"#e8e8e8\" stroke=\"{stroke}\" stroke-width=\"{width}\"/>",
                    c.x - 13.0,
                    c.y - 7.5
                );
            }
            NodeType::Joint => {
                let _ = write!(
                    s,
                    "<circle class=\"legend-node\" cx=\"{}\" cy=\"{}\" r=\"8\" fill=\"#e8e8e8\" stroke=\"{stroke}\" stroke-width=\"{width}\"/>",
                    c.x, c.y
                );
            }
            NodeType::Foot => {
                let _ = write!(
                    s,
                    "<polygon class=\"legend-node\" points=\"{}\" fill=\"#e8e8e8\" stroke=\"{stroke}\" stroke-width=\"{width}\" stroke-linejoin=\"round\"/>",
                    triangle(c, -std::f64::consts::FRAC_PI_2, 10.0)
                );
            }
        }
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" font-size=\"12\" fill=\"#111111\">{t} ({})</text>",
            x + 36.0,
            y,
            plural(graph.count(t), "node", "nodes")
        );
        y += 21.0;
    }
    y += 8.0;

    // Edge types.
    heading(s, &mut y, "Colour: edge type (edges, aggregation)");
    for (k, et) in graph.edge_types.iter().enumerate() {
        let colour = &colours[k];
        let marker = marker_attr(et, k);
        let name = escape_xml(&et.name);
        let _ = writeln!(
            s,
            "<g class=\"legend-edge\" data-edge-type=\"{name}\"><path d=\"M {} {} L {} {}\" stroke=\"{colour}\" stroke-width=\"2.4\" fill=\"none\"{marker}/><text x=\"{}\" y=\"{}\" font-size=\"12\" fill=\"#111111\">{name} ({}, {})</text></g>",
            x,
            y - 4.0,
            x + 28.0,
            y - 4.0,
            x + 36.0,
            y,
            et.edges.len(),
            et.aggregation.name()
        );
        y += 19.0;
    }
    y += 12.0;

    // How to read it.
    heading(s, &mut y, "Reading");
    let mut notes = vec![
        "Top view: front up, robot's left on the left.".to_string(),
        "No arrowhead: the type holds both directions.".to_string(),
        "Hover a node or edge for its details.".to_string(),
    ];
    if graph.kind == GraphKind::MsHgnn {
        notes.insert(
            0,
            "(p, q) = B: instance of class q for element p,".to_string(),
        );
        notes.insert(1, "   reading the physical branch B.".to_string());
    } else {
        notes.insert(0, "Every leg is an instance of one class.".to_string());
    }
    notes.insert(
        0,
        format!(
            "{}: chains are instances, ids as in DOT.",
            kind_label(graph.kind)
        ),
    );
    for note in notes {
        let _ = writeln!(
            s,
            "<text x=\"{x}\" y=\"{y}\" font-size=\"11.5\" fill=\"#333333\">{}</text>",
            escape_xml(&note)
        );
        y += 17.0;
    }
    let _ = writeln!(
        out,
        "<g class=\"legend\"><rect x=\"{x0}\" y=\"84\" width=\"{w}\" height=\"{:.0}\" rx=\"8\" fill=\"#f6f6f6\" stroke=\"#bbbbbb\"/>",
        y - 84.0 + 2.0
    );
    out.push_str(&body);
    out.push_str("</g>\n");
}

/// The arrowhead attribute of edge type `k`: none for types that hold both directions.
fn marker_attr(et: &crate::EdgeType, k: usize) -> String {
    if is_symmetric(et) {
        String::new()
    } else {
        format!(" marker-end=\"url(#arrow{k})\"")
    }
}
