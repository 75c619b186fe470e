//! Compute backends by name.
//!
//! Burn 0.22 picks the backend at run time from the [`Device`]. With both CPU backends compiled
//! in, `Device::default()` would pick Flex (Burn's order of preference), so nothing here relies on
//! it: NdArray is this project's default (docs/architecture.md) and every caller names its backend.
//!
//! - `ndarray`: Burn's NdArray backend (matrixmultiply GEMMs, one thread);
//! - `flex`: Burn's Flex backend (the `gemm` crate, rayon threads, SIMD element-wise ops).

use crate::error::ModelError;
use burn::tensor::Device;

/// A CPU backend of Burn, by name (`ndarray`, `flex`).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Backend {
    /// Burn's NdArray backend (matrixmultiply GEMMs, one thread): this project's default.
    #[default]
    NdArray,
    /// Burn's Flex backend (the `gemm` crate, rayon threads, SIMD element-wise ops).
    Flex,
}

impl Backend {
    /// Every backend, the default first.
    pub const ALL: [Backend; 2] = [Backend::NdArray, Backend::Flex];

    /// The name the command line and run files use.
    pub const fn name(self) -> &'static str {
        match self {
            Backend::NdArray => "ndarray",
            Backend::Flex => "flex",
        }
    }

    /// The backend's CPU device.
    pub fn device(self) -> Device {
        match self {
            Backend::NdArray => ndarray(),
            Backend::Flex => flex(),
        }
    }
}

impl std::fmt::Display for Backend {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Backend {
    type Err = ModelError;

    /// # Errors
    ///
    /// [`ModelError::UnknownBackend`] for a name not in [`BACKENDS`].
    fn from_str(name: &str) -> Result<Self, ModelError> {
        Backend::ALL
            .into_iter()
            .find(|b| b.name() == name)
            .ok_or_else(|| ModelError::UnknownBackend {
                name: name.to_string(),
                available: BACKENDS.join(", "),
            })
    }
}

/// The backend names [`Backend`] parses, the default first.
pub const BACKENDS: [&str; 2] = [Backend::NdArray.name(), Backend::Flex.name()];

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
    Ok(name.parse::<Backend>()?.device())
}
