//! The host kernels of the baselines' operations, forward and backward: the 1-D convolution as
//! one product over overlapping rows, ReLU and ELU, the max-pool with its argmax, dropout with
//! masks from a seeded generator, and the CNN's channel-major flatten.
//!
//! # The convolution
//!
//! A window is held time-major with a zero row before and after it (`[steps + 2, channels]`
//! per sample, samples one after another). Output step `t` of a kernel-3, padding-1
//! convolution reads padded rows `t, t + 1, t + 2`: `3 * channels` consecutive values. So the
//! im2col matrix of a whole batch is a strided view of the padded input with row stride
//! `channels` (rows overlap; nothing is copied), and the convolution is one product with the
//! weight in the layout `[3 * c_in, c_out]`. The view runs across the windows' boundaries; the
//! two rows per window it computes there land on the output's own pad rows, which are set back
//! to zero. Backward: `dW = im2col^T dY` is the same view transposed, and `dX` is `dY W^T`
//! added back onto the overlapping rows.

use crate::engine::gemm::{matmul, MatRef};
use crate::engine::linear::add_column_sums;
use crate::kernel::{gemm_acc_range, split_point, PackedWeight};
use rand::RngCore;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// `y` resized to `rows` copies of `row` (a bias before a product adds in), reusing its
/// allocation.
fn fill_rows_slice(y: &mut [f32], row: &[f32]) {
    for chunk in y.chunks_exact_mut(row.len().max(1)) {
        chunk.copy_from_slice(row);
    }
}

/// Zeroes the two pad rows of every window of a padded `[batch, steps + 2, channels]` buffer.
fn zero_pads(y: &mut [f32], steps: usize, channels: usize) {
    let window = (steps + 2) * channels;
    for w in y.chunks_exact_mut(window) {
        w[..channels].fill(0.0);
        w[window - channels..].fill(0.0);
    }
}

/// `[batch, steps, width]` windows to the padded time-major layout.
pub(crate) fn pad_input(x: &[f32], batch: usize, steps: usize, width: usize, out: &mut Vec<f32>) {
    out.clear();
    out.resize(batch * (steps + 2) * width, 0.0);
    let (src, dst) = (steps * width, (steps + 2) * width);
    for b in 0..batch {
        out[b * dst + width..b * dst + width + src].copy_from_slice(&x[b * src..(b + 1) * src]);
    }
}

/// A kernel-3, padding-1 convolution: `x` padded `[batch, steps + 2, c_in]`, `w` `[3 c_in,
/// c_out]`, `b` `[c_out]`, to `y` padded `[batch, steps + 2, c_out]` with ReLU.
#[allow(clippy::too_many_arguments)]
pub(crate) fn conv_relu_forward(
    x: &[f32],
    batch: usize,
    steps: usize,
    c_in: usize,
    w: &[f32],
    b: &[f32],
    c_out: usize,
    y: &mut Vec<f32>,
) {
    let padded = batch * (steps + 2);
    y.clear();
    y.resize(padded * c_out, 0.0);
    let m = padded - 2;
    let out = &mut y[c_out..(m + 1) * c_out];
    fill_rows_slice(out, b);
    matmul(
        out,
        MatRef::strided(x, m, 3 * c_in, c_in),
        MatRef::new(w, 3 * c_in, c_out),
        true,
    );
    crate::kernel::relu_inplace(y);
    zero_pads(y, steps, c_out);
}

/// The backward of [`conv_relu_forward`] given `dy` (the gradient of its output; `y` its
/// output). `dy` becomes the gradient before the ReLU. Writes `gw = im2col^T dpre`, `gb = sum
/// dpre`, and, when `dx` is given, the gradient of the padded input (pad rows zero).
#[allow(clippy::too_many_arguments)]
pub(crate) fn conv_relu_backward(
    x: &[f32],
    y: &[f32],
    dy: &mut [f32],
    batch: usize,
    steps: usize,
    c_in: usize,
    w: &[f32],
    c_out: usize,
    gw: &mut [f32],
    gb: &mut [f32],
    dx: Option<(&mut Vec<f32>, &mut Vec<f32>)>,
) {
    relu_grad(dy, y);
    // Pad rows of `y` are zero, so their gradient is now zero too: the product below may run
    // over them.
    let padded = batch * (steps + 2);
    let m = padded - 2;
    let dpre = &dy[c_out..(m + 1) * c_out];
    matmul(
        gw,
        MatRef::strided(x, m, 3 * c_in, c_in).t(),
        MatRef::new(dpre, m, c_out),
        false,
    );
    gb.fill(0.0);
    add_column_sums(gb, dpre, c_out);
    if let Some((dx, dcol)) = dx {
        dcol.clear();
        dcol.resize(m * 3 * c_in, 0.0);
        matmul(
            dcol,
            MatRef::new(dpre, m, c_out),
            MatRef::new(w, 3 * c_in, c_out).t(),
            false,
        );
        dx.clear();
        dx.resize(padded * c_in, 0.0);
        for (r, row) in dcol.chunks_exact(3 * c_in).enumerate() {
            for (d, g) in dx[r * c_in..r * c_in + 3 * c_in].iter_mut().zip(row) {
                *d += g;
            }
        }
        zero_pads(dx, steps, c_in);
    }
}

