//! Writing a [`Recording`] as a robot log in the layout of `/work/sim-topics.md`: a ROS 1 bag
//! ([`write_bag`]), an MCAP file ([`write_mcap`]) or one CSV table ([`write_csv`]), for ANY robot
//! (joints and feet are named as the robot names them, in robot order; nothing is mapped to a
//! real data set's table, unlike the `.mat` writer). [`OutputFormat::from_path`] picks the writer
//! from a file's extension and [`write_output`] writes it.
//!
//! One message per topic per sample, every one stamped (header and log time) at
//! `round(time[k] * 1e9)` ns, written in the order `/joint_states`, `/imu`,
//! `/foot_force/<FOOT>` (robot foot order), `/foot_contact`:
//!
//! - `/joint_states` `sensor_msgs/JointState`: frame `""`, the joint names, `position` = q,
//!   `velocity` = dq, `effort` = tau_est;
//! - `/imu` `sensor_msgs/Imu`: frame `"base"`, `orientation` = base_quat (x, y, z, w; base to
//!   world), `angular_velocity` = imu_omega, `linear_acceleration` = imu_acc (base frame), every
//!   covariance 0;
//! - `/foot_force/<FOOT>` `geometry_msgs/WrenchStamped`: frame `"world"`, `force` = the foot's
//!   ground force (world frame, N), `torque` = 0;
//! - `/foot_contact` `mshgnn_msgs/FootContact`: the foot names and one bool per foot.
//!
//! Each header's `seq` is the sample index. Messages are encoded with
//! [`mshgnn_data::msg::encode`] from the parsed definition texts of [`definitions`], so the bytes
//! are exactly what the decoder reads. No file holds a wall-clock time: the same recording gives
//! the same bytes.

pub mod definitions;

mod bag;
mod csv;
mod mcap;

pub use bag::write_bag;
pub use csv::{csv_bytes, write_csv};
pub use mcap::{write_mcap, write_mcap_with};

use crate::error::SimError;
use crate::record::{write_recording, Recording};
use mshgnn_data::logs::{BagCompression, McapCompression};
use mshgnn_data::msg::{encode, MessageEncoding, Schema, SchemaEncoding, Value};
use mshgnn_morphology::Robot;
use std::path::Path;

/// The joint states topic.
pub const JOINT_STATES_TOPIC: &str = "/joint_states";
/// The IMU topic.
pub const IMU_TOPIC: &str = "/imu";
/// The prefix of each foot's ground force topic (`/foot_force/<FOOT>`).
pub const FOOT_FORCE_PREFIX: &str = "/foot_force/";
/// The contact flags topic.
pub const FOOT_CONTACT_TOPIC: &str = "/foot_contact";

/// What an output file is written as, picked by its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputFormat {
    /// `.mat`: the real data sets' table ([`write_recording`]); only robots whose joints and
    /// feet match that table.
    Mat,
    /// `.bag`: a ROS 1 bag, LZ4 chunks.
    Bag,
    /// `.mcap`: an MCAP file, `ros1msg` schemas, `ros1` messages, zstd chunks.
    Mcap,
    /// `.csv`: one table, a row per sample.
    Csv,
}

/// Every output format with its extension.
pub const OUTPUT_FORMATS: [(&str, OutputFormat); 4] = [
    ("mat", OutputFormat::Mat),
    ("bag", OutputFormat::Bag),
    ("mcap", OutputFormat::Mcap),
    ("csv", OutputFormat::Csv),
];

