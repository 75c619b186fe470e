//! Our own radial layout: base nodes on a ring, every branch instance a chain radiating outward.
//!
//! Angles are screen angles (x right, y down, clockwise). The robot is seen from above with its
//! front up: base-frame `+x` points up and `+y` (left) points left.

use crate::hetero::HeteroGraph;
use mshgnn_morphology::KinematicTree;
use std::f64::consts::TAU;

/// A point on the canvas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Point {
    pub x: f64,
    pub y: f64,
}

impl Point {
    pub(crate) fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    pub(crate) fn polar(centre: Point, r: f64, angle: f64) -> Self {
        Self::new(centre.x + r * angle.cos(), centre.y + r * angle.sin())
    }

    pub(crate) fn dist(self, o: Point) -> f64 {
        (self.x - o.x).hypot(self.y - o.y)
    }
}

/// One branch instance `(p, q)`: its joint nodes base to foot and its foot node.
#[derive(Debug, Clone)]
pub(crate) struct Instance {
    pub element: usize,
    pub class: usize,
    pub branch: usize,
    pub joints: Vec<usize>,
    pub foot: Option<usize>,
    /// Screen angle of the chain.
    pub angle: f64,
}

/// Positions of every node and the instances they were laid out by.
#[derive(Debug, Clone)]
pub(crate) struct Layout {
    pub centre: Point,
    pub base: Vec<Point>,
    pub joints: Vec<Point>,
    pub feet: Vec<Point>,
    pub instances: Vec<Instance>,
    /// Radius of the outermost chain node (the feet).
    pub outer: f64,
}

/// Angle difference wrapped to `(-pi, pi]`.
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(TAU);
    if w > TAU / 2.0 {
        w - TAU
    } else {
        w
    }
}

/// Circular mean of angles, `None` when they cancel out.
fn circular_mean(angles: impl Iterator<Item = f64>) -> Option<f64> {
    let (s, c, n) = angles.fold((0.0, 0.0, 0usize), |(s, c, n), a| {
        (s + a.sin(), c + a.cos(), n + 1)
    });
    (n > 0 && s.hypot(c) > 1e-6 * n as f64).then(|| s.atan2(c))
}

/// Equally spaced slots for items with preferred angles: the items keep their cyclic order, and
/// the slot ring is rotated to fit the preferred angles best (least squares on the circle).
fn slots(preferred: &[f64], tie: &[(f64, usize, usize)]) -> Vec<f64> {
    let n = preferred.len();
    if n == 0 {
        return Vec::new();
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| {
        preferred[a]
            .rem_euclid(TAU)
            .total_cmp(&preferred[b].rem_euclid(TAU))
            .then(tie[a].0.total_cmp(&tie[b].0))
            .then((tie[a].1, tie[a].2).cmp(&(tie[b].1, tie[b].2)))
    });
    let step = TAU / n as f64;
    let phase = circular_mean(
        order
            .iter()
            .enumerate()
            .map(|(k, &i)| preferred[i] - k as f64 * step),
    )
    .unwrap_or(preferred[order[0]]);
    let mut out = vec![0.0; n];
    for (k, &i) in order.iter().enumerate() {
        out[i] = wrap(phase + k as f64 * step);
    }
    out
}

