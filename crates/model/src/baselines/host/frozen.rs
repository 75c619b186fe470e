//! [`HostBaseline`]: a trained baseline's inference on the host, the training pass's forward
//! without dropout (Burn's `Dropout` is the identity outside autodiff), for `predict`, `bench`,
//! the C API and Python.

use super::pass::{self, Cache};
use super::plan::{Output, Plan};

/// A baseline read out of Burn once, run on host buffers.
#[derive(Debug, Clone)]
pub struct HostBaseline {
    plan: Plan,
    cache: Cache,
}

impl HostBaseline {
    pub(crate) fn new(plan: Plan) -> Self {
        Self {
            plan,
            cache: Cache::default(),
        }
    }

    /// Values per window, `history * width`.
    pub fn d_in(&self) -> usize {
        self.plan.history * self.plan.width
    }

    /// Outputs per window: the physical outputs of an MLP, the `2^feet` contact-state logits
    /// of a CNN.
    pub fn d_out(&self) -> usize {
        self.plan.n_out
    }

    /// Whether the outputs are contact-state logits (the CNNs).
    pub fn predicts_states(&self) -> bool {
        matches!(self.plan.output, Output::States { .. })
    }

    /// `[rows, history, width]` normalised windows to `[rows, d_out]`, borrowed until the next
    /// call; allocates nothing once its buffers have grown to the batch.
    ///
    /// # Panics
    /// If `x` holds fewer than `rows * d_in` values (a bug of the caller in this crate).
    pub fn forward(&mut self, x: &[f32], rows: usize) -> &[f32] {
        let n = rows * self.d_in();
        assert!(x.len() >= n, "fewer windows than rows");
        pass::forward(&self.plan, &mut self.cache, &x[..n], rows, None);
        self.cache.output()
    }
}
