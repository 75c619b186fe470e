//! `mshgnn predict` end to end: momentum in physical units with the figures `eval` gives, a
//! simulated bag's contact predictions equal to its imported store's, and bad input refused
//! before any file is written.

use super::train_eval::{eval, mshgnn, root, tiny_config, train};
use mshgnn_data::store::load_store;
use std::path::{Path, PathBuf};

fn ok(args: &[&str]) -> std::process::Output {
    let o = mshgnn().args(args).output().unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn refused(args: &[&str]) -> String {
    let o = mshgnn().args(args).output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{args:?} should be refused");
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// One row of a predict CSV: sequence, sample, values.
type Row = (String, usize, Vec<f64>);

/// The header and rows of a predict CSV.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Row>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let values = f[3..].iter().map(|v| v.parse().unwrap()).collect();
            (f[0].to_string(), f[1].parse().unwrap(), values)
        })
        .collect();
    (header, rows)
}

fn cosine(a: &[f64], b: &[f64]) -> f64 {
    let dot: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    let na: f64 = a.iter().map(|x| x * x).sum::<f64>().sqrt();
    let nb: f64 = b.iter().map(|x| x * x).sum::<f64>().sqrt();
    dot / (na * nb).max(1e-12)
}

#[test]
fn momentum_predictions_are_in_kg_m_s_and_give_evals_cosines() {
    momentum_rows_give_evals_cosines("ms-hgnn", "k4");
}

/// The MLP and EMLP predict on the host path (`HostBaseline`), eval on Burn: the same
/// cosines.
#[test]
fn an_mlp_and_an_emlp_predict_on_the_host_path_with_evals_cosines() {
    momentum_rows_give_evals_cosines("mlp", "c2");
    momentum_rows_give_evals_cosines("emlp", "k4");
}

