//! Converting raw `.mat` sequences (umich-contact, quadsdk-grf) into store sequences, driven by the
//! format tables of [`super::formats`].

use super::error::DataError;
use super::formats::{
    robot_file, target_names, vertical_names, ColumnMap, Columns, Format, MatLayout, Role,
    CHANNEL_ORDER,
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
                vertical: vertical_names(layout, robot),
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

    /// Reads one `.mat` file into a sequence named by [`sequence_name`] (split `None`), with every
    /// channel of [`Self::header`].
    ///
    /// # Errors
    /// Besides what a file can get wrong, [`DataError::OptionalArrayMissing`] when the file lacks
    /// an optional array (umich-contact's `tau_est`): the header has its channel, so the sequence
    /// could not fill it; [`Self::convert_files`] writes a header without it instead.
    pub fn convert(&self, path: &Path) -> Result<Sequence, DataError> {
        let (sequence, absent) = self.convert_present(path)?;
        match absent.first() {
            None => Ok(sequence),
            Some(&i) => {
                let spec = &self.layout.arrays[i];
                Err(DataError::OptionalArrayMissing {
                    path: path.to_path_buf(),
                    key: spec.key.to_string(),
                    channel: match spec.role {
                        Role::Input(name) => name.to_string(),
                        _ => spec.key.to_string(),
                    },
                })
            }
        }
    }

    /// Converts `files` (in order) into one store's sequences and the header that describes them
    /// (with `sources` filled in). An optional array that none of the files holds leaves its
    /// channel out of the header (so an experiment asking for it is told the store has no such
    /// channel); one that some files hold and others lack is an error naming one of each, since a
    /// store's sequences share one channel list. `on_file` is called after each file (for
    /// progress messages).
    pub fn convert_files(
        &self,
        files: &[PathBuf],
        mut on_file: impl FnMut(&Path, &Sequence),
    ) -> Result<(StoreHeader, Vec<Sequence>), DataError> {
        let mut sequences = Vec::with_capacity(files.len());
        let mut absent_sets: Vec<Vec<usize>> = Vec::with_capacity(files.len());
        for file in files {
            let (sequence, absent) = self.convert_present(file)?;
            on_file(file, &sequence);
            sequences.push(sequence);
            absent_sets.push(absent);
        }
        let mut header = self.header.clone();
        if let Some(first) = absent_sets.first() {
            for (i, spec) in self.layout.arrays.iter().enumerate() {
                if !spec.optional {
                    continue;
                }
                let lacking = absent_sets.iter().position(|a| a.contains(&i));
                let holding = absent_sets.iter().position(|a| !a.contains(&i));
                if let (Some(l), Some(h)) = (lacking, holding) {
                    return Err(DataError::MixedArrays {
                        key: spec.key.to_string(),
                        with: files[h].clone(),
                        without: files[l].clone(),
                    });
                }
            }
            let kept: Vec<(&str, usize)> = self
                .plan
                .iter()
                .filter(|(_, source, _)| !matches!(source, Source::Array(i) if first.contains(i)))
                .map(|&(name, _, w)| (name, w))
                .collect();
            header.channels = channels(&kept);
        }
        header.sources = files.iter().map(|f| f.display().to_string()).collect();
        Ok((header, sequences))
    }

    /// Reads one file into a sequence holding the channels whose arrays the file has, and the
    /// indices (into the table) of the optional arrays it lacks.
    fn convert_present(&self, path: &Path) -> Result<(Sequence, Vec<usize>), DataError> {
        let layout = self.layout;
        let contents = read_mat(path)?;
        let format = layout.format.name();
        let expected = layout.array_list();
        check_format(&contents, layout)?;
        let mut arrays: Vec<Option<Matrix>> = Vec::with_capacity(layout.arrays.len());
        let mut absent = Vec::new();
        // The row-count reference: the first array the file holds (the first array of every
        // table is required).
        let mut reference: Option<(usize, usize)> = None;
        for (i, spec) in layout.arrays.iter().enumerate() {
            if spec.optional && !contents.has_variable(spec.key) {
                absent.push(i);
                arrays.push(None);
                continue;
            }
            let m = contents.matrix(spec.key, layout.width(spec.columns), format, &expected)?;
            match reference {
                Some((r, reference_rows)) if m.rows != reference_rows => {
                    return Err(DataError::RowMismatch {
                        path: path.to_path_buf(),
                        key: spec.key.to_string(),
                        rows: m.rows,
                        reference: layout.arrays[r].key.to_string(),
                        reference_rows,
                    });
                }
                Some(_) => {}
                None => reference = Some((i, m.rows)),
            }
            check_finite(path, spec.key, &m)?;
            check_f32_range(path, spec.key, &m)?;
            arrays.push(Some(m));
        }
        let (reference_index, rows) = reference.unwrap_or((0, 0));
        // Every array the table reads from here on is present: a missing required one was an
        // error above, and plan entries of absent optional ones are skipped.
        let array = |i: usize| -> &Matrix {
            arrays[i]
                .as_ref()
                .expect("only present arrays are read (absent optional ones are skipped)")
        };
        if rows < self.options.min_rows {
            return Err(DataError::TooFewRows {
                path: path.to_path_buf(),
                key: layout.arrays[reference_index].key.to_string(),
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
        let plan: Vec<(Source, usize)> = self
            .plan
            .iter()
            .filter(|(_, source, _)| !matches!(source, Source::Array(i) if absent.contains(i)))
            .map(|&(_, source, w)| (source, w))
            .collect();
        let width: usize = plan.iter().map(|&(_, w)| w).sum();
        let t_cols = self.header.targets.columns;
        let v_cols = self.header.targets.vertical.len();
        let mut inputs = vec![0f32; rows * width];
        let mut targets = vec![0f32; rows * t_cols];
        let mut vertical = vec![0f32; rows * v_cols];

        // Robot-order joint positions and velocities, for forward kinematics.
        let needs_fk = plan
            .iter()
            .any(|(s, _)| matches!(s, Source::FkPositions | Source::FkVelocities));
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
                    q[j] = array(qi).row(r)[c];
                    dq[j] = array(dqi).row(r)[c];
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
            for &(source, w) in &plan {
                let dst = &mut out[offset..offset + w];
                match source {
                    Source::Array(i) => {
                        let row = array(i).row(r);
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
                let row = array(i).row(r);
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
                        let x = array(o).row(r);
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
                let row = array(i).row(r);
                let vrow = &mut vertical[r * v_cols..(r + 1) * v_cols];
                for (l, &f) in self.map.feet.iter().enumerate() {
                    let world = Vector3::new(row[3 * l], row[3 * l + 1], row[3 * l + 2]);
                    let base = inverse * world;
                    for k in 0..3 {
                        trow[3 * f + k] = base[k] as f32;
                    }
                    // As recorded: the reference's 1-D label is F's z column, not rotated.
                    if let Some(v) = vrow.get_mut(f) {
                        *v = row[3 * l + 2] as f32;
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
        let sequence = Sequence {
            name: sequence_name(path),
            inputs,
            targets,
            samples: rows,
            split: None,
            vertical,
        };
        Ok((sequence, absent))
    }
}

/// Refuses a file that lacks some of `layout`'s arrays but holds all of another `.mat` format's:
/// the formats share array names (`imu_acc`, `q`, `qd`) but not their leg order, so the file is
/// the other format's, and the message says which to use.
fn check_format(contents: &MatContents, layout: &MatLayout) -> Result<(), DataError> {
    let missing: Vec<&str> = layout
        .arrays
        .iter()
        .filter(|a| !a.optional)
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
        .find(|l| {
            l.arrays
                .iter()
                .all(|a| a.optional || contents.contains(a.key))
        });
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

/// The folder the reference's own processing writes each sequence's file into, and that file's
/// name: `QuadSDK-A1-Alpha/processed/data.mat`, one sequence folder per sequence.
const PROCESSED: &str = "processed";
const PROCESSED_FILE: &str = "data.mat";
/// The prefix of the reference's A1 sequence folders, left out of the sequence name.
const A1_FOLDER_PREFIX: &str = "QuadSDK-A1-";

/// A sequence's name: the file stem, except for a `processed/data.mat` (the reference's layout,
/// `QuadSDK-A1-Alpha/processed/data.mat`, where every file is `data`), which is named
/// after its sequence folder, without a `QuadSDK-A1-` prefix and lower-cased (`alpha`).
pub fn sequence_name(path: &Path) -> String {
    let sequence_folder = Some(path)
        .filter(|p| p.file_name().is_some_and(|n| n == PROCESSED_FILE))
        .and_then(Path::parent)
        .filter(|p| p.file_name().is_some_and(|n| n == PROCESSED))
        .and_then(Path::parent)
        .and_then(Path::file_name)
        .map(|n| n.to_string_lossy().into_owned());
    if let Some(folder) = sequence_folder {
        let name = match folder.get(..A1_FOLDER_PREFIX.len()) {
            Some(head) if head.eq_ignore_ascii_case(A1_FOLDER_PREFIX) => {
                &folder[A1_FOLDER_PREFIX.len()..]
            }
            _ => folder.as_str(),
        };
        if !name.is_empty() {
            return name.to_lowercase();
        }
    }
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string())
}

/// The reference's processed file of a sequence folder, if it has one
/// (`FOLDER/processed/data.mat`).
fn processed_file(folder: &Path) -> Option<PathBuf> {
    let file = folder.join(PROCESSED).join(PROCESSED_FILE);
    file.is_file().then_some(file)
}

/// Expands `inputs` into `.mat` files: a file as given; a folder as all `*.mat` inside (not
/// recursive), sorted by name, or, in the reference's A1 layout, the `processed/data.mat` of the
/// folder itself (a sequence folder, `QuadSDK-A1-Alpha/`) or of each folder inside it (the
/// folder of sequence folders), sorted by path. [`sequence_name`] names the latter after their
/// sequence folders.
pub fn expand_inputs(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, DataError> {
    let mut files = Vec::new();
    for input in inputs {
        if input.is_dir() {
            if let Some(file) = processed_file(input) {
                files.push(file);
                continue;
            }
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
                } else if p.is_dir() {
                    found.extend(processed_file(&p));
                }
            }
            if found.is_empty() {
                return Err(DataError::Invalid {
                    what: input.display().to_string(),
                    problem: format!(
                        "folder holds no .mat files, and no sequence folders with a {PROCESSED}/{PROCESSED_FILE} (the A1 layout, e.g. {A1_FOLDER_PREFIX}Alpha/{PROCESSED}/{PROCESSED_FILE})"
                    ),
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
