//! The task losses of [`crate::task_loss`] with their gradients, on host buffers.

use crate::spec::Task;

/// Shapes of the decoded outputs of one batch.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Decoded {
    pub(crate) batch: usize,
    /// Output nodes.
    pub(crate) nodes: usize,
    /// Outputs per node.
    pub(crate) width: usize,
    /// Physical outputs per sample.
    pub(crate) n_out: usize,
}

impl Decoded {
    /// Target values per sample: one label per foot, the physical forces, or the 6 momentum
    /// components.
    pub(crate) fn target_width(&self, task: Task) -> usize {
        match task {
            Task::Contact => self.n_out / 2,
            Task::Grf => self.n_out,
            Task::Com => self.width,
        }
    }
}

/// The loss of [`crate::task_loss`] on `flat` (`[batch, nodes * width]`, the instances) and
/// `pred` (`[batch, n_out]`), and in `dflat` its gradient with respect to `flat`; `pool_t`
/// (`[nodes * width, n_out]`) carries a prediction's gradient back onto the instances.
pub(crate) fn loss_and_grad(
    task: Task,
    shape: Decoded,
    flat: &[f32],
    pred: &[f32],
    targets: &[f32],
    pool_t: &[f32],
    dflat: &mut Vec<f32>,
) -> f32 {
    let Decoded {
        batch,
        nodes,
        width,
        n_out,
    } = shape;
    let n = nodes * width;
    dflat.clear();
    dflat.resize(batch * n, 0.0);
    let mut dpred = vec![0.0f32; batch * n_out];
    let loss = match task {
        Task::Contact => {
            // Pairs of logits against 0/1 labels: -mean(log_softmax . onehot).
            let pairs = batch * n_out / 2;
            let scale = 1.0 / pairs as f64;
            let mut total = 0.0f64;
            for ((z, y), d) in pred
                .chunks_exact(2)
                .zip(targets)
                .zip(dpred.chunks_exact_mut(2))
            {
                let (z0, z1, y) = (f64::from(z[0]), f64::from(z[1]), f64::from(*y));
                let top = z0.max(z1);
                let lse = top + ((z0 - top).exp() + (z1 - top).exp()).ln();
                let onehot = [1.0 - y, y];
                total -= onehot[0] * (z0 - lse) + onehot[1] * (z1 - lse);
                let mass = onehot[0] + onehot[1];
                d[0] = (((z0 - lse).exp() * mass - onehot[0]) * scale) as f32;
                d[1] = (((z1 - lse).exp() * mass - onehot[1]) * scale) as f32;
            }
            total * scale
        }
        Task::Grf => {
            let scale = 1.0 / (batch * n_out) as f64;
            let mut total = 0.0f64;
            for ((p, y), d) in pred.iter().zip(targets).zip(dpred.iter_mut()) {
                let r = f64::from(*p) - f64::from(*y);
                total += r * r;
                *d = (2.0 * r * scale) as f32;
            }
            total * scale
        }
        Task::Com => {
            // Every instance against the sample's target, the momentum loss of docs/architecture.md.
            let scale = 1.0 / (batch * n) as f64;
            let mut total = 0.0f64;
            for ((f, d), y) in flat
                .chunks_exact(n)
                .zip(dflat.chunks_exact_mut(n))
                .zip(targets.chunks_exact(width))
            {
                for ((f, d), y) in f
                    .chunks_exact(width)
                    .zip(d.chunks_exact_mut(width))
                    .zip(std::iter::repeat(y))
                {
                    for ((f, d), y) in f.iter().zip(d.iter_mut()).zip(y) {
                        let r = f64::from(*f) - f64::from(*y);
                        total += r * r;
                        *d = (2.0 * r * scale) as f32;
                    }
                }
            }
            return (total * scale) as f32;
        }
    };
    // d flat = d pred pool_t^T.
    for (dp, df) in dpred.chunks_exact(n_out).zip(dflat.chunks_exact_mut(n)) {
        for (df, prow) in df.iter_mut().zip(pool_t.chunks_exact(n_out)) {
            *df = dp.iter().zip(prow).map(|(a, b)| a * b).sum();
        }
    }
    loss as f32
}
