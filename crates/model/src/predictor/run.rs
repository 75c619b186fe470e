//! [`Predictor`]: a loaded run's network between physical windows and physical predictions.

use super::columns::{input_columns, output_columns, OutputColumn};
use super::heads::{contact_from_pairs, contact_from_states};
use crate::baselines::host::HostBaseline;
use crate::checkpoint::{files, Checkpoint, CheckpointError};
use crate::error::ModelError;
use crate::frozen::{FrozenNet, Workspace};
use crate::hgnn::batch::normalize_host;
use crate::hgnn::network::Network;
use crate::spec::{ModelSpec, Task};
use crate::standardize::Standardizer;

/// What runs the network: the frozen host path for the graph networks (a control loop's path),
/// the baselines' host path for every baseline ([`HostBaseline`]).
#[derive(Debug)]
enum Engine {
    Frozen(FrozenNet, Box<Workspace>),
    Host(Box<HostBaseline>),
}

/// A trained network that takes windows in physical units, in the column order of
/// [`Predictor::input_columns`], and gives predictions in physical units, one row of
/// [`Predictor::columns`] per window.
///
/// It applies what training applied around the network: the input standardisation of
/// history-1 runs before it, and the inverse of the target standardisation (momentum) after
/// it, so a momentum comes out in kg m/s and kg m^2/s; contact logits become a probability and a
/// state per foot.
#[derive(Debug)]
pub struct Predictor {
    net: Network,
    engine: Engine,
    inputs: Option<Standardizer>,
    targets: Option<Standardizer>,
    columns: Vec<OutputColumn>,
    input_names: Vec<String>,
    feet: usize,
    scratch: Vec<f32>,
    /// The window slices of the last call, emptied: only its allocation is kept (see
    /// [`recycle`]).
    refs: Vec<&'static [f32]>,
    raw: Vec<f32>,
    out: Vec<f32>,
}

impl Predictor {
    /// The predictor of a loaded checkpoint.
    ///
    /// # Errors
    ///
    /// [`ModelError::TensorRead`] if a graph network's weights cannot be read back.
    pub fn new(checkpoint: &Checkpoint) -> Result<Self, ModelError> {
        let net = checkpoint.net.clone();
        let engine = match (
            checkpoint.model.graph(),
            checkpoint.model.host_baseline(&net)?,
        ) {
            (Some(graph), _) => {
                Engine::Frozen(FrozenNet::new(graph, &net.encoder)?, Box::default())
            }
            (None, Some(host)) => Engine::Host(Box::new(host)),
            (None, None) => {
                return Err(ModelError::Spec(
                    "a model that is neither a graph network nor a baseline".into(),
                ))
            }
        };
        let tree = &checkpoint.robot.tree;
        let (joints, feet) = (tree.joint_names(), tree.foot_names());
        let columns = output_columns(&checkpoint.spec, &feet);
        let input_names = input_columns(&net.encoder.layout, &joints, &feet);
        Ok(Self {
            engine,
            inputs: checkpoint.standardization.inputs.clone(),
            targets: checkpoint.standardization.targets.clone(),
            columns,
            input_names,
            feet: feet.len(),
            net,
            scratch: Vec::new(),
            refs: Vec::new(),
            raw: Vec::new(),
            out: Vec::new(),
        })
    }

    /// Loads the run folder (or weights file inside one) at `path` with its own robot copy, on
    /// the CPU, refusing files changed since training.
    ///
    /// # Errors
    ///
    /// As [`crate::checkpoint::load_checkpoint`]; [`CheckpointError::Model`] when the
    /// network's weights cannot be read back.
    pub fn load(path: &std::path::Path) -> Result<Self, CheckpointError> {
        let device = crate::backend::ndarray();
        let checkpoint = crate::checkpoint::load_checkpoint(
            path,
            crate::checkpoint::RobotSource::RunFolder,
            &device,
        )?;
        Self::new(&checkpoint).map_err(|source| CheckpointError::Model {
            path: checkpoint.run_dir.join(files::CONFIG),
            source,
        })
    }

    /// The model spec of the run.
    pub fn spec(&self) -> &ModelSpec {
        &self.net.spec
    }

    /// Time steps per window.
    pub fn history(&self) -> usize {
        self.net.encoder.history
    }

    /// Columns per time step.
    pub fn width(&self) -> usize {
        self.net.encoder.layout.width
    }

    /// Values per window: `history * width`, time-major.
    pub fn window_len(&self) -> usize {
        self.history() * self.width()
    }

    /// The names of one time step's columns, in order.
    pub fn input_columns(&self) -> &[String] {
        &self.input_names
    }

    /// The physical output columns, in order.
    pub fn columns(&self) -> &[OutputColumn] {
        &self.columns
    }

