//! Converting raw `.mat` sequences (umich-contact, quadsdk-grf) into store sequences, driven by the
//! format tables of [`super::formats`].

use super::error::DataError;
use super::formats::{
    robot_file, target_names, ColumnMap, Columns, Format, MatLayout, Role, CHANNEL_ORDER,
};
use super::fsutil;
use super::mat::{
    check_f32_range, check_finite, check_finite_values, read_mat, MatContents, Matrix,
};
use super::store::{channels, Sequence, StoreHeader, Targets};
use mshgnn_morphology::Robot;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Options of a `.mat` conversion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReadOptions {
    /// Fewer rows than this is an error (the training code checks window lengths later).
    pub min_rows: usize,
    /// Compute foot positions and velocities (`p`, `v`) by forward kinematics from `q`, `dq` for
    /// formats that have none (quadsdk-grf).
    pub fk: bool,
}

impl Default for ReadOptions {
    fn default() -> Self {
        Self {
            min_rows: 1,
            fk: false,
        }
    }
}

/// Where a store channel's values come from.
#[derive(Debug, Clone, Copy)]
enum Source {
    /// Copied from a data array (with the table's column layout).
    Array(usize),
    /// Foot positions by forward kinematics.
    FkPositions,
    /// Foot velocities by forward kinematics.
    FkVelocities,
}

/// Converts the `.mat` files of one format onto one robot.
#[derive(Debug)]
pub struct MatConverter<'r> {
    layout: &'static MatLayout,
    robot: &'r Robot,
    map: ColumnMap,
    options: ReadOptions,
    /// Store channels in order with their sources and widths.
    plan: Vec<(&'static str, Source, usize)>,
    header: StoreHeader,
}

impl<'r> MatConverter<'r> {
    /// Checks the format table against `robot` (every joint and foot name must exist there) and
    /// plans the store's channels. `robot_label` is recorded in the manifest as given.
    pub fn new(
        layout: &'static MatLayout,
        robot: &'r Robot,
        robot_label: &str,
        options: ReadOptions,
    ) -> Result<Self, DataError> {
        let map = layout.column_map(robot)?;
        let n_joints = robot.tree.joints.len();
        let n_feet = robot.tree.feet.len();
        let width_of = |c: Columns| match c {
            Columns::PerJoint => n_joints,
            Columns::PerFoot3 => 3 * n_feet,
            Columns::PerFoot => n_feet,
            other => layout.width(other),
        };
        let mut plan = Vec::new();
        for name in CHANNEL_ORDER {
            let from_array = layout
                .arrays
                .iter()
                .position(|a| a.role == Role::Input(name));
            match (from_array, name) {
                (Some(i), _) => {
                    plan.push((name, Source::Array(i), width_of(layout.arrays[i].columns)))
                }
                (None, "p") if options.fk => plan.push((name, Source::FkPositions, 3 * n_feet)),
                (None, "v") if options.fk => plan.push((name, Source::FkVelocities, 3 * n_feet)),
                _ => {}
            }
        }
        let kind = layout.format.target_kind();
        let names = target_names(kind, robot);
        let header = StoreHeader {
            format: layout.format,
            robot: robot_label.to_string(),
            rate_hz: Some(layout.rate_hz),
            channels: channels(&plan.iter().map(|&(n, _, w)| (n, w)).collect::<Vec<_>>()),
            targets: Targets {
                kind,
                columns: names.len(),
                names,
            },
            generator: None,
            sources: Vec::new(),
        };
        Ok(Self {
            layout,
            robot,
            map,
            options,
            plan,
            header,
        })
    }

    /// The store header (without sources) for sequences made by this converter.
    pub fn header(&self) -> &StoreHeader {
        &self.header
    }

    /// The column map from data columns onto the robot.
    pub fn column_map(&self) -> &ColumnMap {
        &self.map
    }

