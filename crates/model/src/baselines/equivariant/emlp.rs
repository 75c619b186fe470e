//! [`Emlp`]: the equivariant MLP baseline of the momentum experiment (paper, Experiments; the
//! reference's EMLP): `width -> h -> ... -> h -> n_out` with `layers` hidden layers and ELU, every
//! linear map equivariant, hidden features in `h / |G|` copies of the group's regular
//! representation (a permutation of channels, with which the pointwise ELU commutes).

use crate::baselines::equivariant::basis::EquivariantBasis;
use crate::baselines::equivariant::linear::EquivariantLinear;
use crate::baselines::equivariant::representation::{Cayley, GroupRep, NetworkReps};
use crate::error::ModelError;
use crate::hgnn::network::number_params;
use crate::hgnn::network::Network;
use burn::module::Module;
use burn::tensor::activation::elu;
use burn::tensor::{Device, Tensor};

/// The equivariant MLP.
#[derive(Module, Debug)]
pub struct Emlp {
    /// `layers + 1` equivariant linear maps; ELU after all but the last.
    pub linears: Vec<EquivariantLinear>,
}

/// The hidden representation: `hidden / |G|` copies of the regular representation.
///
/// # Errors
/// [`ModelError::Spec`] when `hidden` is not a positive multiple of `|G|`: a remainder would
/// need channels in another representation, and silently rounding would change the width the
/// config names.
pub fn hidden_rep(cayley: &Cayley, hidden: usize, what: &str) -> Result<GroupRep, ModelError> {
    let order = cayley.len();
    if hidden == 0 || !hidden.is_multiple_of(order) {
        return Err(ModelError::Spec(format!(
            "{what} = {hidden} must be a positive multiple of the group's order {order}: hidden \
             features are copies of the regular representation ({order} channels each)"
        )));
    }
    Ok(GroupRep::regular(cayley).copies(hidden / order))
}

impl Emlp {
    /// The EMLP of `net`'s input (one time step, `net.encoder.layout`), output
    /// (`net.decoder`) and symmetries (every element of `net.symmetries`).
    ///
    /// # Errors
    /// [`ModelError::Spec`] for `layers = 0`, a `hidden` that is not a multiple of `|G|`, or
    /// symmetries that are not a faithful group of orthogonal representations.
    pub fn new(
        net: &Network,
        hidden: usize,
        layers: usize,
        device: &Device,
    ) -> Result<Emlp, ModelError> {
        let reps = NetworkReps::new(net)?;
        Self::from_reps(
            &reps.input,
            &reps.output,
            &reps.cayley,
            hidden,
            layers,
            device,
        )
    }

    /// The EMLP between explicit representations of the group of `cayley`.
    ///
    /// # Errors
    /// As [`Emlp::new`].
    pub fn from_reps(
        input: &GroupRep,
        output: &GroupRep,
        cayley: &Cayley,
        hidden: usize,
        layers: usize,
        device: &Device,
    ) -> Result<Emlp, ModelError> {
        if layers == 0 {
            return Err(ModelError::Spec(
                "model.layers = 0: an EMLP needs at least one hidden layer".into(),
            ));
        }
        let h = hidden_rep(cayley, hidden, "model.hidden")?;
        let reg = GroupRep::regular(cayley);
        let copies = hidden / cayley.len();
        let first = EquivariantBasis::new(&h, input);
        let last = EquivariantBasis::new(output, &h);
        let hidden_bias = EquivariantBasis::bias(&h);
        let out_bias = EquivariantBasis::bias(output);
        let mut linears = vec![EquivariantLinear::from_bases(
            &first,
            Some(&hidden_bias),
            device,
        )];
        for _ in 1..layers {
            // Hidden to hidden: copies of the regular representation on both sides.
            linears.push(EquivariantLinear::between_copies(
                &reg, copies, &reg, copies, true, device,
            ));
        }
        linears.push(EquivariantLinear::from_bases(
            &last,
            Some(&out_bias),
            device,
        ));
        Ok(number_params(Emlp { linears }))
    }

    /// Free parameters (the basis coefficients; the same as Burn's `Module::num_params`).
    pub fn num_params(&self) -> usize {
        Module::num_params(self)
    }

    /// Parameters of the plain MLP of the same widths, which the equivariant one stands for.
    pub fn dense_params(&self) -> usize {
        self.linears
            .iter()
            .map(EquivariantLinear::dense_params)
            .sum()
    }

    /// # Shapes
    /// `[batch, width] -> [batch, n_out]`.
    pub fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        let last = self.linears.len() - 1;
        self.linears.iter().enumerate().fold(x, |x, (i, l)| {
            let y = l.forward(x);
            if i < last {
                elu(y, 1.0)
            } else {
                y
            }
        })
    }
}