impl OutputFormat {
    /// The format a file's extension (any case) names.
    ///
    /// # Errors
    /// [`SimError::UnknownOutput`] naming the extensions there are.
    pub fn from_path(path: &Path) -> Result<Self, SimError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().into_owned())
            .unwrap_or_default();
        OUTPUT_FORMATS
            .iter()
            .find(|(e, _)| e.eq_ignore_ascii_case(&ext))
            .map(|&(_, f)| f)
            .ok_or_else(|| SimError::UnknownOutput {
                path: path.to_path_buf(),
                found: ext,
                known: OUTPUT_FORMATS
                    .iter()
                    .map(|(e, _)| format!(".{e}"))
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// Its extension, without the dot.
    pub fn extension(self) -> &'static str {
        OUTPUT_FORMATS
            .iter()
            .find(|(_, f)| *f == self)
            .map_or("", |(e, _)| e)
    }

    /// Checks, before a run, that this format can hold `robot`'s recording: the `.mat` layout
    /// must find every joint and foot of its table in the robot; the logs hold any robot.
    ///
    /// # Errors
    /// [`SimError::Data`] naming the joint or foot the `.mat` table lacks.
    pub fn check_robot(self, robot: &Robot) -> Result<(), SimError> {
        if self == Self::Mat {
            crate::record::layout_for(robot).column_map(robot)?;
        }
        Ok(())
    }
}

/// Writes `rec` to `path` in the format its extension picks (bags LZ4, MCAP zstd), atomically,
/// ROS 1 messages in the logs; see [`write_output_with`] for ROS 2 CDR messages in an MCAP file.
///
/// # Errors
/// [`SimError::UnknownOutput`] for an extension that picks no writer; the writer's errors.
pub fn write_output(path: &Path, rec: &Recording, robot: &Robot) -> Result<OutputFormat, SimError> {
    let format = OutputFormat::from_path(path)?;
    match format {
        OutputFormat::Mat => write_recording(path, rec, robot)?,
        OutputFormat::Bag => write_bag(path, rec, robot, BagCompression::Lz4)?,
        OutputFormat::Mcap => write_mcap(path, rec, robot, McapCompression::Zstd)?,
        OutputFormat::Csv => write_csv(path, rec, robot)?,
    }
    Ok(format)
}

/// As [`write_output`], with a log's messages in `encoding`: [`MessageEncoding::Cdr`] writes an
/// MCAP file of ROS 2 messages (`ros2msg` schemas, `cdr` messages; MCAP's ROS 2 profile), the
/// layout rosbag2 records.
///
/// # Errors
/// [`SimError::EncodingFormat`] for CDR into anything but `.mcap`; as [`write_output`].
pub fn write_output_with(
    path: &Path,
    rec: &Recording,
    robot: &Robot,
    encoding: MessageEncoding,
) -> Result<OutputFormat, SimError> {
    let format = OutputFormat::from_path(path)?;
    match (format, encoding) {
        (_, MessageEncoding::Ros1) => write_output(path, rec, robot),
        (OutputFormat::Mcap, MessageEncoding::Cdr) => {
            write_mcap_with(path, rec, robot, McapCompression::Zstd, encoding)?;
            Ok(format)
        }
        (other, MessageEncoding::Cdr) => Err(SimError::EncodingFormat {
            path: path.to_path_buf(),
            format: other.extension(),
        }),
    }
}

/// A sample's time as a log time: `round(t * 1e9)` ns (negative times clamp to 0).
pub fn stamp_ns(t: f64) -> u64 {
    (t * 1e9).round().max(0.0) as u64
}

/// One topic of the log: its name, message type, definition text, parsed schema and MD5 sum.
#[derive(Debug, Clone)]
pub struct LogTopic {
    /// The topic, e.g. `/foot_force/FL_foot`.
    pub topic: String,
    /// The message type, e.g. `geometry_msgs/WrenchStamped` (`geometry_msgs/msg/WrenchStamped`
    /// in a ROS 2 layout).
    pub type_name: String,
    /// The full ROS 1 `message_definition` ([`definitions::definition`]), or the ROS 2 text
    /// ([`definitions::definition_ros2`]).
    pub definition: String,
    /// The definition parsed.
    pub schema: Schema,
    /// The type's ROS 1 MD5 sum ([`definitions::md5sum`]).
    pub md5sum: String,
}

/// The topics of a robot's log and the names its messages carry.
#[derive(Debug, Clone)]
pub struct LogLayout {
    encoding: MessageEncoding,
    topics: Vec<LogTopic>,
    joints: Vec<String>,
    feet: Vec<String>,
}

