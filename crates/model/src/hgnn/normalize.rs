//! Per-window normalisation that commutes with the group (docs/architecture.md).
//!
//! Each channel loses its window mean (always commutes). Joint scalars are divided by their own
//! Bessel-corrected std; each 3-vector by one factor shared by its three components, the
//! Bessel-corrected RMS of its centred norm, so any orthogonal `R_g` commutes with it. The paper's
//! per-channel form divides every column by its own std, which commutes only with diagonal `R_g`.
//! Constant channels (std 0) become 0, as the reference turns NaN into 0.

use crate::channels::ChannelKind;
use crate::hgnn::encoder::InputLayout;
use crate::spec::WindowNorm;

/// Normalises a window `[history, width]` in place.
pub fn normalize_window(
    window: &mut [f32],
    history: usize,
    layout: &InputLayout,
    mode: WindowNorm,
) {
    normalize_window_with(window, history, layout, mode, &mut Vec::new());
}

/// [`normalize_window`] with its per-column statistics in `scratch`, so that a loop calling it
/// allocates nothing after the first call.
///
/// The passes run along rows, every column its own running sum (the sums run over time in the
/// same order as a column at a time would, so the result is the same): a column at a time is a
/// chain of dependent additions, ten times slower on a 150-step window.
pub fn normalize_window_with(
    window: &mut [f32],
    history: usize,
    layout: &InputLayout,
    mode: WindowNorm,
    scratch: &mut Vec<f64>,
) {
    let w = layout.width;
    if mode == WindowNorm::None || history == 0 || w == 0 {
        return;
    }
    let denom = (history.max(2) - 1) as f64;
    scratch.clear();
    scratch.resize(3 * w, 0.0);
    let (means, rest) = scratch.split_at_mut(w);
    let (sq, inv) = rest.split_at_mut(w);
    let rows = || window.chunks_exact(w).take(history);
    for row in rows() {
        for (m, &x) in means.iter_mut().zip(row) {
            *m += f64::from(x);
        }
    }
    means.iter_mut().for_each(|m| *m /= history as f64);
    for row in rows() {
        for ((s, &x), &m) in sq.iter_mut().zip(row).zip(&*means) {
            let d = f64::from(x) - m;
            *s += d * d;
        }
    }
    // Columns outside every group stay as they are (NaN marks them).
    inv.fill(f64::NAN);
    let recip = |var: f64| {
        let s = (var / denom).sqrt();
        if s > 0.0 && s.is_finite() {
            1.0 / s
        } else {
            0.0
        }
    };
    for (start, size, kind) in layout.groups() {
        let joint_like = kind == ChannelKind::JointScalar || mode == WindowNorm::PerChannel;
        let cols = start..start + size;
        if joint_like {
            for c in cols {
                inv[c] = recip(sq[c]);
            }
        } else {
            let shared = recip(sq[cols.clone()].iter().sum::<f64>());
            inv[cols].fill(shared);
        }
    }
    for (m, k) in means.iter_mut().zip(&*inv) {
        if k.is_nan() {
            // Outside every group: `(x - 0) * 1` leaves the value as it is.
            *m = 0.0;
        }
    }
    inv.iter_mut().filter(|k| k.is_nan()).for_each(|k| *k = 1.0);
    // A select, not branches, so that the pass vectorises; `k == 0` (a constant or non-finite
    // column) gives 0 even where `x - m` is not finite.
    for row in window.chunks_exact_mut(w).take(history) {
        for ((x, &m), &k) in row.iter_mut().zip(&*means).zip(&*inv) {
            let v = ((f64::from(*x) - m) * k) as f32;
            *x = if k == 0.0 { 0.0 } else { v };
        }
    }
}
