//! The reference's momentum MLP: `width -> h -> ... -> h -> n_out` with `layers` hidden layers,
//! ELU between them, no batch norm, PyTorch's default fan-in initialisation.

use crate::hgnn::network::Network;
use burn::module::Module;
use burn::nn::{Elu, EluConfig, Linear, LinearConfig};
use burn::tensor::{Device, Tensor};

/// Sizes of an [`Mlp`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MlpConfig {
    /// Inputs (one time step of the encoder's layout).
    pub inputs: usize,
    /// Width of every hidden layer.
    pub hidden: usize,
    /// Hidden layers (3 in the reference).
    pub layers: usize,
    /// Outputs (the decoder's physical output width).
    pub outputs: usize,
}

impl MlpConfig {
    /// The MLP of a network's spec: its input layout's width in, `hidden` and `layers` from the
    /// spec, the decoder's physical outputs out.
    pub fn of(net: &Network) -> Self {
        Self {
            inputs: net.encoder.layout.width,
            hidden: net.spec.hidden,
            layers: net.spec.layers,
            outputs: net.decoder.n_out,
        }
    }

    /// Trainable parameters, weights and biases of every layer.
    pub fn num_params(&self) -> usize {
        let widths = self.widths();
        widths.windows(2).map(|w| w[0] * w[1] + w[1]).sum()
    }

    /// Widths from input to output.
    fn widths(&self) -> Vec<usize> {
        std::iter::once(self.inputs)
            .chain(std::iter::repeat_n(self.hidden, self.layers))
            .chain(std::iter::once(self.outputs))
            .collect()
    }
}

/// The MLP.
#[derive(Module, Debug)]
pub struct Mlp {
    /// The `layers + 1` linear maps, input first.
    linears: Vec<Linear>,
    /// ELU (alpha 1) after every hidden layer.
    activation: Elu,
}

impl Mlp {
    /// A freshly initialised MLP. Burn's `LinearConfig` default initialiser,
    /// `KaimingUniform { gain: 1/sqrt(3), fan_out_only: false }`, draws weights and biases from
    /// `U(-1/sqrt(fan_in), 1/sqrt(fan_in))`, which is PyTorch's `kaiming_uniform(a = sqrt 5)`
    /// default for `nn.Linear`, as the reference trains it.
    pub fn new(config: &MlpConfig, device: &Device) -> Self {
        let widths = config.widths();
        Self {
            linears: widths
                .windows(2)
                .map(|w| LinearConfig::new(w[0], w[1]).init(device))
                .collect(),
            activation: EluConfig::new().init(),
        }
    }

    /// The `layers + 1` linear maps, input first (what the host plan reads, `host/plan.rs`).
    pub fn linears(&self) -> &[Linear] {
        &self.linears
    }

    /// `[batch, 1, width]` (or `[batch, history, width]` with history 1) to `[batch, n_out]`.
    pub fn forward(&self, x: Tensor<3>) -> Tensor<2> {
        let [batch, history, width] = x.dims();
        let mut h: Tensor<2> = x.reshape([batch, history * width]);
        let last = self.linears.len().saturating_sub(1);
        for (i, linear) in self.linears.iter().enumerate() {
            h = linear.forward(h);
            if i < last {
                h = self.activation.forward(h);
            }
        }
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mlp_counts_match_the_papers_at_every_width() {
        for (hidden, want) in [(64, 10_310), (128, 36_998), (256, 139_526), (512, 541_190)] {
            let c = MlpConfig {
                inputs: 24,
                hidden,
                layers: 3,
                outputs: 6,
            };
            assert_eq!(c.num_params(), want, "h = {hidden}");
        }
    }

    #[test]
    fn mlp_built_has_the_count_its_config_gives() {
        let device = crate::backend::ndarray();
        let c = MlpConfig {
            inputs: 24,
            hidden: 64,
            layers: 3,
            outputs: 6,
        };
        let mlp = Mlp::new(&c, &device);
        assert_eq!(mlp.num_params(), c.num_params());
        let y = mlp.forward(Tensor::<3>::zeros([5, 1, 24], &device));
        assert_eq!(y.dims(), [5, 6]);
    }
}
