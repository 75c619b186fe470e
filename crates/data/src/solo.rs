//! The Solo centroidal momentum data set of the paper's experiments (synthetic: random joint
//! states labelled with their centroidal momentum), generated from the robot description.
//!
//! - Samples: one `ChaCha8Rng::seed_from_u64(seed)` draws every state in order with
//!   `tree.sample_state` (positions uniform in the limits clipped to [-pi, pi], velocities uniform
//!   in +-min(velocity limit, pi)); the label is `tree.centroidal_momentum(q, dq)` with the base at
//!   the identity: linear (kg m/s) then angular about the CoM (kg m^2/s).
//! - Split: a seeded shuffle of the sample indices (`ChaCha8Rng::seed_from_u64(seed)` on stream 1,
//!   `SliceRandom::shuffle`), then `train = floor(0.70 N)`, `val = floor(0.15 N)`, `test = the rest`
//!   (so the test set takes the rounding: N = 100,000 gives 70,000 / 15,000 / 15,000; N = 10 gives
//!   7 / 1 / 2). Train and val keep the shuffled order.
//! - The test set is extended by its whole orbit under the robot's largest group (k4 for Solo):
//!   row `i * |G| + k` is test sample `i` acted on by group element `k` (element 0 is the identity):
//!   `(rho_Q(g) q, rho_Q(g) dq, (R_g (+) det(R_g) R_g) h)`.
//! - Store: sequences `train`, `val`, `test` with inputs `[q, dq]` (robot joint order) and targets
//!   `h`, both f32; plus `solo-com.npz` with all N samples in generation order before the split:
//!   `X [N, 2 n_joints]` (q then dq) and `Y [N, 6]`, both **f64**.

use super::error::DataError;
use super::formats::{robot_file, target_names, Format, TargetKind};
use super::store::{
    channels, load_store, npz_bytes, read_manifest, write_store_with, Generator, Manifest,
    Sequence, StoreHeader, Targets, MANIFEST,
};
use mshgnn_morphology::{Group, Representation, Robot};
use nalgebra::DVector;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::Path;

/// Name of the file holding all samples before the split.
pub const SOLO_COM_FILE: &str = "solo-com.npz";

/// Largest [`SoloStore::orbit_defect`] of a robot that counts as exactly symmetric under the group
/// (above it, a caller should warn that the orbit labels are not the recomputed momenta).
pub const ORBIT_DEFECT_TOLERANCE: f64 = 1e-6;

/// Generated states and labels, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct SoloSamples {
    /// Joints per state.
    pub joints: usize,
    /// `[N, joints]`, robot joint order.
    pub q: Vec<f64>,
    /// `[N, joints]`.
    pub dq: Vec<f64>,
    /// `[N, 6]`: linear then angular momentum.
    pub h: Vec<f64>,
}

impl SoloSamples {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.h.len() / 6
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.h.is_empty()
    }

    /// Sample `i`: `(q, dq, h)`.
    pub fn sample(&self, i: usize) -> (&[f64], &[f64], [f64; 6]) {
        let n = self.joints;
        let mut h = [0.0; 6];
        h.copy_from_slice(&self.h[6 * i..6 * i + 6]);
        (&self.q[n * i..n * (i + 1)], &self.dq[n * i..n * (i + 1)], h)
    }

    fn with_capacity(joints: usize, n: usize) -> Self {
        Self {
            joints,
            q: Vec::with_capacity(n * joints),
            dq: Vec::with_capacity(n * joints),
            h: Vec::with_capacity(n * 6),
        }
    }

    fn push(&mut self, q: &[f64], dq: &[f64], h: &[f64; 6]) {
        self.q.extend_from_slice(q);
        self.dq.extend_from_slice(dq);
        self.h.extend_from_slice(h);
    }

    /// The samples at `indices`, in that order.
    pub fn select(&self, indices: &[usize]) -> SoloSamples {
        let mut out = SoloSamples::with_capacity(self.joints, indices.len());
        for &i in indices {
            let (q, dq, h) = self.sample(i);
            out.push(q, dq, &h);
        }
        out
    }

    /// Store rows: inputs `[q, dq]` and targets `h`, as f32.
    pub fn to_sequence(&self, name: &str, split: Option<&str>) -> Sequence {
        let n = self.joints;
        let mut inputs = Vec::with_capacity(self.len() * 2 * n);
        for i in 0..self.len() {
            inputs.extend(self.q[n * i..n * (i + 1)].iter().map(|&v| v as f32));
            inputs.extend(self.dq[n * i..n * (i + 1)].iter().map(|&v| v as f32));
        }
        Sequence {
            name: name.to_string(),
            inputs,
            targets: self.h.iter().map(|&v| v as f32).collect(),
            samples: self.len(),
            split: split.map(String::from),
            vertical: Vec::new(),
        }
    }
}

