//! The shipped robots against their symmetry files, and the real descriptions in `shared/robots`.
//!
//! These tests check each robot description and its symmetry file against each other: a failure
//! means one of them is wrong.

use mshgnn_morphology::{symmetry_defect, Group, Representation, Robot};
use nalgebra::{DVector, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn robot(name: &str) -> Robot {
    let path = root()
        .join("configs/robots")
        .join(name)
        .join("symmetry.toml");
    Robot::from_symmetry_file(&path, None).unwrap_or_else(|e| panic!("{e}"))
}

const SHIPPED: [(&str, &[&str]); 4] = [
    ("mini_cheetah", &["c2", "k4"]),
    ("a1", &["c2"]),
    ("solo", &["c2", "k4"]),
    ("tripod", &["c3"]),
];

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let num: f64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt();
    let den: f64 = b.iter().map(|y| y * y).sum::<f64>().sqrt();
    num / den.max(1e-12)
}

#[test]
fn shipped_groups_have_the_expected_names_and_orders() {
    let expect = [
        ("mini_cheetah", "c2", "C2", 2),
        ("mini_cheetah", "k4", "K4", 4),
        ("a1", "c2", "C2", 2),
        ("solo", "c2", "C2", 2),
        ("solo", "k4", "K4", 4),
        ("tripod", "c3", "C3", 3),
    ];
    for (name, key, group_name, order) in expect {
        let g = robot(name).group(key).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(g.name, group_name, "{name} {key}");
        assert_eq!(g.order(), order, "{name} {key}");
    }
}

fn check_group_axioms(g: &Group) {
    let n = g.order();
    for a in 0..n {
        assert_eq!(g.cayley[0][a], a);
        assert_eq!(g.cayley[a][0], a);
        assert_eq!(g.cayley[a][g.inverse[a]], 0);
        let mut row = g.cayley[a].clone();
        row.sort_unstable();
        assert_eq!(
            row,
            (0..n).collect::<Vec<_>>(),
            "Cayley row {a} is not a permutation"
        );
        for b in 0..n {
            for c in 0..n {
                assert_eq!(
                    g.cayley[g.cayley[a][b]][c], g.cayley[a][g.cayley[b][c]],
                    "associativity"
                );
            }
        }
    }
}

#[test]
fn cayley_tables_satisfy_the_group_axioms() {
    for (name, groups) in SHIPPED {
        for key in groups {
            check_group_axioms(&robot(name).group(key).unwrap_or_else(|e| panic!("{e}")));
        }
    }
}

#[test]
fn representations_are_homomorphisms_for_every_pair() {
    for (name, groups) in SHIPPED {
        let r = robot(name);
        for key in groups {
            let g = r.group(key).unwrap_or_else(|e| panic!("{e}"));
            let reps: Vec<Representation> = g
                .elements
                .iter()
                .map(|e| Representation::new(&e.action, &r.tree))
                .collect();
            for a in 0..g.order() {
                for b in 0..g.order() {
                    let ab = &reps[g.cayley[a][b]];
                    let (ra, rb) = (&reps[a], &reps[b]);
                    let tol = 1e-12;
                    assert!(
                        (&ra.joints * &rb.joints - &ab.joints).abs().max() < tol,
                        "{name} {key} joints"
                    );
                    assert!(
                        (ra.vector * rb.vector - ab.vector).abs().max() < tol,
                        "{name} {key} vector"
                    );
                    assert!(
                        (ra.pseudo_vector * rb.pseudo_vector - ab.pseudo_vector)
                            .abs()
                            .max()
                            < tol
                    );
                    assert!(
                        (&ra.foot_vectors * &rb.foot_vectors - &ab.foot_vectors)
                            .abs()
                            .max()
                            < tol
                    );
                    assert!(
                        (&ra.foot_labels * &rb.foot_labels - &ab.foot_labels)
                            .abs()
                            .max()
                            < tol
                    );
                }
            }
        }
    }
}

#[test]
fn momentum_and_feet_are_equivariant_for_every_shipped_robot_and_group() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for (name, groups) in SHIPPED {
        let r = robot(name);
        let t = &r.tree;
        for key in groups {
            let g = r.group(key).unwrap_or_else(|e| panic!("{e}"));
            for element in &g.elements {
                let rep = Representation::new(&element.action, t);
                for _ in 0..50 {
                    let (q, dq) = t.sample_state(&mut rng);
                    let gq = rep.act_joints(&DVector::from_column_slice(&q));
                    let gdq = rep.act_joints(&DVector::from_column_slice(&dq));
                    let h = t.centroidal_momentum(&q, &dq).unwrap();
                    let hg = t
                        .centroidal_momentum(gq.as_slice(), gdq.as_slice())
                        .unwrap();
                    let e = rel(&hg, &rep.act_momentum(&h));
                    assert!(
                        e < 1e-9,
                        "{name} {key} {}: momentum error {e:e}",
                        element.name
                    );
                    let (p, v) = t.foot_kinematics(&q, &dq).unwrap();
                    let (gp, gv) = t.foot_kinematics(gq.as_slice(), gdq.as_slice()).unwrap();
                    let flat = |x: &[Vector3<f64>]| {
                        DVector::from_iterator(
                            3 * x.len(),
                            x.iter().flat_map(|v| v.iter().copied()),
                        )
                    };
                    let ep = rel(
                        flat(&gp).as_slice(),
                        (&rep.foot_vectors * flat(&p)).as_slice(),
                    );
                    let ev = rel(
                        flat(&gv).as_slice(),
                        (&rep.foot_vectors * flat(&v)).as_slice(),
                    );
                    assert!(
                        ep < 1e-9 && ev < 1e-9,
                        "{name} {key} {}: feet {ep:e} {ev:e}",
                        element.name
                    );
                }
            }
        }
    }
}

