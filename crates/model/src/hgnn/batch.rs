//! From physical windows to the network's per-node-type input tensors.
//!
//! Encoding is split in two so that a trainer can prepare the next batch on another thread while
//! the current one trains: [`encode_host`] (normalise and encode, plain vectors, no device) and
//! [`HostBatch::into_tensors`] (the device tensors).

use crate::hgnn::encoder::InputEncoder;
use crate::hgnn::normalize::normalize_window_with;
use burn::tensor::{Device, Tensor, TensorData};

/// A batch of encoded inputs on the host: per node type `[batch, n_t, in_width_t]` row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct HostBatch {
    /// Values per node type ([`mshgnn_graph::NodeType::index`] order).
    pub data: [Vec<f32>; 3],
    /// Shape per node type.
    pub shapes: [[usize; 3]; 3],
}

impl HostBatch {
    /// The network's input tensors on `device`.
    pub fn into_tensors(self, device: &Device) -> [Tensor<3>; 3] {
        let [a, b, c] = self.data;
        let [sa, sb, sc] = self.shapes;
        [(a, sa), (b, sb), (c, sc)]
            .map(|(data, shape)| Tensor::<3>::from_data(TensorData::new(data, shape), device))
    }
}

/// Normalises (per window, as the encoder's spec says) and encodes a batch of windows
/// `[history, width]` each, on the host.
pub fn encode_host(encoder: &InputEncoder, windows: &[&[f32]]) -> HostBatch {
    let mut data: [Vec<f32>; 3] = Default::default();
    let widths = encoder.in_widths();
    for ((o, w), t) in data.iter_mut().zip(widths).zip(&encoder.types) {
        o.reserve(windows.len() * w * t.nodes);
    }
    let (mut buffer, mut columns, mut stats) = (Vec::new(), Vec::new(), Vec::new());
    for w in windows {
        buffer.clear();
        buffer.extend_from_slice(w);
        normalize_window_with(
            &mut buffer,
            encoder.history,
            &encoder.layout,
            encoder.window_norm,
            &mut stats,
        );
        encoder.encode_into(&buffer, &mut columns, &mut data);
    }
    let batch = windows.len();
    let shapes = [0, 1, 2].map(|t| [batch, encoder.types[t].nodes, widths[t]]);
    HostBatch { data, shapes }
}

/// A batch of normalised windows on the host, `[batch, history, width]` row-major: what the
/// baselines read.
#[derive(Debug, Clone, PartialEq)]
pub struct HostWindows {
    /// The values.
    pub data: Vec<f32>,
    /// `[batch, history, width]`.
    pub shape: [usize; 3],
}

impl HostWindows {
    /// The `[batch, history, width]` tensor on `device`.
    pub fn into_tensor(self, device: &Device) -> Tensor<3> {
        Tensor::<3>::from_data(TensorData::new(self.data, self.shape), device)
    }
}

/// Normalises a batch of windows `[history, width]` each, per window as the encoder's spec
/// says (the same normalisation [`encode_host`] applies before encoding), on the host.
pub fn normalize_host(encoder: &InputEncoder, windows: &[&[f32]]) -> HostWindows {
    let (history, width) = (encoder.history, encoder.layout.width);
    let mut data = Vec::with_capacity(windows.len() * history * width);
    let mut stats = Vec::new();
    for w in windows {
        let start = data.len();
        data.extend_from_slice(w);
        normalize_window_with(
            &mut data[start..],
            history,
            &encoder.layout,
            encoder.window_norm,
            &mut stats,
        );
    }
    HostWindows {
        data,
        shape: [windows.len(), history, width],
    }
}

/// [`encode_host`] then [`HostBatch::into_tensors`]: `[batch, n_t, in_width_t]` tensors.
pub fn encode_batch(encoder: &InputEncoder, windows: &[&[f32]], device: &Device) -> [Tensor<3>; 3] {
    encode_host(encoder, windows).into_tensors(device)
}
