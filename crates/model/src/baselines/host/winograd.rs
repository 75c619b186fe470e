//! [`WinogradConv`]: the baselines' kernel-3, padding-1 convolution at inference as Winograd's
//! minimal filtering F(4, 3) (Lavin and Gray, "Fast Algorithms for Convolutional Neural
//! Networks", CVPR 2016, section 4): four outputs of a tile from six inputs with six products
//! instead of twelve, so the channel products cost half of the direct convolution's.
//!
//! # Why
//!
//! At the reference CNN's batch of 30 the four convolutions took about 40% of a host inference
//! call, on `gemm` near the core's FMA peak: fewer multiplications was the way left to go faster.
//! The weights are transformed once, when a [`super::HostBaseline`] is built; training keeps the
//! direct product ([`super::ops::conv_relu_forward`]), whose weights change every step.
//!
//! # The transform
//!
//! For a tile of output steps `4 tau .. 4 tau + 4` of one window, the inputs are padded rows
//! `d_r = x[4 tau + r]`, `r = 0..6` (rows past the window's end read as zero). With `B^T`, `G`
//! and `A^T` of Lavin and Gray's F(4, 3) (points 0, 1, -1, 2, -2 and infinity):
//!
//! - `V_xi = sum_r B^T[xi][r] d_r`, `[tiles, c_in]` for each of the six points `xi`;
//! - `U_xi = sum_j G[xi][j] W_j`, `[c_in, c_out]`, from the im2col weight's three taps `W_j`;
//! - `M_xi = V_xi U_xi`: six products on [`PackedWeight`]s;
//! - `y[4 tau + i] = sum_xi A^T[i][xi] M_xi + b`, then ReLU.
//!
//! Tiles run in chunks of about [`CHUNK_TILES`], so that `V` and `M` stay in L2 between the
//! transforms and the products.

use crate::kernel::{gemm_acc, Isa, PackedWeight};

/// Taps of the filter, outputs per tile, inputs per tile (`TILE + TAPS - 1`).
const TAPS: usize = 3;
const TILE: usize = 4;
const POINTS: usize = TILE + TAPS - 1;

/// `G` of F(4, 3): the weight transform, `[POINTS, TAPS]`.
const G: [[f32; TAPS]; POINTS] = [
    [1.0 / 4.0, 0.0, 0.0],
    [-1.0 / 6.0, -1.0 / 6.0, -1.0 / 6.0],
    [-1.0 / 6.0, 1.0 / 6.0, -1.0 / 6.0],
    [1.0 / 24.0, 1.0 / 12.0, 1.0 / 6.0],
    [1.0 / 24.0, -1.0 / 12.0, 1.0 / 6.0],
    [0.0, 0.0, 1.0],
];

/// Tiles per chunk: six `[tiles, 128]` input and output blocks of 96 tiles are 288 KB each,
/// which leaves room in a 1 MB L2 for the transformed weight being multiplied.
const CHUNK_TILES: usize = 96;

