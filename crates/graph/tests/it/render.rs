//! Pictures of the graphs: DOT text and our own SVG, on the shipped robots.

use mshgnn_graph::render::{escape_dot, escape_xml, node_id, to_dot, to_svg};
use mshgnn_graph::{HeteroGraph, NodeType};
use mshgnn_morphology::Robot;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn robot(name: &str) -> Robot {
    Robot::from_symmetry_file(
        &root()
            .join("configs/robots")
            .join(name)
            .join("symmetry.toml"),
        None,
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// The robot and its graph: `group` is a group key, or `mi-hgnn`.
fn graph(name: &str, group: &str) -> (Robot, HeteroGraph) {
    let r = robot(name);
    let g = if group == "mi-hgnn" {
        HeteroGraph::mi_hgnn(&r.tree)
    } else {
        HeteroGraph::ms_hgnn(&r.tree, &r.group(group).unwrap_or_else(|e| panic!("{e}")))
    }
    .unwrap_or_else(|e| panic!("{e}"));
    (r, g)
}

const CASES: [(&str, &str); 7] = [
    ("mini_cheetah", "k4"),
    ("mini_cheetah", "c2"),
    ("mini_cheetah", "mi-hgnn"),
    ("a1", "c2"),
    ("solo", "k4"),
    ("solo", "c2"),
    ("tripod", "c3"),
];

/// Node ids in graph order.
fn node_ids(g: &HeteroGraph) -> Vec<String> {
    NodeType::ALL
        .iter()
        .flat_map(|&t| (0..g.count(t)).map(move |i| node_id(t, i)))
        .collect()
}

/// `src -> dst` of every edge, in edge-type order.
fn edge_pairs(g: &HeteroGraph) -> Vec<String> {
    g.edge_types
        .iter()
        .flat_map(|et| {
            et.edges
                .iter()
                .map(move |&(s, d)| format!("{} -> {}", node_id(et.src, s), node_id(et.dst, d)))
        })
        .collect()
}

/// A DOT node id (`b0`, `j12`, ...) at the start of `s`, and the rest.
fn dot_id(s: &str) -> Option<(&str, &str)> {
    let mut chars = s.char_indices();
    let (_, c) = chars.next()?;
    if !matches!(c, 'b' | 'j' | 'f') {
        return None;
    }
    let end = s[1..]
        .find(|c: char| !c.is_ascii_digit())
        .map_or(s.len(), |k| k + 1);
    (end > 1).then(|| (&s[..end], &s[end..]))
}

/// The node lines (`id [`) and edge lines (`id -> id [`) of DOT text.
fn dot_lines(dot: &str) -> (Vec<String>, Vec<String>) {
    let (mut nodes, mut edges) = (Vec::new(), Vec::new());
    for line in dot.lines().map(str::trim_start) {
        let Some((a, rest)) = dot_id(line) else {
            continue;
        };
        if rest.starts_with(" [") {
            nodes.push(a.to_string());
        } else if let Some(rest) = rest.strip_prefix(" -> ") {
            if let Some((b, tail)) = dot_id(rest) {
                if tail.starts_with(" [") {
                    edges.push(format!("{a} -> {b}"));
                }
            }
        }
    }
    (nodes, edges)
}

/// A small well-formedness check: one root, balanced and matching tags, quoted attributes, no raw
/// `<` in text or attribute values, every `&` starts a known or numeric entity. Returns the number
/// of elements.
fn check_xml(s: &str) -> Result<usize, String> {
    fn check_text(t: &str, at: usize) -> Result<(), String> {
        if t.contains('<') {
            return Err(format!("raw '<' near byte {at}"));
        }
        let mut rest = t;
        while let Some(k) = rest.find('&') {
            rest = &rest[k + 1..];
            let end = rest
                .find(';')
                .ok_or(format!("unterminated '&' near byte {at}"))?;
            let ent = &rest[..end];
            let ok = matches!(ent, "amp" | "lt" | "gt" | "quot" | "apos")
                || ent
                    .strip_prefix("#x")
                    .is_some_and(|h| !h.is_empty() && h.chars().all(|c| c.is_ascii_hexdigit()))
                || ent
                    .strip_prefix('#')
                    .is_some_and(|d| !d.is_empty() && d.chars().all(|c| c.is_ascii_digit()));
            if !ok {
                return Err(format!("bad entity &{ent}; near byte {at}"));
            }
        }
        Ok(())
    }
    let is_name = |c: char| c.is_alphanumeric() || matches!(c, '-' | '_' | ':' | '.');
    let mut stack: Vec<String> = Vec::new();
    let mut roots = 0;
    let mut elements = 0;
    let mut i = 0;
    let b = s.as_bytes();
    while i < s.len() {
        let Some(k) = s[i..].find('<') else {
            check_text(&s[i..], i)?;
            if !s[i..].trim().is_empty() && stack.is_empty() {
                return Err("text after the root".into());
            }
            break;
        };
        let text = &s[i..i + k];
        check_text(text, i)?;
        if stack.is_empty() && !text.trim().is_empty() {
            return Err(format!("text outside the root near byte {i}"));
        }
        i += k;
        if s[i..].starts_with("<?") {
            i += s[i..].find("?>").ok_or("unterminated <?")? + 2;
        } else if s[i..].starts_with("<!--") {
            i += s[i..].find("-->").ok_or("unterminated comment")? + 3;
        } else if s[i..].starts_with("</") {
            let end = s[i..].find('>').ok_or("unterminated end tag")?;
            let name = s[i + 2..i + end].trim();
            match stack.pop() {
                Some(open) if open == name => {}
                other => return Err(format!("</{name}> closes {other:?} near byte {i}")),
            }
            i += end + 1;
        } else {
            // Start tag: name, then name="value" pairs, then > or />.
            let mut j = i + 1;
            let name_end = s[j..]
                .find(|c: char| !is_name(c))
                .map_or(s.len(), |e| j + e);
            let name = &s[j..name_end];
            if name.is_empty() {
                return Err(format!("empty tag name near byte {i}"));
            }
            j = name_end;
            if stack.is_empty() {
                roots += 1;
            }
            let mut attrs = Vec::new();
            loop {
                while j < s.len() && b[j].is_ascii_whitespace() {
                    j += 1;
                }
                if s[j..].starts_with("/>") {
                    j += 2;
                    break;
                }
                if s[j..].starts_with('>') {
                    stack.push(name.to_string());
                    j += 1;
                    break;
                }
                let an_end = s[j..]
                    .find(|c: char| !is_name(c))
                    .map_or(s.len(), |e| j + e);
                let an = &s[j..an_end];
                if an.is_empty() || !s[an_end..].starts_with("=\"") {
                    return Err(format!("bad attribute in <{name}> near byte {j}"));
                }
                if attrs.contains(&an) {
                    return Err(format!("duplicate attribute {an} in <{name}>"));
                }
                attrs.push(an);
                let v0 = an_end + 2;
                let v_end = s[v0..]
                    .find('"')
                    .map(|e| v0 + e)
                    .ok_or("unterminated value")?;
                check_text(&s[v0..v_end], v0)?;
                j = v_end + 1;
            }
            elements += 1;
            i = j;
        }
    }
    if !stack.is_empty() {
        return Err(format!("unclosed {stack:?}"));
    }
    if roots != 1 {
        return Err(format!("{roots} root elements"));
    }
    Ok(elements)
}

fn count(haystack: &str, needle: &str) -> usize {
    haystack.matches(needle).count()
}

#[test]
fn dot_has_one_line_per_node_and_per_edge() {
    for (name, group) in [
        ("mini_cheetah", "k4"),
        ("mini_cheetah", "c2"),
        ("mini_cheetah", "mi-hgnn"),
        ("tripod", "c3"),
    ] {
        let (r, g) = graph(name, group);
        let dot = to_dot(&g, &r.tree);
        assert!(dot.starts_with("digraph \""), "{name} {group}");
        assert!(dot.trim_end().ends_with('}'));
        let (nodes, edges) = dot_lines(&dot);
        assert_eq!(nodes, node_ids(&g), "{name} {group}");
        assert_eq!(edges, edge_pairs(&g), "{name} {group}");
        // Every edge type is in the legend.
        for et in &g.edge_types {
            assert!(dot.contains(&escape_xml(&et.name)), "{}", et.name);
        }
    }
}

#[test]
fn dot_labels_joints_with_element_and_physical_name() {
    let (r, g) = graph("mini_cheetah", "k4");
    let dot = to_dot(&g, &r.tree);
    // Joint nodes of instance (gs, FL) read the physical FR leg.
    let j = g
        .joints
        .iter()
        .position(|j| j.element == 1 && j.dof == 2)
        .unwrap();
    assert_eq!(r.tree.joints[g.joints[j].joint].name, "FR_calf_joint");
    assert!(
        dot.contains(&format!(
            "j{j} [label=\"gs \u{b7} FR_calf_joint\", shape=circle"
        )),
        "{dot}"
    );
    assert!(dot.contains("shape=box") && dot.contains("shape=triangle"));
    let tripod = graph("tripod", "c3");
    assert_eq!(
        dot_lines(&to_dot(&tripod.1, &tripod.0.tree)).1.len(),
        3 + 3 * 2 + 12 + 6
    );
}

#[test]
fn svg_is_well_formed_for_every_shipped_graph() {
    for (name, group) in CASES {
        let (r, g) = graph(name, group);
        let svg = to_svg(&g, &r.tree);
        let n = check_xml(&svg).unwrap_or_else(|e| panic!("{name} {group}: {e}"));
        assert!(n > 50, "{name} {group}: {n} elements");
        assert!(svg.contains("<svg xmlns=\"http://www.w3.org/2000/svg\""));
    }
}

#[test]
fn svg_has_one_shape_per_node_one_path_per_edge_and_a_legend_entry_per_edge_type() {
    for (name, group) in CASES {
        let (r, g) = graph(name, group);
        let svg = to_svg(&g, &r.tree);
        let [b, j, f] = g.counts();
        assert_eq!(count(&svg, "class=\"node base\""), b, "{name} {group}");
        assert_eq!(count(&svg, "class=\"node joint\""), j, "{name} {group}");
        assert_eq!(count(&svg, "class=\"node foot\""), f, "{name} {group}");
        assert_eq!(count(&svg, "class=\"node "), b + j + f);
        for id in node_ids(&g) {
            assert_eq!(count(&svg, &format!("data-id=\"{id}\"")), 1, "{id}");
        }
        let edges: usize = g.edge_types.iter().map(|e| e.edges.len()).sum();
        assert_eq!(count(&svg, "class=\"edge\""), edges, "{name} {group}");
        assert_eq!(count(&svg, "class=\"legend-edge\""), g.edge_types.len());
        for et in &g.edge_types {
            let name = escape_xml(&et.name);
            assert_eq!(
                count(
                    &svg,
                    &format!("class=\"legend-edge\" data-edge-type=\"{name}\"")
                ),
                1,
                "{name}"
            );
            assert_eq!(
                count(&svg, &format!("class=\"edge\" data-edge-type=\"{name}\"")),
                et.edges.len(),
                "{name}"
            );
        }
        // Title: robot, kind, group and order.
        assert!(svg.contains(&format!("<title>{}", r.tree.description.name)));
        if group != "mi-hgnn" {
            assert!(svg.contains(&format!(
                "group {} ({group}), order {}",
                g.group.name,
                g.group.order()
            )));
        }
    }
}

#[test]
fn svg_draws_arrowheads_only_for_one_way_edge_types() {
    // C3's Cayley type is one-way; K4's are involutions, drawn without arrowheads.
    let (r, g) = graph("tripod", "c3");
    let svg = to_svg(&g, &r.tree);
    let c3 = svg
        .lines()
        .filter(|l| l.contains("class=\"edge\" data-edge-type=\"base-&gt;base/r\""))
        .collect::<Vec<_>>();
    assert_eq!(c3.len(), 3);
    assert!(c3
        .iter()
        .all(|l| l.contains("marker-end=") && l.contains(" Q ")));
    let (r, g) = graph("mini_cheetah", "k4");
    let svg = to_svg(&g, &r.tree);
    for line in svg.lines().filter(|l| l.contains("class=\"edge\"")) {
        let two_way = line.contains("base/g") || line.contains("joint-&gt;joint\"");
        assert_eq!(line.contains("marker-end="), !two_way, "{line}");
    }
}

#[test]
fn escapes_turn_special_characters_into_entities_and_backslashes() {
    assert_eq!(
        escape_xml("a&b <c> \"d\" 'e'"),
        "a&amp;b &lt;c&gt; &quot;d&quot; &apos;e&apos;"
    );
    assert_eq!(escape_xml("FR_calf_joint"), "FR_calf_joint");
    assert_eq!(
        escape_dot("say \"hi\" \\ now\nnext"),
        "say \\\"hi\\\" \\\\ now\\nnext"
    );
    assert_eq!(node_id(NodeType::Base, 0), "b0");
    assert_eq!(node_id(NodeType::Joint, 5), "j5");
    assert_eq!(node_id(NodeType::Foot, 2), "f2");
}

#[test]
fn names_with_special_characters_stay_escaped_in_both_pictures() {
    let (mut r, mut g) = graph("mini_cheetah", "c2");
    let nasty = "a&b <\"q\"> 'x' \\";
    r.tree.description.name = nasty.into();
    r.tree.joints[0].name = format!("{nasty} joint");
    r.tree.branches[0].name = format!("{nasty} branch");
    g.group.elements[1].name = format!("{nasty} element");
    g.classes[0].name = format!("{nasty} class");
    g.edge_types[0].name = format!("{nasty} edge");

    let svg = to_svg(&g, &r.tree);
    check_xml(&svg).unwrap_or_else(|e| panic!("{e}"));
    assert!(!svg.contains(nasty) && !svg.contains("a&b"));
    assert!(svg.contains("a&amp;b &lt;&quot;q&quot;&gt; &apos;x&apos; \\ edge"));
    assert_eq!(count(&svg, "class=\"legend-edge\""), g.edge_types.len());

    let dot = to_dot(&g, &r.tree);
    let (nodes, edges) = dot_lines(&dot);
    assert_eq!((nodes, edges), (node_ids(&g), edge_pairs(&g)));
    assert!(dot.contains("a&b <\\\"q\\\"> 'x' \\\\ joint"), "{dot}");
    // In the HTML-like legend the names are XML-escaped instead.
    assert!(dot.contains("a&amp;b &lt;&quot;q&quot;&gt; &apos;x&apos; \\ edge"));
    // Every double quote outside an escape opens or closes a string: an even count per line.
    for line in dot.lines() {
        let unescaped = line.replace("\\\\", "").replace("\\\"", "");
        assert_eq!(unescaped.matches('"').count() % 2, 0, "{line}");
    }
}

#[test]
fn graphviz_accepts_the_dot_text_when_it_is_installed() {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let (mut r, mut g) = graph("tripod", "c3");
    r.tree.description.name = "tri\"pod & <co>".into();
    g.edge_types[0].name = "r \"&\" <back\\slash>".into();
    for dot in [
        to_dot(&g, &r.tree),
        to_dot(&graph("solo", "k4").1, &robot("solo").tree),
    ] {
        let Ok(mut child) = Command::new("dot")
            .arg("-Tsvg")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
        else {
            eprintln!("graphviz `dot` not installed: skipped");
            return;
        };
        child
            .stdin
            .take()
            .unwrap()
            .write_all(dot.as_bytes())
            .unwrap();
        let out = child.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "{}\n{dot}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(String::from_utf8_lossy(&out.stdout).contains("<svg"));
    }
}

/// Writes the pictures of the shipped robots to `docs/graphs/`:
/// `cargo test -p mshgnn-graph --test render -- --ignored`.
#[test]
#[ignore]
fn write_pictures_of_the_shipped_robots() {
    let dir = root().join("docs/graphs");
    std::fs::create_dir_all(&dir).unwrap();
    for (name, group) in CASES {
        let (r, g) = graph(name, group);
        let file = dir.join(format!("{name}-{group}.svg"));
        std::fs::write(&file, to_svg(&g, &r.tree)).unwrap();
        eprintln!("wrote {}", file.display());
    }
}