/// `y = x w + b` over `rows` rows, `w` `[d_in, d_out]`.
pub(crate) fn linear_forward(
    x: &[f32],
    rows: usize,
    w: &[f32],
    b: &[f32],
    d_out: usize,
    y: &mut Vec<f32>,
) {
    let d_in = w.len() / d_out.max(1);
    y.clear();
    y.resize(rows * d_out, 0.0);
    fill_rows_slice(y, b);
    matmul(
        y,
        MatRef::new(x, rows, d_in),
        MatRef::new(w, d_in, d_out),
        true,
    );
}

/// `y = x w + b` over `rows` rows with `w` packed once for inference ([`PackedWeight`]), on
/// this thread or, with `two`, split at [`split_point`]: columns `0..split` on this thread and
/// the rest on another of Rayon's pool, each into its own buffer of `halves`, their rows then
/// interleaved into `y`. Split, each thread streams half of the weight: for a weight too large
/// to be read once per thread's share of the batch (`frozen.rs`'s `BIG_WEIGHT`).
///
/// Measured 2026-12-21 on the CNN's 4736 x 2048 layer at 30 rows, two threads: 3.6-5.8 ms,
/// against 4.7-7.5 ms for the same split on `gemm` (which packs the weight anew on every call).
pub(crate) fn linear_forward_packed(
    x: &[f32],
    rows: usize,
    w: &PackedWeight,
    b: &[f32],
    two: bool,
    y: &mut Vec<f32>,
    halves: &mut [Vec<f32>; 2],
) {
    let d_out = w.shape().1;
    let product = |out: &mut Vec<f32>, c0: usize, c1: usize| {
        out.clear();
        out.resize(rows * (c1 - c0), 0.0);
        fill_rows_slice(out, &b[c0..c1]);
        gemm_acc_range(x, rows, w, c0, c1, out);
    };
    let split = if two { split_point(w) } else { 0 };
    if split == 0 {
        return product(y, 0, d_out);
    }
    let [left, right] = halves;
    rayon::in_place_scope(|s| {
        s.spawn(|_| product(right, split, d_out));
        product(left, 0, split);
    });
    y.clear();
    y.reserve(rows * d_out);
    for (l, r) in left
        .chunks_exact(split)
        .zip(right.chunks_exact(d_out - split))
    {
        y.extend_from_slice(l);
        y.extend_from_slice(r);
    }
}

/// Below this many rows `gemm`'s packing of the whole weight on every call outweighs its
/// products: `dx = dpre w^T` is then computed as `dx^T = w dpre^T` and transposed (measured on
/// the CNN's first fully connected layer, 15 rows x 2048 x 4736: 31 ms against 5 ms,
/// 2026-12-21), and inference runs a weight packed once ([`linear_forward_packed`]; the MLP's
/// one-sample call: 3.1-5.0 us against 5.9-8.4 us).
pub(crate) const FEW_ROWS: usize = 64;