#[test]
fn shipped_descriptions_have_no_symmetry_defect() {
    for (name, groups) in SHIPPED {
        let r = robot(name);
        for key in groups {
            let g = r.group(key).unwrap();
            for (gen, defect) in symmetry_defect(&r, &g, 100, 1).unwrap() {
                assert!(defect < 1e-9, "{name} {key} {gen}: {defect:e}");
            }
        }
    }
}

#[test]
fn mini_cheetah_joint_order_follows_the_symmetry_file() {
    let r = robot("mini_cheetah");
    assert_eq!(
        &r.tree.joint_names()[..3],
        ["FL_hip_joint", "FL_thigh_joint", "FL_calf_joint"]
    );
    assert_eq!(
        r.tree.foot_names(),
        ["FL_foot", "FR_foot", "RL_foot", "RR_foot"]
    );
    let k4 = r.group("k4").unwrap();
    // K4 has one orbit of legs, C2 (sagittal) two: front and hind.
    assert_eq!(k4.branch_orbits(), vec![vec![0, 1, 2, 3]]);
    assert_eq!(
        r.group("c2").unwrap().branch_orbits(),
        vec![vec![0, 1], vec![2, 3]]
    );
}

/// The real, unmodified descriptions, when `shared/` sits beside the checkout (as in CI).
fn real(file: &str) -> Option<PathBuf> {
    let p = root().join("../shared/robots").join(file);
    p.exists().then_some(p)
}

#[test]
fn real_descriptions_load_with_twelve_joints_four_feet_four_branches() {
    let files = ["mini_cheetah.urdf", "a1.urdf", "solo12.urdf"];
    let found: Vec<PathBuf> = files.iter().filter_map(|f| real(f)).collect();
    if found.is_empty() {
        eprintln!("shared/robots not found beside the checkout; skipping");
        return;
    }
    for path in found {
        let r = Robot::from_urdf(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(r.tree.joints.len(), 12, "{}", path.display());
        assert_eq!(r.tree.feet.len(), 4, "{}", path.display());
        assert_eq!(r.tree.branches.len(), 4, "{}", path.display());
        assert!(r.tree.branches.iter().all(|b| b.class == 0));
    }
}

#[test]
fn real_solo_is_measurably_asymmetric_under_the_shipped_symmetry() {
    let Some(path) = real("solo12.urdf") else {
        return;
    };
    let sym = root().join("configs/robots/solo/symmetry.toml");
    let r = Robot::from_symmetry_file(&sym, Some(&path)).unwrap();
    let g = r.group("k4").unwrap();
    let d = symmetry_defect(&r, &g, 200, 3).unwrap();
    assert!(d.iter().all(|(_, e)| *e > 1e-5 && *e < 0.1), "{d:?}");
}

#[test]
fn contact_state_permutations_compose_like_the_group_and_move_each_foot_bit() {
    for (name, groups) in SHIPPED {
        let r = robot(name);
        let nf = r.tree.feet.len();
        for key in groups {
            let g = r.group(key).unwrap_or_else(|e| panic!("{e}"));
            let perms: Vec<Vec<usize>> = g
                .elements
                .iter()
                .map(|e| Representation::new(&e.action, &r.tree).contact_states())
                .collect();
            for (a, pa) in perms.iter().enumerate() {
                let mut sorted = pa.clone();
                sorted.sort_unstable();
                assert_eq!(
                    sorted,
                    (0..1 << nf).collect::<Vec<_>>(),
                    "{name} {key}: a bijection"
                );
                let labels = &Representation::new(&g.elements[a].action, &r.tree).foot_labels;
                for src in 0..nf {
                    let dst = (0..nf).find(|&d| labels[(d, src)] == 1.0).unwrap();
                    assert_eq!(pa[1 << src], 1 << dst, "{name} {key}: foot {src} alone");
                }
                for (b, pb) in perms.iter().enumerate() {
                    let ab = &perms[g.cayley[a][b]];
                    for s in 0..1 << nf {
                        assert_eq!(pa[pb[s]], ab[s], "{name} {key}: ({a} {b}) on state {s}");
                    }
                }
            }
        }
    }
}
