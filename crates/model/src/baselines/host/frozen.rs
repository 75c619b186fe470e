//! [`HostBaseline`]: a trained baseline's inference on the host, the training pass's forward
//! without dropout (Burn's `Dropout` is the identity outside autodiff), for `predict`, `bench`,
//! the C API and Python.

use super::pass::{self, Cache, PackedLayer, Prepared, Span};
use super::plan::{Op, Output, Plan, Shape};
use super::winograd::WinogradConv;
use crate::engine::shares;
use crate::error::ModelError;
use crate::kernel::{Isa, PackedWeight};
use crate::spec::Task;

/// Weights of at least this many values (16 MB: the CNNs' first fully connected layer, 4736 x
/// 2048) are read once per batch by every thread splitting the product's columns, not once per
/// thread's share of the batch: two shares would stream the weight from memory twice, and the
/// product of few rows is bound by that (measured 2026-12-21: 1,937 windows/s with shares
/// throughout, batch 30).
const BIG_WEIGHT: usize = 1 << 22;

/// Weights of at least this many values (1 MB: the CNNs' fully connected layers, not the MLPs'
/// 128 x 128) have their products' columns split over two threads: smaller products take less
/// than the Rayon join that splitting costs (about 30 us).
const SPLIT_WEIGHT: usize = 1 << 18;

/// Inner rows of a packed panel that one pass over six output rows reads
/// ([`PackedWeight::with_k_block`]): 256 rows of a 64-column panel are 64 KB, which stay in L2
/// while the batch's row blocks go by, instead of the CNN's whole 1.2 MB panel coming from L3
/// or memory once per six rows.
const K_BLOCK: usize = 256;

/// A baseline read out of Burn once, run on host buffers.
#[derive(Debug, Clone)]
pub struct HostBaseline {
    plan: Plan,
    /// The layers' weights prepared once, by layer: fully connected layers packed (the
    /// products of few rows stream a packed weight front to back instead of `gemm` repacking
    /// it on every call), convolutions in the Winograd domain (half the multiplications;
    /// [`WinogradConv`]). `None`: layers narrower than a panel, which run on `gemm`.
    prepared: Vec<Option<Prepared>>,
    /// One per thread.
    caches: Vec<Cache>,
    /// The shares' rows joined where the whole batch goes on (two threads).
    joined: Vec<f32>,
}

impl HostBaseline {
    pub(crate) fn new(plan: Plan) -> Self {
        // Without AVX2 a packed weight runs a scalar loop: `gemm` is faster there.
        let simd = Isa::detect() != Isa::Portable;
        let prepared = (0..plan.layers.len())
            .map(|l| match plan.layers[l].shape {
                _ if !simd => None,
                Shape::Linear { d_in, d_out } if d_out >= 64 => {
                    Some(Prepared::Linear(PackedLayer {
                        w: PackedWeight::new(plan.weight(l), d_in, d_out).with_k_block(K_BLOCK),
                        split: d_in * d_out >= SPLIT_WEIGHT,
                    }))
                }
                Shape::Conv { c_in, c_out } if c_out % 64 == 0 => Some(Prepared::Conv(
                    WinogradConv::new(plan.weight(l), c_in, c_out),
                )),
                _ => None,
            })
            .collect();
        Self {
            plan,
            prepared,
            caches: vec![Cache::default()],
            joined: Vec::new(),
        }
    }

    /// This path on `threads` threads (1 or more): a batch of at least two windows is cut into
    /// that many shares, one per thread, up to the first layer of [`BIG_WEIGHT`] values, whose
    /// products and the rest then run on the whole batch with every thread.
    pub fn with_threads(mut self, threads: usize) -> Self {
        self.caches.resize_with(threads.max(1), Cache::default);
        self
    }

    /// The plan this path runs (what the ONNX export lowers).
    pub(crate) fn plan(&self) -> &Plan {
        &self.plan
    }

    /// Values per window, `history * width`.
    pub fn d_in(&self) -> usize {
        self.plan.history * self.plan.width
    }

    /// Outputs per window: the physical outputs of an MLP, the `2^feet` contact-state logits
    /// of a CNN.
    pub fn d_out(&self) -> usize {
        self.plan.n_out
    }

