//! A whole model assembled from its spec: graph, topology, morphological encoder and decoder, and
//! the core configuration. Plain Rust; [`Network::init`] makes the Burn module.

use crate::error::ModelError;
use crate::hgnn::core::HgnnCoreConfig;
use crate::hgnn::decoder::OutputDecoder;
use crate::hgnn::encoder::InputEncoder;
use crate::hgnn::model::MsHgnn;
use crate::hgnn::topology::{Relation, Topology};
use crate::spec::{ModelKind, ModelSpec, Task};
use burn::module::{Module, ModuleMapper, ModuleVisitor, Param, ParamId};
use burn::tensor::{Device, Tensor};
use mshgnn_graph::{GraphOptions, HeteroGraph, NodeType};
use mshgnn_morphology::{Action, Group, Representation, Robot};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Everything fixed about a model before its weights exist.
#[derive(Debug, Clone)]
pub struct Network {
    /// The spec it was built from.
    pub spec: ModelSpec,
    /// The heterogeneous graph.
    pub graph: HeteroGraph,
    /// Physical windows -> node features.
    pub encoder: InputEncoder,
    /// Output nodes -> physical prediction.
    pub decoder: OutputDecoder,
    /// Dense relations for the core.
    pub topology: Topology,
    /// Core configuration (widths, layers, MS-HGNN or MI-HGNN layer).
    pub core: HgnnCoreConfig,
    /// Group elements the model must be equivariant to, with their representations on the robot.
    /// For MS-HGNN the morphological group; for MI-HGNN the branch permutations of the spec's group
    /// without reflections (MI-HGNN permutes legs and knows no signs).
    pub symmetries: Vec<(String, Representation)>,
}

impl Network {
    /// Assembles the network of `spec` on `robot`.
    pub fn new(spec: &ModelSpec, robot: &Robot) -> Result<Self, ModelError> {
        spec.validate()?;
        let tree = &robot.tree;
        let named_group = match &spec.group {
            Some(key) => Some(robot.group(key)?),
            None => None,
        };
        // A baseline keeps the graph of its group (or MI-HGNN's without one): it needs no graph,
        // but its input layout, output decoder and symmetries are the graph networks', so loss,
        // metrics, standardisation and the equivariance check are shared.
        let graph_kind = match spec.kind {
            ModelKind::MiHgnn => ModelKind::MiHgnn,
            ModelKind::MsHgnn => ModelKind::MsHgnn,
            _ if named_group.is_some() => ModelKind::MsHgnn,
            _ => ModelKind::MiHgnn,
        };
        let graph = match graph_kind {
            ModelKind::MsHgnn => {
                let group = named_group.clone().ok_or_else(|| {
                    ModelError::Spec(format!(
                        "an ms-hgnn model needs a group (robot groups: {})",
                        robot.group_keys().join(", ")
                    ))
                })?;
                HeteroGraph::ms_hgnn_with(tree, &group, graph_options(spec))?
            }
            _ => HeteroGraph::mi_hgnn_with(tree, graph_options(spec))?,
        };
        let symmetries = match (spec.kind, &named_group) {
            (ModelKind::MiHgnn, None) => reps(&Group::trivial(tree), tree, |a| a.clone()),
            (ModelKind::MiHgnn, Some(g)) => reps(g, tree, |a| {
                let mut plain = Action::identity(
                    &tree
                        .branches
                        .iter()
                        .map(|b| b.joints.len())
                        .collect::<Vec<_>>(),
                );
                plain.perm = a.perm.clone();
                plain
            }),
            // MS-HGNN and the baselines: the group's full action (a baseline that is not
            // equivariant is checked against it honestly).
            (_, Some(g)) => reps(g, tree, |a| a.clone()),
            (_, None) => reps(&Group::trivial(tree), tree, |a| a.clone()),
        };
        let encoder = InputEncoder::new(&graph, tree, spec)?;
        let decoder = OutputDecoder::new(&graph, tree, spec)?;
        let counts = graph.counts();
        let relations = graph
            .edge_types
            .iter()
            .map(|e| {
                Relation::from_edges(
                    e.name.clone(),
                    (e.src, counts[e.src.index()]),
                    (e.dst, counts[e.dst.index()]),
                    &e.edges,
                    e.aggregation,
                )
            })
            .collect::<Result<Vec<_>, _>>()?;
        let topology = Topology { counts, relations };
        let ms = graph_kind == ModelKind::MsHgnn;
        let core = HgnnCoreConfig::new(encoder.in_widths(), decoder.out_node, decoder.node_width)
            .with_hidden(spec.hidden)
            .with_layers(spec.layers)
            .with_base_mlp(ms)
            .with_residual(ms);
        core.expected_num_params(&topology)?;
        Ok(Self {
            spec: spec.clone(),
            graph,
            encoder,
            decoder,
            topology,
            core,
            symmetries,
        })
    }

