//! The reference's contact CNN (Lin et al., CoRL 2021, `contact_cnn`, as the paper trains it):
//! two blocks of two `Conv1d` (kernel 3, padding 1) with ReLU after each, dropout 0.5 and a
//! max-pool of 2, then fully connected `128 * (history / 4) -> 2048 -> 512 -> 2^feet` with ReLU
//! and dropout 0.5 between. Its output is one logit per joint contact state: state `s` has bit `f`
//! set when foot `f` (the tree's foot order, the decoder's) is in contact.

use crate::error::ModelError;
use crate::hgnn::network::Network;
use burn::module::Module;
use burn::nn::conv::{Conv1d, Conv1dConfig};
use burn::nn::pool::{MaxPool1d, MaxPool1dConfig};
use burn::nn::{Dropout, DropoutConfig, Linear, LinearConfig, PaddingConfig1d, Relu};
use burn::tensor::{Device, Tensor};

pub use crate::spec::CNN_MIN_HISTORY as MIN_HISTORY;

/// The most feet a state head is built for (`2^feet` logits).
pub const MAX_FEET: usize = 12;

/// Channels of the two convolution blocks (the reference's).
const BLOCK_CHANNELS: [usize; 2] = [64, 128];
/// Widths of the hidden fully connected layers (the reference's).
const FC: [usize; 2] = [2048, 512];
/// Dropout probability everywhere (the reference's).
const DROPOUT: f64 = 0.5;

/// Sizes of a [`Cnn`]: what the data fix (channels, history, feet); the rest is the reference's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CnnConfig {
    /// Input channels per time step (54 on Mini-Cheetah with q, dq, imu_acc, imu_omega, p, v).
    pub channels: usize,
    /// Time steps per window (150 in the reference).
    pub history: usize,
    /// Feet; the head has `2^feet` logits.
    pub feet: usize,
}

impl CnnConfig {
    /// The CNN of a network's spec.
    ///
    /// # Errors
    /// [`ModelError::Spec`] for a window shorter than [`MIN_HISTORY`] or more than [`MAX_FEET`]
    /// feet.
    pub fn of(net: &Network) -> Result<Self, ModelError> {
        let c = Self {
            channels: net.encoder.layout.width,
            history: net.spec.history,
            feet: net.encoder.layout.n_feet,
        };
        if c.history < MIN_HISTORY {
            return Err(ModelError::Spec(format!(
                "model.history = {}: the cnn needs at least {MIN_HISTORY} steps",
                c.history
            )));
        }
        if c.feet == 0 || c.feet > MAX_FEET {
            return Err(ModelError::Spec(format!(
                "the robot has {} feet: the cnn's contact-state head is built for 1 to {MAX_FEET}",
                c.feet
            )));
        }
        Ok(c)
    }

    /// Contact states, `2^feet`.
    pub fn states(&self) -> usize {
        1 << self.feet
    }

    /// Width after flattening: the last block's channels times the twice-halved window
    /// (150 -> 75 -> 37: 128 x 37 = 4736 in the reference).
    pub fn flat(&self) -> usize {
        BLOCK_CHANNELS[1] * (self.history / 2 / 2)
    }

    /// Trainable parameters (10,855,440 on Mini-Cheetah with 54 channels over 150 steps).
    pub fn num_params(&self) -> usize {
        let conv = |i: usize, o: usize| i * o * 3 + o;
        let fc = |i: usize, o: usize| i * o + o;
        let [a, b] = BLOCK_CHANNELS;
        conv(self.channels, a)
            + conv(a, a)
            + conv(a, b)
            + conv(b, b)
            + fc(self.flat(), FC[0])
            + fc(FC[0], FC[1])
            + fc(FC[1], self.states())
    }
}

/// The contact CNN.
#[derive(Module, Debug)]
pub struct Cnn {
    /// The four convolutions, two per block.
    convs: Vec<Conv1d>,
    /// The three fully connected layers.
    fcs: Vec<Linear>,
    pool: MaxPool1d,
    dropout: Dropout,
    relu: Relu,
}

impl Cnn {
    /// A freshly initialised CNN (Burn's default initialisers: PyTorch's fan-in uniform, as the
    /// reference).
    pub fn new(config: &CnnConfig, device: &Device) -> Self {
        let [a, b] = BLOCK_CHANNELS;
        let conv = |i, o| {
            Conv1dConfig::new(i, o, 3)
                .with_padding(PaddingConfig1d::Explicit(1, 1))
                .init(device)
        };
        Self {
            convs: vec![conv(config.channels, a), conv(a, a), conv(a, b), conv(b, b)],
            fcs: vec![
                LinearConfig::new(config.flat(), FC[0]).init(device),
                LinearConfig::new(FC[0], FC[1]).init(device),
                LinearConfig::new(FC[1], config.states()).init(device),
            ],
            pool: MaxPool1dConfig::new(2).init(),
            dropout: DropoutConfig::new(DROPOUT).init(),
            relu: Relu::new(),
        }
    }

    /// This CNN with dropout probability `prob` everywhere (0: none, as the equivalence tests
    /// of the host engine compare it with Burn's; training uses the reference's 0.5).
    pub fn with_dropout(mut self, prob: f64) -> Self {
        self.dropout.prob = prob;
        self
    }

    /// The dropout probability.
    pub fn dropout_prob(&self) -> f64 {
        self.dropout.prob
    }

    /// Channels of the two convolution blocks.
    pub(crate) fn block_channels(&self) -> [usize; 2] {
        BLOCK_CHANNELS
    }

    /// The four convolutions, two per block.
    pub(crate) fn convs(&self) -> &[Conv1d] {
        &self.convs
    }

    /// The three fully connected layers.
    pub(crate) fn fcs(&self) -> &[Linear] {
        &self.fcs
    }

    /// `[batch, history, channels]` windows to `[batch, 2^feet]` contact-state logits.
    /// Dropout is active only on an autodiff device (training), as Burn's `Dropout` does.
    pub fn forward(&self, x: Tensor<3>) -> Tensor<2> {
        let mut h = x.swap_dims(1, 2);
        for block in self.convs.chunks(2) {
            for conv in block {
                h = self.relu.forward(conv.forward(h));
            }
            h = self.pool.forward(self.dropout.forward(h));
        }
        let [batch, channels, steps] = h.dims();
        let mut y: Tensor<2> = h.reshape([batch, channels * steps]);
        let last = self.fcs.len() - 1;
        for (i, fc) in self.fcs.iter().enumerate() {
            y = fc.forward(y);
            if i < last {
                y = self.dropout.forward(self.relu.forward(y));
            }
        }
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cnn_count_is_the_references_on_mini_cheetah() {
        let c = CnnConfig {
            channels: 54,
            history: 150,
            feet: 4,
        };
        assert_eq!(c.flat(), 4736);
        assert_eq!(c.num_params(), 10_855_440);
    }

    #[test]
    fn a_small_cnn_has_its_configs_count_and_shapes() {
        let device = crate::backend::ndarray();
        let c = CnnConfig {
            channels: 6,
            history: 10,
            feet: 4,
        };
        let cnn = Cnn::new(&c, &device);
        assert_eq!(cnn.num_params(), c.num_params());
        let y = cnn.forward(Tensor::<3>::zeros([3, 10, 6], &device));
        assert_eq!(y.dims(), [3, 16]);
    }
}
