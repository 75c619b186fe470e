//! The mapping file: a TOML document (`docs/importing.md` lists every key) that says, for one
//! robot and one task, where each store signal comes from in a log (a topic and a field path) or
//! in a CSV file (a column pattern), how it is aligned to the one clock, and how names, signs and
//! frames are fixed on the way. Unknown keys are refused, so a typo is an error, not a default.

use super::error::ImportError;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The largest mapping file read (they are a few KiB).
pub const MAX_MAPPING_BYTES: u64 = 1 << 20;

/// The task a store serves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Task {
    /// Per-foot contact state, 0/1 (the store format `umich-contact`).
    Contact,
    /// Per-foot 3-D ground reaction force in the base frame (the store format `quadsdk-grf`).
    Grf,
    /// Centroidal momentum `[linear(3), angular about the CoM(3)]` computed from the logged joint
    /// positions and velocities through the URDF, the base fixed at the identity (the store
    /// format `generated-com`, as the generated Solo set; the experiments' `task = "com"`).
    Momentum,
}

/// Where one input file's sequences end.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Split {
    /// One input file, one sequence; a clock tick with no sample within a signal's tolerance is
    /// an error.
    #[default]
    File,
    /// Also split where a signal's timestamps have a gap beyond `max_gap_s`.
    Gap,
}

/// Which time a message is placed at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Stamp {
    /// `header.stamp` where the message type has one, else the log time.
    #[default]
    Header,
    /// The time the message was logged (a bag record's time, an MCAP `log_time`).
    Log,
}

/// How a signal's samples are aligned to the clock.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Align {
    /// The latest sample at or before the tick (zero-order hold).
    Hold,
    /// The sample closest to the tick (the earlier one on a tie).
    Nearest,
    /// Linear interpolation between the samples either side of the tick.
    #[default]
    Linear,
}

/// The frame a force is logged in (REP 103: `base` is the robot's body frame, `world` the fixed
/// frame, both x forward / y left / z up).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Frame {
    /// The fixed world frame: rotated into the base frame with the logged orientation.
    World,
    /// The robot's base frame: stored as it is.
    Base,
}

/// The order a quaternion's components are logged in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum QuatOrder {
    /// x, y, z, w (`geometry_msgs/Quaternion`'s field order).
    #[default]
    Xyzw,
    /// w, x, y, z (Unitree's `IMU.quaternion`, Eigen's constructor).
    Wxyz,
}

/// A signal computed rather than read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Compute {
    /// Foot positions (`p`) or velocities (`v`) in the base frame from q and dq through the URDF.
    ForwardKinematics,
}

/// Where one signal comes from.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SignalSpec {
    /// The topic in a log; `{joint}` or `{foot}` in it makes one topic per joint or foot.
    pub topic: Option<String>,
    /// The field path in the topic's messages (`position`, `linear_acceleration`,
    /// `wrench.force`, `motorState[].q`); empty for the message itself.
    pub field: Option<String>,
    /// For an array of joints or feet: the field holding each element's name (JointState's
    /// `name`), matched to URDF names in every message.
    pub names: Option<String>,
    /// For an array of joints or feet without names: each element's name, in the log's order
    /// (`""` skips an element).
    pub elements: Option<Vec<String>>,
    /// The CSV column pattern (`q.{joint}`, `imu_acc.{axis}`, `field.position{i}`).
    pub column: Option<String>,
    /// The `.npz` array (`q`, `imu_acc`), or one per joint or foot (`force_{foot}`).
    pub array: Option<String>,
    /// A signal computed, not read (`p` and `v`: `"forward-kinematics"`).
    pub compute: Option<Compute>,
    /// How it is aligned to the clock (default `linear`).
    pub align: Option<Align>,
    /// The farthest a tick may be from the sample it uses, in seconds (default 0.05).
    pub tolerance_s: Option<f64>,
    /// The frame of a force (`force` only; required there).
    pub frame: Option<Frame>,
    /// The order of a quaternion's components (`orientation` only; default `xyzw`).
    pub order: Option<QuatOrder>,
    /// Contact from a foot force: in contact at or above this many newtons (`contact` only).
    pub threshold_n: Option<f64>,
    /// Contact from a foot force: ticks at or above the threshold before contact starts.
    pub on_n: Option<usize>,
    /// Contact from a foot force: ticks below the threshold before contact ends.
    pub off_n: Option<usize>,
    /// Contact from a foot force: which signal, `force` (its norm) or `foot_force` (default:
    /// `foot_force` where it is mapped, else `force`).
    pub source: Option<String>,
}

