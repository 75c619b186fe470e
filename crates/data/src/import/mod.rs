//! `import`: a robot's own logs (ROS 1 bags, MCAP files, CSV exports, `.npz` archives) into the store
//! `preprocess` writes, driven by a [mapping file](mapping::Mapping).
//!
//! - [`mapping`]: the TOML mapping file, checked on its own when read;
//! - [`plan`]: the mapping checked against the robot's URDF names before any data is read;
//! - [`log`] / [`csv`] / [`npz`]: the readers, keeping only the mapped numbers (one `f64` per value);
//! - [`resample`]: the one clock (from the latest first sample to the earliest last one, at
//!   `rate_hz`) and each signal aligned to it;
//! - [`labels`]: contact from a foot force, by threshold with hysteresis;
//! - `task = "momentum"`: labels computed, not read: each tick's centroidal momentum from its
//!   joint positions and velocities through the URDF, the base at the identity (as the generated
//!   Solo set's);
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
use crate::store::{channels, Sequence, StoreHeader, StoreWriter, Targets};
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

/// Where an import's sequences go, a block of rows at a time: a [`StoreWriter`] (nothing held in
/// memory) or a list of [`Sequence`]s.
pub trait Sink {
    /// Starts sequence `name`, read from `source`.
    ///
    /// # Errors
    /// The sink's, as an [`ImportError`].
    fn begin(&mut self, name: &str, source: &str) -> Result<(), ImportError>;
    /// Appends rows to the current sequence.
    ///
    /// # Errors
    /// The sink's, as an [`ImportError`].
    fn rows(&mut self, rows: &Rows) -> Result<(), ImportError>;
}

impl Sink for StoreWriter {
    fn begin(&mut self, name: &str, source: &str) -> Result<(), ImportError> {
        Ok(StoreWriter::begin(self, name, source)?)
    }
    fn rows(&mut self, rows: &Rows) -> Result<(), ImportError> {
        Ok(self.append(&rows.inputs, &rows.targets, &rows.vertical)?)
    }
}

impl Sink for Vec<Sequence> {
    fn begin(&mut self, name: &str, _source: &str) -> Result<(), ImportError> {
        self.push(Sequence {
            name: name.to_string(),
            inputs: Vec::new(),
            targets: Vec::new(),
            samples: 0,
            split: None,
            vertical: Vec::new(),
        });
        Ok(())
    }
    fn rows(&mut self, rows: &Rows) -> Result<(), ImportError> {
        let Some(s) = self.last_mut() else {
            return Ok(());
        };
        s.samples += rows.samples;
        s.inputs.extend_from_slice(&rows.inputs);
        s.targets.extend_from_slice(&rows.targets);
        s.vertical.extend_from_slice(&rows.vertical);
        Ok(())
    }
}

/// What [`import_into`] read: the store header, the messages per topic, the pieces dropped.
#[derive(Debug, Clone)]
pub struct Summary {
    /// The store header (`sources`: one per input file).
    pub header: StoreHeader,
    /// Messages read per topic (logs only).
    pub messages: BTreeMap<String, u64>,
    /// Pieces between gaps (`split = "gap"`) too short for one sample, left out.
    pub dropped_segments: usize,
}

/// The store header an import through `mapping` onto `robot` writes, before any file is read.
pub fn store_header(mapping: &Mapping, robot: &Robot, files: &[PathBuf]) -> StoreHeader {
    let kind = match mapping.task {
        Task::Contact => TargetKind::Contact,
        Task::Grf => TargetKind::Grf,
        Task::Momentum => TargetKind::Com,
    };
    let names = if mapping.labels {
        target_names(kind, robot)
    } else {
        Vec::new()
    };
    StoreHeader {
        format: match mapping.task {
            Task::Contact => Format::UmichContact,
            Task::Grf => Format::QuadsdkGrf,
            Task::Momentum => Format::GeneratedCom,
        },
        robot: mapping.robot.clone(),
        rate_hz: Some(mapping.rate_hz),
        channels: channels(&input_channels(mapping, robot)),
        targets: Targets {
            kind,
            columns: names.len(),
            names,
            vertical: if mapping.task == Task::Grf && mapping.labels {
                crate::formats::vertical_label_names(robot)
            } else {
                Vec::new()
            },
        },
        generator: None,
        sources: files.iter().map(|f| f.display().to_string()).collect(),
    }
}

