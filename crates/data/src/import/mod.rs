//! `import`: a robot's own logs (ROS 1 bags, MCAP files, CSV exports, `.npz` archives) into the store
//! `preprocess` writes, driven by a [mapping file](mapping::Mapping).
//!
//! - [`mapping`]: the TOML mapping file, checked on its own when read;
//! - [`plan`]: the mapping checked against the robot's URDF names before any data is read;
//! - [`log`] / [`csv`] / [`npz`]: the readers, keeping only the mapped numbers (one `f64` per value);
//! - [`resample`]: the one clock (from the latest first sample to the earliest last one, at
//!   `rate_hz`) and each signal aligned to it;
//! - [`labels`]: contact from a foot force, by threshold with hysteresis;
//! - [`ImportError`]: every error names the file, the topic or column and the field.
//!
//! The store is the caller's to write, after [`import`] has read and checked every input, so a
//! bad input leaves nothing behind.

pub mod csv;
mod error;
pub mod labels;
pub mod log;
pub mod mapping;
pub mod npz;
pub mod plan;
pub mod read;
pub mod resample;

pub use error::ImportError;
pub use mapping::{Mapping, Split, Task};
pub use read::{Origin, Read};

use crate::convert::sequence_name;
use crate::formats::{target_names, Format, TargetKind, CHANNEL_ORDER};
use crate::logs::open_log;
use crate::solo::Progress;
use crate::store::{channels, Sequence, StoreHeader, Targets};
use mapping::Frame;
use mshgnn_morphology::Robot;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use plan::{Plan, PlannedSignal};
use resample::{align, clock, Series};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What an import made.
#[derive(Debug, Clone)]
pub struct Imported {
    /// The store header (sources filled in).
    pub header: StoreHeader,
    /// The sequences, in input order.
    pub sequences: Vec<Sequence>,
    /// Messages read per topic (logs only).
    pub messages: BTreeMap<String, u64>,
    /// Pieces between gaps (`split = "gap"`) too short for one sample, left out.
    pub dropped_segments: usize,
}

/// The store's input channels this mapping fills, in [`CHANNEL_ORDER`], with their widths.
pub fn input_channels(mapping: &Mapping, robot: &Robot) -> Vec<(&'static str, usize)> {
    let nj = robot.tree.joints.len();
    let nf = robot.tree.feet.len();
    CHANNEL_ORDER
        .into_iter()
        .filter(|c| mapping.signal(c).is_some())
        .map(|c| {
            (
                c,
                match c {
                    "imu_acc" | "imu_omega" => 3,
                    "q" | "dq" | "tau" => nj,
                    _ => 3 * nf,
                },
            )
        })
        .collect()
}

/// The extensions a folder given as an input stands for.
pub const INPUT_EXTENSIONS: [&str; 4] = ["bag", "mcap", "csv", "npz"];

/// The files of `inputs`: a file as given, a folder as its `.bag`, `.mcap`, `.csv` and `.npz`
/// files (not recursive), sorted by name.
///
/// # Errors
/// [`ImportError::File`] for a path that does not exist or a folder with none of those files.
pub fn expand_inputs(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, ImportError> {
    let mut out = Vec::new();
    for input in inputs {
        if input.is_dir() {
            let entries = std::fs::read_dir(input)
                .map_err(|e| crate::DataError::io(input, "cannot list folder", e))?;
            let mut found: Vec<PathBuf> = entries
                .filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| {
                    p.is_file()
                        && p.extension().is_some_and(|e| {
                            INPUT_EXTENSIONS.iter().any(|x| e.eq_ignore_ascii_case(x))
                        })
                })
                .collect();
            if found.is_empty() {
                return Err(ImportError::File {
                    file: input.clone(),
                    problem: "folder holds no .bag, .mcap, .csv or .npz files".into(),
                });
            }
            found.sort();
            out.extend(found);
        } else if input.exists() {
            out.push(input.clone());
        } else {
            return Err(ImportError::File {
                file: input.clone(),
                problem: "no such file or folder".into(),
            });
        }
    }
    Ok(out)
}

