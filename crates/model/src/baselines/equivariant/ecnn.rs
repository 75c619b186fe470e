//! [`Ecnn`]: the equivariant CNN baseline of the contact experiment (paper, Experiments; the
//! CNN of Lin et al. with equivariant layers): over a window `[history, width]`,
//! `Conv1d width -> 64 -> 64` (kernel 3, padding 1, ReLU each), dropout 0.5, max-pool 2,
//! `Conv1d -> 128 -> 128`, dropout, max-pool 2, flatten, `FC -> 2048 -> 512` (ReLU, dropout
//! 0.5) `-> 2^n_feet` logits over the joint contact states.
//!
//! The group acts on channels: the input by the encoder layout's action on one time step, the
//! hidden channels by copies of the regular representation (`ceil(c / |G|)` copies for a width
//! `c` of the CNN: 64, 128, 2048, 512 exactly for C2 and K4, one more copy's worth for C3), the
//! logits by the permutation of contact states ([`Representation::contact_states`]). ReLU,
//! dropout (off in evaluation) and max-pool over time commute with channel permutations. The
//! flatten is time-major, so the action on the flattened vector is `I_time (x) rho_channels`,
//! itself copies of the regular representation.
//!
//! [`Representation::contact_states`]: mshgnn_morphology::Representation::contact_states

use crate::baselines::equivariant::conv::EquivariantConv1d;
use crate::baselines::equivariant::linear::EquivariantLinear;
use crate::baselines::equivariant::representation::{Cayley, GroupRep, NetworkReps};
use crate::error::ModelError;
use crate::hgnn::network::number_params;
use crate::hgnn::network::Network;
use burn::module::Module;
use burn::nn::pool::{MaxPool1d, MaxPool1dConfig};
use burn::nn::{Dropout, DropoutConfig};
use burn::tensor::activation::relu;
use burn::tensor::{Device, Tensor};

/// Channel widths of the CNN this mirrors: the two convolution stages and the two hidden FCs.
pub const WIDTHS: [usize; 4] = [64, 128, 2048, 512];

/// Dropout probability of the reference.
pub const DROPOUT: f64 = 0.5;

/// The most feet the contact-state head enumerates (`2^n` logits).
pub const MAX_FEET: usize = 12;

/// The equivariant CNN.
#[derive(Module, Debug)]
pub struct Ecnn {
    /// `width -> c1`, `c1 -> c1`, `c1 -> c2`, `c2 -> c2`.
    pub convs: Vec<EquivariantConv1d>,
    /// `time * c2 -> f1`, `f1 -> f2`, `f2 -> 2^n_feet`.
    pub fcs: Vec<EquivariantLinear>,
    /// Dropout after each convolution stage and hidden FC.
    pub dropout: Dropout,
    /// Max-pool 2 over time.
    pub pool: MaxPool1d,
}

impl Ecnn {
    /// The ECNN of `net`'s input layout over `net.encoder.history` steps and its symmetries,
    /// predicting the joint contact state of `layout.n_feet` feet.
    ///
    /// # Errors
    /// [`ModelError::Spec`] for a history under 4 steps (nothing left after two max-pools),
    /// more than [`MAX_FEET`] feet, or symmetries that are not a faithful group.
    pub fn new(net: &Network, device: &Device) -> Result<Ecnn, ModelError> {
        let reps = NetworkReps::new(net)?;
        let n_feet = net.encoder.layout.n_feet;
        if n_feet > MAX_FEET {
            return Err(ModelError::Spec(format!(
                "the contact-state head enumerates 2^{n_feet} states; at most {MAX_FEET} feet"
            )));
        }
        let states: Vec<Vec<usize>> = net
            .symmetries
            .iter()
            .map(|(_, r)| r.contact_states())
            .collect();
        let output = GroupRep::new(
            "of the contact states",
            1 << n_feet,
            GroupRep::permutation(&states).matrices,
            &reps.cayley,
        )?;
        Self::from_reps(
            &reps.input,
            &output,
            &reps.cayley,
            net.encoder.history,
            device,
        )
    }

    /// The ECNN between explicit representations (input per time step, output on the logits).
    ///
    /// # Errors
    /// [`ModelError::Spec`] for a history under 4 steps.
    pub fn from_reps(
        input: &GroupRep,
        output: &GroupRep,
        cayley: &Cayley,
        history: usize,
        device: &Device,
    ) -> Result<Ecnn, ModelError> {
        let time = history / 2 / 2;
        if time == 0 {
            return Err(ModelError::Spec(format!(
                "model.history = {history}: the ECNN's two max-pools need at least 4 steps"
            )));
        }
        let reg = GroupRep::regular(cayley);
        let [c1, c2, f1, f2] = WIDTHS.map(|w| w.div_ceil(cayley.len()));
        let conv =
            |o: usize, i: usize| EquivariantConv1d::between_copies(&reg, o, &reg, i, 3, 1, device);
        let convs = vec![
            EquivariantConv1d::new(input, &reg.copies(c1), 3, 1, device),
            conv(c1, c1),
            conv(c2, c1),
            conv(c2, c2),
        ];
        // The time-major flatten of `time` steps of `c2` copies: `I_time (x) rho_c2`, that is
        // `time * c2` copies of the regular representation.
        let fc =
            |o: usize, i: usize| EquivariantLinear::between_copies(&reg, o, &reg, i, true, device);
        let fcs = vec![
            fc(f1, time * c2),
            fc(f2, f1),
            EquivariantLinear::new(&reg.copies(f2), output, true, device),
        ];
        Ok(number_params(Ecnn {
            convs,
            fcs,
            dropout: DropoutConfig::new(DROPOUT).init(),
            pool: MaxPool1dConfig::new(2).init(),
        }))
    }

    /// Free parameters (the basis coefficients; the same as Burn's `Module::num_params`).
    pub fn num_params(&self) -> usize {
        Module::num_params(self)
    }

    /// Parameters of the plain CNN of the same widths.
    pub fn dense_params(&self) -> usize {
        self.convs
            .iter()
            .map(EquivariantConv1d::dense_params)
            .chain(self.fcs.iter().map(EquivariantLinear::dense_params))
            .sum()
    }

    /// Logits over the joint contact states: state `s` has bit `f` set when foot `f` is in
    /// contact.
    ///
    /// # Shapes
    /// `[batch, history, width] -> [batch, 2^n_feet]`.
    pub fn forward(&self, x: Tensor<3>) -> Tensor<2> {
        // Channels first for the convolutions.
        let mut x = x.swap_dims(1, 2);
        for (i, conv) in self.convs.iter().enumerate() {
            x = relu(conv.forward(x));
            if i % 2 == 1 {
                x = self.pool.forward(self.dropout.forward(x));
            }
        }
        let [batch, channels, time] = x.dims();
        // Time-major flatten: entry t * channels + c.
        let mut y = x.swap_dims(1, 2).reshape([batch, time * channels]);
        let last = self.fcs.len() - 1;
        for (i, fc) in self.fcs.iter().enumerate() {
            y = fc.forward(y);
            if i < last {
                y = self.dropout.forward(relu(y));
            }
        }
        y
    }
}
