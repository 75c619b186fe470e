//! Optional sensor noise ([`SimOptions::noise`](crate::SimOptions::noise)): zero-mean Gaussian, independent per channel
//! and sample, added to what a robot's sensors would report, never to the ground truth.
//!
//! | channel | sigma | why this size |
//! | --- | --- | --- |
//! | `imu_acc` | 0.05 m/s^2 | white noise of a MEMS IMU at ~1 kHz (e.g. the Mini-Cheetah's and A1's: ~150-300 ug/sqrt(Hz)) |
//! | `imu_omega` | 0.005 rad/s | gyro white noise of the same class (~0.01 deg/s/sqrt(Hz) over ~500 Hz) |
//! | `q` | 0.001 rad | a few counts of the motor encoders seen through the gearbox |
//! | `qd` | 0.02 rad/s | `q` noise differenced at 1 kHz and low-pass filtered, as robot drivers do |
//! | `tau_est` | 0.1 N m | torque estimated from motor current (Mini-Cheetah `tau_est`) |
//!
//! `p` and `v` are recomputed by forward kinematics from the noisy `q` and `qd`, as the real
//! data sets compute them from the encoders. `tau` (the commanded torque), `contacts`, `F`,
//! `r_p`, `r_o` and the time stamps stay clean. The controller acts on the true state, so a run
//! with noise moves exactly as the same run without: only the recorded sensor channels differ.
//! The noise stream is ChaCha8 seeded from the run's seed, separate from the initial-state
//! jitter and the terrain, so the same seed gives the same bytes.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Standard deviation of the IMU specific force noise (m/s^2).
pub const SIGMA_ACC: f64 = 0.05;
/// Standard deviation of the gyro noise (rad/s).
pub const SIGMA_GYRO: f64 = 0.005;
/// Standard deviation of the joint position noise (rad).
pub const SIGMA_Q: f64 = 0.001;
/// Standard deviation of the joint velocity noise (rad/s).
pub const SIGMA_DQ: f64 = 0.02;
/// Standard deviation of the estimated torque noise (N m).
pub const SIGMA_TAU_EST: f64 = 0.1;

/// A seeded Gaussian source (Box-Muller on ChaCha8 uniforms: portable, no extra dependency).
#[derive(Debug, Clone)]
pub struct SensorNoise {
    rng: ChaCha8Rng,
    spare: Option<f64>,
}

impl SensorNoise {
    /// The noise stream of `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x5e75_0a15_e000_0001),
            spare: None,
        }
    }

    /// One standard normal draw.
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        // u1 in (0, 1]: ln is finite.
        let u1 = 1.0 - self.rng.gen::<f64>();
        let u2 = self.rng.gen::<f64>();
        let r = (-2.0 * u1.ln()).sqrt();
        let a = 2.0 * std::f64::consts::PI * u2;
        self.spare = Some(r * a.sin());
        r * a.cos()
    }

    /// Adds `N(0, sigma^2)` to every value.
    pub fn add(&mut self, values: &mut [f64], sigma: f64) {
        for v in values {
            *v += sigma * self.normal();
        }
    }
}
