//! Hand-built topologies of a quadruped (4 legs of hip -> thigh -> calf, one foot per leg) and
//! small helpers shared by the integration tests and the bench.
#![allow(dead_code)]

pub mod reference;

use burn::tensor::{Device, Tensor, TensorData};
use mshgnn_graph::{Aggregation, NodeType};
use mshgnn_model::{
    Channel, HgnnCoreConfig, ModelKind, ModelSpec, Relation, Task, Topology, WindowNorm,
};
use mshgnn_morphology::Robot;
use std::path::PathBuf;

/// A shipped robot by folder name (`configs/robots/NAME/symmetry.toml`).
pub fn shipped_robot(name: &str) -> Robot {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../configs/robots")
        .join(name)
        .join("symmetry.toml");
    Robot::from_symmetry_file(&p, None).unwrap_or_else(|e| panic!("{e}"))
}

/// The paper's contact inputs: IMU, joint positions and velocities, foot positions and velocities.
pub fn contact_inputs() -> Vec<Channel> {
    vec![
        Channel::ImuAcc,
        Channel::ImuOmega,
        Channel::JointPos,
        Channel::JointVel,
        Channel::FootPos,
        Channel::FootVel,
    ]
}

/// Every head of the model: (task, GRF components).
pub const HEADS: [(Task, usize); 4] = [
    (Task::Contact, 3),
    (Task::Grf, 1),
    (Task::Grf, 3),
    (Task::Com, 3),
];

/// A small MS-HGNN (3 layers) of `task` on a shipped robot: every proprioceptive channel over
/// `history` steps with per-vector normalisation, or joint positions and velocities of one step
/// for the momentum task.
pub fn small_spec(
    robot: &str,
    group: &str,
    (task, grf_dims): (Task, usize),
    hidden: usize,
    history: usize,
) -> ModelSpec {
    let com = task == Task::Com;
    ModelSpec {
        task,
        robot: robot.into(),
        kind: ModelKind::MsHgnn,
        group: Some(group.into()),
        inputs: if com {
            vec![Channel::JointPos, Channel::JointVel]
        } else {
            vec![
                Channel::ImuAcc,
                Channel::ImuOmega,
                Channel::JointPos,
                Channel::JointVel,
                Channel::JointTorque,
                Channel::FootPos,
                Channel::FootVel,
            ]
        },
        history: if com { 1 } else { history },
        hidden,
        layers: 3,
        grf_dims,
        window_norm: if com {
            WindowNorm::None
        } else {
            WindowNorm::PerVector
        },
        paper_literal_encoder: false,
    }
}

/// The paper's Mini-Cheetah contact net under `group`: 150 steps of history, hidden 128, 8
/// layers, per-channel std (2,144,642 parameters under K4).
pub fn paper_contact_spec(group: &str) -> ModelSpec {
    ModelSpec {
        task: Task::Contact,
        robot: "mini_cheetah".into(),
        kind: ModelKind::MsHgnn,
        group: Some(group.into()),
        inputs: contact_inputs(),
        history: 150,
        hidden: 128,
        layers: 8,
        grf_dims: 3,
        window_norm: WindowNorm::PerChannel,
        paper_literal_encoder: false,
    }
}

/// Legs, joints per leg.
pub const LEGS: usize = 4;
/// Joints per leg (hip, thigh, calf).
pub const JOINTS_PER_LEG: usize = 3;
/// Input widths of the paper's setting: 6 x 150 base, 2 x 150 joint, 6 x 150 foot.
pub const PAPER_IN_WIDTHS: [usize; 3] = [900, 300, 900];

const B: NodeType = NodeType::Base;
const J: NodeType = NodeType::Joint;
const F: NodeType = NodeType::Foot;

fn hip(leg: usize) -> usize {
    leg * JOINTS_PER_LEG
}

fn calf(leg: usize) -> usize {
    leg * JOINTS_PER_LEG + JOINTS_PER_LEG - 1
}

fn rel(
    name: &str,
    src: (NodeType, usize),
    dst: (NodeType, usize),
    edges: &[(usize, usize)],
    aggregation: Aggregation,
) -> Relation {
    Relation::from_edges(name, src, dst, edges, aggregation).unwrap()
}

