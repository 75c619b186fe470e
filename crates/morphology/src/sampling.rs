//! Random robot states, as the Solo momentum data set draws them (docs/reference.md#data-formats): joint positions
//! uniform within the URDF limits clipped to [-pi, pi], velocities uniform within
//! +-min(velocity limit, pi).

use crate::tree::KinematicTree;
use rand::Rng;
use std::f64::consts::PI;

impl KinematicTree {
    /// Position range of each joint used for sampling.
    pub fn sampling_ranges(&self) -> Vec<((f64, f64), f64)> {
        self.joints
            .iter()
            .map(|j| {
                let lo = j.limits.lower.max(-PI);
                let hi = j.limits.upper.min(PI);
                let v = if j.limits.velocity > 0.0 {
                    j.limits.velocity.min(PI)
                } else {
                    PI
                };
                ((lo, hi), v)
            })
            .collect()
    }

    /// Draws one random state `(q, dq)`.
    pub fn sample_state<R: Rng>(&self, rng: &mut R) -> (Vec<f64>, Vec<f64>) {
        self.sampling_ranges()
            .into_iter()
            .map(|((lo, hi), v)| {
                let q = if hi > lo { rng.gen_range(lo..hi) } else { lo };
                (q, rng.gen_range(-v..v))
            })
            .unzip()
    }
}
