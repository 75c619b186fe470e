//! The heterogeneous graph network: encoder, `L` message-passing layers, decoder.
//!
//! # Burn 0.22.1 facts this code relies on
//!
//! Read from the burn-* 0.22.1 sources, not older Burn:
//!
//! - No backend type parameter anywhere: `Tensor<D>` (float), `Tensor<D, Int>`, `Linear`,
//!   modules are plain `#[derive(Module, Debug)]` structs. The backend is chosen at run time by
//!   the [`Device`]: `Device::default()` picks the first enabled backend in Burn's order (Flex
//!   before NdArray; `BURN_DEVICE` overrides), so callers name theirs through
//!   [`crate::backend`]. `Device::ndarray()` is `#[deprecated]` (Burn prefers `flex`).
//! - Autodiff is a property of the device: `device.clone().autodiff()` gives a device whose
//!   tensors and freshly initialised parameters track gradients; `loss.backward()` returns
//!   `Gradients`, `param.grad(&grads)` (through `Param`'s `Deref` to `Tensor`) a parameter's
//!   gradient. `module.valid()` returns the same module type with autodiff removed (inference);
//!   `module.train()` goes back.
//! - `#[derive(Module)]`: `Linear`, `Option<M>`, `Vec<M>` fields are sub-modules; primitive
//!   fields (`usize`, `bool`, `[usize; 3]`, `Vec<usize>`) are constants; a plain `Tensor` field
//!   is a constant too: not a parameter, not in the record, but moved by `to_device` and
//!   stripped of autodiff by `valid()`. That is where the adjacency matrices live.
//! - `#[derive(Config)]`: fields with `#[config(default = ...)]` get `with_*` setters, the others
//!   are the arguments of `new` in declaration order.
//! - `LinearConfig::new(d_in, d_out).with_bias(false).init(&device)`; `Linear::weight` is
//!   `Param<Tensor<2>>` of shape `[d_in, d_out]` (`y = x W + b`), `bias: Option<Param<Tensor<1>>>`.
//!   `burn::tensor::module::linear(x, w, b)` is the same op on any weight tensor.
//! - `matmul` broadcasts batch dims of size 1 (`[1, n, m] @ [B, m, k]` is allowed), but on
//!   NdArray it then runs one small GEMM per batch entry; a rank-2 product is one GEMM, so this
//!   crate works on rank-2 node-major rows (see `dense`).
//! - Tensors from host data: `Tensor::<2>::from_data(TensorData::new(vec, [r, c]), &device)`;
//!   back: `tensor.try_into_vec_as::<f32>()` (or `into_data()`).
//! - Adam: `AdamConfig::new().init()` gives a non-generic `ModuleOptimizer`;
//!   `let grads = GradientsParams::from_grads(loss.backward(), &model);`
//!   `model = optim.step(lr, model, grads);`.
//! - Records: `model.clone().into_record()` is a `burn::store::ModuleRecord` (burnpack format)
//!   with `save(path)` / `ModuleRecord::load(path)` and `into_bytes()` / `from_bytes(bytes)`;
//!   `fresh.load_record(record)` (panics) or `fresh.try_load_record(record)` (fallible) applies
//!   it by parameter path; `Module::save_file` / `try_load_file` are the one-call forms. Missing
//!   or unused entries are refused unless allowed. `ModuleRecord::load` reads the file lazily:
//!   the file must outlive the record until it is applied.
//! - Seeding: `device.seed(s)`; on NdArray the RNG is one process-wide mutex, so concurrent
//!   tests that draw random numbers interleave.
//! - `module.num_params()` counts the parameter elements (constants excluded) without
//!   initialising them: parameters are lazy until first read.

