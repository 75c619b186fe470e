//! Writing a [`SymmetryFile`] as `symmetry.toml` text with comments that say what each generator
//! does and what each group is. The text is what [`SymmetryFile::from_str_at`] reads back into the
//! same value (tested), in the layout of the shipped files.

use crate::symmetry_file::SymmetryFile;

/// Comments to write with a symmetry file.
#[derive(Debug, Clone, Default)]
pub struct Comments {
    /// Lines at the top (each becomes `# line`).
    pub header: Vec<String>,
    /// One comment per generator, in file order.
    pub generators: Vec<String>,
    /// One comment per group key.
    pub groups: Vec<(String, String)>,
}

/// The file as TOML text. Numbers are written exactly (Rust's shortest round-trip form, whole
/// numbers without a fraction), strings through the TOML encoder.
pub fn render(file: &SymmetryFile, comments: &Comments) -> String {
    let mut out = String::new();
    for line in &comments.header {
        out.push_str(&comment(line));
    }
    out.push_str(&format!(
        "urdf = {}\n",
        string(&file.urdf.to_string_lossy())
    ));
    if let Some(base) = &file.base {
        out.push_str(&format!("base = {}\n", string(base)));
    }
    if let Some(branches) = &file.branches {
        out.push_str("branches = [\n");
        for b in branches {
            out.push_str(&format!(
                "  {{ name = {}, foot = {} }},\n",
                string(&b.name),
                string(&b.foot)
            ));
        }
        out.push_str("]\n");
    }
    for (k, g) in file.generators.iter().enumerate() {
        out.push_str("\n[[generators]]\n");
        if let Some(c) = comments.generators.get(k) {
            out.push_str(&comment(c));
        }
        out.push_str(&format!("name = {}\n", string(&g.name)));
        let perm: Vec<String> = g.permutation.iter().map(|p| string(p)).collect();
        out.push_str(&format!("permutation = [{}]\n", perm.join(", ")));
        let rows: Vec<String> = g
            .rotation
            .iter()
            .map(|row| format!("[{}]", row.map(number).join(", ")))
            .collect();
        out.push_str(&format!("rotation = [{}]\n", rows.join(", ")));
        let signs: Vec<String> = g
            .joint_signs
            .iter()
            .map(|s| {
                let v: Vec<String> = s.iter().map(|&x| number(x)).collect();
                format!("[{}]", v.join(", "))
            })
            .collect();
        out.push_str(&format!("joint_signs = [{}]\n", signs.join(", ")));
    }
    if !file.groups.is_empty() {
        out.push_str("\n[groups]\n");
        for (key, generators) in &file.groups {
            if let Some((_, c)) = comments.groups.iter().find(|(k, _)| k == key) {
                out.push_str(&comment(c));
            }
            let names: Vec<String> = generators.iter().map(|g| string(g)).collect();
            out.push_str(&format!("{} = [{}]\n", key_text(key), names.join(", ")));
        }
    }
    out
}

fn comment(text: &str) -> String {
    text.lines().map(|l| format!("# {l}\n")).collect()
}

fn string(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

/// A bare key when TOML allows one, a quoted key otherwise.
fn key_text(key: &str) -> String {
    let bare = !key.is_empty()
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    if bare {
        key.to_string()
    } else {
        string(key)
    }
}

fn number(v: f64) -> String {
    if v == v.trunc() && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v:?}")
    }
}
