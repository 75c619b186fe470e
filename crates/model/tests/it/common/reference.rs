//! A plain `f64` implementation of the [`HgnnCore`] forward pass, to test every compute path
//! against. It is independent of the crate's plan: it runs the formula per edge.
//!
//! Per sample, per relation, per edge, per node, with explicit loops and no Burn: one message
//! per edge `(j -> i)` with weight `A_ij`, summed at `i`, then
//! `out_i += W_rel agg_i + b + W_root x_i` for every relation into `i`'s type.

use burn::nn::Linear;
use burn::tensor::Tensor;
use mshgnn_graph::NodeType;
use mshgnn_model::{HgnnCore, Topology};

/// A linear map `y = x W + b` with `W` row-major `[d_in, d_out]` (Burn's layout).
#[derive(Debug, Clone, PartialEq)]
pub struct DenseLinear {
    /// Input width.
    pub d_in: usize,
    /// Output width.
    pub d_out: usize,
    /// Row-major `[d_in, d_out]`.
    pub weight: Vec<f64>,
    /// `[d_out]`, if any.
    pub bias: Option<Vec<f64>>,
}

impl DenseLinear {
    /// Copies the weights of a Burn [`Linear`].
    ///
    /// # Errors
    ///
    /// A weight that cannot be read back.
    pub fn from_linear(linear: &Linear) -> Result<Self, String> {
        let [d_in, d_out] = linear.weight.dims();
        let weight = read(linear.weight.val())?;
        let bias = match &linear.bias {
            Some(b) => Some(read(b.val())?),
            None => None,
        };
        Ok(Self {
            d_in,
            d_out,
            weight,
            bias,
        })
    }

    /// `y_o = b_o + sum_i x_i W_io` for one vector `x` of length `d_in`.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        let mut y = match &self.bias {
            Some(b) => b.clone(),
            None => vec![0.0; self.d_out],
        };
        for (i, xi) in x.iter().enumerate() {
            for (o, yo) in y.iter_mut().enumerate() {
                *yo += xi * self.weight[i * self.d_out + o];
            }
        }
        y
    }
}

fn read<const D: usize>(tensor: Tensor<D>) -> Result<Vec<f64>, String> {
    tensor
        .try_into_vec_as::<f32>()
        .map(|v| v.into_iter().map(f64::from).collect())
        .map_err(|e| e.to_string())
}

/// One edge `src_node -> dst_node` with its aggregation weight `A[dst, src]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    /// Source node index.
    pub src: usize,
    /// Destination node index.
    pub dst: usize,
    /// Aggregation weight (edge count, or count / in-degree for Mean).
    pub weight: f64,
}

/// The weights of one relation in one layer, read out of its `RelationConv`
/// as `L` (here [`DenseLinear`]; the fused training pass reads them into its own host layers).
#[derive(Debug, Clone, PartialEq)]
pub struct RelationWeights<L = DenseLinear> {
    /// `W_rel`, `b`.
    pub rel: L,
    /// `W_root` (no bias).
    pub root: L,
}

/// Every relation's weights of every layer of `core`, each `Linear` read by `read`.
///
/// # Errors
///
/// The first error of `read`.
fn read_relations<L>(
    core: &HgnnCore,
    read: impl Fn(&Linear) -> Result<L, String>,
) -> Result<Vec<Vec<RelationWeights<L>>>, String> {
    core.layers()
        .iter()
        .map(|layer| {
            layer
                .convs
                .iter()
                .map(|c| {
                    Ok(RelationWeights {
                        rel: read(&c.rel)?,
                        root: read(&c.root)?,
                    })
                })
                .collect()
        })
        .collect()
}

/// The reference network: the weights of an [`HgnnCore`] and its topology as edge lists.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceModel {
    counts: [usize; 3],
    in_widths: [usize; 3],
    hidden: usize,
    out_node: usize,
    residual: bool,
    /// `(src type, dst type, edges)` per relation.
    relations: Vec<(usize, usize, Vec<Edge>)>,
    encoders: Vec<Option<DenseLinear>>,
    layers: Vec<Vec<RelationWeights>>,
    base_mlp: Option<(DenseLinear, DenseLinear)>,
    decoder: DenseLinear,
}

/// Node features of one sample: `[type][node][width]`.
type NodeFeatures = Vec<Vec<Vec<f64>>>;