/// How an input file is read: a table or an archive by its extension, a log (bag or MCAP, by
/// its magic bytes) otherwise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum InputKind {
    Log,
    Csv,
    Npz,
}

fn input_kind(path: &Path) -> InputKind {
    match path.extension() {
        Some(e) if e.eq_ignore_ascii_case("csv") => InputKind::Csv,
        Some(e) if e.eq_ignore_ascii_case("npz") => InputKind::Npz,
        _ => InputKind::Log,
    }
}

/// Reads every input through `mapping` onto `robot` and builds the store's header and sequences.
/// Every input is opened and every topic and field checked against its schema (and every name
/// against the URDF) before any message is read; nothing is written.
///
/// # Errors
/// [`ImportError`] naming the file, the topic or column and the field.
pub fn import(
    mapping: &Mapping,
    robot: &Robot,
    inputs: &[PathBuf],
    progress: &mut dyn Progress,
) -> Result<Imported, ImportError> {
    let plan = Plan::new(mapping, robot)?;
    let signals = &plan.signals;
    let files = expand_inputs(inputs)?;
    // Bind every log first: a wrong topic or field in the last file fails before any reading.
    let mut bound = Vec::with_capacity(files.len());
    let mut total = 0u64;
    for file in &files {
        if input_kind(file) != InputKind::Log {
            bound.push(None);
        } else {
            let reader = open_log(file)?;
            let b = log::bind(reader, &plan, mapping.stamp, signals)?;
            total += b.message_count();
            bound.push(Some(b));
        }
    }
    let total = usize::try_from(total).unwrap_or(usize::MAX);
    let mut done = 0;
    let mut messages = BTreeMap::new();
    let mut sequences = Vec::new();
    let mut dropped_segments = 0;
    for (file, b) in files.iter().zip(bound) {
        let reads = match b {
            Some(b) => log::read(b, &plan, signals, progress, &mut done, total, &mut messages)?,
            None if input_kind(file) == InputKind::Npz => {
                npz::read(file, &plan, &mapping.npz, signals)?
            }
            None => csv::read(file, &plan, &mapping.csv, signals)?,
        };
        let (seqs, dropped) = assemble(mapping, robot, &plan, file, &reads)?;
        dropped_segments += dropped;
        sequences.extend(seqs);
    }
    progress.finish();
    let kind = match mapping.task {
        Task::Contact => TargetKind::Contact,
        Task::Grf => TargetKind::Grf,
    };
    let names = target_names(kind, robot);
    let header = StoreHeader {
        format: match mapping.task {
            Task::Contact => Format::UmichContact,
            Task::Grf => Format::QuadsdkGrf,
        },
        robot: mapping.robot.clone(),
        rate_hz: Some(mapping.rate_hz),
        channels: channels(&input_channels(mapping, robot)),
        targets: Targets {
            kind,
            columns: names.len(),
            names,
            vertical: if mapping.task == Task::Grf {
                crate::formats::vertical_label_names(robot)
            } else {
                Vec::new()
            },
        },
        generator: None,
        sources: files.iter().map(|f| f.display().to_string()).collect(),
    };
    Ok(Imported {
        header,
        sequences,
        messages,
        dropped_segments,
    })
}

fn where_of(r: &Read) -> String {
    match r.origin {
        Origin::Log => format!("topic {}: field {}", r.topic, r.field),
        Origin::Csv => format!("column {}", r.field),
        Origin::Npz => format!("array {}", r.field),
    }
}

fn secs(ns: i64) -> f64 {
    ns as f64 * 1e-9
}

