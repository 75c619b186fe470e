//! The names, inside a run folder, of the files a checkpoint is made of, and the size limit
//! every one of them is read under.

/// The largest file a run folder holds: weights of the largest network the settings' limits
/// allow are far below it, and a larger file (or a device such as `/dev/zero`) is refused before
/// it is read into memory.
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// The resolved experiment (its `[model]` table is the [`ModelSpec`](crate::ModelSpec)).
pub const CONFIG: &str = "config.toml";
/// Best weights by validation loss (what a run folder given alone means).
pub const BEST: &str = "best.bpk";
/// Data standardisation.
pub const STANDARDIZATION: &str = "standardization.json";
/// The folder of the robot's copy.
pub const ROBOT_DIR: &str = "robot";
/// The copied symmetry file, inside [`ROBOT_DIR`].
pub const ROBOT_SYMMETRY: &str = "symmetry.toml";
/// The copied URDF, inside [`ROBOT_DIR`] (the copied symmetry file names it).
pub const ROBOT_URDF: &str = "robot.urdf";
/// The run's manifest ([`RunManifest`](super::RunManifest)): the committed epoch and the
/// checksum of every file of it.
pub const MANIFEST: &str = "manifest.json";
/// The robot copy's symmetry file, relative to the run folder.
pub const ROBOT_SYMMETRY_PATH: &str = "robot/symmetry.toml";
/// The robot copy's URDF, relative to the run folder.
pub const ROBOT_URDF_PATH: &str = "robot/robot.urdf";
