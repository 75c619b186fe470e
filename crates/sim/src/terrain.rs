//! Ground shapes: flat (the default) or a seeded rough surface.
//!
//! The rough surface is value noise: heights drawn uniformly in `[-A, A]` (`A` =
//! [`ROUGH_AMPLITUDE`], 2 cm) on a coarse lattice of [`ROUGH_LATTICE`] (0.25 m, about a foot step
//! of the shipped quadrupeds, so consecutive footholds land at different heights), smoothly
//! interpolated (cubic Hermite, C1) onto a rapier heightfield of [`ROUGH_CELL`] (5 cm) cells. It is
//! faded to zero within [`FLAT_START`] (0.6 m) of the start so every episode begins on level
//! ground. Slopes stay below about `3 A / L` = 0.24 (13 degrees), well inside the friction cone
//! of the default friction 0.8. The lattice values come from ChaCha8 seeded by the run's seed, so
//! one seed always gives the same ground; a different seed, different ground. This is the kind of
//! uneven ground of the A1 "unseen terrain" sequences (Quad-SDK on rough patches), not stairs.

use crate::error::SimError;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::fmt;
use std::str::FromStr;

/// Peak height of the rough surface (m).
pub const ROUGH_AMPLITUDE: f64 = 0.02;
/// Spacing of the random lattice (m).
pub const ROUGH_LATTICE: f64 = 0.25;
/// Heightfield cell size (m).
pub const ROUGH_CELL: f64 = 0.05;
/// Radius around the start that stays level (m).
pub const FLAT_START: f64 = 0.6;

/// The terrain of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Terrain {
    /// A flat ground plane at z = 0.
    Flat,
    /// Seeded value-noise heightfield (module docs).
    Rough,
}

/// Every terrain, in the order a command line lists them.
pub const TERRAINS: [Terrain; 2] = [Terrain::Flat, Terrain::Rough];

impl FromStr for Terrain {
    type Err = SimError;

    /// Parses `flat` or `rough`.
    fn from_str(s: &str) -> Result<Self, SimError> {
        TERRAINS
            .iter()
            .copied()
            .find(|t| t.name() == s)
            .ok_or_else(|| SimError::UnknownTerrain {
                name: s.to_string(),
                known: TERRAINS.map(Terrain::name).join(", "),
            })
    }
}

impl fmt::Display for Terrain {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Terrain {
    /// The terrain's name (what [`FromStr`] parses).
    pub fn name(self) -> &'static str {
        match self {
            Terrain::Flat => "flat",
            Terrain::Rough => "rough",
        }
    }
}

/// A rough height map: a square `half_extent` either side of the origin.
#[derive(Debug, Clone)]
pub struct HeightMap {
    /// Half the side of the square (m).
    pub half_extent: f64,
    lattice: Vec<f64>,
    n: usize,
}

fn hermite(t: f64) -> f64 {
    t * t * (3.0 - 2.0 * t)
}

impl HeightMap {
    /// The rough surface of `seed` over `[-half_extent, half_extent]^2`.
    pub fn rough(seed: u64, half_extent: f64) -> Self {
        // A stream of its own, so the terrain does not shift the initial-state jitter.
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x7e22_a1e5_0f00_d5ed);
        let n = (2.0 * half_extent / ROUGH_LATTICE).ceil() as usize + 2;
        let lattice = (0..n * n)
            .map(|_| rng.gen_range(-ROUGH_AMPLITUDE..=ROUGH_AMPLITUDE))
            .collect();
        Self {
            half_extent,
            lattice,
            n,
        }
    }

    /// Ground height at world `(x, y)`.
    pub fn height(&self, x: f64, y: f64) -> f64 {
        let fx = ((x + self.half_extent) / ROUGH_LATTICE).clamp(0.0, (self.n - 2) as f64);
        let fy = ((y + self.half_extent) / ROUGH_LATTICE).clamp(0.0, (self.n - 2) as f64);
        let (i, j) = (fx.floor() as usize, fy.floor() as usize);
        let (i, j) = (i.min(self.n - 2), j.min(self.n - 2));
        let (tx, ty) = (hermite(fx - i as f64), hermite(fy - j as f64));
        let at = |a: usize, b: usize| self.lattice[b * self.n + a];
        let h0 = at(i, j) * (1.0 - tx) + at(i + 1, j) * tx;
        let h1 = at(i, j + 1) * (1.0 - tx) + at(i + 1, j + 1) * tx;
        let h = h0 * (1.0 - ty) + h1 * ty;
        let r = (x * x + y * y).sqrt();
        h * hermite(((r - 0.5 * FLAT_START) / (0.5 * FLAT_START)).clamp(0.0, 1.0))
    }

    /// Number of heightfield cells per side.
    pub fn cells(&self) -> usize {
        (2.0 * self.half_extent / ROUGH_CELL).round() as usize
    }
}