impl LogLayout {
    /// The topics for `robot`'s recording `rec`, after checking that every array of `rec` holds
    /// `len()` rows of the robot's joints and feet.
    ///
    /// # Errors
    /// [`SimError::RecordingShape`] for an array of the wrong length; [`SimError::Message`] if a
    /// definition does not parse (a bug of [`definitions`]).
    pub fn new(rec: &Recording, robot: &Robot) -> Result<Self, SimError> {
        Self::with_encoding(rec, robot, MessageEncoding::Ros1)
    }

    /// As [`Self::new`], with messages in `encoding`: ROS 1 types and definitions for
    /// [`MessageEncoding::Ros1`], their ROS 2 forms (`ros2msg`, no header `seq`) for
    /// [`MessageEncoding::Cdr`].
    ///
    /// # Errors
    /// As [`Self::new`].
    pub fn with_encoding(
        rec: &Recording,
        robot: &Robot,
        encoding: MessageEncoding,
    ) -> Result<Self, SimError> {
        let joints: Vec<String> = robot
            .tree
            .joint_names()
            .into_iter()
            .map(String::from)
            .collect();
        let feet: Vec<String> = robot
            .tree
            .foot_names()
            .into_iter()
            .map(String::from)
            .collect();
        check_shapes(rec, joints.len(), feet.len())?;
        let topic = |topic: String, ros1_type: &'static str| -> Result<LogTopic, SimError> {
            let (type_name, definition, schema_encoding) = match encoding {
                MessageEncoding::Ros1 => (
                    ros1_type.to_string(),
                    definitions::definition(ros1_type),
                    SchemaEncoding::Ros1Msg,
                ),
                MessageEncoding::Cdr => (
                    definitions::ros2_type_name(ros1_type),
                    definitions::definition_ros2(ros1_type),
                    SchemaEncoding::Ros2Msg,
                ),
            };
            let definition = definition.unwrap_or_default();
            let schema =
                Schema::parse(&type_name, &definition, schema_encoding).map_err(|source| {
                    SimError::Message {
                        topic: type_name.clone(),
                        source: Box::new(source),
                    }
                })?;
            let md5sum = definitions::md5sum(&schema);
            Ok(LogTopic {
                topic,
                type_name,
                definition,
                schema,
                md5sum,
            })
        };
        let mut topics = vec![
            topic(JOINT_STATES_TOPIC.into(), definitions::JOINT_STATE)?,
            topic(IMU_TOPIC.into(), definitions::IMU)?,
        ];
        for foot in &feet {
            topics.push(topic(
                format!("{FOOT_FORCE_PREFIX}{foot}"),
                definitions::WRENCH_STAMPED,
            )?);
        }
        topics.push(topic(FOOT_CONTACT_TOPIC.into(), definitions::FOOT_CONTACT)?);
        Ok(Self {
            encoding,
            topics,
            joints,
            feet,
        })
    }

    /// The topics, in the order each sample's messages are written.
    pub fn topics(&self) -> &[LogTopic] {
        &self.topics
    }

    /// The messages of sample `k`, one per topic in [`Self::topics`] order.
    pub fn sample(&self, rec: &Recording, k: usize) -> Vec<Value> {
        let (nj, nf) = (self.joints.len(), self.feet.len());
        let ns = stamp_ns(rec.time[k]);
        let ros1 = self.encoding == MessageEncoding::Ros1;
        let header = |frame: &str| {
            let mut fields = Vec::with_capacity(3);
            if ros1 {
                fields.push(("seq".into(), Value::U64(k as u64)));
            }
            fields.push((
                "stamp".into(),
                Value::Time {
                    sec: (ns / 1_000_000_000) as i64,
                    nsec: (ns % 1_000_000_000) as u32,
                },
            ));
            fields.push(("frame_id".into(), Value::String(frame.into())));
            Value::Struct(fields)
        };
        let floats = |xs: &[f64]| Value::Array(xs.iter().map(|&x| Value::F64(x)).collect());
        let names = |xs: &[String]| Value::Array(xs.iter().cloned().map(Value::String).collect());
        let xyz = |v: &[f64]| {
            Value::Struct(vec![
                ("x".into(), Value::F64(v[0])),
                ("y".into(), Value::F64(v[1])),
                ("z".into(), Value::F64(v[2])),
            ])
        };
        let zeros9 = || floats(&[0.0; 9]);
        let mut out = Vec::with_capacity(self.topics.len());
        out.push(Value::Struct(vec![
            ("header".into(), header("")),
            ("name".into(), names(&self.joints)),
            ("position".into(), floats(&rec.q[k * nj..(k + 1) * nj])),
            ("velocity".into(), floats(&rec.dq[k * nj..(k + 1) * nj])),
            ("effort".into(), floats(&rec.tau_est[k * nj..(k + 1) * nj])),
        ]));
        let o = &rec.base_quat[4 * k..4 * k + 4];
        out.push(Value::Struct(vec![
            ("header".into(), header("base")),
            (
                "orientation".into(),
                Value::Struct(vec![
                    ("x".into(), Value::F64(o[0])),
                    ("y".into(), Value::F64(o[1])),
                    ("z".into(), Value::F64(o[2])),
                    ("w".into(), Value::F64(o[3])),
                ]),
            ),
            ("orientation_covariance".into(), zeros9()),
            (
                "angular_velocity".into(),
                xyz(&rec.imu_omega[3 * k..3 * k + 3]),
            ),
            ("angular_velocity_covariance".into(), zeros9()),
            (
                "linear_acceleration".into(),
                xyz(&rec.imu_acc[3 * k..3 * k + 3]),
            ),
            ("linear_acceleration_covariance".into(), zeros9()),
        ]));
        for f in 0..nf {
            let at = 3 * (k * nf + f);
            out.push(Value::Struct(vec![
                ("header".into(), header("world")),
                (
                    "wrench".into(),
                    Value::Struct(vec![
                        ("force".into(), xyz(&rec.force[at..at + 3])),
                        ("torque".into(), xyz(&[0.0; 3])),
                    ]),
                ),
            ]));
        }
        out.push(Value::Struct(vec![
            ("header".into(), header("")),
            ("name".into(), names(&self.feet)),
            (
                "contact".into(),
                Value::Array(
                    rec.contacts[k * nf..(k + 1) * nf]
                        .iter()
                        .map(|&c| Value::Bool(c > 0.5))
                        .collect(),
                ),
            ),
        ]));
        out
    }

    /// The encoding its messages are built for.
    pub fn encoding(&self) -> MessageEncoding {
        self.encoding
    }

    /// Sample `k`'s messages encoded in `encoding`, one per topic in [`Self::topics`] order.
    ///
    /// # Errors
    /// [`SimError::Message`] naming the topic whose value does not fit its definition.
    pub fn encoded(
        &self,
        rec: &Recording,
        k: usize,
        encoding: MessageEncoding,
    ) -> Result<Vec<Vec<u8>>, SimError> {
        self.sample(rec, k)
            .iter()
            .zip(&self.topics)
            .map(|(v, t)| {
                encode(&t.schema, encoding, v).map_err(|source| SimError::Message {
                    topic: t.topic.clone(),
                    source: Box::new(source),
                })
            })
            .collect()
    }

    /// The joint names (robot order).
    pub fn joints(&self) -> &[String] {
        &self.joints
    }

    /// The foot link names (robot order).
    pub fn feet(&self) -> &[String] {
        &self.feet
    }
}

/// Checks every array of `rec` against `rec.len()` rows of `nj` joints and `nf` feet.
pub(crate) fn check_shapes(rec: &Recording, nj: usize, nf: usize) -> Result<(), SimError> {
    let n = rec.len();
    let arrays: [(&'static str, usize, usize); 8] = [
        ("imu_acc", rec.imu_acc.len(), 3 * n),
        ("imu_omega", rec.imu_omega.len(), 3 * n),
        ("q", rec.q.len(), nj * n),
        ("dq", rec.dq.len(), nj * n),
        ("tau_est", rec.tau_est.len(), nj * n),
        ("contacts", rec.contacts.len(), nf * n),
        ("force", rec.force.len(), 3 * nf * n),
        ("base_quat", rec.base_quat.len(), 4 * n),
    ];
    for (array, len, expected) in arrays {
        if len != expected {
            return Err(SimError::RecordingShape {
                array,
                len,
                expected,
            });
        }
    }
    Ok(())
}