/// The backward of [`linear_forward`] given `dpre` (the gradient of its output before any
/// activation): `gw = x^T dpre`, `gb = sum dpre`, and `dx = dpre w^T` when given (`scratch`
/// holds `dx^T` on the way for a batch of few rows).
#[allow(clippy::too_many_arguments)]
pub(crate) fn linear_backward(
    x: &[f32],
    dpre: &[f32],
    rows: usize,
    w: &[f32],
    d_out: usize,
    gw: &mut [f32],
    gb: &mut [f32],
    dx: Option<(&mut Vec<f32>, &mut Vec<f32>)>,
) {
    let d_in = w.len() / d_out.max(1);
    matmul(
        gw,
        MatRef::new(x, rows, d_in).t(),
        MatRef::new(dpre, rows, d_out),
        false,
    );
    gb.fill(0.0);
    add_column_sums(gb, dpre, d_out);
    let Some((dx, scratch)) = dx else {
        return;
    };
    dx.clear();
    dx.resize(rows * d_in, 0.0);
    if rows < FEW_ROWS && d_in >= FEW_ROWS {
        scratch.clear();
        scratch.resize(d_in * rows, 0.0);
        matmul(
            scratch,
            MatRef::new(w, d_in, d_out),
            MatRef::new(dpre, rows, d_out).t(),
            false,
        );
        for (i, col) in scratch.chunks_exact(rows).enumerate() {
            for (r, &v) in col.iter().enumerate() {
                dx[r * d_in + i] = v;
            }
        }
    } else {
        matmul(
            dx,
            MatRef::new(dpre, rows, d_out),
            MatRef::new(w, d_in, d_out).t(),
            false,
        );
    }
}

/// `d *= [y > 0]` (ReLU's derivative read from its output).
pub(crate) fn relu_grad(d: &mut [f32], y: &[f32]) {
    for (g, &v) in d.iter_mut().zip(y) {
        if v <= 0.0 {
            *g = 0.0;
        }
    }
}

/// The reference's ELU (alpha 1), as Burn's: `x` for `x > 0`, else `exp(x) - 1`, with `exp`
/// evaluated by [`exp_nonpositive`] so the loop vectorises (a libm call per element was most of
/// a batch's time at the reference's width).
pub(crate) fn elu_inplace(x: &mut [f32]) {
    for v in x {
        let e = exp_nonpositive(v.min(0.0)) - 1.0;
        *v = if *v > 0.0 { *v } else { e };
    }
}

/// `d *= elu'(x)` read from the output `y`: 1 above zero, `exp(x) = y + 1` below.
pub(crate) fn elu_grad(d: &mut [f32], y: &[f32]) {
    for (g, &v) in d.iter_mut().zip(y) {
        if v <= 0.0 {
            *g *= v + 1.0;
        }
    }
}

/// `e^t` for `t <= 0`, within 1e-6 relative (the test's bound): `e^t = 2^n e^r` with
/// `n = floor(t log2 e)` placed in the exponent bits and `r = t - n ln 2` in `[0, ln 2)`, reduced
/// in two parts (Cody and Waite: `ln 2 = LN2_HI + LN2_LO` with `LN2_HI` short enough that
/// `n LN2_HI` is exact), and `e^r` from its Taylor series to degree 7 (remainder below
/// `(ln 2)^8 / 8! < 1.4e-7`). Below -87 (where `e^t` leaves f32's normal range) it returns about
/// `e^-87`, which `exp(x) - 1` cannot tell from 0 anyway. Written without branches or calls, so
/// it vectorises on plain SSE2.
#[inline]
pub(crate) fn exp_nonpositive(t: f32) -> f32 {
    const LN2_HI: f32 = 0.693_359_4;
    const LN2_LO: f32 = -2.121_944_4e-4;
    let t = t.max(-87.0);
    let z = t * std::f32::consts::LOG2_E;
    // floor(z) through truncation (z <= 0 truncates upwards).
    let trunc = z as i32;
    let n = if (trunc as f32) > z { trunc - 1 } else { trunc };
    let nf = n as f32;
    let r = (t - nf * LN2_HI) - nf * LN2_LO;
    // e^r: Horner on 1/k!.
    let p = 1.0
        + r * (1.0
            + r * (1.0 / 2.0
                + r * (1.0 / 6.0
                    + r * (1.0 / 24.0
                        + r * (1.0 / 120.0 + r * (1.0 / 720.0 + r * (1.0 / 5040.0)))))));
    // 2^n for n in [-126, 0]: the exponent bits of a normal f32.
    let two_n = f32::from_bits(((n + 127) as u32) << 23);
    p * two_n
}