/// The signals a mapping may name.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Signals {
    /// Base linear acceleration (IMU, base frame), m/s^2.
    pub imu_acc: Option<SignalSpec>,
    /// Base angular velocity (IMU, base frame), rad/s.
    pub imu_omega: Option<SignalSpec>,
    /// Base orientation, base to world.
    pub orientation: Option<SignalSpec>,
    /// Joint positions, rad (or m).
    pub q: Option<SignalSpec>,
    /// Joint velocities.
    pub dq: Option<SignalSpec>,
    /// Joint torques (measured or estimated).
    pub tau: Option<SignalSpec>,
    /// Foot positions, base frame.
    pub p: Option<SignalSpec>,
    /// Foot velocities, base frame.
    pub v: Option<SignalSpec>,
    /// Per-foot 3-D ground force.
    pub force: Option<SignalSpec>,
    /// Per-foot scalar force (a foot sensor's reading), for threshold contacts.
    pub foot_force: Option<SignalSpec>,
    /// Per-foot contact, 0/1 (a boolean field, or from a foot force by threshold).
    pub contact: Option<SignalSpec>,
}

/// A joint's correction: the stored value is `sign * scale * logged + offset` (the offset for
/// positions only; velocities and torques take `sign * scale`).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointAdjust {
    /// `1` or `-1` (default 1).
    #[serde(default = "one")]
    pub sign: f64,
    /// A factor (default 1).
    #[serde(default = "one")]
    pub scale: f64,
    /// Added to positions (default 0).
    #[serde(default)]
    pub offset: f64,
}

fn one() -> f64 {
    1.0
}

/// CSV options.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CsvOptions {
    /// The time column (default `time` in seconds, or `%time` in nanoseconds as `rostopic echo
    /// -p` writes it, whichever the header has).
    pub time_column: Option<String>,
    /// The time column's unit, `s` or `ns` (default: `ns` for `%time`, else `s`).
    pub time_unit: Option<String>,
}

/// `.npz` options: where the times come from.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NpzOptions {
    /// The time array, one time per sample (default `time`, unless `rate_hz` is given).
    pub time_array: Option<String>,
    /// The time array's unit, `s` (default) or `ns`.
    pub time_unit: Option<String>,
    /// Instead of a time array: the samples are `1 / rate_hz` s apart, the first at 0.
    pub rate_hz: Option<f64>,
}

/// A mapping file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mapping {
    /// The robot: a folder name under `configs/robots/` or a path to a `symmetry.toml`.
    pub robot: String,
    /// The task the store serves.
    pub task: Task,
    /// The clock every signal is resampled onto, in Hz.
    pub rate_hz: f64,
    /// Sequence boundaries (default `file`).
    #[serde(default)]
    pub split: Split,
    /// With `split = "gap"`: a gap longer than this in any signal's timestamps ends a sequence.
    pub max_gap_s: Option<f64>,
    /// Which time a message is placed at (default `header`).
    #[serde(default)]
    pub stamp: Stamp,
    /// Log names (joints and feet) to URDF names.
    #[serde(default)]
    pub rename: BTreeMap<String, String>,
    /// Per URDF joint: sign, scale and offset.
    #[serde(default)]
    pub joints: BTreeMap<String, JointAdjust>,
    /// CSV options.
    #[serde(default)]
    pub csv: CsvOptions,
    /// `.npz` options.
    #[serde(default)]
    pub npz: NpzOptions,
    /// Where each signal comes from.
    pub signals: Signals,
    /// The file it was read from (for messages).
    #[serde(skip)]
    pub path: PathBuf,
    /// Whether the targets are read ([`Mapping::inputs_only`] turns it off).
    #[serde(skip, default = "yes")]
    pub labels: bool,
}

fn yes() -> bool {
    true
}

/// The default alignment tolerance, in seconds.
pub const DEFAULT_TOLERANCE_S: f64 = 0.05;

impl Mapping {
    /// Reads a mapping file.
    ///
    /// # Errors
    /// [`ImportError::Data`] when it cannot be read, [`ImportError::Mapping`] when it is not a
    /// valid mapping.
    pub fn load(path: &Path) -> Result<Mapping, ImportError> {
        let bytes = crate::fsutil::read_input_file(path, MAX_MAPPING_BYTES)?;
        let text = String::from_utf8(bytes).map_err(|_| ImportError::Mapping {
            path: path.to_path_buf(),
            problem: "not UTF-8 text".into(),
        })?;
        Mapping::parse(&text, path)
    }