/// The instances of a graph, in order of first appearance, with their preferred angles: the
/// direction of their physical foot at the zero configuration, seen from above with the front up.
fn instances(graph: &HeteroGraph, tree: &KinematicTree) -> Vec<Instance> {
    let mut out: Vec<Instance> = Vec::new();
    let find = |out: &mut Vec<Instance>, element, class, branch| -> usize {
        match out
            .iter()
            .position(|i| (i.element, i.class, i.branch) == (element, class, branch))
        {
            Some(k) => k,
            None => {
                out.push(Instance {
                    element,
                    class,
                    branch,
                    joints: Vec::new(),
                    foot: None,
                    angle: 0.0,
                });
                out.len() - 1
            }
        }
    };
    for (i, j) in graph.joints.iter().enumerate() {
        let k = find(&mut out, j.element, j.class, j.branch);
        out[k].joints.push(i);
    }
    for (i, f) in graph.feet.iter().enumerate() {
        let k = find(&mut out, f.element, f.class, f.branch);
        out[k].foot.get_or_insert(i);
    }
    for inst in out.iter_mut() {
        inst.joints.sort_by_key(|&j| graph.joints[j].dof);
    }
    // Physical directions; if any is missing or degenerate, fall back to instance order.
    let zeros = vec![0.0; tree.joints.len()];
    let physical: Option<Vec<f64>> =
        tree.foot_kinematics(&zeros, &zeros)
            .ok()
            .and_then(|(p, _)| {
                out.iter()
                    .map(|inst| {
                        let foot = tree.branches.get(inst.branch)?.foot;
                        let v = p.get(foot)?;
                        // Screen direction of base-frame (x, y): up is +x, left is +y.
                        let (sx, sy) = (-v.y, -v.x);
                        (sx.hypot(sy) > 1e-9 && sx.is_finite() && sy.is_finite())
                            .then(|| sy.atan2(sx))
                    })
                    .collect()
            });
    let n = out.len();
    let preferred: Vec<f64> = physical.unwrap_or_else(|| {
        (0..n)
            .map(|k| -TAU / 4.0 + k as f64 * TAU / n as f64)
            .collect()
    });
    // Instances sharing a direction (orbit completion repeats a branch) are ordered by where their
    // base node will sit, so that base-to-joint edges do not cross.
    let tie: Vec<(f64, usize, usize)> = out
        .iter()
        .zip(&preferred)
        .map(|(inst, &a)| {
            let base = circular_mean(
                out.iter()
                    .zip(&preferred)
                    .filter(|(o, _)| o.element == inst.element)
                    .map(|(_, &b)| b),
            );
            (base.map_or(0.0, |b| wrap(b - a)), inst.class, inst.element)
        })
        .collect();
    for (inst, a) in out.iter_mut().zip(slots(&preferred, &tie)) {
        inst.angle = a;
    }
    out
}

