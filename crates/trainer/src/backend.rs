//! Choosing the compute backend from `--backend`.

use anyhow::{bail, Result};
use burn::tensor::Device;

/// The device of a backend name. NdArray is the default CPU backend.
pub fn device(name: &str) -> Result<Device> {
    match name {
        "ndarray" => Ok(Device::default()),
        other => bail!("backend \"{other}\" is not built into this binary (available: ndarray)"),
    }
}
