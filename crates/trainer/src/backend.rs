//! Choosing the compute backend from `--backend`.

use anyhow::Result;
use burn::tensor::Device;

/// The device of a backend name (`ndarray`, the default, or `flex`).
pub fn device(name: &str) -> Result<Device> {
    Ok(mshgnn_model::backend::device(name)?)
}