/// The leg relations shared by every variant: joint <-> joint along each leg (both
/// directions), foot -> calf and calf -> foot.
fn leg_relations() -> Vec<Relation> {
    let nj = LEGS * JOINTS_PER_LEG;
    let mut jj = Vec::new();
    for leg in 0..LEGS {
        for k in 0..JOINTS_PER_LEG - 1 {
            let (a, b) = (hip(leg) + k, hip(leg) + k + 1);
            jj.push((a, b));
            jj.push((b, a));
        }
    }
    let fj: Vec<_> = (0..LEGS).map(|leg| (leg, calf(leg))).collect();
    let jf: Vec<_> = (0..LEGS).map(|leg| (calf(leg), leg)).collect();
    vec![
        rel("joint_joint", (J, nj), (J, nj), &jj, Aggregation::Add),
        rel("foot_joint", (F, LEGS), (J, nj), &fj, Aggregation::Add),
        rel("joint_foot", (J, nj), (F, LEGS), &jf, Aggregation::Add),
    ]
}

/// base -> hip and hip -> base relations for the legs `legs`, whose base node is `base_of(leg)`.
fn base_leg_relations(
    suffix: &str,
    n_base: usize,
    legs: &[usize],
    base_of: impl Fn(usize) -> usize,
) -> [Relation; 2] {
    let nj = LEGS * JOINTS_PER_LEG;
    let bj: Vec<_> = legs.iter().map(|&l| (base_of(l), hip(l))).collect();
    let jb: Vec<_> = legs.iter().map(|&l| (hip(l), base_of(l))).collect();
    [
        rel(
            &format!("base_joint{suffix}"),
            (B, n_base),
            (J, nj),
            &bj,
            Aggregation::Add,
        ),
        rel(
            &format!("joint_base{suffix}"),
            (J, nj),
            (B, n_base),
            &jb,
            Aggregation::Add,
        ),
    ]
}

/// Cayley relation of generator `s` on a group whose elements multiply as XOR of their codes
/// (K4 = Z2 x Z2, C2): edge `p -> p * s`, Mean aggregation.
fn cayley(name: &str, order: usize, s: usize) -> Relation {
    let edges: Vec<_> = (0..order).map(|p| (p, p ^ s)).collect();
    rel(name, (B, order), (B, order), &edges, Aggregation::Mean)
}

/// MI-HGNN: one base node, 5 relations.
pub fn mi_hgnn() -> Topology {
    let all: Vec<usize> = (0..LEGS).collect();
    let [bj, jb] = base_leg_relations("", 1, &all, |_| 0);
    let mut relations = vec![bj, jb];
    relations.extend(leg_relations());
    Topology {
        counts: [1, LEGS * JOINTS_PER_LEG, LEGS],
        relations,
    }
}

/// MS-HGNN with K4 = {e, gs, gt, gs gt}: 4 base nodes, leg `l` is the instance `(p = l, q = 0)`,
/// 5 relations + Cayley relations of `gs` (code 1) and `gt` (code 2).
pub fn ms_hgnn_k4() -> Topology {
    let all: Vec<usize> = (0..LEGS).collect();
    let [bj, jb] = base_leg_relations("", 4, &all, |leg| leg);
    let mut relations = vec![bj, jb];
    relations.extend(leg_relations());
    relations.push(cayley("base_base_gs", 4, 1));
    relations.push(cayley("base_base_gt", 4, 2));
    Topology {
        counts: [4, LEGS * JOINTS_PER_LEG, LEGS],
        relations,
    }
}

/// MS-HGNN with C2 = {e, g}: 2 base nodes; legs `(p, q)` with `q` in {front, hind}, leg index
/// `2 q + p`; base <-> hip split per leg class (4 relations), the 3 leg relations and the Cayley
/// relation of `g`: 8 relations.
pub fn ms_hgnn_c2() -> Topology {
    let [bj_front, jb_front] = base_leg_relations("_front", 2, &[0, 1], |leg| leg % 2);
    let [bj_hind, jb_hind] = base_leg_relations("_hind", 2, &[2, 3], |leg| leg % 2);
    let mut relations = vec![bj_front, bj_hind, jb_front, jb_hind];
    relations.extend(leg_relations());
    relations.push(cayley("base_base_g", 2, 1));
    Topology {
        counts: [2, LEGS * JOINTS_PER_LEG, LEGS],
        relations,
    }
}

