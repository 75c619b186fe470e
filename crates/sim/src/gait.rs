//! Gaits: which legs are in stance when, and the swing trajectory.
//!
//! A periodic gait is a cycle period, a duty factor (the fraction of the cycle a foot is on the
//! ground) and one phase offset per leg. Legs are told apart by where their feet stand, not by
//! their names: a foot ahead of the base origin (`x > 0`) is a front foot, one to its left (`y > 0`)
//! a left foot, so any quadruped description works whatever it calls its branches. The offsets are
//! the textbook footfall patterns of quadrupeds (Hildebrand 1965; Alexander, "Principles of Animal
//! Locomotion", 2003, ch. 7), the ones the MIT Mini-Cheetah and Unitree controllers schedule
//! (Di Carlo et al., IROS 2018, table I: trot, pace, bound, pronk):
//!
//! | gait | FL | FR | RL | RR | duty | period |
//! | --- | --- | --- | --- | --- | --- | --- |
//! | walk (lateral sequence) | 0.25 | 0.75 | 0 | 0.5 | 0.75 | 0.6 s |
//! | trot (diagonal pairs) | 0 | 0.5 | 0.5 | 0 | 0.6 | 0.4 s |
//! | pace (lateral pairs) | 0 | 0.5 | 0 | 0.5 | 0.6 | 0.4 s |
//! | bound (front / rear pairs) | 0 | 0 | 0.5 | 0.5 | 0.5 | 0.36 s |
//! | pronk (all together) | 0 | 0 | 0 | 0 | 0.6 | 0.3 s |
//!
//! An offset `o` means the leg's cycle starts (touches down) at `t / period + o = 0 (mod 1)`, i.e.
//! a leg with offset 0.25 touches down a quarter of a cycle before one with offset 0. The pronk
//! holds duty 0.6 with a short period: the joint-PD controller has no ballistic planner, so the
//! flight phase (all four feet up, 0.12 s) is kept short enough that the legs catch the body.

use crate::error::SimError;
use serde::Serialize;
use std::fmt;
use std::str::FromStr;

/// A gait the simulator can run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Gait {
    /// All feet on the ground under the hips.
    Stand,
    /// Lateral-sequence walk: one foot at a time (rear left, front left, rear right, front right),
    /// three on the ground at most times.
    Walk,
    /// Diagonal pairs alternate.
    Trot,
    /// Lateral (same-side) pairs alternate.
    Pace,
    /// Front pair and rear pair alternate.
    Bound,
    /// All four feet together, with a short flight phase.
    Pronk,
}

/// Every gait, in the order a command line lists them.
pub const GAITS: [Gait; 6] = [
    Gait::Stand,
    Gait::Walk,
    Gait::Trot,
    Gait::Pace,
    Gait::Bound,
    Gait::Pronk,
];

impl FromStr for Gait {
    type Err = SimError;

    /// Parses a gait name (`stand, walk, trot, pace, bound, pronk`).
    fn from_str(s: &str) -> Result<Self, SimError> {
        GAITS
            .iter()
            .copied()
            .find(|g| g.name() == s)
            .ok_or_else(|| SimError::UnknownGait {
                name: s.to_string(),
                known: GAITS.map(Gait::name).join(", "),
            })
    }
}

impl fmt::Display for Gait {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Gait {
    /// The gait's name (what [`FromStr`] parses).
    pub fn name(self) -> &'static str {
        match self {
            Gait::Stand => "stand",
            Gait::Walk => "walk",
            Gait::Trot => "trot",
            Gait::Pace => "pace",
            Gait::Bound => "bound",
            Gait::Pronk => "pronk",
        }
    }

    /// The gait's default timing (module table). Standing uses the trot timing but never swings.
    pub fn timing(self) -> GaitTiming {
        let lift = 0.06;
        match self {
            Gait::Stand | Gait::Trot | Gait::Pace => GaitTiming {
                period: 0.4,
                duty: 0.6,
                lift,
            },
            Gait::Walk => GaitTiming {
                period: 0.6,
                duty: 0.75,
                lift,
            },
            Gait::Bound => GaitTiming {
                period: 0.36,
                duty: 0.5,
                lift,
            },
            Gait::Pronk => GaitTiming {
                period: 0.3,
                duty: 0.6,
                lift: 0.04,
            },
        }
    }

    /// Phase offset (fraction of a cycle) of the leg whose foot stands `front` of the base origin
    /// (or behind it) and to its `left` (or right); module table. Zero for standing.
    pub fn offset(self, front: bool, left: bool) -> f64 {
        match (self, front, left) {
            (Gait::Stand | Gait::Pronk, _, _) => 0.0,
            (Gait::Walk, false, true) => 0.0,
            (Gait::Walk, true, true) => 0.25,
            (Gait::Walk, false, false) => 0.5,
            (Gait::Walk, true, false) => 0.75,
            (Gait::Trot, f, l) => {
                if f == l {
                    0.0
                } else {
                    0.5
                }
            }
            (Gait::Pace, _, l) => {
                if l {
                    0.0
                } else {
                    0.5
                }
            }
            (Gait::Bound, f, _) => {
                if f {
                    0.0
                } else {
                    0.5
                }
            }
        }
    }

    /// Whether the gait ever lifts a foot.
    pub fn moves(self) -> bool {
        self != Gait::Stand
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
        Gait::Trot.timing()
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_gait_parses_back_from_its_name() {
        for g in GAITS {
            assert_eq!(g.name().parse::<Gait>().unwrap(), g);
        }
        let e = "gallop".parse::<Gait>().unwrap_err();
        assert!(matches!(&e, SimError::UnknownGait { name, .. } if name == "gallop"));
        assert_eq!(
            e.to_string(),
            "unknown gait gallop (gaits: stand, walk, trot, pace, bound, pronk)"
        );
    }

    #[test]
    fn pairs_share_offsets() {
        let o = |g: Gait, f, l| g.offset(f, l);
        assert_eq!(o(Gait::Trot, true, true), o(Gait::Trot, false, false));
        assert_ne!(o(Gait::Trot, true, true), o(Gait::Trot, true, false));
        assert_eq!(o(Gait::Pace, true, true), o(Gait::Pace, false, true));
        assert_eq!(o(Gait::Bound, true, true), o(Gait::Bound, true, false));
        let mut walk: Vec<f64> = [(true, true), (true, false), (false, true), (false, false)]
            .iter()
            .map(|&(f, l)| o(Gait::Walk, f, l))
            .collect();
        walk.sort_by(f64::total_cmp);
        assert_eq!(walk, vec![0.0, 0.25, 0.5, 0.75]);
    }
}