/// A tiny momentum run of `kind`: predict's rows over its store are in kg m/s and kg m^2/s, give
/// eval's cosines on the test split to 1e-4, and the .npz holds the CSV's numbers.
fn momentum_rows_give_evals_cosines(kind: &str, group: &str) {
    let dir = tempfile::tempdir().unwrap();
    let config = tiny_config(dir.path(), kind, group, 2);
    let run = dir.path().join("run");
    train(&config, &run, &[]);
    let want = eval(&run);
    let out = dir.path().join("p.csv");
    let store = dir.path().join("store");
    let o = ok(&[
        "predict",
        "--json",
        "--checkpoint",
        s(&run),
        "--input",
        s(&store),
        "--out",
        s(&out),
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["columns"][0]["name"], "momentum.lin_x");
    assert_eq!(v["columns"][0]["unit"], "kg m/s");
    assert_eq!(v["columns"][3]["unit"], "kg m^2/s");
    let (header, rows) = read_csv(&out);
    assert_eq!(header[3], "momentum.lin_x [kg m/s; base frame]");
    assert_eq!(header.len(), 3 + 6);
    // The test split's rows against the store's physical targets: eval's cosines.
    let (_, seqs) = load_store(&store).unwrap();
    let test = seqs
        .iter()
        .find(|q| q.split.as_deref() == Some("test"))
        .unwrap();
    let rows: Vec<_> = rows.iter().filter(|r| r.0 == test.name).collect();
    assert_eq!(rows.len(), test.samples);
    assert_eq!(rows.len() as u64, want["test_windows"].as_u64().unwrap());
    for (at, key) in [(0, "lin_cos"), (3, "ang_cos")] {
        let mean = rows
            .iter()
            .map(|(_, k, p)| {
                let t: Vec<f64> = test.targets[k * 6 + at..k * 6 + at + 3]
                    .iter()
                    .map(|&x| f64::from(x))
                    .collect();
                cosine(&p[at..at + 3], &t)
            })
            .sum::<f64>()
            / rows.len() as f64;
        let e = want[key].as_f64().unwrap();
        assert!(
            (mean - e).abs() < 1e-4,
            "{kind} {key}: predict {mean}, eval {e}"
        );
    }
    // The same run written as .npz holds the same numbers, one array per column.
    let npz = dir.path().join("p.npz");
    ok(&[
        "predict",
        "--checkpoint",
        s(&run),
        "--input",
        s(&store),
        "--out",
        s(&npz),
    ]);
    let bytes = std::fs::read(&npz).unwrap();
    let lin_x = mshgnn_data::store::read_npz::<f64>(&npz, &bytes, "momentum.lin_x").unwrap();
    let (_, all) = read_csv(&out);
    assert_eq!(lin_x.len(), all.len());
    assert!((lin_x[[5, 0]] - all[5].2[0]).abs() < 1e-6 * all[5].2[0].abs().max(1.0));
}

fn simulate(out: &Path, seconds: &str) {
    ok(&[
        "simulate",
        "--robot",
        "mini_cheetah",
        "--gait",
        "trot",
        "--seconds",
        seconds,
        "--seed",
        "2",
        "--out",
        s(out),
    ]);
}

/// Checks that the per-leg F1 of predict's `rows` on `store` is `eval --data store`'s.
fn assert_f1_is_evals(run: &Path, store: &Path, rows: &[Row]) {
    let o = ok(&["eval", "--json", "--checkpoint", s(run), "--data", s(store)]);
    let want: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let (_, seqs) = load_store(store).unwrap();
    let feet = 4;
    let mut f1 = Vec::new();
    for f in 0..feet {
        let (mut tp, mut fp, mut fneg) = (0.0, 0.0, 0.0);
        for (name, k, v) in rows {
            let seq = seqs.iter().find(|q| &q.name == name).unwrap();
            let truth = seq.targets[k * feet + f] > 0.5;
            let pred = v[2 * f + 1] > 0.5;
            match (pred, truth) {
                (true, true) => tp += 1.0,
                (true, false) => fp += 1.0,
                (false, true) => fneg += 1.0,
                _ => {}
            }
        }
        f1.push(if tp == 0.0 {
            0.0
        } else {
            2.0 * tp / (2.0 * tp + fp + fneg)
        });
    }
    let mean = f1.iter().sum::<f64>() / feet as f64;
    let e = want["f1_avg"].as_f64().unwrap();
    assert!((mean - e).abs() < 1e-9, "predict F1 {mean}, eval {e}");
    assert_eq!(rows.len() as u64, want["test_windows"].as_u64().unwrap());
}

fn contact_config(dir: &Path, store: &Path) -> PathBuf {
    contact_config_of(
        dir,
        store,
        "kind = \"ms-hgnn\"\ngroup = \"c2\"\nhidden = 8\nlayers = 2",
    )
}

fn contact_config_of(dir: &Path, store: &Path, kind: &str) -> PathBuf {
    let text = format!(
        r#"name = "tiny-contact"
[model]
task = "contact"
robot = "mini_cheetah"
{kind}
inputs = ["imu_acc", "imu_omega", "q", "dq", "p", "v"]
history = 8
window_norm = "per-channel"
[data]
store = {store:?}
stride = 1
[train]
batch_size = 64
lr = 1e-3
epochs = 1
seed = 0
"#
    );
    let path = dir.join(format!("contact-{}.toml", kind.len()));
    std::fs::write(&path, text).unwrap();
    path
}

/// A simulated trot of `seconds` as a bag in `dir`, the shipped mapping that reads it, and the
/// store it imports to.
fn simulated_store(dir: &Path, seconds: &str) -> (PathBuf, PathBuf, PathBuf) {
    let bag = dir.join("trot.bag");
    simulate(&bag, seconds);
    let mapping = root().join("configs/imports/sim-bag.toml");
    let store = dir.join("store");
    ok(&[
        "import",
        "--mapping",
        s(&mapping),
        "--input",
        s(&bag),
        "--output",
        s(&store),
    ]);
    (bag, mapping, store)
}

#[test]
fn a_bags_contact_predictions_equal_its_stores_and_give_evals_f1() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (bag, mapping, store) = simulated_store(d, "0.6");
    let config = contact_config(d, &store);
    let run = d.join("run");
    train(&config, &run, &[]);
    let from_bag = d.join("bag.csv");
    let from_store = d.join("store.csv");
    ok(&[
        "predict",
        "--checkpoint",
        s(&run),
        "--mapping",
        s(&mapping),
        "--input",
        s(&bag),
        "--out",
        s(&from_bag),
    ]);
    ok(&[
        "predict",
        "--checkpoint",
        s(&run),
        "--input",
        s(&store),
        "--out",
        s(&from_store),
    ]);
    let (header, rows) = read_csv(&from_bag);
    assert_eq!(header[3], "FL_foot.contact_prob", "{header:?}");
    assert_eq!(header[4], "FL_foot.contact");
    assert_eq!(
        std::fs::read(&from_bag).unwrap(),
        std::fs::read(&from_store).unwrap()
    );
    for (_, _, v) in &rows {
        for foot in v.chunks(2) {
            assert!((0.0..=1.0).contains(&foot[0]));
            assert_eq!(foot[1], f64::from(u8::from(foot[0] > 0.5)), "{foot:?}");
        }
    }
    // Every window of the store is a test window of eval --data: the same per-leg F1.
    assert_f1_is_evals(&run, &store, &rows);

    // Bad input: each refused with exit 1 and nothing written.
    let out = d.join("never.csv");
    let short = d.join("short.bag");
    simulate(&short, "0.004");
    let e = refused(&[
        "predict",
        "--checkpoint",
        s(&run),
        "--mapping",
        s(&mapping),
        "--input",
        s(&short),
        "--out",
        s(&out),
    ]);
    assert!(e.contains("as long as one window"), "{e}");
    let e = refused(&[
        "predict",
        "--checkpoint",
        s(&run),
        "--input",
        s(&bag),
        "--out",
        s(&out),
    ]);
    assert!(e.contains("--mapping"), "{e}");
    let e = refused(&[
        "predict",
        "--checkpoint",
        s(&run),
        "--input",
        s(&store),
        "--out",
        s(&d.join("no-such-folder/p.csv")),
    ]);
    assert!(e.contains("does not exist"), "{e}");
    let e = refused(&[
        "predict",
        "--checkpoint",
        s(&run),
        "--input",
        s(&store),
        "--out",
        s(&d.join("p.txt")),
    ]);
    assert!(e.contains(".csv or .npz"), "{e}");
    assert!(!out.exists());
    let before = std::fs::read(&from_store).unwrap();
    let e = refused(&[
        "predict",
        "--checkpoint",
        s(&run),
        "--input",
        s(&store),
        "--out",
        s(&from_store),
    ]);
    assert!(e.contains("--force"), "{e}");
    assert_eq!(std::fs::read(&from_store).unwrap(), before);
    ok(&[
        "predict",
        "--force",
        "--checkpoint",
        s(&run),
        "--input",
        s(&store),
        "--out",
        s(&from_store),
    ]);
}

