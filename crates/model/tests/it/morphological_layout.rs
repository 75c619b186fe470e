//! Golden tests of the morphological encoder, decoder and normalisation on the shipped robots.

use crate::common;

use mshgnn_model::{
    normalize_window, normalize_window_with, Channel, ChannelKind, InputLayout, ModelSpec, Network,
    Task, WindowNorm,
};
use mshgnn_morphology::{Representation, Robot};

fn robot(name: &str) -> Robot {
    common::shipped_robot(name)
}

fn contact_spec(group: &str) -> ModelSpec {
    common::paper_contact_spec(group)
}

#[test]
fn contact_inputs_have_the_reference_widths() {
    let net = Network::new(&contact_spec("k4"), &robot("mini_cheetah")).unwrap();
    // Base 6 x 150, joint 2 x 150, foot 6 x 150 (docs/reference.md#parameter-counts).
    assert_eq!(net.encoder.in_widths(), [900, 300, 900]);
    assert_eq!(net.encoder.layout.width, 6 + 24 + 24);
}

#[test]
fn c2_joint_node_of_the_mirrored_instance_reads_the_mirrored_leg_with_a_flipped_abduction() {
    let r = robot("mini_cheetah");
    let net = Network::new(&contact_spec("c2"), &r).unwrap();
    let names = r.tree.joint_names();
    // Instance (gs, FL) is the physical FR leg; its abduction joint reads FR_hip_joint times -1.
    let (i, node) = net
        .graph
        .joints
        .iter()
        .enumerate()
        .find(|(_, j)| j.element == 1 && j.class == 0 && j.dof == 0)
        .unwrap();
    assert_eq!(names[node.joint], "FR_hip_joint");
    let q = net.encoder.layout.offset(Channel::JointPos).unwrap();
    let row = &net.encoder.types[1].rows[i * 2];
    assert_eq!(row, &vec![(q + node.joint, -1.0)]);
    // Its thigh keeps its sign.
    let (i, node) = net
        .graph
        .joints
        .iter()
        .enumerate()
        .find(|(_, j)| j.element == 1 && j.class == 0 && j.dof == 1)
        .unwrap();
    assert_eq!(
        net.encoder.types[1].rows[i * 2],
        vec![(q + node.joint, 1.0)]
    );
    // The base node of gs sees the acceleration mirrored: a_y -> -a_y.
    let base_rows = &net.encoder.types[0].rows;
    assert_eq!(base_rows[6 + 1], vec![(1, -1.0)]);
}

#[test]
fn decoder_averages_repeated_instances_and_base_nodes() {
    let r = robot("solo");
    let mut s = contact_spec("k4");
    s.task = Task::Com;
    s.robot = "solo".into();
    s.inputs = vec![Channel::JointPos, Channel::JointVel];
    s.history = 1;
    s.window_norm = WindowNorm::None;
    let net = Network::new(&s, &r).unwrap();
    assert_eq!(net.decoder.n_out, 6);
    // Each of the 4 base nodes contributes a quarter.
    let n = net.decoder.nodes * net.decoder.node_width;
    assert_eq!(net.decoder.pool[0], 0.25);
    assert_eq!(net.decoder.pool[6], 0.25);
    assert_eq!(net.decoder.pool.len(), 6 * n);
    // Base nodes get the reference's constant input, six zeros: no base channels in this task.
    assert_eq!(net.encoder.in_widths()[0], 6);
    assert_eq!(net.encoder.types[0].constant, vec![0.0; 6]);
}

fn window(history: usize, width: usize, seed: u32) -> Vec<f32> {
    (0..history * width)
        .map(|i| (((i as u32).wrapping_mul(2654435761) ^ seed) % 1000) as f32 / 100.0 - 5.0)
        .collect()
}

fn act(layout: &InputLayout, rep: &Representation, x: &[f32]) -> Vec<f32> {
    let a = layout.action(rep);
    let w = layout.width;
    let mut out = Vec::with_capacity(x.len());
    for row in x.chunks(w) {
        out.extend((0..w).map(|r| (0..w).map(|c| a[r * w + c] as f32 * row[c]).sum::<f32>()));
    }
    out
}

fn commutes(robot_name: &str, group: &str, mode: WindowNorm) -> f32 {
    let r = robot(robot_name);
    let g = r.group(group).unwrap();
    let channels = [
        Channel::ImuAcc,
        Channel::ImuOmega,
        Channel::JointPos,
        Channel::FootPos,
    ];
    let layout = InputLayout::new(&channels, r.tree.joints.len(), r.tree.feet.len());
    let h = 20;
    let x = window(h, layout.width, 7);
    let mut worst = 0.0f32;
    for e in &g.elements {
        let rep = Representation::new(&e.action, &r.tree);
        let mut a = act(&layout, &rep, &x);
        normalize_window(&mut a, h, &layout, mode);
        let mut b = x.clone();
        normalize_window(&mut b, h, &layout, mode);
        let b = act(&layout, &rep, &b);
        worst = a
            .iter()
            .zip(&b)
            .fold(worst, |m, (p, q)| m.max((p - q).abs()));
    }
    worst
}