/// Max-pool of 2, stride 2, over the valid steps of a padded `[batch, steps + 2, channels]`
/// buffer, to `[batch, steps / 2 (+ 2 pad rows when pad_out), channels]`; `arg` records which
/// of each pair won (1: the second), for the backward. An odd last step is dropped, as Burn's
/// and PyTorch's pools do.
pub(crate) fn pool_forward(
    y: &[f32],
    batch: usize,
    steps: usize,
    channels: usize,
    pad_out: bool,
    out: &mut Vec<f32>,
    arg: &mut Vec<u8>,
) {
    let half = steps / 2;
    let pad = usize::from(pad_out);
    let (src_w, dst_w) = ((steps + 2) * channels, (half + 2 * pad) * channels);
    out.clear();
    out.resize(batch * dst_w, 0.0);
    arg.clear();
    arg.resize(batch * half * channels, 0);
    for b in 0..batch {
        for t in 0..half {
            let a0 = &y[b * src_w + (1 + 2 * t) * channels..][..channels];
            let a1 = &y[b * src_w + (2 + 2 * t) * channels..][..channels];
            let o = &mut out[b * dst_w + (t + pad) * channels..][..channels];
            let g = &mut arg[(b * half + t) * channels..][..channels];
            for c in 0..channels {
                let second = a1[c] > a0[c];
                o[c] = if second { a1[c] } else { a0[c] };
                g[c] = u8::from(second);
            }
        }
    }
}

/// The backward of [`pool_forward`]: each output's gradient to the step that won, into `dx`
/// padded `[batch, steps + 2, channels]` (zero elsewhere).
pub(crate) fn pool_backward(
    dout: &[f32],
    arg: &[u8],
    batch: usize,
    steps: usize,
    channels: usize,
    pad_out: bool,
    dx: &mut Vec<f32>,
) {
    let half = steps / 2;
    let pad = usize::from(pad_out);
    let (src_w, dst_w) = ((steps + 2) * channels, (half + 2 * pad) * channels);
    dx.clear();
    dx.resize(batch * src_w, 0.0);
    for b in 0..batch {
        for t in 0..half {
            let d = &dout[b * dst_w + (t + pad) * channels..][..channels];
            let g = &arg[(b * half + t) * channels..][..channels];
            let base = b * src_w + (1 + 2 * t) * channels;
            for c in 0..channels {
                dx[base + usize::from(g[c]) * channels + c] = d[c];
            }
        }
    }
}

/// Per-sample `[steps, channels]` to `[channels, steps]` (and back with the two swapped).
pub(crate) fn transpose_samples(
    x: &[f32],
    batch: usize,
    rows: usize,
    cols: usize,
    out: &mut Vec<f32>,
) {
    out.clear();
    out.resize(batch * rows * cols, 0.0);
    let n = rows * cols;
    for b in 0..batch {
        let (src, dst) = (&x[b * n..(b + 1) * n], &mut out[b * n..(b + 1) * n]);
        for r in 0..rows {
            for c in 0..cols {
                dst[c * rows + r] = src[r * cols + c];
            }
        }
    }
}

/// Where dropout masks come from: a run's seed and the optimiser step they are drawn for.
///
/// Each sample of each dropout layer draws from its own ChaCha8 stream, keyed by the seed, the
/// step, the sample's row in the whole batch and the layer: the masks do not depend on how the
/// batch is cut among threads, and a resumed run (whose step count comes back with Adam's state)
/// draws the masks it would have drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct MaskKey {
    pub(crate) seed: u64,
    pub(crate) step: u64,
}

impl MaskKey {
    fn stream(self, row: usize, site: usize) -> ChaCha8Rng {
        // SplitMix64's finaliser on each part, so nearby keys give unrelated streams.
        let mix = |mut z: u64| {
            z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        };
        let key =
            mix(self.seed) ^ mix(self.step ^ 0x5bd1_e995) ^ mix((row as u64) << 8 | site as u64);
        ChaCha8Rng::seed_from_u64(key)
    }
}

/// Dropout with probability `p` on `rows` samples of `per_row` values starting at batch row
/// `start`: `mask` holds `1 / (1 - p)` for a kept value and 0 for a dropped one (Burn's
/// `Dropout`: Bernoulli keeps scaled by the keep probability), and `out = x * mask`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn dropout_forward(
    x: &[f32],
    rows: usize,
    start: usize,
    site: usize,
    p: f32,
    key: MaskKey,
    mask: &mut Vec<f32>,
    out: &mut Vec<f32>,
) {
    let per_row = x.len() / rows.max(1);
    let keep = 1.0 - p;
    // Keep when a uniform u32 falls below keep * 2^32.
    let threshold = (f64::from(keep) * 4_294_967_296.0) as u64;
    let scale = 1.0 / keep;
    mask.clear();
    mask.resize(x.len(), 0.0);
    for r in 0..rows {
        let mut rng = key.stream(start + r, site);
        for m in &mut mask[r * per_row..(r + 1) * per_row] {
            if u64::from(rng.next_u32()) < threshold {
                *m = scale;
            }
        }
    }
    out.clear();
    out.extend(x.iter().zip(mask.iter()).map(|(a, m)| a * m));
}