    /// Reads one `.mat` file into a sequence named after the file stem (split `None`).
    pub fn convert(&self, path: &Path) -> Result<Sequence, DataError> {
        let layout = self.layout;
        let contents = read_mat(path)?;
        let format = layout.format.name();
        let expected = layout.array_list();
        check_format(&contents, layout)?;
        let mut arrays: Vec<Matrix> = Vec::with_capacity(layout.arrays.len());
        for spec in layout.arrays {
            let m = contents.matrix(spec.key, layout.width(spec.columns), format, &expected)?;
            if let Some(first) = arrays.first() {
                if m.rows != first.rows {
                    return Err(DataError::RowMismatch {
                        path: path.to_path_buf(),
                        key: spec.key.to_string(),
                        rows: m.rows,
                        reference: layout.arrays[0].key.to_string(),
                        reference_rows: first.rows,
                    });
                }
            }
            check_finite(path, spec.key, &m)?;
            check_f32_range(path, spec.key, &m)?;
            arrays.push(m);
        }
        let rows = arrays.first().map(|m| m.rows).unwrap_or(0);
        if rows < self.options.min_rows {
            return Err(DataError::TooFewRows {
                path: path.to_path_buf(),
                key: layout.arrays[0].key.to_string(),
                rows,
                min_rows: self.options.min_rows,
            });
        }
        let by_role: HashMap<Role, usize> = layout
            .arrays
            .iter()
            .enumerate()
            .map(|(i, a)| (a.role, i))
            .collect();
        let n_joints = self.robot.tree.joints.len();
        let width = self.header.inputs_width();
        let t_cols = self.header.targets.columns;
        let mut inputs = vec![0f32; rows * width];
        let mut targets = vec![0f32; rows * t_cols];

        // Robot-order joint positions and velocities, for forward kinematics.
        let needs_fk = self
            .plan
            .iter()
            .any(|(_, s, _)| matches!(s, Source::FkPositions | Source::FkVelocities));
        let q_index = by_role.get(&Role::Input("q")).copied();
        let dq_index = by_role.get(&Role::Input("dq")).copied();
        let mut q = vec![0.0; n_joints];
        let mut dq = vec![0.0; n_joints];

        for r in 0..rows {
            let out = &mut inputs[r * width..(r + 1) * width];
            let mut offset = 0;
            let fk = if needs_fk {
                let (qi, dqi) = match (q_index, dq_index) {
                    (Some(a), Some(b)) => (a, b),
                    _ => {
                        return Err(DataError::Invalid {
                            what: format!("format table {format}"),
                            problem: "forward kinematics (ReadOptions::fk) needs q and dq arrays"
                                .into(),
                        })
                    }
                };
                for (c, &j) in self.map.joints.iter().enumerate() {
                    q[j] = arrays[qi].row(r)[c];
                    dq[j] = arrays[dqi].row(r)[c];
                }
                let (p, v) =
                    self.robot
                        .tree
                        .foot_kinematics(&q, &dq)
                        .map_err(|e| DataError::Robot {
                            robot_file: robot_file(self.robot),
                            problem: format!(
                                "{}: row {r}: forward kinematics: {e}",
                                path.display()
                            ),
                        })?;
                Some((p, v))
            } else {
                None
            };
            for &(_, source, w) in &self.plan {
                let dst = &mut out[offset..offset + w];
                match source {
                    Source::Array(i) => {
                        let row = arrays[i].row(r);
                        match layout.arrays[i].columns {
                            Columns::PerJoint => {
                                for (c, &j) in self.map.joints.iter().enumerate() {
                                    dst[j] = row[c] as f32;
                                }
                            }
                            Columns::PerFoot3 => {
                                for (l, &f) in self.map.feet.iter().enumerate() {
                                    for k in 0..3 {
                                        dst[3 * f + k] = row[3 * l + k] as f32;
                                    }
                                }
                            }
                            Columns::PerFoot => {
                                for (l, &f) in self.map.feet.iter().enumerate() {
                                    dst[f] = row[l] as f32;
                                }
                            }
                            Columns::Base3 | Columns::Fixed(_) => {
                                for (d, &s) in dst.iter_mut().zip(row) {
                                    *d = s as f32;
                                }
                            }
                        }
                    }
                    Source::FkPositions | Source::FkVelocities => {
                        if let Some((p, v)) = &fk {
                            let vecs = if matches!(source, Source::FkPositions) {
                                p
                            } else {
                                v
                            };
                            for (f, x) in vecs.iter().enumerate() {
                                for k in 0..3 {
                                    dst[3 * f + k] = x[k] as f32;
                                }
                            }
                        }
                    }
                }
                offset += w;
            }

            let trow = &mut targets[r * t_cols..(r + 1) * t_cols];
            if let Some(&i) = by_role.get(&Role::ContactTarget) {
                let row = arrays[i].row(r);
                for (l, &f) in self.map.feet.iter().enumerate() {
                    let c = row[l];
                    if c != 0.0 && c != 1.0 {
                        return Err(DataError::BadValue {
                            path: path.to_path_buf(),
                            key: layout.arrays[i].key.to_string(),
                            row: r,
                            problem: format!("value {c} in column {l}; contact states are 0 or 1"),
                        });
                    }
                    trow[f] = c as f32;
                }
            }
            if let Some(&i) = by_role.get(&Role::WorldForceTarget) {
                let rotation = match by_role.get(&Role::Orientation) {
                    Some(&o) => {
                        let x = arrays[o].row(r);
                        let quat = Quaternion::new(x[3], x[0], x[1], x[2]);
                        let norm = quat.norm();
                        if !norm.is_finite() || norm <= 1e-9 {
                            return Err(DataError::BadValue {
                                path: path.to_path_buf(),
                                key: layout.arrays[o].key.to_string(),
                                row: r,
                                problem: format!(
                                    "orientation quaternion (x, y, z, w) = ({}, {}, {}, {}) has zero length",
                                    x[0], x[1], x[2], x[3]
                                ),
                            });
                        }
                        UnitQuaternion::from_quaternion(quat)
                    }
                    None => UnitQuaternion::identity(),
                };
                let inverse = rotation.inverse();
                let row = arrays[i].row(r);
                for (l, &f) in self.map.feet.iter().enumerate() {
                    let world = Vector3::new(row[3 * l], row[3 * l + 1], row[3 * l + 2]);
                    let base = inverse * world;
                    for k in 0..3 {
                        trow[3 * f + k] = base[k] as f32;
                    }
                }
            }
        }
        // Values computed from in-range data (a rotated force) can still leave f32's range.
        check_finite_values(
            path,
            "(store inputs)",
            width,
            inputs.iter().map(|&v| f64::from(v)),
        )?;
        check_finite_values(
            path,
            "(store targets)",
            t_cols,
            targets.iter().map(|&v| f64::from(v)),
        )?;
        Ok(Sequence {
            name: sequence_name(path),
            inputs,
            targets,
            samples: rows,
            split: None,
        })
    }
}