/// Reads every input through `mapping` onto `robot` and builds the store's header and sequences
/// in memory; see [`import_into`] for an import that holds a bounded amount.
///
/// # Errors
/// [`ImportError`] naming the file, the topic or column and the field.
pub fn import(
    mapping: &Mapping,
    robot: &Robot,
    inputs: &[PathBuf],
    progress: &mut dyn Progress,
) -> Result<Imported, ImportError> {
    let mut sequences: Vec<Sequence> = Vec::new();
    let summary = import_into(mapping, robot, inputs, progress, &mut sequences)?;
    Ok(Imported {
        header: summary.header,
        sequences,
        messages: summary.messages,
        dropped_segments: summary.dropped_segments,
    })
}

/// Reads every input through `mapping` onto `robot`, handing each sequence's rows to `sink` a
/// block at a time. Every input is opened and every topic and field checked against its schema
/// (and every name against the URDF) before any message is read.
///
/// With `split = "file"` a log is streamed: each signal's samples are kept only until every
/// clock tick that needs them is made (the reader holds one chunk, the resampler the samples
/// since the slowest signal's latest one), and rows go to `sink` in blocks of [`BLOCK_TICKS`];
/// with `split = "gap"`, and for CSV and `.npz` inputs, a file's values are read whole first.
///
/// # Errors
/// [`ImportError`] naming the file, the topic or column and the field; `sink` may have received
/// rows of the files before (a [`StoreWriter`] dropped unfinished leaves no store).
pub fn import_into(
    mapping: &Mapping,
    robot: &Robot,
    inputs: &[PathBuf],
    progress: &mut dyn Progress,
    sink: &mut dyn Sink,
) -> Result<Summary, ImportError> {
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
    let mut dropped_segments = 0;
    for (file, b) in files.iter().zip(bound) {
        let source = file.display().to_string();
        let ctx = Context {
            mapping,
            robot,
            plan: &plan,
            file,
        };
        match (b, mapping.split) {
            (Some(b), Split::File) => {
                let templates = b.templates();
                sink.begin(&sequence_name(file), &source)?;
                let mut resampler = Resampler::new(&ctx, &templates);
                log::stream(
                    b,
                    &plan,
                    signals,
                    progress,
                    &mut done,
                    total,
                    &mut messages,
                    &mut |s, t, values| resampler.push(s, t, values, sink),
                )?;
                resampler.finish(sink)?;
            }
            (b, split) => {
                let reads = match b {
                    Some(b) => {
                        log::read(b, &plan, signals, progress, &mut done, total, &mut messages)?
                    }
                    None if input_kind(file) == InputKind::Npz => {
                        npz::read(file, &plan, &mapping.npz, signals)?
                    }
                    None => csv::read(file, &plan, &mapping.csv, signals)?,
                };
                if split == Split::File {
                    sink.begin(&sequence_name(file), &source)?;
                    let mut resampler = Resampler::new(&ctx, &reads);
                    for (s, r) in reads.iter().enumerate() {
                        let w = r.series.width;
                        for (k, &t) in r.series.times.iter().enumerate() {
                            resampler.push(s, t, &r.series.values[k * w..(k + 1) * w], sink)?;
                        }
                    }
                    resampler.finish(sink)?;
                } else {
                    dropped_segments += assemble(&ctx, &reads, &source, sink)?;
                }
            }
        }
    }
    progress.finish();
    Ok(Summary {
        header: store_header(mapping, robot, &files),
        messages,
        dropped_segments,
    })
}

/// One input file being imported.
struct Context<'a> {
    mapping: &'a Mapping,
    robot: &'a Robot,
    plan: &'a Plan,
    file: &'a Path,
}