/// One file's reads cut into sequences (at gaps, with `split = "gap"`), resampled and turned
/// into store rows; and how many pieces were too short to keep.
fn assemble(
    mapping: &Mapping,
    robot: &Robot,
    plan: &Plan,
    file: &Path,
    reads: &[Read],
) -> Result<(Vec<Sequence>, usize), ImportError> {
    let file_err = |problem: String| ImportError::File {
        file: file.to_path_buf(),
        problem,
    };
    if let Some(r) = reads.iter().find(|r| r.series.is_empty()) {
        return Err(file_err(format!("{} has no samples", where_of(r))));
    }
    let period_ns = 1e9 / mapping.rate_hz;
    // Pieces between gaps.
    let mut pieces: Vec<(i64, i64)> = vec![(i64::MIN, i64::MAX)];
    if let (Split::Gap, Some(max_gap)) = (mapping.split, mapping.max_gap_s) {
        let max_gap = (max_gap * 1e9).round() as i64;
        let mut gaps: Vec<(i64, i64)> = reads
            .iter()
            .flat_map(|r| r.series.times.windows(2).map(|w| (w[0], w[1])))
            .filter(|(a, b)| b - a > max_gap)
            .collect();
        gaps.sort_unstable();
        pieces.clear();
        let mut start = i64::MIN;
        for (a, b) in gaps {
            if a >= start {
                pieces.push((start, a));
            }
            start = start.max(b);
        }
        pieces.push((start, i64::MAX));
    }
    let mut out = Vec::new();
    let mut dropped = 0;
    let several = pieces.len() > 1;
    for (from, to) in pieces {
        let sliced: Vec<Series> = reads.iter().map(|r| r.series.slice(from, to)).collect();
        if sliced.iter().any(Series::is_empty) {
            dropped += 1;
            continue;
        }
        let (first, start_of) = sliced
            .iter()
            .zip(reads)
            .map(|(s, r)| (s.times[0], r))
            .max_by_key(|(t, _)| *t)
            .map(|(t, r)| (t, where_of(r)))
            .unwrap_or((0, String::new()));
        let (last, end_of) = sliced
            .iter()
            .zip(reads)
            .map(|(s, r)| (s.times[s.len() - 1], r))
            .min_by_key(|(t, _)| *t)
            .map(|(t, r)| (t, where_of(r)))
            .unwrap_or((0, String::new()));
        if ((last - first) as f64) < period_ns {
            if several {
                dropped += 1;
                continue;
            }
            return Err(file_err(format!(
                "shorter than one sample at rate_hz = {}: the signals overlap from {:.6} s ({start_of} starts) to {:.6} s ({end_of} ends), {:.6} s, less than {:.6} s",
                mapping.rate_hz,
                secs(first),
                secs(last),
                secs(last - first).max(0.0),
                1.0 / mapping.rate_hz
            )));
        }
        let ticks = clock(first, last, mapping.rate_hz);
        let mut data: Vec<Vec<f64>> = plan
            .signals
            .iter()
            .map(|s| vec![0.0; ticks.len() * s.width()])
            .collect();
        for (r, s) in reads.iter().zip(&sliced) {
            let sig = &plan.signals[r.signal];
            let aligned = align(s, &ticks, sig.align, sig.tolerance_ns).map_err(|m| {
                let problem = format!(
                    "no sample within tolerance_s = {} of the clock tick at {:.6} s ({}; align = {:?}){}",
                    secs(sig.tolerance_ns),
                    secs(m.tick),
                    if m.distance == i64::MAX {
                        "none on that side".to_string()
                    } else {
                        format!("the nearest usable one is {:.6} s away", secs(m.distance))
                    },
                    sig.align,
                    if mapping.split == Split::File {
                        "; a gap in the log: raise tolerance_s, or split = \"gap\" with max_gap_s"
                    } else {
                        ""
                    }
                );
                match r.origin {
                    Origin::Csv => ImportError::Csv {
                        file: file.to_path_buf(),
                        location: String::new(),
                        column: r.field.clone(),
                        problem,
                    },
                    Origin::Npz => ImportError::Data(crate::DataError::Npz {
                        path: file.to_path_buf(),
                        key: r.field.clone(),
                        problem,
                    }),
                    Origin::Log => ImportError::Field {
                        file: file.to_path_buf(),
                        topic: r.topic.clone(),
                        field: r.field.clone(),
                        problem,
                    },
                }
            })?;
            let w = sig.width();
            let rw = r.dest.len();
            let d = &mut data[r.signal];
            for k in 0..ticks.len() {
                for (j, &c) in r.dest.iter().enumerate() {
                    d[k * w + c] = aligned[k * rw + j];
                }
            }
        }
        let name = if several {
            format!("{}-{}", sequence_name(file), out.len() + dropped + 1)
        } else {
            sequence_name(file)
        };
        out.push(rows(mapping, robot, plan, file, &name, ticks.len(), data)?);
    }
    if out.is_empty() {
        return Err(file_err(format!(
            "no piece between gaps (max_gap_s = {}) holds one sample at rate_hz = {}",
            mapping.max_gap_s.unwrap_or(0.0),
            mapping.rate_hz
        )));
    }
    Ok((out, dropped))
}