/// `d *= mask`.
pub(crate) fn dropout_backward(d: &mut [f32], mask: &[f32]) {
    for (g, m) in d.iter_mut().zip(mask) {
        *g *= m;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_nonpositive_is_exp_to_f32_round_off() {
        let mut worst = 0f64;
        for k in 0..=200_000 {
            let t = -87.0 * k as f32 / 200_000.0;
            let want = f64::from(t).exp();
            let got = f64::from(exp_nonpositive(t));
            worst = worst.max((got - want).abs() / want);
        }
        assert!(worst < 1e-6, "worst relative error {worst:e}");
        assert_eq!(exp_nonpositive(0.0), 1.0);
    }

    #[test]
    fn elu_is_the_identity_above_zero_and_exp_minus_one_below() {
        let mut x = vec![2.5, 0.0, -0.5, -3.0, -100.0];
        elu_inplace(&mut x);
        assert_eq!(x[0], 2.5);
        assert_eq!(x[1], 0.0);
        assert!((x[2] - ((-0.5f32).exp() - 1.0)).abs() < 1e-7);
        assert!((x[3] - ((-3.0f32).exp() - 1.0)).abs() < 1e-7);
        assert!((x[4] + 1.0).abs() < 1e-7);
    }

    /// The convolution against its definition, one output at a time.
    #[test]
    fn padded_convolution_is_the_definition() {
        let (batch, steps, c_in, c_out) = (3, 5, 2, 4);
        let x: Vec<f32> = (0..batch * steps * c_in)
            .map(|i| (i as f32 * 0.71).sin())
            .collect();
        let w: Vec<f32> = (0..3 * c_in * c_out)
            .map(|i| (i as f32 * 0.37).cos())
            .collect();
        let b = [0.1, -0.2, 0.3, 0.0];
        let mut xp = Vec::new();
        pad_input(&x, batch, steps, c_in, &mut xp);
        let mut y = Vec::new();
        conv_relu_forward(&xp, batch, steps, c_in, &w, &b, c_out, &mut y);
        for s in 0..batch {
            for t in 0..steps {
                for o in 0..c_out {
                    let mut want = b[o];
                    for k in 0..3 {
                        let tt = t as isize + k as isize - 1;
                        if tt < 0 || tt >= steps as isize {
                            continue;
                        }
                        for c in 0..c_in {
                            want += x[(s * steps + tt as usize) * c_in + c]
                                * w[(k * c_in + c) * c_out + o];
                        }
                    }
                    let got = y[(s * (steps + 2) + t + 1) * c_out + o];
                    assert!((got - want.max(0.0)).abs() < 1e-5, "{got} vs {want}");
                }
            }
            assert!(y[s * (steps + 2) * c_out..][..c_out]
                .iter()
                .all(|&v| v == 0.0));
        }
    }

    #[test]
    fn dropout_keeps_about_half_scaled_by_two_and_repeats_per_key() {
        let x = vec![1.0f32; 4 * 1000];
        let key = MaskKey { seed: 7, step: 3 };
        let (mut m, mut out) = (Vec::new(), Vec::new());
        dropout_forward(&x, 4, 0, 0, 0.5, key, &mut m, &mut out);
        let kept = out.iter().filter(|&&v| v == 2.0).count();
        assert_eq!(kept + out.iter().filter(|&&v| v == 0.0).count(), 4000);
        assert!((1800..2200).contains(&kept), "{kept} of 4000 kept");
        // Rows 2..4 of the batch drawn on their own get the same masks.
        let (mut m2, mut out2) = (Vec::new(), Vec::new());
        dropout_forward(&x[2000..], 2, 2, 0, 0.5, key, &mut m2, &mut out2);
        assert_eq!(&m[2000..], &m2[..]);
        // Another step draws other masks.
        dropout_forward(
            &x,
            4,
            0,
            0,
            0.5,
            MaskKey { seed: 7, step: 4 },
            &mut m2,
            &mut out2,
        );
        assert_ne!(m, m2);
    }
}
