//! The regression corpus: each input that once hung, crashed or passed silently, with the error it
//! must now end in.

use mshgnn_morphology::{Description, SymmetryFile};
use std::path::Path;

fn urdf_error(text: &str) -> String {
    match Description::from_str_at(text, Path::new("case.urdf")) {
        Ok(_) => "loaded".into(),
        Err(e) => e.to_string(),
    }
}

fn symmetry_error(text: &str) -> String {
    match SymmetryFile::from_str_at(text, Path::new("case.toml")) {
        Ok(_) => "read".into(),
        Err(e) => e.to_string(),
    }
}

const BASE: &str = r#"<link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>"#;

fn robot(body: &str) -> String {
    format!("<robot name=\"r\">{BASE}{body}</robot>")
}

#[test]
fn urdf_corpus_cases_fail_with_their_messages() {
    let deep = |open: &str, close: &str, n: usize| {
        format!(
            "<robot name=\"r\">{}{}</robot>",
            open.repeat(n),
            close.repeat(n)
        )
    };
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "nested 50,000 deep (stack overflow in the XML parser)",
            deep("<a>", "</a>", 50_000),
            "case.urdf: line 1: XML elements nest deeper than the maximum of 64 levels",
        ),
        (
            "nested 257 deep with attributes",
            deep("<a x=\"/>\">", "</a>", 257),
            "nest deeper than the maximum of 64",
        ),
        (
            "origin 1e200 (overflowing momentum read as no defect)",
            robot(r#"<link name="f"/><joint name="jf" type="fixed"><parent link="base"/><child link="f"/><origin xyz="1e200 0 0"/></joint>"#),
            "case.urdf: joint \"jf\": origin xyz[0] is 1e200, beyond the bound of 1e6 on URDF values",
        ),
        (
            "mass overflowing to infinity",
            robot(r#"<link name="h"><inertial><mass value="1e400"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link><joint name="jh" type="fixed"><parent link="base"/><child link="h"/></joint>"#),
            "case.urdf: link \"h\": mass is non-finite (inf)",
        ),
        (
            "NaN velocity limit",
            robot(r#"<link name="l"/><joint name="jl" type="revolute"><parent link="base"/><child link="l"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="NaN"/></joint>"#),
            "case.urdf: joint \"jl\": limit velocity is non-finite (NaN)",
        ),
    ];
    for (what, text, expect) in cases {
        let m = urdf_error(&text);
        assert!(m.contains(expect), "{what}: expected {expect:?}, got {m:?}");
    }
}

#[test]
fn symmetry_corpus_cases_fail_with_their_messages() {
    let generator = |name: &str| {
        format!("[[generators]]\nname = \"{name}\"\npermutation = [\"R\", \"L\"]\nrotation = [[1, 0, 0], [0, -1, 0], [0, 0, 1]]\njoint_signs = [[-1, 1], [-1, 1]]\n")
    };
    let branches = "urdf = \"r.urdf\"\nbranches = [{ name = \"L\", foot = \"L_foot\" }, { name = \"R\", foot = \"R_foot\" }]\n";
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "second generator of one name (silently ignored)",
            format!("{branches}{}{}[groups]\nc2 = [\"gs\"]\n", generator("gs"), generator("gs")),
            "case.toml: generator \"gs\": is defined twice",
        ),
        (
            "second branch of one name (a misleading later error)",
            "urdf = \"r.urdf\"\nbranches = [{ name = \"L\", foot = \"L_foot\" }, { name = \"L\", foot = \"R_foot\" }]\n".to_string(),
            "case.toml: branch \"L\": is defined twice",
        ),
        (
            "empty branch list",
            "urdf = \"r.urdf\"\nbranches = []\n".to_string(),
            "case.toml: branches: is an empty list",
        ),
        (
            "group without generators",
            format!("{branches}{}[groups]\nc1 = []\n", generator("gs")),
            "case.toml: group \"c1\": lists no generators",
        ),
        (
            "group shadowed by the reserved trivial group",
            format!("{branches}{}[groups]\ntrivial = [\"gs\"]\n", generator("gs")),
            "case.toml: group \"trivial\": is a reserved name",
        ),
        (
            "arrays nested 50,000 deep",
            format!("urdf = \"r.urdf\"\nx = {}{}\n", "[".repeat(50_000), "]".repeat(50_000)),
            "case.toml: malformed symmetry file",
        ),
    ];
    for (what, text, expect) in cases {
        let m = symmetry_error(&text);
        assert!(m.contains(expect), "{what}: expected {expect:?}, got {m:?}");
    }
}
