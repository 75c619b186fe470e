//! Wrong symmetry files are refused with a message naming the file and the generator.

use mshgnn_morphology::{Robot, SymmetryFile};
use std::path::PathBuf;

fn fixture_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

/// Writes a symmetry file for the two-leg fixture with the given generator body and group, loads
/// it and returns the error message of generating group `g`.
fn group_error(generators: &str) -> String {
    let dir = std::env::temp_dir().join(format!("mshgnn-sym-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = fixture_dir().join("two_leg.urdf");
    let text = format!(
        "urdf = {urdf:?}\nbase = \"base\"\nbranches = [{{ name = \"L\", foot = \"L_foot\" }}, {{ name = \"R\", foot = \"R_foot\" }}]\n{generators}\n[groups]\ng = [\"a\"]\n"
    );
    // One file per text: tests run in parallel, and two texts of one length must not share a file.
    let key = {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        text.hash(&mut h);
        h.finish()
    };
    let path = dir.join(format!("{key:016x}.toml"));
    std::fs::write(&path, text).unwrap();
    let robot = Robot::from_symmetry_file(&path, None).unwrap_or_else(|e| panic!("{e}"));
    let message = match robot.group("g") {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    };
    assert!(message.contains(path.to_str().unwrap()), "{message}");
    message
}

fn generator(perm: &str, rotation: &str, signs: &str) -> String {
    format!("[[generators]]\nname = \"a\"\npermutation = {perm}\nrotation = {rotation}\njoint_signs = {signs}\n")
}

const MIRROR: &str = "[[1, 0, 0], [0, -1, 0], [0, 0, 1]]";

#[test]
fn permutation_that_is_not_a_bijection_is_refused() {
    let m = group_error(&generator(r#"["R", "R"]"#, MIRROR, "[[-1, 1], [-1, 1]]"));
    assert!(
        m.contains("generator \"a\"") && m.contains("bijection"),
        "{m}"
    );
}

#[test]
fn unknown_branch_is_refused() {
    let m = group_error(&generator(r#"["R", "X"]"#, MIRROR, "[[-1, 1], [-1, 1]]"));
    assert!(m.contains("unknown branch \"X\""), "{m}");
}

#[test]
fn non_orthogonal_rotation_is_refused() {
    let m = group_error(&generator(
        r#"["R", "L"]"#,
        "[[1, 0, 0], [0, -2, 0], [0, 0, 1]]",
        "[[-1, 1], [-1, 1]]",
    ));
    assert!(m.contains("not orthogonal"), "{m}");
}

#[test]
fn signs_outside_plus_minus_one_are_refused() {
    let m = group_error(&generator(r#"["R", "L"]"#, MIRROR, "[[-1, 0.5], [-1, 1]]"));
    assert!(m.contains("-1 or 1"), "{m}");
}

#[test]
fn wrong_number_of_signs_is_refused() {
    let m = group_error(&generator(r#"["R", "L"]"#, MIRROR, "[[-1, 1, 1], [-1, 1]]"));
    assert!(m.contains("has 3 entries") && m.contains("2 joints"), "{m}");
}

#[test]
fn closure_larger_than_128_is_refused() {
    // A rotation by 1 rad about z never closes.
    let (c, s) = (1f64.cos(), 1f64.sin());
    let rot = format!("[[{c}, {}, 0], [{s}, {c}, 0], [0, 0, 1]]", -s);
    let m = group_error(&generator(r#"["L", "R"]"#, &rot, "[[1, 1], [1, 1]]"));
    assert!(m.contains("exceeds 128"), "{m}");
}

#[test]
fn words_colliding_with_different_actions_are_refused() {
    // Identity on branches and on the base, but a sign flip: a^1 and e act alike but differ in signs.
    let m = group_error(&generator(
        r#"["L", "R"]"#,
        "[[1, 0, 0], [0, 1, 0], [0, 0, 1]]",
        "[[-1, 1], [1, 1]]",
    ));
    assert!(m.contains("not a group action"), "{m}");
}

#[test]
fn mapping_onto_a_structurally_different_branch_is_refused() {
    let dir = std::env::temp_dir().join(format!("mshgnn-sym3-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A robot whose two legs differ: one revolute, one prismatic.
    let urdf = r#"<robot name="odd"><link name="base"/><link name="a"/><link name="b"/><link name="fa"/><link name="fb"/>
      <joint name="ja" type="revolute"><parent link="base"/><child link="a"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="jb" type="prismatic"><parent link="base"/><child link="b"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="fa_fixed" type="fixed"><parent link="a"/><child link="fa"/><origin xyz="0 0 -1"/></joint>
      <joint name="fb_fixed" type="fixed"><parent link="b"/><child link="fb"/><origin xyz="0 0 -1"/></joint></robot>"#;
    std::fs::write(dir.join("odd.urdf"), urdf).unwrap();
    let sym = "urdf = \"odd.urdf\"\nbranches = [{ name = \"A\", foot = \"fa\" }, { name = \"B\", foot = \"fb\" }]\n[[generators]]\nname = \"a\"\npermutation = [\"B\", \"A\"]\nrotation = [[1, 0, 0], [0, -1, 0], [0, 0, 1]]\njoint_signs = [[1], [1]]\n[groups]\ng = [\"a\"]\n";
    let path = dir.join("symmetry.toml");
    std::fs::write(&path, sym).unwrap();
    let m = Robot::from_symmetry_file(&path, None)
        .unwrap()
        .group("g")
        .unwrap_err()
        .to_string();
    assert!(m.contains("not structurally identical"), "{m}");
}

#[test]
fn malformed_toml_and_unknown_group_are_refused() {
    let p = PathBuf::from("bad.toml");
    let e = SymmetryFile::from_str_at("urdf = ", &p)
        .unwrap_err()
        .to_string();
    assert!(e.contains("bad.toml") && e.contains("malformed"), "{e}");
    let e = SymmetryFile::from_str_at("urdf = \"x.urdf\"\nbogus = 1\n", &p)
        .unwrap_err()
        .to_string();
    assert!(e.contains("bogus"), "{e}");
    let robot = Robot::from_symmetry_file(&fixture_dir().join("two_leg.toml"), None).unwrap();
    let e = robot.group("k9").unwrap_err().to_string();
    assert!(e.contains("group \"k9\"") && e.contains("c2"), "{e}");
}

/// The error of parsing symmetry-file text (no robot is needed: these are refused on reading).
fn read_error(text: &str) -> String {
    SymmetryFile::from_str_at(text, &PathBuf::from("sym.toml"))
        .expect_err("expected an error")
        .to_string()
}

const TWO_BRANCHES: &str =
    "urdf = \"x.urdf\"\nbranches = [{ name = \"L\", foot = \"L_foot\" }, { name = \"R\", foot = \"R_foot\" }]\n";

#[test]
fn two_generators_with_one_name_are_refused_on_reading() {
    let g = generator(r#"["R", "L"]"#, MIRROR, "[[-1, 1], [-1, 1]]");
    let m = read_error(&format!("{TWO_BRANCHES}{g}{g}[groups]\ng = [\"a\"]\n"));
    assert_eq!(m, "sym.toml: generator \"a\": is defined twice");
}

#[test]
fn two_branches_with_one_name_are_refused_on_reading() {
    let m = read_error(
        "urdf = \"x.urdf\"\nbranches = [{ name = \"L\", foot = \"L_foot\" }, { name = \"L\", foot = \"R_foot\" }]\n",
    );
    assert_eq!(m, "sym.toml: branch \"L\": is defined twice");
}

#[test]
fn empty_branch_list_is_refused_on_reading() {
    let m = read_error("urdf = \"x.urdf\"\nbranches = []\n");
    assert!(m.starts_with("sym.toml: branches: is an empty list"), "{m}");
}

#[test]
fn group_with_no_generators_is_refused_on_reading() {
    let m = read_error(&format!("{TWO_BRANCHES}[groups]\nnone = []\n"));
    assert!(
        m.starts_with("sym.toml: group \"none\": lists no generators"),
        "{m}"
    );
}

#[test]
fn group_named_trivial_is_refused_as_reserved() {
    let g = generator(r#"["R", "L"]"#, MIRROR, "[[-1, 1], [-1, 1]]");
    let m = read_error(&format!("{TWO_BRANCHES}{g}[groups]\ntrivial = [\"a\"]\n"));
    assert!(
        m.starts_with("sym.toml: group \"trivial\": is a reserved name"),
        "{m}"
    );
}
