//! The simulator's error type: every variant names the option, gait, terrain, joint or step it is
//! about, in the library's own words (field names, not command-line flags).

use mshgnn_data::logs::LogError;
use mshgnn_data::msg::MsgError;
use mshgnn_data::DataError;
use mshgnn_morphology::MorphologyError;
use std::path::PathBuf;
use thiserror::Error;

/// Everything that can go wrong while setting up, running or writing a simulation.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SimError {
    /// A numeric field of [`SimOptions`](crate::SimOptions) is out of range.
    #[error("{field} = {value}: {reason}")]
    InvalidOption {
        /// The field's name, e.g. `seconds`.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be, e.g. `must be positive`.
        reason: &'static str,
    },
    /// A gait name that is not one of [`GAITS`](crate::GAITS).
    #[error("unknown gait {name} (gaits: {known})")]
    UnknownGait {
        /// The name given.
        name: String,
        /// The known names, comma-separated.
        known: String,
    },
    /// A terrain name that is not one of [`TERRAINS`](crate::TERRAINS).
    #[error("unknown terrain {name} (terrains: {known})")]
    UnknownTerrain {
        /// The name given.
        name: String,
        /// The known names, comma-separated.
        known: String,
    },
    /// The initial joint positions do not match the robot.
    #[error("initial posture has {values} joint values, the robot {joints} joints")]
    InitialPosture {
        /// Values given.
        values: usize,
        /// Joints of the robot.
        joints: usize,
    },
    /// A joint the simulator cannot build (it simulates revolute joints only).
    #[error("joint {joint}: only revolute joints are simulated")]
    UnsupportedJoint {
        /// The joint's name.
        joint: String,
    },
    /// rapier refused to build the multibody (a joint it would not insert, or an unexpected number
    /// of degrees of freedom).
    #[error("{part}: {problem}")]
    Multibody {
        /// What was being built, e.g. `joint FR_hip_joint` or `multibody`.
        part: String,
        /// What went wrong.
        problem: String,
    },
    /// The robot's kinematics failed (forward kinematics, centre of mass, foot kinematics).
    #[error("{what}")]
    Kinematics {
        /// The computation, e.g. `forward kinematics`.
        what: &'static str,
        /// The morphology crate's error.
        #[source]
        source: MorphologyError,
    },
    /// The robot does not fit the recording's `.mat` layout, or the recording could not be written.
    #[error(transparent)]
    Data(#[from] DataError),
    /// An output file whose extension picks no writer.
    #[error("{}: unknown output format {found:?} (the extension picks the writer: {known})", path.display())]
    UnknownOutput {
        /// The file asked for.
        path: PathBuf,
        /// Its extension (empty when it has none).
        found: String,
        /// The extensions there are, comma-separated.
        known: String,
    },
    /// ROS 2 CDR messages asked for in a format that does not hold them.
    #[error("{}: CDR (ROS 2) messages are written into .mcap files only, not .{format}", path.display())]
    EncodingFormat {
        /// The file asked for.
        path: PathBuf,
        /// Its format's extension.
        format: &'static str,
    },
    /// A robot log (bag, MCAP) could not be written.
    #[error(transparent)]
    Log(Box<LogError>),
    /// A message of the log could not be built or encoded (a message definition the decoder
    /// refuses, or a value that does not fit its field).
    #[error("{topic}: {source}")]
    Message {
        /// The topic, or the message type for a definition.
        topic: String,
        /// The message crate's error.
        #[source]
        source: Box<MsgError>,
    },
    /// A recording whose array does not hold `len()` rows of the robot's joints or feet.
    #[error(
        "recording array {array} holds {len} values, the robot's joints and feet need {expected}"
    )]
    RecordingShape {
        /// The array, e.g. `q`.
        array: &'static str,
        /// Its length.
        len: usize,
        /// The length the sample count and the robot give.
        expected: usize,
    },
}

impl SimError {
    /// A [`SimError::Kinematics`] for `what`.
    pub(crate) fn kinematics(what: &'static str) -> impl FnOnce(MorphologyError) -> Self {
        move |source| Self::Kinematics { what, source }
    }
}

impl From<LogError> for SimError {
    fn from(e: LogError) -> Self {
        Self::Log(Box::new(e))
    }
}