/// Lays out `graph` around `centre`, with the feet on the circle of radius `outer`.
pub(crate) fn layout(
    graph: &HeteroGraph,
    tree: &KinematicTree,
    centre: Point,
    outer: f64,
) -> Layout {
    let instances = instances(graph, tree);
    let n_base = graph.base.len();
    // Base ring: large enough that the base boxes (about 56 px wide) do not touch.
    let ring = if n_base <= 1 {
        0.0
    } else {
        (95.0f64).max(70.0 * n_base as f64 / TAU).min(outer * 0.45)
    };
    let base_pref: Vec<f64> = (0..n_base)
        .map(|p| {
            circular_mean(instances.iter().filter(|i| i.element == p).map(|i| i.angle))
                .or_else(|| instances.iter().find(|i| i.element == p).map(|i| i.angle))
                .unwrap_or(-TAU / 4.0 + p as f64 * TAU / n_base as f64)
        })
        .collect();
    let base_tie: Vec<(f64, usize, usize)> = (0..n_base).map(|p| (0.0, p, 0)).collect();
    let mut base: Vec<Point> = slots(&base_pref, &base_tie)
        .into_iter()
        .map(|a| Point::polar(centre, ring, a))
        .collect();

    let inner = if n_base <= 1 {
        outer * 0.36
    } else {
        ring + (outer - ring) * 0.33
    };
    let mut joints = vec![centre; graph.joints.len()];
    let mut feet = vec![centre; graph.feet.len()];
    for inst in &instances {
        let links = inst.joints.len() + usize::from(inst.foot.is_some());
        let step = if links > 1 {
            (outer - inner) / (links - 1) as f64
        } else {
            0.0
        };
        for (k, &j) in inst.joints.iter().enumerate() {
            joints[j] = Point::polar(centre, inner + k as f64 * step, inst.angle);
        }
        if let Some(f) = inst.foot {
            let r = if links > 1 { outer } else { inner };
            feet[f] = Point::polar(centre, r, inst.angle);
        }
    }
    // Centre the drawing's bounding box (nodes and instance labels) on `centre`.
    let label_ring = outer + 36.0;
    let points = base.iter().chain(&joints).chain(&feet).copied().chain(
        instances
            .iter()
            .map(|i| Point::polar(centre, label_ring, i.angle)),
    );
    let (mut lo, mut hi) = (centre, centre);
    for p in points {
        lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    let (dx, dy) = (
        centre.x - (lo.x + hi.x) / 2.0,
        centre.y - (lo.y + hi.y) / 2.0,
    );
    let shift = |p: &mut Point| {
        p.x += dx;
        p.y += dy;
    };
    let mut centre = centre;
    shift(&mut centre);
    base.iter_mut()
        .chain(joints.iter_mut())
        .chain(feet.iter_mut())
        .for_each(shift);
    Layout {
        centre,
        base,
        joints,
        feet,
        instances,
        outer,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_keep_order_and_fit_the_preferred_angles() {
        let pref = [0.1, 1.6, 3.0, -1.5];
        let s = slots(&pref, &[(0.0, 0, 0), (0.0, 0, 1), (0.0, 0, 2), (0.0, 0, 3)]);
        for (a, b) in s.iter().zip(pref) {
            assert!(wrap(a - b).abs() < 0.2, "{s:?}");
        }
        // Equal preferred angles are spread apart, in tie order.
        let s = slots(&[1.0, 1.0], &[(0.0, 0, 1), (0.0, 0, 0)]);
        assert!((wrap(s[0] - s[1]).abs() - TAU / 2.0).abs() < 1e-9);
    }

    /// The shipped robots' graphs, the trivial group and the orbit-completion fixture.
    fn graphs() -> Vec<(String, HeteroGraph, KinematicTree)> {
        use mshgnn_morphology::{Group, Robot};
        let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        let load = |p: std::path::PathBuf| Robot::from_symmetry_file(&p, None).unwrap();
        let mut out = Vec::new();
        for (name, groups) in [
            ("mini_cheetah", &["c2", "k4"][..]),
            ("a1", &["c2"]),
            ("solo", &["c2", "k4"]),
            ("tripod", &["c3"]),
        ] {
            let r = load(
                dir.join("../../configs/robots")
                    .join(name)
                    .join("symmetry.toml"),
            );
            for &key in groups {
                let g = HeteroGraph::ms_hgnn(&r.tree, &r.group(key).unwrap()).unwrap();
                out.push((format!("{name} {key}"), g, r.tree.clone()));
            }
            out.push((
                format!("{name} trivial"),
                HeteroGraph::ms_hgnn(&r.tree, &Group::trivial(&r.tree)).unwrap(),
                r.tree.clone(),
            ));
            if let Ok(g) = HeteroGraph::mi_hgnn(&r.tree) {
                out.push((format!("{name} mi-hgnn"), g, r.tree.clone()));
            }
        }
        let r = load(dir.join("tests/fixtures/three_leg.toml"));
        let g = HeteroGraph::ms_hgnn(&r.tree, &r.group("c2").unwrap()).unwrap();
        out.push(("three_leg c2".into(), g, r.tree));
        out
    }

    #[test]
    fn chains_are_evenly_spread_and_nodes_keep_apart() {
        let centre = Point::new(462.0, 492.0);
        for (name, g, tree) in graphs() {
            let lay = layout(&g, &tree, centre, 330.0);
            let n = lay.instances.len();
            assert_eq!(n, g.feet.len(), "{name}");
            for (a, i) in lay.instances.iter().enumerate() {
                for j in &lay.instances[a + 1..] {
                    let gap = wrap(i.angle - j.angle).abs();
                    assert!(gap > TAU / n as f64 - 1e-6, "{name}: chains {gap} apart");
                }
            }
            let all: Vec<Point> = lay
                .base
                .iter()
                .chain(&lay.joints)
                .chain(&lay.feet)
                .copied()
                .collect();
            for (a, p) in all.iter().enumerate() {
                assert!(
                    p.x > 40.0 && p.x < 900.0 && p.y > 100.0 && p.y < 880.0,
                    "{name}: {p:?}"
                );
                for q in &all[a + 1..] {
                    assert!(p.dist(*q) > 40.0, "{name}: nodes at {p:?} and {q:?}");
                }
            }
            // Quadrupeds: the (e, first class) instance is the front-left leg, drawn up and left.
            if name.starts_with("solo") || name.starts_with("a1") {
                let first = &lay.instances[0];
                assert_eq!(first.branch, 0, "{name}");
                assert!(first.angle.cos() < 0.0 && first.angle.sin() < 0.0, "{name}");
            }
        }
    }
}
