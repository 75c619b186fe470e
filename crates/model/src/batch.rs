//! From physical windows to the network's per-node-type input tensors.

use crate::encoder::InputEncoder;
use crate::normalize::normalize_window;
use burn::tensor::{Device, Tensor, TensorData};

/// Normalises (per window, as the encoder's spec says) and encodes a batch of windows
/// `[history, width]` each, into `[batch, n_t, in_width_t]` tensors.
pub fn encode_batch(encoder: &InputEncoder, windows: &[&[f32]], device: &Device) -> [Tensor<3>; 3] {
    let mut out: [Vec<f32>; 3] = Default::default();
    let widths = encoder.in_widths();
    for (o, w) in out.iter_mut().zip(widths) {
        o.reserve(windows.len() * w * 4);
    }
    let mut buffer = Vec::new();
    for w in windows {
        buffer.clear();
        buffer.extend_from_slice(w);
        normalize_window(
            &mut buffer,
            encoder.history,
            &encoder.layout,
            encoder.window_norm,
        );
        encoder.encode_into(&buffer, &mut out);
    }
    let batch = windows.len();
    let mut i = 0;
    out.map(|data| {
        let t = i;
        i += 1;
        let n = encoder.types[t].nodes;
        let shape = [batch, n, widths[t]];
        Tensor::<3>::from_data(TensorData::new(data, shape), device)
    })
}