/// Calls `$f` with the named locals, compiled for the vector unit the weights were packed for:
/// the compiler vectorises the transforms over the channels, where a portable build would use
/// SSE2's four lanes only.
macro_rules! for_isa {
    ($isa:expr, $f:ident($($a:ident: $t:ty),* $(,)?)) => {{
        #[cfg(target_arch = "x86_64")]
        {
            /// # Safety
            /// The CPU has AVX-512F.
            #[target_feature(enable = "avx512f")]
            unsafe fn avx512($($a: $t),*) {
                $f($($a),*)
            }
            /// # Safety
            /// The CPU has AVX2 and FMA.
            #[target_feature(enable = "avx2,fma")]
            unsafe fn avx2($($a: $t),*) {
                $f($($a),*)
            }
            match $isa {
                // SAFETY: `Isa::detect` found the features.
                Isa::Avx512 => unsafe { avx512($($a),*) },
                // SAFETY: as above.
                Isa::Avx2 => unsafe { avx2($($a),*) },
                Isa::Portable => $f($($a),*),
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        $f($($a),*)
    }};
}

/// A convolution's weight in the Winograd domain, one packed `[c_in, c_out]` matrix per point.
#[derive(Debug, Clone)]
pub(crate) struct WinogradConv {
    isa: Isa,
    c_in: usize,
    c_out: usize,
    u: Vec<PackedWeight>,
}

impl WinogradConv {
    /// Transforms `w`, the im2col weight `[TAPS * c_in, c_out]` (tap-major rows).
    ///
    /// # Panics
    /// If `w` does not hold `TAPS c_in c_out` values (a bug of the caller).
    pub(crate) fn new(w: &[f32], c_in: usize, c_out: usize) -> Self {
        Self::for_isa(w, c_in, c_out, Isa::detect())
    }

    /// [`WinogradConv::new`] for `isa`, falling back to [`Isa::Portable`] if the CPU lacks it
    /// (as [`PackedWeight::for_isa`]).
    pub(crate) fn for_isa(w: &[f32], c_in: usize, c_out: usize, isa: Isa) -> Self {
        let isa = if isa.available() { isa } else { Isa::Portable };
        assert_eq!(w.len(), TAPS * c_in * c_out, "not a [3 c_in, c_out] weight");
        let tap = c_in * c_out;
        let u = G
            .iter()
            .map(|g| {
                let mut u = vec![0.0f32; tap];
                for (j, &gj) in g.iter().enumerate() {
                    if gj != 0.0 {
                        for (o, &v) in u.iter_mut().zip(&w[j * tap..(j + 1) * tap]) {
                            *o += gj * v;
                        }
                    }
                }
                PackedWeight::for_isa(&u, c_in, c_out, isa)
            })
            .collect();
        Self {
            isa,
            c_in,
            c_out,
            u,
        }
    }

    /// The convolution with ReLU, as [`super::ops::conv_relu_forward`]: `x` padded `[batch,
    /// steps + 2, c_in]`, `b` `[c_out]`, into `y` padded `[batch, steps + 2, c_out]` (pad rows
    /// zero). `scratch` holds the transformed tiles between calls.
    pub(crate) fn forward(
        &self,
        x: &[f32],
        batch: usize,
        steps: usize,
        b: &[f32],
        y: &mut Vec<f32>,
        scratch: &mut Vec<f32>,
    ) {
        let (c_in, c_out) = (self.c_in, self.c_out);
        let rows = steps + 2;
        assert!(x.len() >= batch * rows * c_in && b.len() == c_out);
        // Every value is written below (pad rows zeroed, every step's row computed).
        y.resize(batch * rows * c_out, 0.0);
        let tiles = steps.div_ceil(TILE);
        let per_chunk = (CHUNK_TILES / tiles).max(1).min(batch.max(1));
        let chunk_tiles = per_chunk * tiles;
        // The tiles' inputs and products, then one row of zeros (the rows past a window's end):
        // all in `scratch`, so a call allocates nothing once it has grown.
        scratch.resize(POINTS * chunk_tiles * (c_in + c_out) + c_in, 0.0);
        let (v, rest) = scratch.split_at_mut(POINTS * chunk_tiles * c_in);
        let (m, zeros) = rest.split_at_mut(POINTS * chunk_tiles * c_out);
        zeros.fill(0.0);
        let zeros: &[f32] = zeros;
        for w0 in (0..batch).step_by(per_chunk) {
            let windows = per_chunk.min(batch - w0);
            let n = windows * tiles;
            let xs = &x[w0 * rows * c_in..(w0 + windows) * rows * c_in];
            for_isa!(
                self.isa,
                input_tiles(
                    xs: &[f32],
                    steps: usize,
                    c_in: usize,
                    zeros: &[f32],
                    v: &mut [f32],
                    chunk_tiles: usize,
                )
            );
            // The six products.
            m.fill(0.0);
            for (p, u) in self.u.iter().enumerate() {
                let vp = &v[p * chunk_tiles * c_in..][..n * c_in];
                let mp = &mut m[p * chunk_tiles * c_out..][..n * c_out];
                gemm_acc(vp, n, u, mp);
            }
            let ys = &mut y[w0 * rows * c_out..(w0 + windows) * rows * c_out];
            for_isa!(
                self.isa,
                output_tiles(m: &[f32], b: &[f32], steps: usize, chunk_tiles: usize, ys: &mut [f32])
            );
        }
    }
}

/// The six point rows of tile row `at` of `v` (`[POINTS, tiles, c]`, `stride = tiles c`).
#[inline(always)]
fn point_rows(v: &mut [f32], at: usize, stride: usize, c: usize) -> [&mut [f32]; POINTS] {
    let mut rest = &mut v[at..];
    std::array::from_fn(|p| {
        let r = std::mem::take(&mut rest);
        let (head, tail) = r.split_at_mut(if p + 1 < POINTS { stride } else { c });
        rest = tail;
        &mut head[..c]
    })
}

/// Input transform of every tile of the padded windows `x` (`[windows, steps + 2, c]`) into
/// `v` (`[POINTS, chunk_tiles, c]`): `V_xi = B^T d` per channel.
#[inline(always)]
fn input_tiles(
    x: &[f32],
    steps: usize,
    c: usize,
    zeros: &[f32],
    v: &mut [f32],
    chunk_tiles: usize,
) {
    let rows = steps + 2;
    let tiles = steps.div_ceil(TILE);
    for (wi, xw) in x.chunks_exact(rows * c).enumerate() {
        for t in 0..tiles {
            let d: [&[f32]; POINTS] = std::array::from_fn(|r| {
                let row = TILE * t + r;
                if row < rows {
                    &xw[row * c..(row + 1) * c]
                } else {
                    &zeros[..c]
                }
            });
            let [d0, d1, d2, d3, d4, d5] = d;
            let [o0, o1, o2, o3, o4, o5] = point_rows(v, (wi * tiles + t) * c, chunk_tiles * c, c);
            for k in 0..c {
                let (a0, a1, a2, a3, a4, a5) = (d0[k], d1[k], d2[k], d3[k], d4[k], d5[k]);
                o0[k] = 4.0 * a0 - 5.0 * a2 + a4;
                o1[k] = -4.0 * (a1 + a2) + a3 + a4;
                o2[k] = 4.0 * (a1 - a2) - a3 + a4;
                o3[k] = 2.0 * (a3 - a1) - a2 + a4;
                o4[k] = 2.0 * (a1 - a3) - a2 + a4;
                o5[k] = 4.0 * a1 - 5.0 * a3 + a5;
            }
        }
    }
}

/// Output transform of the chunk's products `m` (`[POINTS, chunk_tiles, c]`) into the padded
/// windows `y` (`[windows, steps + 2, c]`): `A^T M + b` with ReLU, pad rows zero.
#[inline(always)]
fn output_tiles(m: &[f32], b: &[f32], steps: usize, chunk_tiles: usize, ys: &mut [f32]) {
    let c = b.len();
    let rows = steps + 2;
    let tiles = steps.div_ceil(TILE);
    let stride = chunk_tiles * c;
    for (wi, yw) in ys.chunks_exact_mut(rows * c).enumerate() {
        yw[..c].fill(0.0);
        yw[(rows - 1) * c..].fill(0.0);
        for t in 0..tiles {
            let at = (wi * tiles + t) * c;
            let mt: [&[f32]; POINTS] = std::array::from_fn(|p| &m[p * stride + at..][..c]);
            let [m0, m1, m2, m3, m4, m5] = mt;
            let first = 1 + TILE * t;
            let count = TILE.min(steps - TILE * t);
            let out = &mut yw[first * c..(first + count) * c];
            if count == TILE {
                let (y0, rest) = out.split_at_mut(c);
                let (y1, rest) = rest.split_at_mut(c);
                let (y2, y3) = rest.split_at_mut(c);
                for k in 0..c {
                    let (s12, d12) = (m1[k] + m2[k], m1[k] - m2[k]);
                    let (s34, d34) = (m3[k] + m4[k], m3[k] - m4[k]);
                    y0[k] = (m0[k] + s12 + s34 + b[k]).max(0.0);
                    y1[k] = (d12 + 2.0 * d34 + b[k]).max(0.0);
                    y2[k] = (s12 + 4.0 * s34 + b[k]).max(0.0);
                    y3[k] = (d12 + 8.0 * d34 + m5[k] + b[k]).max(0.0);
                }
            } else {
                for k in 0..c {
                    let (s12, d12) = (m1[k] + m2[k], m1[k] - m2[k]);
                    let (s34, d34) = (m3[k] + m4[k], m3[k] - m4[k]);
                    let tile = [
                        m0[k] + s12 + s34,
                        d12 + 2.0 * d34,
                        s12 + 4.0 * s34,
                        d12 + 8.0 * d34 + m5[k],
                    ];
                    for (r, o) in tile.iter().take(count).enumerate() {
                        out[r * c + k] = (o + b[k]).max(0.0);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::baselines::host::ops::conv_relu_forward;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random(n: usize, rng: &mut ChaCha8Rng, scale: f32) -> Vec<f32> {
        (0..n).map(|_| rng.gen_range(-scale..scale)).collect()
    }

    /// F(4, 3) gives the direct convolution's rows for every remainder of steps by four (the
    /// CNN's 150 and 75 leave 2 and 3), channel counts on and off the panel width, and chunks
    /// that do and do not divide the batch.
    #[test]
    fn winograd_convolution_equals_the_direct_one_for_every_tile_remainder() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        for (batch, steps, c_in, c_out) in [
            (1, 1, 3, 64),
            (2, 2, 5, 64),
            (3, 3, 7, 16),
            (5, 5, 9, 128),
            (4, 8, 54, 64),
            (7, 75, 64, 128),
            (3, 150, 54, 64),
            (2, 7, 8, 70),
        ] {
            let x = {
                let mut x = random(batch * (steps + 2) * c_in, &mut rng, 1.0);
                // The padded layout's zero rows, as the pass hands them over.
                for w in x.chunks_exact_mut((steps + 2) * c_in) {
                    w[..c_in].fill(0.0);
                    w[(steps + 1) * c_in..].fill(0.0);
                }
                x
            };
            let scale = 1.0 / ((3 * c_in) as f32).sqrt();
            let w = random(3 * c_in * c_out, &mut rng, scale);
            let b = random(c_out, &mut rng, 0.1);
            let mut direct = Vec::new();
            conv_relu_forward(&x, batch, steps, c_in, &w, &b, c_out, &mut direct);
            let top = direct.iter().fold(1e-3f32, |m, v| m.max(v.abs()));
            // Every vector unit this CPU has (the others fall back to the portable loop).
            for isa in [Isa::Avx512, Isa::Avx2, Isa::Portable] {
                let conv = WinogradConv::for_isa(&w, c_in, c_out, isa);
                // A stale buffer of the output's length: every value must be written anew.
                let mut ours = vec![f32::NAN; direct.len()];
                let mut scratch = Vec::new();
                conv.forward(&x, batch, steps, &b, &mut ours, &mut scratch);
                assert!(ours.iter().all(|v| v.is_finite()), "a row left unwritten");
                let err = direct
                    .iter()
                    .zip(&ours)
                    .map(|(a, b)| (a - b).abs() / top)
                    .fold(0.0f32, f32::max);
                // F(4, 3)'s transforms (coefficients up to 8) grow the rounding of f32 a few
                // times over the direct product's; the host path's bound against Burn is 1e-5.
                assert!(
                    err < 4e-6,
                    "{isa:?}, batch {batch}, steps {steps}, {c_in} -> {c_out}: {err:e}"
                );
            }
        }
    }
}