/// The network configuration of each variant: `(name, topology, config)`, foot output of width 2.
pub fn variants(
    in_widths: [usize; 3],
    hidden: usize,
    layers: usize,
) -> Vec<(&'static str, Topology, HgnnCoreConfig)> {
    let base = HgnnCoreConfig::new(in_widths, NodeType::Foot, 2)
        .with_hidden(hidden)
        .with_layers(layers);
    let ms = base.clone().with_base_mlp(true).with_residual(true);
    vec![
        ("mi_hgnn", mi_hgnn(), base),
        ("ms_hgnn_k4", ms_hgnn_k4(), ms.clone()),
        ("ms_hgnn_c2", ms_hgnn_c2(), ms),
    ]
}

/// Deterministic pseudo-random numbers in `[-1, 1)` (SplitMix64).
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// Next number in `[-1, 1)`.
    pub fn next_f32(&mut self) -> f32 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
    }

    /// `n` numbers.
    pub fn vec(&mut self, n: usize) -> Vec<f32> {
        (0..n).map(|_| self.next_f32()).collect()
    }
}

/// Random inputs `[batch, n_t, in_width_t]` per node type, as host data and as tensors.
pub fn random_inputs(
    rng: &mut Rng,
    topology: &Topology,
    in_widths: [usize; 3],
    batch: usize,
    device: &Device,
) -> ([Vec<f32>; 3], [Tensor<3>; 3]) {
    let host: [Vec<f32>; 3] =
        std::array::from_fn(|t| rng.vec(batch * topology.counts[t] * in_widths[t]));
    let tensors = std::array::from_fn(|t| {
        let shape = [batch, topology.counts[t], in_widths[t]];
        Tensor::<3>::from_data(TensorData::new(host[t].clone(), shape), device)
    });
    (host, tensors)
}

/// Every float parameter's values, in the module's visiting order.
pub fn weights<M: burn::module::Module>(model: &M) -> Vec<f32> {
    #[derive(Default)]
    struct All(Vec<f32>);
    impl burn::module::ModuleVisitor for All {
        fn visit_float<const D: usize>(&mut self, param: &burn::module::Param<Tensor<D>>) {
            self.0.extend(param.val().try_into_vec_as::<f32>().unwrap());
        }
    }
    let mut all = All::default();
    model.visit(&mut all);
    all.0
}

/// Reads a tensor back as `f32`s.
pub fn to_vec<const D: usize>(tensor: Tensor<D>) -> Vec<f32> {
    tensor.try_into_vec_as::<f32>().unwrap()
}

/// Redraws every float parameter of a module from a generator of its own ([`Rng`]), uniform in
/// `±1/sqrt(rows)` like Burn's default `Linear` init. NdArray's RNG is one process-wide stream and
/// parameters are drawn lazily, so weights drawn from it depend on which tests run beside this
/// one; a test whose bound sits near f32 rounding needs the same weights every run.
pub struct Redraw(pub Rng);

impl Redraw {
    /// A redraw from a seed.
    pub fn new(seed: u64) -> Self {
        Self(Rng::new(seed))
    }
}

impl burn::module::ModuleMapper for Redraw {
    fn map_float<const D: usize>(
        &mut self,
        param: burn::module::Param<Tensor<D>>,
    ) -> burn::module::Param<Tensor<D>> {
        param.map(|t| {
            let dims = t.dims();
            let scale = 1.0 / (dims[0] as f32).sqrt();
            let n: usize = dims.iter().product();
            let v: Vec<f32> = self.0.vec(n).into_iter().map(|x| scale * x).collect();
            let grad = t.is_require_grad();
            Tensor::<D>::from_data(TensorData::new(v, dims), &t.device()).set_require_grad(grad)
        })
    }
}