fn robot_error(robot: &Robot, problem: String) -> DataError {
    DataError::Robot {
        robot_file: robot_file(robot),
        problem,
    }
}

/// Told how far a long generation has got, so that a caller can draw a progress bar; the library
/// draws nothing itself. `()` reports nowhere.
pub trait Progress {
    /// `done` of `total` items of the step `what` (e.g. "sampling states") are finished. Called
    /// every few thousand items, not for each one.
    fn update(&mut self, what: &'static str, done: usize, total: usize);

    /// The step is finished.
    fn finish(&mut self) {}
}

impl Progress for () {
    fn update(&mut self, _what: &'static str, _done: usize, _total: usize) {}
}

/// Draws `samples` states with one RNG seeded by `seed` and labels each with its centroidal
/// momentum. Deterministic: the same robot, count and seed give the same values.
pub fn generate_solo(robot: &Robot, samples: usize, seed: u64) -> Result<SoloSamples, DataError> {
    generate_solo_with(robot, samples, seed, &mut ())
}

/// [`generate_solo`], reporting to `progress` as it goes.
pub fn generate_solo_with(
    robot: &Robot,
    samples: usize,
    seed: u64,
    progress: &mut dyn Progress,
) -> Result<SoloSamples, DataError> {
    const WHAT: &str = "sampling states";
    let tree = &robot.tree;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = SoloSamples::with_capacity(tree.joints.len(), samples);
    for i in 0..samples {
        let (q, dq) = tree.sample_state(&mut rng);
        let h = tree
            .centroidal_momentum(&q, &dq)
            .map_err(|e| robot_error(robot, format!("sample {i}: centroidal momentum: {e}")))?;
        out.push(&q, &dq, &h);
        if i % 4096 == 0 {
            progress.update(WHAT, i, samples);
        }
    }
    progress.finish();
    Ok(out)
}

/// Sample indices of the three splits (see the module documentation for the rounding).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SoloSplit {
    /// 70 %.
    pub train: Vec<usize>,
    /// 15 %.
    pub val: Vec<usize>,
    /// The rest (about 15 %).
    pub test: Vec<usize>,
}

/// Split sizes for `samples`: `(floor(0.70 N), floor(0.15 N), the rest)`.
pub fn split_sizes(samples: usize) -> (usize, usize, usize) {
    let n = samples as u128;
    let train = (n * 70 / 100) as usize;
    let val = (n * 15 / 100) as usize;
    (train, val, samples - train - val)
}

/// Shuffles `0..samples` with `seed` (stream 1 of ChaCha8) and cuts it 70/15/15.
pub fn split_indices(samples: usize, seed: u64) -> SoloSplit {
    let mut indices: Vec<usize> = (0..samples).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(1);
    indices.shuffle(&mut rng);
    let (train, val, _) = split_sizes(samples);
    let test = indices.split_off(train + val);
    let val_part = indices.split_off(train);
    SoloSplit {
        train: indices,
        val: val_part,
        test,
    }
}

/// The robot's largest group (most elements; ties go to the first key in name order), or the
/// trivial group when it has none.
pub fn largest_group(robot: &Robot) -> Result<Group, DataError> {
    let mut best: Option<Group> = None;
    for key in robot.group_keys() {
        let g = robot
            .group(&key)
            .map_err(|e| robot_error(robot, format!("group {key}: {e}")))?;
        if best.as_ref().is_none_or(|b| g.order() > b.order()) {
            best = Some(g);
        }
    }
    Ok(best.unwrap_or_else(|| Group::trivial(&robot.tree)))
}

/// Extends `data` by its orbit under `group`: row `i * |G| + k` is sample `i` acted on by element
/// `k`: `(rho_Q(g) q, rho_Q(g) dq, act_momentum(h))`.
pub fn orbit_extend(robot: &Robot, group: &Group, data: &SoloSamples) -> SoloSamples {
    let reps: Vec<Representation> = group
        .elements
        .iter()
        .map(|e| Representation::new(&e.action, &robot.tree))
        .collect();
    let mut out = SoloSamples::with_capacity(data.joints, data.len() * reps.len());
    for i in 0..data.len() {
        let (q, dq, h) = data.sample(i);
        let qv = DVector::from_column_slice(q);
        let dqv = DVector::from_column_slice(dq);
        for rep in &reps {
            let gq = rep.act_joints(&qv);
            let gdq = rep.act_joints(&dqv);
            out.push(gq.as_slice(), gdq.as_slice(), &rep.act_momentum(&h));
        }
    }
    out
}

/// Largest relative difference between orbit labels (`act_momentum`) and the momentum
/// recomputed from the transformed states, over the first `limit` rows of an orbit-extended set:
/// `max |h_g - h(g.q, g.dq)| / max(|h(g.q, g.dq)|, 1e-12)` (Euclidean norms). Zero (up to rounding)
/// for a robot whose description is exactly symmetric under the group.
pub fn orbit_defect(robot: &Robot, extended: &SoloSamples, limit: usize) -> Result<f64, DataError> {
    let mut worst: f64 = 0.0;
    for i in 0..extended.len().min(limit) {
        let (q, dq, h) = extended.sample(i);
        let r = robot
            .tree
            .centroidal_momentum(q, dq)
            .map_err(|e| robot_error(robot, format!("orbit row {i}: centroidal momentum: {e}")))?;
        let diff: f64 = h
            .iter()
            .zip(&r)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        let norm: f64 = r.iter().map(|b| b * b).sum::<f64>().sqrt();
        worst = worst.max(diff / norm.max(1e-12));
    }
    Ok(worst)
}

/// A generated Solo store, before it is written.
#[derive(Debug, Clone)]
pub struct SoloStore {
    /// Manifest fields.
    pub header: StoreHeader,
    /// `train`, `val`, `test` (orbit-extended).
    pub sequences: Vec<Sequence>,
    /// The bytes of `solo-com.npz`.
    pub com_npz: Vec<u8>,
    /// The group whose orbit extends the test set.
    pub group: Group,
    /// [`orbit_defect`] over the first 1,000 extended test rows.
    pub orbit_defect: f64,
}

/// Generates the Solo store's contents for `robot` (`robot_label` is recorded as given).
pub fn build_solo_store(
    robot: &Robot,
    robot_label: &str,
    samples: usize,
    seed: u64,
) -> Result<SoloStore, DataError> {
    build_solo_store_with(robot, robot_label, samples, seed, &mut ())
}

/// [`build_solo_store`], reporting the sampling to `progress`.
pub fn build_solo_store_with(
    robot: &Robot,
    robot_label: &str,
    samples: usize,
    seed: u64,
    progress: &mut dyn Progress,
) -> Result<SoloStore, DataError> {
    if samples == 0 {
        return Err(DataError::Invalid {
            what: "samples".into(),
            problem: "must be at least 1".into(),
        });
    }
    let data = generate_solo_with(robot, samples, seed, progress)?;
    let split = split_indices(samples, seed);
    let group = largest_group(robot)?;
    let test = orbit_extend(robot, &group, &data.select(&split.test));
    let defect = orbit_defect(robot, &test, 1000)?;
    let n = data.joints;
    let names = target_names(TargetKind::Com, robot);
    let header = StoreHeader {
        format: Format::GeneratedCom,
        robot: robot_label.to_string(),
        rate_hz: None,
        channels: channels(&[("q", n), ("dq", n)]),
        targets: Targets {
            kind: TargetKind::Com,
            columns: names.len(),
            names,
            vertical: Vec::new(),
        },
        generator: Some(Generator {
            samples,
            seed,
            group: group.key.clone(),
        }),
        sources: vec!["generated".into(); 3],
    };
    let sequences = vec![
        data.select(&split.train)
            .to_sequence("train", Some("train")),
        data.select(&split.val).to_sequence("val", Some("val")),
        test.to_sequence("test", Some("test")),
    ];
    let mut x = Vec::with_capacity(samples * 2 * n);
    for i in 0..samples {
        let (q, dq, _) = data.sample(i);
        x.extend_from_slice(q);
        x.extend_from_slice(dq);
    }
    let com_npz = npz_bytes(
        Path::new(SOLO_COM_FILE),
        &[("X", samples, 2 * n, &x), ("Y", samples, 6, &data.h)],
    )?;
    Ok(SoloStore {
        header,
        sequences,
        com_npz,
        group,
        orbit_defect: defect,
    })
}

/// Generates the Solo store and writes it into `dir`.
pub fn write_solo_store(
    dir: &Path,
    robot: &Robot,
    robot_label: &str,
    samples: usize,
    seed: u64,
) -> Result<(Manifest, SoloStore), DataError> {
    write_solo_store_with(dir, robot, robot_label, samples, seed, &mut ())
}

/// [`write_solo_store`], reporting the sampling to `progress`.
pub fn write_solo_store_with(
    dir: &Path,
    robot: &Robot,
    robot_label: &str,
    samples: usize,
    seed: u64,
    progress: &mut dyn Progress,
) -> Result<(Manifest, SoloStore), DataError> {
    // A folder that cannot take the store is refused before the samples are generated.
    crate::store::check_store_folder(dir)?;
    let mut store = build_solo_store_with(robot, robot_label, samples, seed, progress)?;
    let extra = vec![(
        SOLO_COM_FILE.to_string(),
        std::mem::take(&mut store.com_npz),
    )];
    let manifest = write_store_with(dir, &store.header, &store.sequences, &extra)?;
    if let Some((_, bytes)) = extra.into_iter().next() {
        store.com_npz = bytes;
    }
    Ok((manifest, store))
}

/// Whether `dir` holds a store at all (its `manifest.json` exists); [`check_solo_store`] tells
/// whether it is the one asked for.
pub fn store_exists(dir: &Path) -> bool {
    dir.join(MANIFEST).exists()
}

/// Checks that `dir` holds the Solo store for `robot_label` (compared as given), `samples` and
/// `seed`: format, robot, generator settings, then the whole store as [`load_store`] checks it
/// (shapes, values, checksum). Returns its manifest.
///
/// # Errors
/// [`DataError::StoreMismatch`] naming the manifest key that differs, or whatever
/// [`load_store`] finds.
pub fn check_solo_store(
    dir: &Path,
    robot_label: &str,
    samples: usize,
    seed: u64,
) -> Result<Manifest, DataError> {
    let manifest_file = dir.join(MANIFEST);
    let manifest = read_manifest(dir)?;
    let mismatch = |key: &str, found: String, wanted: String| DataError::StoreMismatch {
        path: manifest_file.clone(),
        key: key.to_string(),
        found,
        wanted,
    };
    if manifest.format != Format::GeneratedCom {
        return Err(mismatch(
            "format",
            manifest.format.to_string(),
            Format::GeneratedCom.to_string(),
        ));
    }
    if manifest.robot != robot_label {
        return Err(mismatch(
            "robot",
            manifest.robot.clone(),
            robot_label.to_string(),
        ));
    }
    match &manifest.generator {
        None => {
            return Err(mismatch(
                "generator",
                "none".into(),
                format!("samples {samples}, seed {seed}"),
            ))
        }
        Some(g) if g.samples != samples => {
            return Err(mismatch(
                "generator.samples",
                g.samples.to_string(),
                samples.to_string(),
            ))
        }
        Some(g) if g.seed != seed => {
            return Err(mismatch(
                "generator.seed",
                g.seed.to_string(),
                seed.to_string(),
            ))
        }
        Some(_) => {}
    }
    let (manifest, _) = load_store(dir)?;
    Ok(manifest)
}