impl Context<'_> {
    fn file_err(&self, problem: String) -> ImportError {
        ImportError::File {
            file: self.file.to_path_buf(),
            problem,
        }
    }

    /// The error for a tick signal `r` has no sample for within its tolerance.
    fn miss(&self, r: &Read, m: resample::Miss) -> ImportError {
        let sig = &self.plan.signals[r.signal];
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
            if self.mapping.split == Split::File {
                "; a gap in the log: raise tolerance_s, or split = \"gap\" with max_gap_s"
            } else {
                ""
            }
        );
        match r.origin {
            Origin::Csv => ImportError::Csv {
                file: self.file.to_path_buf(),
                location: String::new(),
                column: r.field.clone(),
                problem,
            },
            Origin::Npz => ImportError::Data(crate::DataError::Npz {
                path: self.file.to_path_buf(),
                key: r.field.clone(),
                problem,
            }),
            Origin::Log => ImportError::Field {
                file: self.file.to_path_buf(),
                topic: r.topic.clone(),
                field: r.field.clone(),
                problem,
            },
        }
    }

    /// The error for signals that overlap for less than one tick period.
    fn too_short(&self, first: (i64, &Read), last: (i64, &Read)) -> ImportError {
        let rate = self.mapping.rate_hz;
        self.file_err(format!(
            "shorter than one sample at rate_hz = {}: the signals overlap from {:.6} s ({} starts) to {:.6} s ({} ends), {:.6} s, less than {:.6} s",
            rate,
            secs(first.0),
            where_of(first.1),
            secs(last.0),
            where_of(last.1),
            secs(last.0 - first.0).max(0.0),
            1.0 / rate
        ))
    }

    /// Aligns `series` (source `r`'s samples) to `ticks`, into `data` (one block of the signals'
    /// values, `ticks.len()` rows each).
    fn align_into(
        &self,
        r: &Read,
        series: &Series,
        ticks: &[i64],
        data: &mut [Vec<f64>],
    ) -> Result<(), ImportError> {
        let sig = &self.plan.signals[r.signal];
        let aligned =
            align(series, ticks, sig.align, sig.tolerance_ns).map_err(|m| self.miss(r, m))?;
        let w = sig.width();
        let rw = r.dest.len();
        let d = &mut data[r.signal];
        for k in 0..ticks.len() {
            for (j, &c) in r.dest.iter().enumerate() {
                d[k * w + c] = aligned[k * rw + j];
            }
        }
        Ok(())
    }

    /// An empty block of `n` ticks of every signal.
    fn block(&self, n: usize) -> Vec<Vec<f64>> {
        self.plan
            .signals
            .iter()
            .map(|s| vec![0.0; n * s.width()])
            .collect()
    }
}

/// The most clock ticks made into rows at once (a block's memory is about 1 KiB a tick).
pub const BLOCK_TICKS: usize = 8192;

/// Samples handed to a [`Resampler`] between two attempts to make ticks.
const PUSHES_PER_DRAIN: usize = 4096;

/// The clock and the alignment of [`resample`], made as the samples arrive: tick `t` is made
/// once every source has a sample after it (so the samples around it are all known, exactly as
/// [`align`] on the whole series would find them), and each source keeps only its samples from
/// the last one at or before the latest tick made. The ticks run from the latest first sample to
/// the earliest last one, as [`clock`] does.
struct Resampler<'c, 'a> {
    ctx: &'c Context<'a>,
    reads: &'c [Read],
    /// Each source's samples not yet passed by the ticks.
    buffers: Vec<Series>,
    first: Vec<Option<i64>>,
    last: Vec<Option<i64>>,
    /// The first tick, once every source has a sample.
    start: Option<i64>,
    /// The next tick's index.
    next: u64,
    pushes: usize,
    carry: Carry,
}

impl<'c, 'a> Resampler<'c, 'a> {
    fn new(ctx: &'c Context<'a>, reads: &'c [Read]) -> Self {
        Self {
            ctx,
            reads,
            buffers: reads.iter().map(|r| Series::new(r.dest.len())).collect(),
            first: vec![None; reads.len()],
            last: vec![None; reads.len()],
            start: None,
            next: 0,
            pushes: 0,
            carry: Carry::default(),
        }
    }

    /// Source `s`'s sample at `t` (not before its last one).
    fn push(
        &mut self,
        s: usize,
        t: i64,
        values: &[f64],
        sink: &mut dyn Sink,
    ) -> Result<(), ImportError> {
        let b = &mut self.buffers[s];
        b.times.push(t);
        b.values.extend_from_slice(values);
        self.first[s].get_or_insert(t);
        self.last[s] = Some(t);
        self.pushes += 1;
        if self.pushes >= PUSHES_PER_DRAIN {
            self.pushes = 0;
            self.drain(false, sink)?;
        }
        Ok(())
    }

    /// Makes every tick that can be made: those before every source's last sample, or with
    /// `end`, those up to the earliest last sample.
    fn drain(&mut self, end: bool, sink: &mut dyn Sink) -> Result<(), ImportError> {
        let Some(newest) = self.last.iter().copied().min().flatten() else {
            return Ok(()); // a source without samples yet
        };
        let start = *self
            .start
            .get_or_insert_with(|| self.first.iter().filter_map(|&t| t).max().unwrap_or(newest));
        let limit = if end { newest } else { newest - 1 };
        let rate = self.ctx.mapping.rate_hz;
        loop {
            let ticks: Vec<i64> = (self.next..)
                .map(|k| resample::tick(start, k, rate))
                .take_while(|&t| t <= limit)
                .take(BLOCK_TICKS)
                .collect();
            if ticks.is_empty() {
                return Ok(());
            }
            let mut data = self.ctx.block(ticks.len());
            for (r, b) in self.reads.iter().zip(&self.buffers) {
                self.ctx.align_into(r, b, &ticks, &mut data)?;
            }
            let base = usize::try_from(self.next).unwrap_or(usize::MAX);
            let rows = rows(
                self.ctx.mapping,
                self.ctx.robot,
                self.ctx.plan,
                self.ctx.file,
                base,
                ticks.len(),
                &mut data,
                &mut self.carry,
            )?;
            sink.rows(&rows)?;
            self.next += ticks.len() as u64;
            // Keep each source's samples from the last one at or before the last tick made.
            let made = ticks[ticks.len() - 1];
            for b in &mut self.buffers {
                let keep = b.times.partition_point(|&t| t <= made).saturating_sub(1);
                b.times.drain(..keep);
                b.values.drain(..keep * b.width);
            }
        }
    }