use crate::error::ModelError;
use crate::hgnn::conv::{RelationConv, RelationConvConfig};
use crate::hgnn::dense::{from_rows, to_rows};
use crate::hgnn::plan::{Activation, LayerPlan, Plan};
use crate::hgnn::topology::Topology;
use burn::config::Config;
use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::tensor::activation::relu;
use burn::tensor::module::linear;
use burn::tensor::{Device, Tensor, TensorData};
use mshgnn_graph::NodeType;
use std::sync::Arc;

/// Configuration of an [`HgnnCore`].
#[derive(Config, Debug)]
pub struct HgnnCoreConfig {
    /// Input feature width per node type, indexed by [`NodeType::index`]. Zero is allowed only
    /// for a node type without nodes (whose width is ignored).
    pub in_widths: [usize; 3],
    /// The node type whose features the decoder reads.
    pub out_node: NodeType,
    /// Output feature width per output node.
    pub out_width: usize,
    /// Hidden width `H` of every node.
    #[config(default = 128)]
    pub hidden: usize,
    /// Number of message-passing layers `L`.
    #[config(default = 8)]
    pub layers: usize,
    /// Base nodes go through one `Linear -> ReLU -> Linear` MLP (shared by all layers) instead
    /// of a ReLU after each layer (MS-HGNN). Ignored when there are no base nodes.
    #[config(default = false)]
    pub base_mlp: bool,
    /// Each layer adds its input to its output (MS-HGNN).
    #[config(default = false)]
    pub residual: bool,
}

impl HgnnCoreConfig {
    /// Checks the configuration against `topology` and builds the network.
    ///
    /// # Errors
    ///
    /// [`ModelError::Topology`] if `topology` fails [`Topology::validate`];
    /// [`ModelError::ZeroHidden`], [`ModelError::ZeroOutWidth`],
    /// [`ModelError::EmptyOutNode`], [`ModelError::ZeroInWidth`] for an unusable configuration.
    pub fn init(&self, topology: &Topology, device: &Device) -> Result<HgnnCore, ModelError> {
        self.check(topology)?;
        let hidden = self.hidden;
        let counts = topology.counts;
        let encoders = NodeType::ALL
            .iter()
            .map(|t| {
                (counts[t.index()] > 0)
                    .then(|| LinearConfig::new(self.in_widths[t.index()], hidden).init(device))
            })
            .collect();
        let layers = (0..self.layers)
            .map(|_| HgnnLayer {
                convs: topology
                    .relations
                    .iter()
                    .map(|_| RelationConvConfig::new(hidden).init(device))
                    .collect(),
            })
            .collect();
        let base_mlp = (self.base_mlp && counts[NodeType::Base.index()] > 0).then(|| BaseMlp {
            lin1: LinearConfig::new(hidden, hidden).init(device),
            lin2: LinearConfig::new(hidden, hidden).init(device),
        });
        let decoder = LinearConfig::new(hidden, self.out_width).init(device);
        let adjacency = topology
            .relations
            .iter()
            .map(|r| {
                let shape = [counts[r.dst.index()], counts[r.src.index()]];
                Tensor::<2>::from_data(TensorData::new(r.adjacency.clone(), shape), device)
            })
            .collect();
        Ok(HgnnCore {
            encoders,
            layers,
            base_mlp,
            decoder,
            adjacency,
            plan: Arc::new(self.plan(topology)),
        })
    }

    /// The plan of the network [`init`](Self::init) builds on `topology` (which must be valid).
    pub(crate) fn plan(&self, topology: &Topology) -> Plan {
        Plan::new(
            topology,
            (self.hidden, self.layers),
            self.in_widths,
            (self.out_node, self.out_width),
            (self.base_mlp, self.residual),
        )
    }

