//! Data-set standardisation that commutes with the group (docs/architecture.md).
//!
//! Statistics come from the training rows extended by their group orbit: the mean is then
//! G-invariant and channels the group maps onto each other share one scale, so
//! `(rho(g) x - m) / s = rho(g) ((x - m) / s)`. For 3-vectors under a group with non-diagonal
//! `R_g` the three components share one scale.

use serde::{Deserialize, Serialize};

/// Per-column mean and scale.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Standardizer {
    /// Mean per column.
    pub mean: Vec<f64>,
    /// Scale per column (1 where a column is constant).
    pub scale: Vec<f64>,
}

impl Standardizer {
    /// Fits on `rows` (`[n, width]` row-major) extended by the `actions` (`[width, width]` each;
    /// none means the identity only). `vectors` lists `(first column, per_component)` of 3-vector
    /// blocks: `per_component = false` shares one scale across the block.
    pub fn fit(
        rows: &[f32],
        width: usize,
        actions: &[Vec<f64>],
        vectors: Option<&[(usize, bool)]>,
    ) -> Self {
        let identity: Vec<f64> = (0..width * width)
            .map(|i| if i / width == i % width { 1.0 } else { 0.0 })
            .collect();
        let acts: Vec<&[f64]> = if actions.is_empty() {
            vec![identity.as_slice()]
        } else {
            actions.iter().map(|a| a.as_slice()).collect()
        };
        let mut sum = vec![0.0f64; width];
        let mut sq = vec![0.0f64; width];
        let mut count = 0usize;
        let mut y = vec![0.0f64; width];
        for row in rows.chunks(width) {
            for a in &acts {
                for (r, yr) in y.iter_mut().enumerate() {
                    *yr = (0..width)
                        .map(|c| a[r * width + c] * f64::from(row[c]))
                        .sum();
                }
                for c in 0..width {
                    sum[c] += y[c];
                    sq[c] += y[c] * y[c];
                }
                count += 1;
            }
        }
        let n = count.max(1) as f64;
        let mean: Vec<f64> = sum.iter().map(|s| s / n).collect();
        let mut var: Vec<f64> = sq
            .iter()
            .zip(&mean)
            .map(|(q, m)| (q / n - m * m).max(0.0))
            .collect();
        for &(at, per_component) in vectors.unwrap_or(&[]) {
            if !per_component {
                let shared = var[at..at + 3].iter().sum::<f64>() / 3.0;
                var[at..at + 3].iter_mut().for_each(|v| *v = shared);
            }
        }
        let scale = var
            .iter()
            .map(|v| if *v > 1e-24 { v.sqrt() } else { 1.0 })
            .collect();
        Self { mean, scale }
    }

    /// Standardises rows in place (`x -> (x - mean) / scale`), any number of rows.
    pub fn apply(&self, x: &mut [f32]) {
        let w = self.mean.len();
        for (i, v) in x.iter_mut().enumerate() {
            let c = i % w;
            *v = ((f64::from(*v) - self.mean[c]) / self.scale[c]) as f32;
        }
    }

    /// Undoes [`Standardizer::apply`].
    pub fn invert(&self, x: &mut [f32]) {
        let w = self.mean.len();
        for (i, v) in x.iter_mut().enumerate() {
            let c = i % w;
            *v = (f64::from(*v) * self.scale[c] + self.mean[c]) as f32;
        }
    }
}

/// Standardisation saved with a run (`standardization.json`), so evaluation and inference apply
/// the training statistics.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SavedStandardization {
    /// Input standardisation (history-1 tasks): apply it to a window before the network.
    pub inputs: Option<Standardizer>,
    /// Target standardisation (momentum): the network predicts standardised targets; invert it.
    pub targets: Option<Standardizer>,
}