    /// Makes the last ticks, after the checks [`assemble`] makes on a whole file: every source
    /// has samples, and they overlap for at least one tick period.
    fn finish(mut self, sink: &mut dyn Sink) -> Result<(), ImportError> {
        if let Some(s) = self.first.iter().position(Option::is_none) {
            return Err(self
                .ctx
                .file_err(format!("{} has no samples", where_of(&self.reads[s]))));
        }
        let pick = |v: &[Option<i64>], latest: bool| {
            let it = v
                .iter()
                .zip(self.reads)
                .filter_map(|(t, r)| t.map(|t| (t, r)));
            if latest {
                it.max_by_key(|(t, _)| *t)
            } else {
                it.min_by_key(|(t, _)| *t)
            }
        };
        if let (Some(first), Some(last)) = (pick(&self.first, true), pick(&self.last, false)) {
            if ((last.0 - first.0) as f64) < 1e9 / self.ctx.mapping.rate_hz {
                return Err(self.ctx.too_short(first, last));
            }
        }
        self.drain(true, sink)
    }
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

/// One file's reads cut into sequences at gaps (`split = "gap"`), resampled, turned into store
/// rows and handed to `sink`; returns how many pieces were too short to keep.
fn assemble(
    ctx: &Context,
    reads: &[Read],
    source: &str,
    sink: &mut dyn Sink,
) -> Result<usize, ImportError> {
    let mapping = ctx.mapping;
    let file = ctx.file;
    if let Some(r) = reads.iter().find(|r| r.series.is_empty()) {
        return Err(ctx.file_err(format!("{} has no samples", where_of(r))));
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
    let mut kept = 0;
    let mut dropped = 0;
    let several = pieces.len() > 1;
    for (from, to) in pieces {
        let sliced: Vec<Series> = reads.iter().map(|r| r.series.slice(from, to)).collect();
        if sliced.iter().any(Series::is_empty) {
            dropped += 1;
            continue;
        }
        let first = sliced
            .iter()
            .zip(reads)
            .map(|(s, r)| (s.times[0], r))
            .max_by_key(|(t, _)| *t);
        let last = sliced
            .iter()
            .zip(reads)
            .map(|(s, r)| (s.times[s.len() - 1], r))
            .min_by_key(|(t, _)| *t);
        let (Some(first), Some(last)) = (first, last) else {
            dropped += 1;
            continue;
        };
        if ((last.0 - first.0) as f64) < period_ns {
            if several {
                dropped += 1;
                continue;
            }
            return Err(ctx.too_short(first, last));
        }
        let ticks = clock(first.0, last.0, mapping.rate_hz);
        let mut data = ctx.block(ticks.len());
        for (r, s) in reads.iter().zip(&sliced) {
            ctx.align_into(r, s, &ticks, &mut data)?;
        }
        let name = if several {
            format!("{}-{}", sequence_name(file), kept + dropped + 1)
        } else {
            sequence_name(file)
        };
        let rows = rows(
            mapping,
            ctx.robot,
            ctx.plan,
            file,
            0,
            ticks.len(),
            &mut data,
            &mut Carry::default(),
        )?;
        sink.begin(&name, source)?;
        sink.rows(&rows)?;
        kept += 1;
    }
    if kept == 0 {
        return Err(ctx.file_err(format!(
            "no piece between gaps (max_gap_s = {}) holds one sample at rate_hz = {}",
            mapping.max_gap_s.unwrap_or(0.0),
            mapping.rate_hz
        )));
    }
    Ok(dropped)
}

/// The store rows of a sequence's ticks `base..base + n`, made from the aligned signals.
pub struct Rows {
    /// `n`.
    pub samples: usize,
    /// `[n, W]`.
    pub inputs: Vec<f32>,
    /// `[n, T]`.
    pub targets: Vec<f32>,
    /// `[n, V]`, empty without vertical labels.
    pub vertical: Vec<f32>,
}

/// What a sequence's rows carry from one block of ticks to the next: each foot's contact
/// hysteresis.
#[derive(Debug, Clone, Default)]
struct Carry {
    hysteresis: Vec<labels::Hysteresis>,
}

/// The store rows of `n` ticks (`base..base + n` of the sequence) from the aligned signals.
#[allow(clippy::too_many_arguments)]
fn rows(
    mapping: &Mapping,
    robot: &Robot,
    plan: &Plan,
    file: &Path,
    base: usize,
    n: usize,
    data: &mut [Vec<f64>],
    carry: &mut Carry,
) -> Result<Rows, ImportError> {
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
                .map_err(|e| file_err(format!("sample {}: forward kinematics: {e}", base + k)))?;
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
        _ if !mapping.labels => (Vec::new(), Vec::new()),
        Task::Contact => (
            contact_targets(mapping, plan, data, n, &mut carry.hysteresis)?,
            Vec::new(),
        ),
        Task::Grf => grf_targets(mapping, plan, file, data, base, n)?,
        Task::Momentum => (
            momentum_targets(mapping, robot, plan, file, data, base, n)?,
            Vec::new(),
        ),
    };
    for (what, values) in [
        ("inputs", &inputs),
        ("targets", &targets),
        ("vertical labels", &vertical),
    ] {
        if let Some(i) = values.iter().position(|x| !x.is_finite()) {
            return Err(file_err(format!(
                "the store's {what} leave f32's range at sample {} (a value logged beyond 3.4e38, or scaled there)",
                base + i / (values.len() / n.max(1)).max(1)
            )));
        }
    }
    Ok(Rows {
        samples: n,
        inputs,
        targets,
        vertical,
    })
}

fn contact_targets(
    mapping: &Mapping,
    plan: &Plan,
    data: &[Vec<f64>],
    n: usize,
    hysteresis: &mut Vec<labels::Hysteresis>,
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
                if hysteresis.len() != nf {
                    *hysteresis = vec![
                        labels::Hysteresis::new(
                            spec.threshold_n.unwrap_or(0.0),
                            spec.on_n.unwrap_or(1),
                            spec.off_n.unwrap_or(1),
                        );
                        nf
                    ];
                }
                for (k, &x) in force.iter().enumerate() {
                    out[k * nf + f] = f32::from(u8::from(hysteresis[f].step(x)));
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
    base: usize,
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
                    "orientation at tick {}: quaternion (x, y, z, w) = ({}, {}, {}, {}) has zero length",
                    base + k, o[0], o[1], o[2], o[3]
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

/// The centroidal momentum labels, `[n, 6]`: `tree.centroidal_momentum(q, dq)` of each tick's
/// joint positions and velocities (after the mapping's sign, scale and offset, so the values the
/// store's q and dq columns hold, before their rounding to f32), the base fixed at the identity:
/// linear (kg m/s) then angular about the CoM (kg m^2/s), as the generated Solo set's labels.
fn momentum_targets(
    mapping: &Mapping,
    robot: &Robot,
    plan: &Plan,
    file: &Path,
    data: &[Vec<f64>],
    base: usize,
    n: usize,
) -> Result<Vec<f32>, ImportError> {
    let nj = plan.joints.len();
    let index = |s: &str| plan.signals.iter().position(|p| p.name == s);
    let missing = |s: &str| ImportError::Mapping {
        path: mapping.path.clone(),
        problem: format!("task = \"momentum\" needs [signals.{s}] read from the file"),
    };
    let qi = index("q").ok_or_else(|| missing("q"))?;
    let dqi = index("dq").ok_or_else(|| missing("dq"))?;
    let mut targets = Vec::with_capacity(n * 6);
    for k in 0..n {
        let q = &data[qi][k * nj..(k + 1) * nj];
        let dq = &data[dqi][k * nj..(k + 1) * nj];
        let h = robot
            .tree
            .centroidal_momentum(q, dq)
            .map_err(|e| ImportError::File {
                file: file.to_path_buf(),
                problem: format!("sample {}: centroidal momentum: {e}", base + k),
            })?;
        targets.extend(h.iter().map(|&x| x as f32));
    }
    Ok(targets)
}

/// The planned signal named `name`, if read from files.
pub fn planned<'a>(plan: &'a Plan, name: &str) -> Option<&'a PlannedSignal> {
    plan.signals.iter().find(|s| s.name == name)
}
