//! The data layer: raw readers (MATLAB `.mat` sequences of the Mini-Cheetah contact and A1 GRF
//! sets), the generated Solo momentum set, and the preprocessed store the training code reads.
//!
//! - [`formats`]: the one table per raw format (arrays -> channels, data legs -> robot names);
//! - [`mat`] / [`mat_writer`]: reading (via the `matfile` crate) and writing Level 5 `.mat` files;
//! - [`convert`]: table-driven conversion of a `.mat` file into a store sequence;
//! - [`solo`]: the Solo centroidal momentum set (FACTS.md);
//! - [`store`]: `manifest.json` + one `.npz` per sequence, written atomically, loaded with checks.

pub mod convert;
pub mod error;
pub mod formats;
mod fsutil;
pub mod mat;
pub mod mat_writer;
pub mod solo;
pub mod store;

pub use convert::{expand_inputs, MatConverter, ReadOptions};
pub use error::DataError;
pub use formats::{Format, TargetKind};
pub use mat_writer::{mat_bytes, write_mat, MatArray, MatData};
pub use solo::{ensure_solo_store, generate_solo, SoloSamples};
pub use store::{load_store, write_store, Manifest, Sequence, StoreHeader};