    /// The number of parameters [`init`](Self::init) would create for `topology`, without
    /// building anything (the contract checked against [`Module::num_params`]).
    ///
    /// # Errors
    ///
    /// As [`init`](Self::init).
    pub fn expected_num_params(&self, topology: &Topology) -> Result<usize, ModelError> {
        self.check(topology)?;
        let h = self.hidden;
        let encoders: usize = NodeType::ALL
            .iter()
            .filter(|t| topology.count(**t) > 0)
            .map(|t| self.in_widths[t.index()] * h + h)
            .sum();
        let convs = self.layers * topology.relations.len() * (2 * h * h + h);
        let mlp = if self.base_mlp && topology.count(NodeType::Base) > 0 {
            2 * (h * h + h)
        } else {
            0
        };
        Ok(encoders + convs + mlp + h * self.out_width + self.out_width)
    }

    fn check(&self, topology: &Topology) -> Result<(), ModelError> {
        topology.validate()?;
        if self.hidden == 0 {
            return Err(ModelError::ZeroHidden);
        }
        if self.out_width == 0 {
            return Err(ModelError::ZeroOutWidth);
        }
        if topology.count(self.out_node) == 0 {
            return Err(ModelError::EmptyOutNode {
                node_type: self.out_node,
            });
        }
        if let Some(&node_type) = NodeType::ALL
            .iter()
            .find(|t| topology.count(**t) > 0 && self.in_widths[t.index()] == 0)
        {
            return Err(ModelError::ZeroInWidth { node_type });
        }
        Ok(())
    }
}

/// One message-passing layer: one [`RelationConv`] per relation, in topology order.
#[derive(Module, Debug)]
pub struct HgnnLayer {
    /// The convolutions, one per relation of the topology.
    pub convs: Vec<RelationConv>,
}

/// The base-node MLP of MS-HGNN, `Linear(H, H) -> ReLU -> Linear(H, H)`, shared by all layers.
#[derive(Module, Debug)]
pub struct BaseMlp {
    /// First linear map.
    pub lin1: Linear,
    /// Second linear map.
    pub lin2: Linear,
}

impl BaseMlp {
    /// `lin2(relu(lin1(x)))`.
    ///
    /// # Shapes
    ///
    /// - `x`: `[rows, H]`
    /// - output: `[rows, H]`
    pub fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        self.lin2.forward(relu(self.lin1.forward(x)))
    }
}

/// The MS-HGNN / MI-HGNN network on a fixed [`Topology`].
///
/// (MI-HGNN, Butterfield et al. 2024, and MS-HGNN, Xie et al., Methodology: heterogeneous
/// `GraphConv` message passing with a per-node-type encoder and decoder.)
///
/// - encoder: per node type with nodes, `h_t = ReLU(Linear_t(x_t))`, shared by its nodes;
/// - layer `l = 1..L`: for every destination type `t`,
///   `m_t = sum_{e: src_e -> t} [ W_rel_e (A_e h_{src_e}) + b_e + W_root_e h_t ]`
///   (PyG `HeteroConv` of `GraphConv`s with `aggr = "sum"`), then
///   `o_base = MLP(m_base)` with `base_mlp`, else `o_t = ReLU(m_t)`; with `residual`,
///   `h_t <- o_t + h_t`, else `h_t <- o_t`;
/// - decoder: `y = Linear(h_out)` on the `out_node` type.
///
/// Dense batched: node features are node-major rows `[n_t * batch, H]`; every `Linear` is one
/// GEMM over all nodes and samples, every aggregation one product with the constant
/// `[n_dst, n_src]` adjacency (a non-trainable tensor, not in the record), and the `W_root_e`
/// of all relations into one type are summed before a single product (same forward and
/// gradients as separate products; they remain separate parameters).
#[derive(Module, Debug)]
pub struct HgnnCore {
    /// Encoder per node type ([`NodeType::index`]); `None` for a type without nodes.
    pub(crate) encoders: Vec<Option<Linear>>,
    /// The message-passing layers.
    pub(crate) layers: Vec<HgnnLayer>,
    /// The shared base MLP, when configured and there are base nodes.
    pub(crate) base_mlp: Option<BaseMlp>,
    /// The decoder on the output node type.
    pub(crate) decoder: Linear,
    /// Constant `[n_dst, n_src]` adjacency per relation (Burn's copy of the plan's maps).
    pub(crate) adjacency: Vec<Tensor<2>>,
    /// The steps every compute path executes (plain Rust, not in the record).
    #[module(skip)]
    pub(crate) plan: Arc<Plan>,
}

