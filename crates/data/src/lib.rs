//! The data of the MS-HGNN experiments (Xie et al., L4DC 2025): the raw readers of the Mini-Cheetah
//! contact and A1 ground-reaction-force sets (MATLAB `.mat` sequences), the Solo centroidal momentum
//! set generated from the robot description, and the preprocessed store the trainer reads.
//!
//! It is a library of its own so that everything that reads or writes these files (the trainer, the
//! simulator, a user's own script) shares one table per format and one store layout, without the
//! network, the training loop or the command line: it speaks of files, arrays, channels and
//! sequences, and every error is a [`DataError`] naming the file and array it is about.
//!
//! - [`formats`]: the one table per raw format (arrays -> channels, data legs -> robot names);
//! - [`mat`] / [`mat_writer`]: reading and writing Level 5 `.mat` files (the project's own reader and writer);
//! - [`convert`]: table-driven conversion of a `.mat` file into a store sequence;
//! - [`solo`]: the Solo centroidal momentum set, generated from the robot description;
//! - [`import`]: a robot's own logs (bags, MCAP, CSV) into a store, through a mapping file;
//! - [`logs`]: ROS 1 bags and MCAP files, read (and written) message by message;
//! - [`msg`]: ROS message schemas and the decoders they drive;
//! - [`store`]: `manifest.json` + one `.npz` per sequence, written atomically, loaded with checks;
//! - [`fsutil`]: atomic file writes (a temporary name in the same folder, then a rename) and the
//!   one guarded way user files are read (regular files only, with a size limit).

pub mod convert;
pub mod error;
pub mod formats;
pub mod fsutil;
pub mod import;
pub mod logs;
pub mod mat;
pub mod mat_writer;
pub mod msg;
pub mod solo;
pub mod store;

pub use convert::{expand_inputs, MatConverter, ReadOptions};
pub use error::DataError;
pub use formats::{Format, TargetKind};
pub use fsutil::write_atomic;
pub use mat_writer::{mat_bytes, write_mat, MatArray, MatData};
pub use solo::{check_solo_store, generate_solo, write_solo_store, Progress, SoloSamples};
pub use store::{load_store, write_store, Manifest, Sequence, StoreHeader};
