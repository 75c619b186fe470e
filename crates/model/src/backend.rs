//! Compute backends by name.
//!
//! Burn 0.22 picks the backend at run time from the [`Device`]. With both CPU backends compiled
//! in, `Device::default()` would pick Flex (Burn's order of preference), so nothing here relies on
//! it: NdArray is this project's default (DESIGN.md) and every caller names its backend.
//!
//! - `ndarray`: Burn's NdArray backend (matrixmultiply GEMMs, one thread);
//! - `flex`: Burn's Flex backend (the `gemm` crate, rayon threads, SIMD element-wise ops).

use crate::error::ModelError;
use burn::tensor::Device;

/// The backend names [`device`] accepts, the default first.
pub const BACKENDS: [&str; 2] = ["ndarray", "flex"];

/// The NdArray CPU device, this project's default.
pub fn ndarray() -> Device {
    // Burn marks burn-ndarray deprecated in favour of Flex; it stays our default because it is
    // what the project was asked to run on, and Flex is one flag away.
    #[allow(deprecated)]
    Device::ndarray()
}

/// The Flex CPU device.
pub fn flex() -> Device {
    Device::flex()
}

/// The device of a backend name from [`BACKENDS`].
///
/// # Errors
///
/// [`ModelError::UnknownBackend`] for any other name.
pub fn device(name: &str) -> Result<Device, ModelError> {
    match name {
        "ndarray" => Ok(ndarray()),
        "flex" => Ok(flex()),
        other => Err(ModelError::UnknownBackend {
            name: other.to_string(),
            available: BACKENDS.join(", "),
        }),
    }
}