/// The store rows of `n` ticks from the aligned signals.
fn rows(
    mapping: &Mapping,
    robot: &Robot,
    plan: &Plan,
    file: &Path,
    name: &str,
    n: usize,
    mut data: Vec<Vec<f64>>,
) -> Result<Sequence, ImportError> {
    let index = |s: &str| plan.signals.iter().position(|p| p.name == s);
    let nj = plan.joints.len();
    let nf = plan.feet.len();
    for s in ["q", "dq", "tau"] {
        if let Some(i) = index(s) {
            for k in 0..n {
                for (j, &(factor, offset)) in plan.adjust.iter().enumerate() {
                    let x = &mut data[i][k * nj + j];
                    *x = *x * factor + if s == "q" { offset } else { 0.0 };
                }
            }
        }
    }
    let file_err = |problem: String| ImportError::File {
        file: file.to_path_buf(),
        problem,
    };
    // Forward kinematics, where p or v is computed.
    let fk_wanted = ["p", "v"]
        .iter()
        .any(|c| mapping.signal(c).is_some_and(|s| s.compute.is_some()));
    let mut fk: Vec<Vec<f64>> = vec![Vec::new(), Vec::new()];
    if fk_wanted {
        let (qi, dqi) = index("q").zip(index("dq")).ok_or_else(|| {
            file_err("forward kinematics needs q and dq read from the file".into())
        })?;
        fk = vec![
            Vec::with_capacity(n * 3 * nf),
            Vec::with_capacity(n * 3 * nf),
        ];
        for k in 0..n {
            let q = &data[qi][k * nj..(k + 1) * nj];
            let dq = &data[dqi][k * nj..(k + 1) * nj];
            let (p, v) = robot
                .tree
                .foot_kinematics(q, dq)
                .map_err(|e| file_err(format!("sample {k}: forward kinematics: {e}")))?;
            for (out, vecs) in fk.iter_mut().zip([p, v]) {
                for x in vecs {
                    out.extend_from_slice(&[x[0], x[1], x[2]]);
                }
            }
        }
    }
    let inputs_plan = input_channels(mapping, robot);
    let width: usize = inputs_plan.iter().map(|(_, w)| w).sum();
    let mut inputs = vec![0f32; n * width];
    let mut offset = 0;
    for (c, w) in inputs_plan {
        let computed = mapping.signal(c).is_some_and(|s| s.compute.is_some());
        let src: &[f64] = match (computed, c) {
            (true, "p") => &fk[0],
            (true, _) => &fk[1],
            (false, _) => index(c).map_or(&[][..], |i| &data[i]),
        };
        for k in 0..n {
            for j in 0..w {
                inputs[k * width + offset + j] = src[k * w + j] as f32;
            }
        }
        offset += w;
    }
    let (targets, vertical) = match mapping.task {
        Task::Contact => (contact_targets(mapping, plan, &data, n)?, Vec::new()),
        Task::Grf => grf_targets(mapping, plan, file, &data, n)?,
    };
    for (what, values) in [
        ("inputs", &inputs),
        ("targets", &targets),
        ("vertical labels", &vertical),
    ] {
        if let Some(i) = values.iter().position(|x| !x.is_finite()) {
            return Err(file_err(format!(
                "the store's {what} leave f32's range at value {i} (a value logged beyond 3.4e38, or scaled there)"
            )));
        }
    }
    Ok(Sequence {
        name: name.to_string(),
        inputs,
        targets,
        samples: n,
        split: None,
        vertical,
    })
}