#[test]
fn a_store_of_another_robot_or_rate_is_refused_naming_what_differs() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // The momentum run of Solo against a Mini-Cheetah contact store.
    let config = tiny_config(d, "ms-hgnn", "c2", 1);
    let run = d.join("run");
    train(&config, &run, &[]);
    let bag = d.join("trot.bag");
    simulate(&bag, "0.05");
    let store = d.join("mc");
    let mapping = root().join("configs/imports/sim-bag.toml");
    ok(&[
        "import",
        "--mapping",
        s(&mapping),
        "--input",
        s(&bag),
        "--output",
        s(&store),
    ]);
    let e = refused(&[
        "predict",
        "--checkpoint",
        s(&run),
        "--input",
        s(&store),
        "--out",
        s(&d.join("p.csv")),
    ]);
    assert!(e.contains("joints") && e.contains("solo"), "{e}");
    // A mapping at another rate than the run's training store.
    let contact = contact_config(d, &store);
    let crun = d.join("crun");
    train(&contact, &crun, &[]);
    let text = std::fs::read_to_string(&mapping)
        .unwrap()
        .replace("rate_hz = 1000.0", "rate_hz = 500.0")
        .replace(
            "robot = \"mini_cheetah\"",
            &format!(
                "robot = {:?}",
                s(&root().join("configs/robots/mini_cheetah"))
            ),
        );
    let slow = d.join("slow.toml");
    std::fs::write(&slow, text).unwrap();
    let e = refused(&[
        "predict",
        "--checkpoint",
        s(&crun),
        "--mapping",
        s(&slow),
        "--input",
        s(&bag),
        "--out",
        s(&d.join("p.csv")),
    ]);
    assert!(e.contains("500 Hz") && e.contains("1000 Hz"), "{e}");
}

#[test]
fn a_cnn_baselines_contact_state_logits_become_per_foot_probabilities_and_states() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (_, _, store) = simulated_store(d, "0.12");
    let config = contact_config_of(d, &store, "kind = \"cnn\"");
    let run = d.join("run");
    train(&config, &run, &[]);
    let out = d.join("p.csv");
    ok(&[
        "predict",
        "--checkpoint",
        s(&run),
        "--input",
        s(&store),
        "--out",
        s(&out),
    ]);
    let (header, rows) = read_csv(&out);
    assert_eq!(header.len(), 3 + 8, "{header:?}");
    for (_, _, v) in &rows {
        for foot in v.chunks(2) {
            assert!((0.0..=1.0).contains(&foot[0]), "{foot:?}");
        }
    }
    assert_f1_is_evals(&run, &store, &rows);
}