    /// Number of trainable parameters.
    pub fn num_params(&self) -> Result<usize, ModelError> {
        self.core.expected_num_params(&self.topology)
    }

    /// A freshly initialised model on `device` (seed the device first for reproducible weights).
    ///
    /// Burn draws a parameter's initial values when it is first read, so the weights would
    /// depend on what reads them first (Burn's forward, the fused training pass, a record
    /// writer). Every parameter is drawn here, in declaration order, so a seed gives the same
    /// weights whatever runs next.
    pub fn init(&self, device: &Device) -> Result<MsHgnn, ModelError> {
        let model = MsHgnn::new(
            self.core.init(&self.topology, device)?,
            &self.decoder,
            device,
        )?;
        Ok(number_params(model))
    }
}

/// Draws every parameter of `model` and numbers it in declaration order (see [`Network::init`]).
pub(crate) fn number_params<M: Module>(model: M) -> M {
    model.visit(&mut DrawAll);
    model.map(&mut NumberParams::default())
}

/// Gives every parameter its position in declaration order as its id. Burn draws ids at random and
/// saves them in a record, so without this two runs of one seed would write different bytes.
#[derive(Default)]
struct NumberParams {
    next: u64,
}

impl ModuleMapper for NumberParams {
    fn map_float<const D: usize>(&mut self, mut param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        param.id = ParamId::from(self.next);
        self.next += 1;
        param
    }
}

/// Reads every float parameter once, which draws its lazily initialised values.
struct DrawAll;

impl ModuleVisitor for DrawAll {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        // The values are only needed to exist; `val` materialises them.
        let _ = param.val();
    }
}

/// The graph a spec needs: foot nodes only when the task reads or predicts something at the
/// feet.
///
/// Contact and GRF predict on the feet, so they always have them. Momentum predicts on the base
/// (paper, Experiments); unless an input channel lives on the feet, the foot nodes would only
/// carry a constant, so the graph is built without them, as the reference's momentum graph
/// (docs/reference.md#parameter-counts). The graph crate knows no tasks; this is the one place
/// that maps a task to the graph's nodes.
pub fn graph_options(spec: &ModelSpec) -> GraphOptions {
    let predicts_at_feet = spec.task != Task::Com;
    let reads_at_feet = spec.inputs.iter().any(|c| c.node_type() == NodeType::Foot);
    GraphOptions {
        feet: predicts_at_feet || reads_at_feet,
    }
}

fn reps(
    group: &Group,
    tree: &mshgnn_morphology::KinematicTree,
    map: impl Fn(&Action) -> Action,
) -> Vec<(String, Representation)> {
    group
        .elements
        .iter()
        .map(|e| (e.name.clone(), Representation::new(&map(&e.action), tree)))
        .collect()
}

/// Random physical windows `[history, width]`: per-column offsets and scales so that normalisation
/// has work to do.
pub fn random_windows(net: &Network, samples: usize, seed: u64) -> Vec<Vec<f32>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (h, w) = (net.encoder.history, net.encoder.layout.width);
    let offsets: Vec<f32> = (0..w).map(|_| rng.gen_range(-2.0..2.0)).collect();
    let scales: Vec<f32> = (0..w).map(|_| rng.gen_range(0.2..3.0)).collect();
    (0..samples)
        .map(|_| {
            (0..h * w)
                .map(|i| offsets[i % w] + scales[i % w] * rng.gen_range(-1.0f32..1.0))
                .collect()
        })
        .collect()
}