fn contact_targets(
    mapping: &Mapping,
    plan: &Plan,
    data: &[Vec<f64>],
    n: usize,
) -> Result<Vec<f32>, ImportError> {
    let nf = plan.feet.len();
    let index = |s: &str| plan.signals.iter().position(|p| p.name == s);
    let mut out = vec![0f32; n * nf];
    match (mapping.contact_source(), &mapping.signals.contact) {
        (Some(source), Some(spec)) => {
            let i = index(source).ok_or_else(|| ImportError::Mapping {
                path: mapping.path.clone(),
                problem: format!(
                    "contact by threshold reads [signals.{source}], which is not read"
                ),
            })?;
            let comps = plan.signals[i].comps;
            for f in 0..nf {
                let force: Vec<f64> = (0..n)
                    .map(|k| {
                        let x = &data[i][(k * nf + f) * comps..(k * nf + f + 1) * comps];
                        if comps == 1 {
                            x[0]
                        } else {
                            x.iter().map(|v| v * v).sum::<f64>().sqrt()
                        }
                    })
                    .collect();
                let labels = labels::hysteresis(
                    &force,
                    spec.threshold_n.unwrap_or(0.0),
                    spec.on_n.unwrap_or(1),
                    spec.off_n.unwrap_or(1),
                );
                for (k, c) in labels.into_iter().enumerate() {
                    out[k * nf + f] = f32::from(u8::from(c));
                }
            }
        }
        _ => {
            let i = index("contact").ok_or_else(|| ImportError::Mapping {
                path: mapping.path.clone(),
                problem: "[signals.contact] is not read".into(),
            })?;
            for (o, &x) in out.iter_mut().zip(&data[i]) {
                *o = if x >= 0.5 { 1.0 } else { 0.0 };
            }
        }
    }
    Ok(out)
}

/// The base-frame force targets and the world-frame vertical labels (as preprocess writes them
/// for quadsdk-grf: the 3-D targets rotated into the base frame by the inverse of the base
/// orientation, the 1-D label the world z component).
fn grf_targets(
    mapping: &Mapping,
    plan: &Plan,
    file: &Path,
    data: &[Vec<f64>],
    n: usize,
) -> Result<(Vec<f32>, Vec<f32>), ImportError> {
    let nf = plan.feet.len();
    let index = |s: &str| plan.signals.iter().position(|p| p.name == s);
    let missing = |s: &str| ImportError::Mapping {
        path: mapping.path.clone(),
        problem: format!("task = \"grf\" needs [signals.{s}] read from the file"),
    };
    let fi = index("force").ok_or_else(|| missing("force"))?;
    let oi = index("orientation").ok_or_else(|| missing("orientation"))?;
    let frame = plan.signals[fi].spec.frame.unwrap_or(Frame::World);
    let mut targets = vec![0f32; n * 3 * nf];
    let mut vertical = vec![0f32; n * nf];
    for k in 0..n {
        let o = &data[oi][k * 4..k * 4 + 4];
        let quat = Quaternion::new(o[3], o[0], o[1], o[2]);
        let norm = quat.norm();
        if !norm.is_finite() || norm <= 1e-9 {
            return Err(ImportError::File {
                file: file.to_path_buf(),
                problem: format!(
                    "orientation at tick {k}: quaternion (x, y, z, w) = ({}, {}, {}, {}) has zero length",
                    o[0], o[1], o[2], o[3]
                ),
            });
        }
        let rotation = UnitQuaternion::from_quaternion(quat);
        for f in 0..nf {
            let x = &data[fi][(k * nf + f) * 3..(k * nf + f + 1) * 3];
            let logged = Vector3::new(x[0], x[1], x[2]);
            let (base, world) = match frame {
                Frame::World => (rotation.inverse() * logged, logged),
                Frame::Base => (logged, rotation * logged),
            };
            for a in 0..3 {
                targets[(k * nf + f) * 3 + a] = base[a] as f32;
            }
            vertical[k * nf + f] = world[2] as f32;
        }
    }
    Ok((targets, vertical))
}

/// The planned signal named `name`, if read from files.
pub fn planned<'a>(plan: &'a Plan, name: &str) -> Option<&'a PlannedSignal> {
    plan.signals.iter().find(|s| s.name == name)
}