/// Refuses a file that lacks some of `layout`'s arrays but holds all of another `.mat` format's:
/// the formats share array names (`imu_acc`, `q`, `qd`) but not their leg order, so the file is
/// the other format's, and the message says which to use.
fn check_format(contents: &MatContents, layout: &MatLayout) -> Result<(), DataError> {
    let missing: Vec<&str> = layout
        .arrays
        .iter()
        .map(|a| a.key)
        .filter(|k| !contents.contains(k))
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    let other = Format::ALL
        .iter()
        .filter(|f| **f != layout.format)
        .filter_map(|f| f.layout())
        .find(|l| l.arrays.iter().all(|a| contents.contains(a.key)));
    match other {
        None => Ok(()), // the array-by-array reading names what is missing
        Some(other) => Err(DataError::WrongFormat {
            path: contents.path().to_path_buf(),
            problem: format!(
                "read as {} but it holds the arrays of a {} file ({}), not {} (missing: {}); use --format {}",
                layout.format,
                other.format,
                other.array_list(),
                layout.format,
                missing.join(", "),
                other.format
            ),
        }),
    }
}

/// A sequence's name: the file stem.
pub fn sequence_name(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string())
}

/// Expands `inputs` into `.mat` files: a file as given, a folder as all `*.mat` inside (not
/// recursive), sorted by name.
pub fn expand_inputs(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, DataError> {
    let mut files = Vec::new();
    for input in inputs {
        if input.is_dir() {
            let entries = std::fs::read_dir(input)
                .map_err(|e| DataError::io(input, "cannot list folder", e))?;
            let mut found: Vec<PathBuf> = Vec::new();
            for entry in entries {
                let entry = entry.map_err(|e| DataError::io(input, "cannot list folder", e))?;
                let p = entry.path();
                let is_mat = p
                    .extension()
                    .map(|e| e.eq_ignore_ascii_case("mat"))
                    .unwrap_or(false);
                if is_mat && p.is_file() {
                    found.push(p);
                }
            }
            if found.is_empty() {
                return Err(DataError::Invalid {
                    what: input.display().to_string(),
                    problem: "folder holds no .mat files".into(),
                });
            }
            found.sort();
            files.extend(found);
        } else if input.is_file() {
            files.push(input.clone());
        } else if let Ok(meta) = std::fs::metadata(input) {
            // It exists but is neither: a pipe, socket or device, refused as the reader would.
            return Err(fsutil::not_regular_error(input, &meta));
        } else {
            return Err(DataError::io(
                input,
                "cannot read",
                std::io::Error::new(std::io::ErrorKind::NotFound, "no such file or folder"),
            ));
        }
    }
    Ok(files)
}
