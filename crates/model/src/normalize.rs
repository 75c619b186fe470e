//! Per-window normalisation that commutes with the group (DESIGN.md).
//!
//! Each channel loses its window mean (always commutes). Joint scalars are divided by their own
//! Bessel-corrected std; each 3-vector by one factor shared by its three components, the
//! Bessel-corrected RMS of its centred norm, so any orthogonal `R_g` commutes with it. The paper's
//! per-channel form divides every column by its own std, which commutes only with diagonal `R_g`.
//! Constant channels (std 0) become 0, as the reference turns NaN into 0.

use crate::channels::ChannelKind;
use crate::encoder::InputLayout;
use crate::spec::WindowNorm;

/// Normalises a window `[history, width]` in place.
pub fn normalize_window(
    window: &mut [f32],
    history: usize,
    layout: &InputLayout,
    mode: WindowNorm,
) {
    if mode == WindowNorm::None || history == 0 {
        return;
    }
    let w = layout.width;
    let denom = (history.max(2) - 1) as f64;
    for (start, size, kind) in layout.groups() {
        let joint_like = kind == ChannelKind::JointScalar || mode == WindowNorm::PerChannel;
        let mut means = [0.0f64; 3];
        for t in 0..history {
            for (c, m) in means.iter_mut().enumerate().take(size) {
                *m += f64::from(window[t * w + start + c]);
            }
        }
        means.iter_mut().for_each(|m| *m /= history as f64);
        let mut sq = [0.0f64; 3];
        for t in 0..history {
            for c in 0..size {
                let d = f64::from(window[t * w + start + c]) - means[c];
                sq[c] += d * d;
            }
        }
        let scales: [f64; 3] = if joint_like {
            sq.map(|s| (s / denom).sqrt())
        } else {
            let shared = (sq.iter().take(size).sum::<f64>() / denom).sqrt();
            [shared; 3]
        };
        for t in 0..history {
            for c in 0..size {
                let x = &mut window[t * w + start + c];
                let s = scales[c];
                *x = if s > 0.0 && s.is_finite() {
                    ((f64::from(*x) - means[c]) / s) as f32
                } else {
                    0.0
                };
            }
        }
    }
}