impl ReferenceModel {
    /// Copies the weights of `core`, which must have been built on `topology`.
    ///
    /// # Errors
    ///
    /// If `topology` is not the network's, or a weight cannot be read.
    pub fn from_core(core: &HgnnCore, topology: &Topology) -> Result<Self, String> {
        let relations: Vec<_> = topology.relations.iter().map(|r| (r.src, r.dst)).collect();
        if topology.counts != core.counts() || relations != core.plan().relations {
            return Err(
                "topology does not match the network: node counts or relations differ".into(),
            );
        }
        let relations = topology
            .relations
            .iter()
            .map(|r| {
                let n_src = topology.count(r.src);
                let mut edges = Vec::new();
                for (k, a) in r.adjacency.iter().enumerate() {
                    if *a != 0.0 {
                        edges.push(Edge {
                            src: k % n_src,
                            dst: k / n_src,
                            weight: f64::from(*a),
                        });
                    }
                }
                (r.src.index(), r.dst.index(), edges)
            })
            .collect();
        let encoders = core
            .encoders()
            .iter()
            .map(|e| e.as_ref().map(DenseLinear::from_linear).transpose())
            .collect::<Result<_, _>>()?;
        let layers = read_relations(core, DenseLinear::from_linear)?;
        let base_mlp = match core.base_mlp() {
            Some(mlp) => Some((
                DenseLinear::from_linear(&mlp.lin1)?,
                DenseLinear::from_linear(&mlp.lin2)?,
            )),
            None => None,
        };
        Ok(Self {
            counts: core.counts(),
            in_widths: core.in_widths(),
            hidden: core.hidden(),
            out_node: core.out_node().index(),
            residual: core.plan().residual,
            relations,
            encoders,
            layers,
            base_mlp,
            decoder: DenseLinear::from_linear(core.decoder())?,
        })
    }

    /// Runs the network on `batch` samples.
    ///
    /// `inputs[t]` is row-major `[batch, n_t, in_width_t]` (ignored for a type without nodes);
    /// the result is row-major `[batch, n_out, out_width]`.
    ///
    /// # Errors
    ///
    /// If an input of a type with nodes has the wrong length.
    pub fn forward(&self, inputs: &[Vec<f64>; 3], batch: usize) -> Result<Vec<f64>, String> {
        for t in NodeType::ALL {
            let i = t.index();
            let expected = [batch, self.counts[i], self.in_widths[i]];
            if self.counts[i] > 0 && inputs[i].len() != expected.iter().product::<usize>() {
                return Err(format!(
                    "input of {t} has {} values, expected {expected:?}",
                    inputs[i].len()
                ));
            }
        }
        let mut output = Vec::new();
        for b in 0..batch {
            let mut h = self.encode(inputs, b);
            for layer in &self.layers {
                h = self.layer(layer, &h);
            }
            for node in &h[self.out_node] {
                output.extend(self.decoder.apply(node));
            }
        }
        Ok(output)
    }

    fn encode(&self, inputs: &[Vec<f64>; 3], b: usize) -> NodeFeatures {
        (0..3)
            .map(|t| {
                let (n, w) = (self.counts[t], self.in_widths[t]);
                match &self.encoders[t] {
                    Some(encoder) => (0..n)
                        .map(|i| {
                            let start = (b * n + i) * w;
                            relu(encoder.apply(&inputs[t][start..start + w]))
                        })
                        .collect(),
                    None => Vec::new(),
                }
            })
            .collect()
    }

    fn layer(&self, layer: &[RelationWeights], h: &NodeFeatures) -> NodeFeatures {
        let mut m: NodeFeatures = (0..3)
            .map(|t| vec![vec![0.0; self.hidden]; self.counts[t]])
            .collect();
        for ((src, dst, edges), weights) in self.relations.iter().zip(layer) {
            let mut agg = vec![vec![0.0; self.hidden]; self.counts[*dst]];
            for edge in edges {
                for (a, x) in agg[edge.dst].iter_mut().zip(&h[*src][edge.src]) {
                    *a += edge.weight * x;
                }
            }
            for (i, agg_i) in agg.iter().enumerate() {
                let message = weights.rel.apply(agg_i);
                let root = weights.root.apply(&h[*dst][i]);
                for ((mk, r), s) in m[*dst][i].iter_mut().zip(&message).zip(&root) {
                    *mk += r + s;
                }
            }
        }
        m.into_iter()
            .enumerate()
            .map(|(t, nodes)| {
                nodes
                    .into_iter()
                    .enumerate()
                    .map(|(i, mi)| {
                        let o = match (&self.base_mlp, t == NodeType::Base.index()) {
                            (Some((lin1, lin2)), true) => lin2.apply(&relu(lin1.apply(&mi))),
                            _ => relu(mi),
                        };
                        if self.residual {
                            o.iter().zip(&h[t][i]).map(|(a, b)| a + b).collect()
                        } else {
                            o
                        }
                    })
                    .collect()
            })
            .collect()
    }
}

fn relu(x: Vec<f64>) -> Vec<f64> {
    x.into_iter().map(|v| v.max(0.0)).collect()
}