    /// Parses a mapping from its text; `path` is used in messages.
    ///
    /// # Errors
    /// [`ImportError::Mapping`] naming the key that is wrong.
    pub fn parse(text: &str, path: &Path) -> Result<Mapping, ImportError> {
        let mut m: Mapping = toml::from_str(text).map_err(|e| ImportError::Mapping {
            path: path.to_path_buf(),
            problem: e.to_string().trim_end().to_string(),
        })?;
        m.path = path.to_path_buf();
        m.check()?;
        Ok(m)
    }

    fn err(&self, problem: impl Into<String>) -> ImportError {
        ImportError::Mapping {
            path: self.path.clone(),
            problem: problem.into(),
        }
    }

    /// The mapped signals by store name, in a fixed order.
    pub fn signals(&self) -> Vec<(&'static str, &SignalSpec)> {
        let s = &self.signals;
        [
            ("imu_acc", &s.imu_acc),
            ("imu_omega", &s.imu_omega),
            ("orientation", &s.orientation),
            ("q", &s.q),
            ("dq", &s.dq),
            ("tau", &s.tau),
            ("p", &s.p),
            ("v", &s.v),
            ("force", &s.force),
            ("foot_force", &s.foot_force),
            ("contact", &s.contact),
        ]
        .into_iter()
        .filter_map(|(n, s)| s.as_ref().map(|s| (n, s)))
        .collect()
    }

    /// The mapping without its labels: the inputs of a log that has no contact or force topic
    /// (what `mshgnn predict` reads), giving sequences with no target columns. With `task =
    /// "momentum"` the joint states stay (they are inputs); only the labels are not computed.
    pub fn inputs_only(mut self) -> Self {
        self.labels = false;
        self.signals.contact = None;
        self.signals.force = None;
        self.signals.foot_force = None;
        self
    }

    /// The signal of store name `name`, if mapped.
    pub fn signal(&self, name: &str) -> Option<&SignalSpec> {
        self.signals()
            .into_iter()
            .find(|(n, _)| *n == name)
            .map(|(_, s)| s)
    }

    /// Checks what can be checked without the robot or a file.
    fn check(&self) -> Result<(), ImportError> {
        if !(self.rate_hz.is_finite() && self.rate_hz > 0.0 && self.rate_hz <= 1e6) {
            return Err(self.err(format!(
                "rate_hz = {}: must be positive, at most 1e6",
                self.rate_hz
            )));
        }
        match (self.split, self.max_gap_s) {
            (Split::Gap, None) => {
                return Err(self.err("split = \"gap\" needs max_gap_s (seconds)"));
            }
            (Split::File, Some(_)) => {
                return Err(self.err(
                    "max_gap_s applies only with split = \"gap\" (with split = \"file\" a gap beyond a signal's tolerance_s is an error)",
                ));
            }
            (_, Some(g)) if !(g.is_finite() && g > 0.0) => {
                return Err(self.err(format!("max_gap_s = {g}: must be positive")));
            }
            _ => {}
        }
        for (j, a) in &self.joints {
            if a.sign != 1.0 && a.sign != -1.0 {
                return Err(self.err(format!("joints.{j}.sign = {}: must be 1 or -1", a.sign)));
            }
            if !a.scale.is_finite() || a.scale == 0.0 || !a.offset.is_finite() {
                return Err(self.err(format!(
                    "joints.{j}: scale must be finite and nonzero, offset finite"
                )));
            }
        }
        for (name, s) in self.signals() {
            self.check_signal(name, s)?;
        }
        let need = |name: &str, why: &str| -> Result<(), ImportError> {
            if self.signal(name).is_none() {
                return Err(self.err(format!("[signals.{name}] is missing: {why}")));
            }
            Ok(())
        };
        match self.task {
            Task::Contact => need("contact", "task = \"contact\" takes its targets from it")?,
            Task::Grf => {
                need("force", "task = \"grf\" takes its targets from it")?;
                need(
                    "orientation",
                    "task = \"grf\" rotates forces between the world and base frames with it",
                )?;
            }
            Task::Momentum => {
                let why = "task = \"momentum\" computes its labels (the centroidal momentum through the URDF) from the joint positions q and velocities dq";
                need("q", why)?;
                need("dq", why)?;
            }
        }
        for name in ["p", "v"] {
            if self.signal(name).is_some_and(|s| s.compute.is_some()) {
                need("q", "forward kinematics reads it")?;
                need("dq", "forward kinematics reads it")?;
            }
        }
        Ok(())
    }

