//! The network's weights read out of Burn once, into host buffers in the plan's order.
//!
//! Both host paths (the fused training pass and the frozen inference path) start from a
//! [`HostWeights`]: one reader of Burn's tensors, one host `Linear` type.

use crate::error::ModelError;
use crate::hgnn::core::HgnnCore;
use crate::hgnn::decoder::OutputDecoder;
use crate::hgnn::dense::read_host;
use burn::module::ParamId;
use burn::nn::Linear;
use burn::tensor::Tensor;
use mshgnn_graph::PerType;

/// A Burn `Linear` on the host: `y = x w + b`, `w` row-major `[d_in, d_out]` as Burn stores it.
#[derive(Debug, Clone)]
pub(crate) struct HostLinear {
    pub(crate) w_id: ParamId,
    pub(crate) b_id: Option<ParamId>,
    pub(crate) d_in: usize,
    pub(crate) d_out: usize,
    pub(crate) w: Vec<f32>,
    /// Zeros when the `Linear` has no bias.
    pub(crate) b: Vec<f32>,
    /// Position in [`HostWeights::linears`] order (the fused pass keeps one gradient per slot).
    pub(crate) slot: usize,
}

impl HostLinear {
    /// Reads `linear`'s parameters (any device, with or without autodiff).
    pub(crate) fn read(linear: &Linear) -> Result<Self, ModelError> {
        let [d_in, d_out] = linear.weight.val().dims();
        let mut this = Self {
            w_id: linear.weight.id,
            b_id: linear.bias.as_ref().map(|b| b.id),
            d_in,
            d_out,
            w: Vec::new(),
            b: Vec::new(),
            slot: 0,
        };
        this.refresh(linear)?;
        Ok(this)
    }

    /// Reads the current values again (after an optimiser step).
    ///
    /// # Errors
    ///
    /// [`ModelError::Spec`] if `linear` is not the layer this one was read from (its parameter
    /// id differs); [`ModelError::TensorRead`] if a value cannot be read back.
    pub(crate) fn refresh(&mut self, linear: &Linear) -> Result<(), ModelError> {
        if linear.weight.id != self.w_id {
            return Err(ModelError::Spec(
                "the model's parameters are not the ones this pass was built from".into(),
            ));
        }
        self.w = read_param(linear.weight.val())?;
        self.b = match &linear.bias {
            Some(b) => read_param(b.val())?,
            None => vec![0.0; self.d_out],
        };
        Ok(())
    }
}

/// A parameter's values. NdArray hands out the values of an array it shares (the module keeps
/// the parameter) one element at a time, which cost a third of a training step at the paper's
/// size; a product with 1 (exact, signs of zeros included) off the autodiff graph makes a fresh
/// array that it hands over whole.
pub(crate) fn read_param<const D: usize>(tensor: Tensor<D>) -> Result<Vec<f32>, ModelError> {
    read_host(tensor.inner().mul_scalar(1.0))
}

/// One relation's two `Linear`s in one layer.
#[derive(Debug, Clone)]
pub(crate) struct RelationLinears {
    /// `W_rel` and the relation's bias `b`.
    pub(crate) rel: HostLinear,
    /// `W_root` (no bias: zeros).
    pub(crate) root: HostLinear,
}

/// Every weight of an [`HgnnCore`], per node type, layer and relation as the plan indexes them.
#[derive(Debug, Clone)]
pub(crate) struct HostWeights {
    /// Encoder per node type with nodes.
    pub(crate) encoders: PerType<Option<HostLinear>>,
    /// Per layer, per relation (topology order).
    pub(crate) layers: Vec<Vec<RelationLinears>>,
    /// The shared base MLP.
    pub(crate) base_mlp: Option<[HostLinear; 2]>,
    /// The output `Linear`.
    pub(crate) decoder: HostLinear,
}

impl HostWeights {
    /// Reads every weight of `core`; each `Linear` gets its slot in [`linears`](Self::linears)
    /// order.
    ///
    /// # Errors
    ///
    /// [`ModelError::TensorRead`] if a weight cannot be read back.
    pub(crate) fn read(core: &HgnnCore) -> Result<Self, ModelError> {
        let mut encoders: PerType<Option<HostLinear>> = PerType::default();
        for ((_, slot), lin) in encoders.iter_mut().zip(&core.encoders) {
            *slot = lin.as_ref().map(HostLinear::read).transpose()?;
        }
        let layers = core
            .layers
            .iter()
            .map(|layer| {
                layer
                    .convs
                    .iter()
                    .map(|c| {
                        Ok(RelationLinears {
                            rel: HostLinear::read(&c.rel)?,
                            root: HostLinear::read(&c.root)?,
                        })
                    })
                    .collect()
            })
            .collect::<Result<_, ModelError>>()?;
        let base_mlp = match &core.base_mlp {
            Some(m) => Some([HostLinear::read(&m.lin1)?, HostLinear::read(&m.lin2)?]),
            None => None,
        };
        let mut weights = Self {
            encoders,
            layers,
            base_mlp,
            decoder: HostLinear::read(&core.decoder)?,
        };
        for (i, lin) in weights.linears_mut().enumerate() {
            lin.slot = i;
        }
        Ok(weights)
    }

