//! Group augmentation of training batches, which turns the MLP into MLP-Aug and the CNN into
//! CNN-Aug (paper, Experiments): a group element `g` acts on a sample's inputs through the
//! per-time-step input representation (the one the MS-HGNN encoder uses,
//! [`crate::InputLayout::action`]) and on its target through the decoder's representation
//! (momentum, forces) or through the permutation `g` induces on the joint contact states
//! ([`mshgnn_morphology::Representation::contact_states`]).
//!
//! The two policies follow the references: MorphoSymm's momentum data set draws an element
//! uniformly among all of the group's, identity included; its contact data set transforms a
//! whole batch with probability 0.5 (by the group's non-identity generator; for a group with
//! several non-identity elements one is drawn uniformly). MorphoSymm draws the momentum element
//! once per batch; here it is drawn per sample, as the issue that specifies MLP-Aug asks.

use crate::error::ModelError;
use crate::hgnn::network::Network;
use crate::spec::{ModelKind, Task};
use rand::Rng;

/// When and how often a batch is transformed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AugmentPolicy {
    /// Each sample by an element drawn uniformly from the whole group (identity included).
    PerSample,
    /// The whole batch, with probability 0.5, by one non-identity element drawn uniformly.
    HalfOfBatches,
}

impl AugmentPolicy {
    /// The reference's policy for a kind: the contact CNNs transform half the batches, the
    /// others every sample.
    pub fn for_kind(kind: ModelKind) -> Self {
        if kind.predicts_states() {
            Self::HalfOfBatches
        } else {
            Self::PerSample
        }
    }
}

/// How one element acts on a target row.
#[derive(Debug, Clone)]
enum TargetAction {
    /// A matrix on the row (`[n, n]` row-major): the decoder's action on momentum or forces.
    Matrix(Vec<f64>),
    /// A permutation of the joint contact states, on rows of 0/1 labels per foot.
    States(Vec<usize>),
}

/// The group's actions on a network's inputs and targets, and the policy that applies them.
#[derive(Debug, Clone)]
pub struct Augmenter {
    policy: AugmentPolicy,
    history: usize,
    width: usize,
    target_width: usize,
    /// Per element (the network's symmetries, identity first): input action `[width, width]`
    /// and target action.
    elements: Vec<(Vec<f64>, TargetAction)>,
}

impl Augmenter {
    /// The augmentation of `net`'s training batches with its symmetries (the spec's group).
    ///
    /// # Errors
    /// [`ModelError::Spec`] when the network has no group beyond the identity.
    pub fn new(net: &Network, policy: AugmentPolicy) -> Result<Self, ModelError> {
        if net.symmetries.len() < 2 {
            return Err(ModelError::Spec(
                "train.augment needs model.group: a group with an element besides the identity"
                    .into(),
            ));
        }
        let contact = net.spec.task == Task::Contact;
        let elements = net
            .symmetries
            .iter()
            .map(|(_, rep)| {
                let target = if contact {
                    TargetAction::States(rep.contact_states())
                } else {
                    TargetAction::Matrix(net.decoder.action(rep))
                };
                (net.encoder.layout.action(rep), target)
            })
            .collect();
        Ok(Self {
            policy,
            history: net.encoder.history,
            width: net.encoder.layout.width,
            target_width: if contact {
                net.encoder.layout.n_feet
            } else {
                net.decoder.n_out
            },
            elements,
        })
    }

    /// Transforms a batch in place: `windows` `[batch, history, width]` and `targets`
    /// `[batch, target_width]`, row-major. Returns the element applied to each sample (0 is the
    /// identity), drawn from `rng`, so a seeded `rng` gives the same batch.
    pub fn apply(
        &self,
        windows: &mut [f32],
        targets: &mut [f32],
        rng: &mut impl Rng,
    ) -> Vec<usize> {
        let per = self.history * self.width;
        let batch = windows.len() / per.max(1);
        let n = self.elements.len();
        let chosen: Vec<usize> = match self.policy {
            AugmentPolicy::PerSample => (0..batch).map(|_| rng.gen_range(0..n)).collect(),
            AugmentPolicy::HalfOfBatches => {
                let g = if rng.gen_bool(0.5) {
                    rng.gen_range(1..n)
                } else {
                    0
                };
                vec![g; batch]
            }
        };
        let mut row = Vec::with_capacity(self.width.max(self.target_width));
        for (i, &g) in chosen.iter().enumerate() {
            if g == 0 {
                continue;
            }
            let (input, target) = &self.elements[g];
            for step in windows[i * per..(i + 1) * per].chunks_mut(self.width) {
                act(input, step, &mut row);
            }
            let t = &mut targets[i * self.target_width..(i + 1) * self.target_width];
            match target {
                TargetAction::Matrix(m) => act(m, t, &mut row),
                TargetAction::States(perm) => {
                    let s = t
                        .iter()
                        .enumerate()
                        .fold(0usize, |s, (f, v)| s | usize::from(*v > 0.5) << f);
                    let gs = perm[s];
                    for (f, v) in t.iter_mut().enumerate() {
                        *v = (gs >> f & 1) as f32;
                    }
                }
            }
        }
        chosen
    }
}

/// `x <- M x` for a square row-major `M`, accumulated in `f64`.
fn act(m: &[f64], x: &mut [f32], buf: &mut Vec<f32>) {
    let n = x.len();
    buf.clear();
    buf.extend((0..n).map(|r| (0..n).map(|c| m[r * n + c] * f64::from(x[c])).sum::<f64>() as f32));
    x.copy_from_slice(buf);
}