    fn check_signal(&self, name: &str, s: &SignalSpec) -> Result<(), ImportError> {
        let bad = |problem: String| self.err(format!("[signals.{name}]: {problem}"));
        let threshold = s.threshold_n.is_some() || s.on_n.is_some() || s.off_n.is_some();
        if let Some(t) = s.tolerance_s {
            if !(t.is_finite() && t >= 0.0) {
                return Err(bad(format!("tolerance_s = {t}: must be 0 or more")));
            }
        }
        if s.frame.is_some() != (name == "force") {
            return Err(bad(if name == "force" {
                "frame is required: \"world\" or \"base\"".into()
            } else {
                "frame applies only to [signals.force]".into()
            }));
        }
        if s.order.is_some() && name != "orientation" {
            return Err(bad("order applies only to [signals.orientation]".into()));
        }
        if (threshold || s.source.is_some()) && name != "contact" {
            return Err(bad(
                "threshold_n, on_n, off_n and source apply only to [signals.contact]".into(),
            ));
        }
        let reads = s.topic.is_some() || s.column.is_some() || s.array.is_some();
        if let Some(c) = s.compute {
            if !matches!(name, "p" | "v") || reads || threshold {
                return Err(bad(format!(
                    "compute = {c:?} applies only to p and v, alone (no topic, field, column or array)"
                )));
            }
            return Ok(());
        }
        if threshold {
            let t = s
                .threshold_n
                .ok_or_else(|| bad("on_n and off_n need threshold_n".into()))?;
            if !t.is_finite() {
                return Err(bad(format!("threshold_n = {t}: must be finite")));
            }
            if reads {
                return Err(bad(
                    "contact from a foot force (threshold_n) reads no topic, column or array itself: map [signals.force] or [signals.foot_force]".into(),
                ));
            }
            if s.on_n == Some(0) || s.off_n == Some(0) {
                return Err(bad("on_n and off_n count ticks: at least 1".into()));
            }
            let source = match s.source.as_deref() {
                Some(src @ ("force" | "foot_force")) => src,
                Some(other) => {
                    return Err(bad(format!(
                        "source = {other:?}: must be \"force\" or \"foot_force\""
                    )))
                }
                None if self.signals.foot_force.is_some() => "foot_force",
                None => "force",
            };
            if self.signal(source).is_none() {
                return Err(bad(format!(
                    "contact by threshold reads [signals.{source}], which is not mapped"
                )));
            }
            return Ok(());
        }
        if s.source.is_some() {
            return Err(bad("source applies only with threshold_n".into()));
        }
        if !reads {
            return Err(bad(
                "says neither where it comes from (topic and field, column, or array) nor how it is computed".into(),
            ));
        }
        if s.topic.is_some() && s.field.is_none() {
            return Err(bad(
                "topic needs field (the field path in its messages; \"\" for the message itself)"
                    .into(),
            ));
        }
        if s.topic.is_none() && (s.field.is_some() || s.names.is_some()) {
            return Err(bad("field and names need topic".into()));
        }
        if s.names.is_some() && s.elements.is_some() {
            return Err(bad(
                "names (a field of names in each message) and elements (a fixed list) exclude each other".into(),
            ));
        }
        Ok(())
    }

    /// The contact-by-threshold source signal, when contacts come from a foot force.
    pub fn contact_source(&self) -> Option<&'static str> {
        let c = self.signals.contact.as_ref()?;
        c.threshold_n?;
        Some(match c.source.as_deref() {
            Some("force") => "force",
            Some(_) => "foot_force",
            None if self.signals.foot_force.is_some() => "foot_force",
            None => "force",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::{Mapping, Task};
    use crate::import::error::ImportError;
    use std::path::Path;

    const JOINTS: &str = r#"
[signals.q]
topic = "/joint_states"
field = "position"
names = "name"
"#;
    const VELOCITIES: &str = r#"
[signals.dq]
topic = "/joint_states"
field = "velocity"
names = "name"
"#;

    fn momentum(signals: &str) -> Result<Mapping, ImportError> {
        let text = format!("robot = \"solo\"\ntask = \"momentum\"\nrate_hz = 100.0\n{signals}");
        Mapping::parse(&text, Path::new("m.toml"))
    }

    #[test]
    fn a_momentum_mapping_reads_q_and_dq() {
        let m = momentum(&format!("{JOINTS}{VELOCITIES}")).expect("valid");
        assert_eq!(m.task, Task::Momentum);
        let inputs = m.inputs_only();
        assert!(!inputs.labels);
        assert!(inputs.signal("q").is_some() && inputs.signal("dq").is_some());
    }

    #[test]
    fn a_momentum_mapping_without_q_or_dq_is_refused_naming_it() {
        for (signals, missing) in [(JOINTS, "dq"), (VELOCITIES, "q")] {
            let e = momentum(signals).expect_err("refused").to_string();
            assert!(
                e.contains(&format!("[signals.{missing}] is missing")) && e.contains("momentum"),
                "{e}"
            );
        }
    }
}
