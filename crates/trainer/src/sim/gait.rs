//! Gaits: which legs are in stance when, and the swing trajectory.

use serde::Serialize;

/// A gait the simulator can run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Gait {
    /// All feet on the ground under the hips.
    Stand,
    /// Diagonal pairs alternate.
    Trot,
}

impl Gait {
    /// Parses `stand` or `trot`; other gaits are not implemented yet.
    pub fn parse(s: &str) -> anyhow::Result<Self> {
        match s {
            "stand" => Ok(Gait::Stand),
            "trot" => Ok(Gait::Trot),
            "walk" | "pace" | "bound" | "gallop" | "pronk" => {
                anyhow::bail!("--gait {s}: not yet (gaits so far: stand, trot)")
            }
            _ => anyhow::bail!("--gait {s}: unknown (gaits: stand, trot)"),
        }
    }

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Gait::Stand => "stand",
            Gait::Trot => "trot",
        }
    }
}

/// Timing of a periodic gait.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GaitTiming {
    /// Cycle period (s).
    pub period: f64,
    /// Fraction of the cycle each foot is in stance.
    pub duty: f64,
    /// Swing foot lift (m).
    pub lift: f64,
}

impl Default for GaitTiming {
    fn default() -> Self {
        Self {
            period: 0.4,
            duty: 0.6,
            lift: 0.06,
        }
    }
}

/// Phase of one leg at time `t`: `Stance(s)` or `Swing(s)`, `s` in [0, 1) through that part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LegPhase {
    /// On the ground, `s` through the stance.
    Stance(f64),
    /// In the air, `s` through the swing.
    Swing(f64),
}

impl GaitTiming {
    /// Phase of a leg with cycle offset `offset` at time `t`.
    pub fn phase(&self, t: f64, offset: f64) -> LegPhase {
        let p = (t / self.period + offset).rem_euclid(1.0);
        if p < self.duty {
            LegPhase::Stance(p / self.duty)
        } else {
            LegPhase::Swing((p - self.duty) / (1.0 - self.duty))
        }
    }

    /// Stance time (s).
    pub fn stance_time(&self) -> f64 {
        self.period * self.duty
    }

    /// Swing time (s).
    pub fn swing_time(&self) -> f64 {
        self.period * (1.0 - self.duty)
    }
}

/// Trot offsets for feet named `FL, FR, RL, RR, ...`: diagonal pairs share an offset.
pub fn trot_offset(foot_name: &str) -> f64 {
    let front = foot_name.starts_with('F');
    let left = foot_name.get(1..2) == Some("L");
    if front == left {
        0.0
    } else {
        0.5
    }
}

/// Swing trajectory: horizontal cubic blend from `start` to `end`, height
/// `lift * (1 - cos(2 pi s)) / 2` (zero vertical speed at lift-off and touchdown);
/// returns the position offset and its rate (per second, given the swing time).
pub fn swing_point(
    start: [f64; 2],
    end: [f64; 2],
    lift: f64,
    s: f64,
    swing_time: f64,
) -> ([f64; 3], [f64; 3]) {
    let s = s.clamp(0.0, 1.0);
    let b = s * s * (3.0 - 2.0 * s);
    let db = 6.0 * s * (1.0 - s) / swing_time;
    let pi = std::f64::consts::PI;
    (
        [
            start[0] + (end[0] - start[0]) * b,
            start[1] + (end[1] - start[1]) * b,
            0.5 * lift * (1.0 - (2.0 * pi * s).cos()),
        ],
        [
            (end[0] - start[0]) * db,
            (end[1] - start[1]) * db,
            lift * pi * (2.0 * pi * s).sin() / swing_time,
        ],
    )
}