/// Node-major rows per node type; `None` for a type without nodes.
type Features = [Option<Tensor<2>>; 3];

impl HgnnCore {
    /// Runs the network (see the type's documentation for the formula).
    ///
    /// Inputs of a node type without nodes are ignored; pass any tensor, e.g.
    /// `Tensor::zeros([batch, 1, 1], &device)`.
    ///
    /// # Shapes
    ///
    /// - `inputs[t]`: `[batch, n_t, in_width_t]` for `t` = base, joint, foot
    ///   ([`NodeType::index`] order)
    /// - output: `[batch, n_out, out_width]`
    ///
    /// # Panics
    ///
    /// Burn panics on mismatched shapes; [`try_forward`](Self::try_forward) checks first.
    pub fn forward(&self, inputs: [Tensor<3>; 3]) -> Tensor<3> {
        let out = self.plan.out_node.index();
        let [batch, _, _] = inputs[out].dims();
        let mut h = self.encode(inputs);
        for (layer, plan) in self.layers.iter().zip(&self.plan.layers) {
            h = self.layer_forward(layer, plan, h, batch);
        }
        match h[out].take() {
            Some(x) => from_rows(self.decoder.forward(x), batch),
            // Unreachable for a network built by `init`, which requires output nodes.
            None => Tensor::zeros(
                [batch, 0, self.plan.out_width],
                &self.decoder.weight.device(),
            ),
        }
    }

    /// [`forward`](Self::forward) after checking every input shape.
    ///
    /// # Errors
    ///
    /// [`ModelError::EmptyBatch`] for a zero batch, [`ModelError::InputShape`] if an input of a
    /// node type with nodes is not `[batch, n_t, in_width_t]` (same `batch` for all).
    pub fn try_forward(&self, inputs: [Tensor<3>; 3]) -> Result<Tensor<3>, ModelError> {
        let shapes = [0, 1, 2].map(|t| inputs[t].dims());
        check_inputs(&self.plan, shapes, None)?;
        Ok(self.forward(inputs))
    }

    /// Nodes per node type ([`NodeType::index`] order).
    pub fn counts(&self) -> [usize; 3] {
        self.plan.counts.0
    }

    /// Input width per node type ([`NodeType::index`] order).
    pub fn in_widths(&self) -> [usize; 3] {
        self.plan.in_widths.0
    }

    /// Hidden width `H`.
    pub fn hidden(&self) -> usize {
        self.plan.hidden
    }

    /// Number of message-passing layers `L`.
    pub fn num_layers(&self) -> usize {
        self.layers.len()
    }

    /// The output node type.
    pub fn out_node(&self) -> NodeType {
        self.plan.out_node
    }

    /// Output width per output node.
    pub fn out_width(&self) -> usize {
        self.plan.out_width
    }

    /// The plan this network executes.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The encoder of each node type ([`NodeType::index`] order; `None` for a type without
    /// nodes).
    pub fn encoders(&self) -> &[Option<Linear>] {
        &self.encoders
    }

    /// The message-passing layers, each with one convolution per relation of the topology.
    pub fn layers(&self) -> &[HgnnLayer] {
        &self.layers
    }

    /// The shared base MLP (MS-HGNN).
    pub fn base_mlp(&self) -> Option<&BaseMlp> {
        self.base_mlp.as_ref()
    }

    /// The output `Linear`.
    pub fn decoder(&self) -> &Linear {
        &self.decoder
    }