    /// Reads `core`'s current values into these buffers (after an optimiser step).
    ///
    /// # Errors
    ///
    /// As [`HostLinear::refresh`]; [`ModelError::Spec`] if `core` has other layers.
    pub(crate) fn refresh(&mut self, core: &HgnnCore) -> Result<(), ModelError> {
        if core.layers.len() != self.layers.len() {
            return Err(ModelError::Spec(
                "the model does not have this pass's layers".into(),
            ));
        }
        for ((_, slot), lin) in self.encoders.iter_mut().zip(&core.encoders) {
            if let (Some(s), Some(l)) = (slot, lin) {
                s.refresh(l)?;
            }
        }
        for (mine, layer) in self.layers.iter_mut().zip(&core.layers) {
            for (c, conv) in mine.iter_mut().zip(&layer.convs) {
                c.rel.refresh(&conv.rel)?;
                c.root.refresh(&conv.root)?;
            }
        }
        if let (Some([a, b]), Some(m)) = (&mut self.base_mlp, &core.base_mlp) {
            a.refresh(&m.lin1)?;
            b.refresh(&m.lin2)?;
        }
        self.decoder.refresh(&core.decoder)
    }

    /// Every `Linear`, in slot order: encoders, each layer's relations (`W_rel`, `W_root`), the
    /// base MLP, the decoder.
    pub(crate) fn linears(&self) -> impl Iterator<Item = &HostLinear> {
        self.encoders
            .values()
            .iter()
            .flatten()
            .chain(self.layers.iter().flatten().flat_map(|c| [&c.rel, &c.root]))
            .chain(self.base_mlp.iter().flatten())
            .chain(std::iter::once(&self.decoder))
    }

    /// [`linears`](Self::linears), mutably.
    pub(crate) fn linears_mut(&mut self) -> impl Iterator<Item = &mut HostLinear> {
        self.encoders
            .0
            .iter_mut()
            .flatten()
            .chain(
                self.layers
                    .iter_mut()
                    .flatten()
                    .flat_map(|c| [&mut c.rel, &mut c.root]),
            )
            .chain(self.base_mlp.iter_mut().flatten())
            .chain(std::iter::once(&mut self.decoder))
    }
}

/// The decoder's fixed maps on the host (plain Rust, as [`crate::OutputDecoder`] made them):
/// `rho(g_p)` per output node and the averaging onto physical targets, both transposed for a
/// right product.
#[derive(Debug, Clone, PartialEq)]
pub struct DecoderMaps {
    /// Output nodes.
    pub nodes: usize,
    /// Values per output node.
    pub node_width: usize,
    /// Physical outputs.
    pub n_out: usize,
    /// `[N, N]` row-major, `N = nodes * node_width`.
    pub per_instance_t: Vec<f32>,
    /// `[N, n_out]` row-major.
    pub pool_t: Vec<f32>,
}

impl DecoderMaps {
    /// The maps of `decoder`, transposed.
    pub(crate) fn new(decoder: &OutputDecoder) -> Self {
        let n = decoder.nodes * decoder.node_width;
        let transpose = |m: &[f32], rows: usize, cols: usize| -> Vec<f32> {
            let mut t = vec![0.0; rows * cols];
            for r in 0..rows {
                for c in 0..cols {
                    t[c * rows + r] = m[r * cols + c];
                }
            }
            t
        };
        Self {
            nodes: decoder.nodes,
            node_width: decoder.node_width,
            n_out: decoder.n_out,
            per_instance_t: transpose(&decoder.per_instance, n, n),
            pool_t: transpose(&decoder.pool, decoder.n_out, n),
        }
    }
}

#[cfg(test)]
impl HostWeights {
    /// Weights for `plan` drawn uniformly in `+-1/sqrt(d_in)` from `seed` (plain Rust, no Burn:
    /// for tests that must run under Miri).
    pub(crate) fn random(plan: &crate::hgnn::plan::Plan, seed: u64) -> Self {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut lin = |d_in: usize, d_out: usize, bias: bool| {
            let a = 1.0 / (d_in as f32).sqrt();
            let mut draw =
                |n: usize| -> Vec<f32> { (0..n).map(|_| rng.gen_range(-a..a)).collect() };
            HostLinear {
                w_id: ParamId::new(),
                b_id: bias.then(ParamId::new),
                d_in,
                d_out,
                w: draw(d_in * d_out),
                b: if bias { draw(d_out) } else { vec![0.0; d_out] },
                slot: 0,
            }
        };
        let h = plan.hidden;
        let encoders =
            PerType::from_fn(|t| (plan.counts[t] > 0).then(|| lin(plan.in_widths[t], h, true)));
        let layers = plan
            .layers
            .iter()
            .map(|_| {
                plan.relations
                    .iter()
                    .map(|_| RelationLinears {
                        rel: lin(h, h, true),
                        root: lin(h, h, false),
                    })
                    .collect()
            })
            .collect();
        let base_mlp = plan
            .uses_base_mlp()
            .then(|| [lin(h, h, true), lin(h, h, true)]);
        let mut weights = Self {
            encoders,
            layers,
            base_mlp,
            decoder: lin(h, plan.out_width, true),
        };
        for (i, l) in weights.linears_mut().enumerate() {
            l.slot = i;
        }
        weights
    }
}