#[test]
fn per_vector_normalisation_commutes_with_c3_rotations() {
    assert!(commutes("tripod", "c3", WindowNorm::PerVector) < 1e-4);
}

#[test]
fn per_channel_normalisation_commutes_with_k4_but_not_with_c3() {
    assert!(commutes("mini_cheetah", "k4", WindowNorm::PerChannel) < 1e-5);
    assert!(commutes("tripod", "c3", WindowNorm::PerChannel) > 1e-2);
}

#[test]
fn normalised_joint_channel_has_zero_mean_and_unit_std() {
    let r = robot("mini_cheetah");
    let layout = InputLayout::new(&[Channel::JointPos], 12, 4);
    let h = 30;
    let mut x = window(h, 12, 3);
    normalize_window(&mut x, h, &layout, WindowNorm::PerVector);
    let col: Vec<f64> = (0..h).map(|t| f64::from(x[t * 12 + 5])).collect();
    let mean = col.iter().sum::<f64>() / h as f64;
    let var = col.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (h - 1) as f64;
    assert!(
        mean.abs() < 1e-5 && (var - 1.0).abs() < 1e-4,
        "{mean} {var}"
    );
    assert_eq!(r.tree.joints.len(), 12);
}

/// The normalisation written out a group and a column at a time, in f64 (docs/architecture.md's rule).
fn normalised_plainly(x: &[f32], h: usize, layout: &InputLayout, mode: WindowNorm) -> Vec<f64> {
    let w = layout.width;
    let mut out: Vec<f64> = x.iter().map(|&v| f64::from(v)).collect();
    for (start, size, kind) in layout.groups() {
        let cols: Vec<usize> = (start..start + size).collect();
        let mean = |c: usize| (0..h).map(|t| out[t * w + c]).sum::<f64>() / h as f64;
        let means: Vec<f64> = cols.iter().map(|&c| mean(c)).collect();
        let ss = |i: usize| {
            (0..h)
                .map(|t| (out[t * w + cols[i]] - means[i]).powi(2))
                .sum::<f64>()
        };
        let per_column = kind == ChannelKind::JointScalar || mode == WindowNorm::PerChannel;
        let scales: Vec<f64> = if per_column {
            (0..size).map(|i| (ss(i) / (h - 1) as f64).sqrt()).collect()
        } else {
            let shared = ((0..size).map(ss).sum::<f64>() / (h - 1) as f64).sqrt();
            vec![shared; size]
        };
        for t in 0..h {
            for (i, &c) in cols.iter().enumerate() {
                let v = &mut out[t * w + c];
                *v = if scales[i] > 0.0 {
                    (*v - means[i]) / scales[i]
                } else {
                    0.0
                };
            }
        }
    }
    out
}

#[test]
fn row_wise_normalisation_matches_a_column_at_a_time_one_and_zeroes_constant_channels() {
    let channels = [
        Channel::ImuAcc,
        Channel::ImuOmega,
        Channel::JointPos,
        Channel::JointVel,
        Channel::FootPos,
    ];
    let layout = InputLayout::new(&channels, 12, 4);
    let (h, w) = (37, layout.width);
    let mut x = window(h, w, 11);
    // A constant joint channel and a constant foot vector.
    for t in 0..h {
        x[t * w + 8] = 2.5;
        for c in 0..3 {
            x[t * w + w - 3 + c] = -1.0;
        }
    }
    let mut scratch = Vec::new();
    for mode in [WindowNorm::PerVector, WindowNorm::PerChannel] {
        let want = normalised_plainly(&x, h, &layout, mode);
        let mut got = x.clone();
        normalize_window_with(&mut got, h, &layout, mode, &mut scratch);
        let worst = got
            .iter()
            .zip(&want)
            .fold(0.0f64, |m, (g, w)| m.max((f64::from(*g) - w).abs()));
        assert!(worst < 1e-6, "{mode:?}: {worst:e}");
        for t in 0..h {
            assert_eq!(got[t * w + 8], 0.0);
            assert_eq!(&got[t * w + w - 3..t * w + w], &[0.0; 3]);
        }
        // The scratch of an earlier call changes nothing, and the plain entry point agrees.
        let mut again = x.clone();
        normalize_window(&mut again, h, &layout, mode);
        assert_eq!(again, got);
    }
}