    /// `h_t = ReLU(Linear_t(x_t))` per node type with nodes.
    ///
    /// # Shapes
    ///
    /// - `inputs[t]`: `[batch, n_t, in_width_t]`
    /// - output `[t]`: `[n_t * batch, H]` (node-major rows)
    fn encode(&self, inputs: [Tensor<3>; 3]) -> Features {
        let mut h: Features = Default::default();
        let encoded = self.plan.encoded.values();
        let each = inputs.into_iter().zip(&self.encoders).zip(h.iter_mut());
        for (((x, encoder), slot), &used) in each.zip(encoded) {
            if let (Some(encoder), true) = (encoder, used) {
                let [batch, n, width] = x.dims();
                let y = relu(encoder.forward(x.reshape([batch * n, width])));
                *slot = Some(to_rows(y.reshape([batch, n, self.plan.hidden])));
            }
        }
        h
    }

    /// One layer as its plan says: per step, the summed root product, the messages, then the
    /// activation (or base MLP) and the residual. A type without a step is dropped (nothing
    /// downstream reads it).
    ///
    /// `m_t = h_t (sum_e W_root_e) + sum_e b_e + sum_e W_rel_e (A_e h_{src_e})` over the
    /// relations `e` into `t`.
    ///
    /// # Shapes
    ///
    /// - `h[t]`, output `[t]`: `[n_t * batch, H]`
    fn layer_forward(
        &self,
        layer: &HgnnLayer,
        plan: &LayerPlan,
        h: Features,
        batch: usize,
    ) -> Features {
        let mut out: Features = Default::default();
        for step in &plan.steps {
            let t = step.dst.index();
            let Some(x) = &h[t] else { continue };
            let convs = || step.roots.iter().map(|&e| &layer.convs[e]);
            let root = convs().map(|c| c.root.weight.val()).reduce(|a, b| a + b);
            let bias = convs()
                .filter_map(|c| c.rel.bias.as_ref().map(|b| b.val()))
                .reduce(|a, b| a + b);
            let Some(root) = root else { continue };
            let mut m = linear(x.clone(), root, bias);
            for msg in &step.messages {
                let Some(src) = &h[msg.src.index()] else {
                    continue;
                };
                let conv = &layer.convs[msg.relation];
                m = m + conv.message_rows(
                    src.clone(),
                    self.adjacency[msg.relation].clone(),
                    batch,
                    msg.side,
                );
            }
            out[t] = Some(match (step.activation, &self.base_mlp) {
                (Activation::BaseMlp, Some(mlp)) => mlp.forward(m),
                _ => relu(m),
            });
        }
        for step in plan.steps.iter().filter(|s| s.residual) {
            let t = step.dst.index();
            if let (Some(o), Some(x)) = (out[t].take(), &h[t]) {
                out[t] = Some(o + x.clone());
            }
        }
        out
    }
}

/// The batch size of inputs of `shapes` (`[batch, n_t, in_width_t]` per node type), after checking
/// every node type with nodes against `counts` and `in_widths`, and, given `lens`, that each
/// input holds as many values as its shape says (host buffers).
///
/// # Errors
///
/// [`ModelError::EmptyBatch`] for a zero batch, [`ModelError::InputShape`] for the first node type
/// whose input does not fit.
pub(crate) fn check_inputs(
    plan: &Plan,
    shapes: [[usize; 3]; 3],
    lens: Option<[usize; 3]>,
) -> Result<usize, ModelError> {
    let batch = shapes[plan.out_node.index()][0];
    if batch == 0 {
        return Err(ModelError::EmptyBatch);
    }
    for t in NodeType::ALL {
        let i = t.index();
        if plan.counts[t] == 0 {
            continue;
        }
        let expected = [batch, plan.counts[t], plan.in_widths[t]];
        let actual = shapes[i];
        let short = lens.is_some_and(|l| l[i] != expected.iter().product::<usize>());
        if actual != expected || short {
            return Err(ModelError::InputShape {
                node_type: t,
                expected,
                actual,
            });
        }
    }
    Ok(batch)
}
