//! Graphviz DOT text of a graph.

use super::{edge_colours, element_fill, escape_dot, escape_xml, node_id, subtitle, title, Names};
use crate::hetero::HeteroGraph;
use crate::types::NodeType;
use mshgnn_morphology::KinematicTree;
use std::fmt::Write;

/// The graph as Graphviz DOT text (`digraph`), to be laid out with `dot`, `neato` or `circo`.
///
/// One line per node, `b0`/`j5`/`f2` (see [`super::node_id`]), labelled `element · physical name`
/// (e.g. `gs · FR_calf_joint`), shaped by node type (base: rounded box, joint: circle, foot:
/// triangle) and filled by group element. One line per edge, `src -> dst`, coloured by edge type
/// with the edge type as tooltip. A `legend` node lists the element colours and every edge type with
/// its colour. Names are escaped, so any robot, branch or element name gives valid DOT.
pub fn to_dot(graph: &HeteroGraph, tree: &KinematicTree) -> String {
    let names = Names::new(graph, tree);
    let mut out = String::new();
    let heading = format!("{}\n{}", title(graph, tree), subtitle(graph));
    // `write!` to a String cannot fail.
    let _ = writeln!(
        out,
        "digraph \"{}\" {{",
        escape_dot(&format!(
            "{} {} {}",
            tree.description.name,
            graph.kind.name(),
            graph.group.key
        ))
    );
    let _ = writeln!(
        out,
        "  graph [label=\"{}\", labelloc=t, fontsize=16, fontname=\"Helvetica\", overlap=false, splines=true];",
        escape_dot(&heading)
    );
    out.push_str(
        "  node [style=filled, fontname=\"Helvetica\", fontsize=10, color=\"#333333\"];\n",
    );
    out.push_str("  edge [penwidth=1.4, arrowsize=0.7];\n");

    for t in NodeType::ALL {
        let _ = writeln!(out, "  // {t} nodes");
        for i in 0..graph.count(t) {
            let (shape, style) = match t {
                NodeType::Base => ("box", "filled,rounded,bold"),
                NodeType::Joint => ("circle", "filled"),
                NodeType::Foot => ("triangle", "filled"),
            };
            let p = names.element_of(t, i);
            let label = format!("{} \u{b7} {}", names.element(p), names.physical(t, i));
            let _ = writeln!(
                out,
                "  {} [label=\"{}\", shape={shape}, style=\"{style}\", fillcolor=\"{}\", tooltip=\"{}\"];",
                node_id(t, i),
                escape_dot(&label),
                element_fill(p),
                escape_dot(&names.describe(t, i)),
            );
        }
    }

    let colours = edge_colours(graph);
    for (k, et) in graph.edge_types.iter().enumerate() {
        let _ = writeln!(
            out,
            "  // edge type {} ({} edges, {} aggregation)",
            escape_dot(&et.name).replace('\n', " "),
            et.edges.len(),
            et.aggregation.name()
        );
        let colour = &colours[k];
        for &(s, d) in &et.edges {
            let _ = writeln!(
                out,
                "  {} -> {} [color=\"{colour}\", tooltip=\"{}\"];",
                node_id(et.src, s),
                node_id(et.dst, d),
                escape_dot(&et.name),
            );
        }
    }

    // Legend: an HTML-like table; its text is XML-escaped, then the whole label is DOT's <...>.
    out.push_str("  // legend\n");
    let mut rows = String::new();
    rows.push_str("<tr><td colspan=\"2\"><b>group elements (fill)</b></td></tr>");
    for (p, e) in graph.group.elements.iter().enumerate() {
        let _ = write!(
            rows,
            "<tr><td bgcolor=\"{}\" width=\"24\"> </td><td align=\"left\">{}</td></tr>",
            element_fill(p),
            escape_xml(&e.name)
        );
    }
    rows.push_str("<tr><td colspan=\"2\"><b>edge types (colour)</b></td></tr>");
    for (k, et) in graph.edge_types.iter().enumerate() {
        let _ = write!(
            rows,
            "<tr><td bgcolor=\"{}\" width=\"24\"> </td><td align=\"left\">{} ({}, {})</td></tr>",
            colours[k],
            escape_xml(&et.name),
            et.edges.len(),
            et.aggregation.name()
        );
    }
    let _ = writeln!(
        out,
        "  legend [shape=plaintext, style=\"\", fontsize=9, label=<<table border=\"0\" cellborder=\"1\" cellspacing=\"0\" cellpadding=\"3\">{rows}</table>>];"
    );
    out.push_str("}\n");
    out
}