    /// The loss of `task` on `rows` windows `x` against `targets` (`[rows, target width]`), as
    /// [`crate::task_loss`] gives it, and the predictions as [`crate::AnyModel::forward`]'s
    /// `prediction`: a CNN's are the per-foot `(not in contact, in contact)` pairs of its argmax
    /// state (1 for the predicted class, 0 for the other), as the reference reads them; for
    /// `eval` and validation.
    ///
    /// # Errors
    /// [`ModelError::TargetLength`] for targets that do not fit; [`ModelError::Spec`] for a
    /// contact label that names no state.
    pub fn evaluate(
        &mut self,
        x: &[f32],
        rows: usize,
        task: Task,
        targets: &[f32],
    ) -> Result<(f32, Vec<f32>), ModelError> {
        let width = pass::target_width(&self.plan, task);
        if targets.len() != rows * width {
            return Err(ModelError::TargetLength {
                expected: rows * width,
                actual: targets.len(),
            });
        }
        let mut grad = Vec::new();
        let n = self.plan.n_out;
        let out = self.forward(x, rows).to_vec();
        let loss = pass::loss_of(&self.plan, &out, task, targets, rows, &mut grad)?;
        let prediction = match self.plan.output {
            Output::States { feet } => out
                .chunks_exact(n)
                .flat_map(|z| {
                    // The first largest logit, as Burn's argmax.
                    let best = z
                        .iter()
                        .enumerate()
                        .fold(0, |b, (i, &v)| if v > z[b] { i } else { b });
                    (0..feet).flat_map(move |f| {
                        let on = (best >> f & 1) as f32;
                        [1.0 - on, on]
                    })
                })
                .collect(),
            Output::Values => out,
        };
        Ok((loss, prediction))
    }

    /// Whether the outputs are contact-state logits (the CNNs).
    pub fn predicts_states(&self) -> bool {
        matches!(self.plan.output, Output::States { .. })
    }

    /// `[rows, history, width]` normalised windows to `[rows, d_out]`, borrowed until the next
    /// call; allocates nothing once its buffers have grown to the batch.
    ///
    /// # Panics
    /// If `x` holds fewer than `rows * d_in` values (a bug of the caller in this crate).
    pub fn forward(&mut self, x: &[f32], rows: usize) -> &[f32] {
        let per = self.d_in();
        assert!(x.len() >= rows * per, "fewer windows than rows");
        let threads = self.caches.len();
        let shares = threads.min(rows).max(1);
        let plan = &self.plan;
        let prepared = &self.prepared[..];
        let n = plan.ops.len();
        if shares == 1 {
            // One window: its large products still split their columns over the threads.
            let span = Span {
                first: 0,
                end: n,
                threads,
                prepared,
            };
            pass::forward_span(
                plan,
                &mut self.caches[0],
                &x[..rows * per],
                rows,
                None,
                span,
            );
            return self.caches[0].output();
        }
        // The ops before the first large layer run on shares of the batch; from there on the
        // whole batch runs on the first cache, each product on every thread (`BIG_WEIGHT`).
        let split = plan
            .ops
            .iter()
            .position(|op| matches!(*op, Op::Linear { layer, .. } if plan.weight(layer).len() >= BIG_WEIGHT))
            .unwrap_or(n);
        let bounds = shares::bounds(rows, shares);
        self.joined.clear();
        if split == 0 {
            self.joined.extend_from_slice(&x[..rows * per]);
        } else {
            let run = |cache: &mut Cache, (start, end): (usize, usize)| {
                let span = Span {
                    first: 0,
                    end: split,
                    threads: 1,
                    prepared,
                };
                pass::forward_span(
                    plan,
                    cache,
                    &x[start * per..end * per],
                    end - start,
                    None,
                    span,
                );
            };
            shares::run_each(&mut self.caches[..shares], |i, cache| run(cache, bounds[i]));
            for cache in &self.caches[..shares] {
                self.joined
                    .extend_from_slice(pass::output_of(cache, split - 1));
            }
        }
        if split == n {
            return &self.joined;
        }
        let span = Span {
            first: split,
            end: n,
            threads,
            prepared,
        };
        pass::forward_span(plan, &mut self.caches[0], &self.joined, rows, None, span);
        self.caches[0].output()
    }
}