    /// Numbers per window of [`Predictor::predict`]'s output.
    pub fn n_out(&self) -> usize {
        self.columns.len()
    }

    /// Predicts a batch of physical windows: `[batch, n_out]` row-major in physical units,
    /// borrowed until the next call.
    ///
    /// # Errors
    ///
    /// [`ModelError::EmptyBatch`], [`ModelError::WindowLength`] for a window of the wrong size,
    /// [`ModelError::NonFinite`] naming the first window whose prediction is NaN or infinite.
    pub fn predict(&mut self, windows: &[&[f32]]) -> Result<&[f32], ModelError> {
        let expected = self.window_len();
        crate::error::check_windows(windows, expected)?;
        self.scratch.clear();
        for w in windows {
            self.scratch.extend_from_slice(w);
        }
        self.run()
    }

    /// Predicts windows laid end to end in one buffer, `[batch, history, width]` row-major (as a
    /// C array or a NumPy array holds them): the same as [`Predictor::predict`] on its
    /// `window_len()` chunks.
    ///
    /// # Errors
    ///
    /// [`ModelError::EmptyBatch`] for an empty buffer, [`ModelError::WindowLength`] naming the
    /// last window when the length is not a multiple of `window_len()`, and
    /// [`ModelError::NonFinite`] as [`Predictor::predict`].
    pub fn predict_flat(&mut self, windows: &[f32]) -> Result<&[f32], ModelError> {
        if windows.is_empty() {
            return Err(ModelError::EmptyBatch);
        }
        let expected = self.window_len();
        if !windows.len().is_multiple_of(expected) {
            return Err(ModelError::WindowLength {
                index: windows.len() / expected,
                expected,
                actual: windows.len() % expected,
            });
        }
        self.scratch.clear();
        self.scratch.extend_from_slice(windows);
        self.run()
    }

    /// Runs the windows in `scratch` (a positive number of whole windows): the input
    /// standardisation, the network, the heads. In a steady loop it allocates nothing on the
    /// frozen path: every buffer, the window slices' included, is kept from the last call.
    fn run(&mut self) -> Result<&[f32], ModelError> {
        let expected = self.window_len();
        // A NaN must not reach the network: the per-window normalisation's min/max would drop
        // it, and the prediction would look finite.
        if let Some(at) = self.scratch.iter().position(|v| !v.is_finite()) {
            let width = self.width();
            return Err(ModelError::NonFiniteInput {
                index: at / expected,
                step: at % expected / width,
                column: self.input_names[at % width].clone(),
            });
        }
        if let Some(s) = &self.inputs {
            s.apply(&mut self.scratch);
        }
        let mut refs = recycle(std::mem::take(&mut self.refs));
        refs.extend(self.scratch.chunks(expected));
        let batch = refs.len();
        let mut states = false;
        match &mut self.engine {
            Engine::Frozen(frozen, ws) => {
                let raw = frozen.predict(&refs, ws)?;
                self.raw.clear();
                self.raw.extend_from_slice(raw);
            }
            Engine::Host(host) => {
                // The same per-window normalisation the Burn model's inputs get.
                let windows = normalize_host(&self.net.encoder, &refs);
                states = host.predicts_states();
                let raw = host.forward(&windows.data, batch);
                self.raw.clear();
                self.raw.extend_from_slice(raw);
            }
        }
        self.refs = recycle(refs);
        let n_out = self.columns.len();
        self.out.clear();
        self.out.resize(batch * n_out, 0.0);
        match self.net.spec.task {
            Task::Contact if states => {
                let per = self.raw.len() / batch;
                for (s, o) in self.raw.chunks(per).zip(self.out.chunks_mut(n_out)) {
                    contact_from_states(s, self.feet, o);
                }
            }
            Task::Contact => contact_from_pairs(&self.raw, &mut self.out),
            Task::Grf | Task::Com => {
                self.out.copy_from_slice(&self.raw);
                if let Some(t) = &self.targets {
                    t.invert(&mut self.out);
                }
            }
        }
        if let Some(at) = self.out.iter().position(|v| !v.is_finite()) {
            return Err(ModelError::NonFinite {
                index: at / n_out,
                column: self.columns[at % n_out].name.clone(),
            });
        }
        Ok(&self.out)
    }
}

/// An emptied vector of slices with another lifetime, on the same allocation: collecting a
/// `Vec`'s own `into_iter().map(..)` reuses its buffer when the element layouts match (the
/// standard library's docs of `impl FromIterator for Vec`, "In-place iteration optimization"),
/// and an empty vector holds no borrow to outlive. Were that ever not done, this would only
/// allocate again, never be wrong.
fn recycle<'a, 'b>(mut refs: Vec<&'a [f32]>) -> Vec<&'b [f32]> {
    refs.clear();
    refs.into_iter().map(|_| -> &'b [f32] { &[] }).collect()
}
