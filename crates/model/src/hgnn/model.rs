//! The trainable model: the core network followed by the fixed morphological decoder.
//!
//! The encoder side is applied to the data before the tensors are made
//! ([`crate::hgnn::batch`]); the decoder must be inside the autodiff graph, because losses are computed
//! on decoded outputs (e.g. the momentum loss is the mean over base nodes of each node's decoded
//! MSE, docs/architecture.md).

use crate::error::ModelError;
use crate::hgnn::core::HgnnCore;
use crate::hgnn::decoder::OutputDecoder;
use crate::hgnn::host::DecoderMaps;
use burn::module::Module;
use burn::tensor::{Device, Tensor, TensorData};
use std::sync::Arc;

/// MS-HGNN (or MI-HGNN) with its task head.
#[derive(Module, Debug)]
pub struct MsHgnn {
    /// Encoders, message passing and the output `Linear`.
    pub core: HgnnCore,
    /// `rho(g_p)` per output node, transposed for a right product: `[N, N]`, `N = nodes * width`.
    pub(crate) per_instance_t: Tensor<2>,
    /// Averaging onto physical outputs, transposed: `[N, n_out]`.
    pub(crate) pool_t: Tensor<2>,
    /// The same maps on the host, for the host paths.
    #[module(skip)]
    pub(crate) maps: Arc<DecoderMaps>,
}

/// What one forward pass gives.
#[derive(Debug, Clone)]
pub struct ModelOutput {
    /// Every output node's prediction carried onto its physical branch: `[batch, nodes, width]`.
    pub instances: Tensor<3>,
    /// The physical prediction (instances of the same target averaged): `[batch, n_out]`.
    pub prediction: Tensor<2>,
    /// Logits over the joint contact states `[batch, 2^feet]`, for the models that predict the
    /// joint state (the CNNs); `prediction` then holds the per-foot pairs of its argmax.
    pub states: Option<Tensor<2>>,
}

impl MsHgnn {
    /// The decoder's fixed maps on the host.
    pub fn decoder_maps(&self) -> &DecoderMaps {
        &self.maps
    }

    /// Wraps a core with the decoder's fixed maps.
    pub fn new(
        core: HgnnCore,
        decoder: &OutputDecoder,
        device: &Device,
    ) -> Result<Self, ModelError> {
        let n = decoder.nodes * decoder.node_width;
        if core.out_width() != decoder.node_width
            || core.counts()[decoder.out_node.index()] != decoder.nodes
        {
            return Err(ModelError::Spec(
                "decoder does not match the core's output nodes".into(),
            ));
        }
        let maps = DecoderMaps::new(decoder);
        let per_instance_t =
            Tensor::<2>::from_data(TensorData::new(maps.per_instance_t.clone(), [n, n]), device);
        let pool_t = Tensor::<2>::from_data(
            TensorData::new(maps.pool_t.clone(), [n, decoder.n_out]),
            device,
        );
        Ok(Self {
            core,
            per_instance_t,
            pool_t,
            maps: Arc::new(maps),
        })
    }

    /// Runs the network and the decoder.
    ///
    /// # Shapes
    /// - inputs: per node type `[batch, n_t, in_width_t]` (see [`crate::hgnn::batch::encode_batch`]);
    /// - `instances`: `[batch, nodes, width]`, `y_p -> rho(g_p) y_p` on every output node;
    /// - `prediction`: `[batch, n_out]`, the mean of the instances of each physical target.
    pub fn forward(&self, inputs: [Tensor<3>; 3]) -> ModelOutput {
        let y = self.core.forward(inputs);
        let [batch, nodes, width] = y.dims();
        let flat = y
            .reshape([batch, nodes * width])
            .matmul(self.per_instance_t.clone());
        let prediction = flat.clone().matmul(self.pool_t.clone());
        ModelOutput {
            instances: flat.reshape([batch, self.maps.nodes, self.maps.node_width]),
            prediction,
            states: None,
        }
    }
}
