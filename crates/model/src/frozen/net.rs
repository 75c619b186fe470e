//! [`FrozenNet`]: a trained model's weights read out of Burn once and folded, and its
//! [`predict`](FrozenNet::predict).

use super::folded::{Dense, Folded, StepWeights};
use super::workspace::{Workspace, DEBT_PER_BUSY};
use crate::error::ModelError;
use crate::hgnn::encoder::InputEncoder;
use crate::hgnn::host::{DecoderMaps, HostLinear, HostWeights};
use crate::hgnn::model::MsHgnn;
use crate::hgnn::plan::Plan;
use crate::kernel::{add_inplace, fill_rows, gemm_acc, split_point, PackedWeight};
use mshgnn_graph::PerType;
use std::sync::Arc;

/// A trained network ready for fast inference on the CPU, without Burn.
///
/// Cloning is cheap: clones share the folded weights (a two-thread [`Workspace`] whose caller
/// went on without its helper lets the helper finish on its own reference to them).
#[derive(Debug, Clone)]
pub struct FrozenNet(pub(super) Arc<Folded>);

impl FrozenNet {
    /// Reads `model`'s weights (on any device, with or without autodiff) and folds them.
    ///
    /// `encoder` must be the one the model was built with ([`crate::Network::encoder`]).
    ///
    /// # Errors
    ///
    /// [`ModelError::TensorRead`] if a weight cannot be read back; [`ModelError::Spec`] if the
    /// encoder does not match the model's input widths.
    pub fn new(model: &MsHgnn, encoder: &InputEncoder) -> Result<Self, ModelError> {
        let weights = HostWeights::read(&model.core)?;
        Self::fold(&model.core.plan, &weights, &model.maps, encoder)
    }

    /// Folds host weights laid out as `plan` says (the plain-Rust half of [`FrozenNet::new`]).
    pub(super) fn fold(
        plan: &Arc<Plan>,
        weights: &HostWeights,
        maps: &DecoderMaps,
        encoder: &InputEncoder,
    ) -> Result<Self, ModelError> {
        if encoder.in_widths() != plan.in_widths.0 {
            return Err(ModelError::Spec(format!(
                "encoder widths {:?} do not match the model's {:?}",
                encoder.in_widths(),
                plan.in_widths.0
            )));
        }
        let h = plan.hidden;
        let encoders = PerType::from_fn(|t| match (&weights.encoders[t], plan.encoded[t]) {
            (Some(lin), true) => Some(Dense::from_host(lin)),
            _ => None,
        });
        let steps: Vec<Vec<StepWeights>> = plan
            .layers
            .iter()
            .zip(&weights.layers)
            .map(|(layer, convs)| {
                layer
                    .steps
                    .iter()
                    .map(|step| {
                        let (mut w, mut b) = (vec![0.0; h * h], vec![0.0; h]);
                        for &e in &step.roots {
                            add_inplace(&mut w, &convs[e].root.w);
                            add_inplace(&mut b, &convs[e].rel.b);
                        }
                        StepWeights {
                            root: Dense::new(&w, &b, h, h),
                            rels: step
                                .messages
                                .iter()
                                .map(|m| PackedWeight::new(&convs[m.relation].rel.w, h, h))
                                .collect(),
                        }
                    })
                    .collect()
            })
            .collect();
        let base_mlp = weights
            .base_mlp
            .as_ref()
            .map(|[a, b]| (Dense::from_host(a), Dense::from_host(b)));
        let (decoder, decoder_bias, n_out) = fold_decoder(&weights.decoder, maps);
        let split = steps
            .first()
            .and_then(|l| l.first())
            .map_or(0, |s| split_point(&s.root.w));
        Ok(Self(Arc::new(Folded {
            encoder: encoder.clone(),
            plan: Arc::clone(plan),
            encoders,
            steps,
            base_mlp,
            decoder,
            decoder_bias,
            n_out,
            split,
        })))
    }

    /// The folded weights, for other executors of them (`crate::export`).
    pub(crate) fn folded(&self) -> &Folded {
        &self.0
    }

    /// Outputs per sample (the width of [`MsHgnn`]'s `prediction`).
    pub fn n_out(&self) -> usize {
        self.0.n_out
    }

    /// Values per window: `history * width` of one time step.
    pub fn window_len(&self) -> usize {
        self.0.encoder.history * self.0.encoder.layout.width
    }

    /// Predicts a batch of physical windows (`[history, width]` each, row-major): normalisation,
    /// morphological encoder, network and decoder. Returns `[batch, n_out]` row-major, borrowed
    /// from `ws`.
    ///
    /// # Errors
    ///
    /// [`ModelError::EmptyBatch`] for no window, [`ModelError::WindowLength`] for a window of the
    /// wrong size.
    pub fn predict<'w>(
        &self,
        windows: &[&[f32]],
        ws: &'w mut Workspace,
    ) -> Result<&'w [f32], ModelError> {
        crate::error::check_windows(windows, self.window_len())?;
        let batch = windows.len();
        let net = &*self.0;
        let two_thread = ws.threads > 1 && net.split > 0;
        let two = two_thread && !ws.in_spell();
        let helper_free = two && {
            let patience = ws.patience();
            ws.helper
                .start()
                .is_some_and(|helper| helper.wait_idle(patience))
        };
        let h_out = if helper_free {
            let Some(helper) = ws.helper.get() else {
                unreachable!("the helper was just found idle")
            };
            // SAFETY: the helper is idle (`wait_idle` said so) and nothing was posted since.
            let lent = unsafe { helper.lent_mut() };
            net.encode(windows, &mut ws.scratch, &mut lent.input);
            let (out, abandoned, woke) = self.forward_split(batch, ws);
            ws.record(abandoned, woke);
            out
        } else {
            // Counted: in a one-thread spell, or the helper is still in an abandoned call (not
            // when the OS had no thread for it).
            let started = ws.helper.get().is_some();
            ws.solo += u64::from(two_thread && started);
            if two && started {
                ws.charge(DEBT_PER_BUSY);
            }
            net.encode(windows, &mut ws.scratch, &mut ws.own.input);
            net.alone(batch, &mut ws.own, None)
        };
        // Decoder: out[b] = c + sum_p h_out[p * batch + b] D_p.
        let hid = net.plan.hidden;
        let out_node = net.plan.out_node;
        let len = net.plan.counts[out_node] * batch * hid;
        fill_rows(&mut ws.out, &net.decoder_bias, batch);
        // SAFETY: the final features of the call, complete: on the caller's own buffers, or on
        // the helper's after the last meeting, after which the helper writes nothing.
        let h_out = unsafe { std::slice::from_raw_parts(h_out, len) };
        for (p, d) in net.decoder.iter().enumerate() {
            let rows = &h_out[p * batch * hid..(p + 1) * batch * hid];
            gemm_acc(rows, batch, d, &mut ws.out);
        }
        Ok(&ws.out)
    }
}

/// Folds the output `Linear`, `rho(g_p)` per output node and the averaging into one `[H, n_out]`
/// matrix per output node and a bias (all linear, so composing them once is exact up to
/// rounding).
fn fold_decoder(dec: &HostLinear, maps: &DecoderMaps) -> (Vec<PackedWeight>, Vec<f32>, usize) {
    let (nodes, width, n_out) = (maps.nodes, maps.node_width, maps.n_out);
    let n = nodes * width;
    let (per, pool) = (&maps.per_instance_t, &maps.pool_t);
    // P = per_instance_t [n, n] x pool_t [n, n_out].
    let mut p = vec![0.0f64; n * n_out];
    for r in 0..n {
        for c in 0..n {
            let a = f64::from(per[r * n + c]);
            if a != 0.0 {
                for o in 0..n_out {
                    p[r * n_out + o] += a * f64::from(pool[c * n_out + o]);
                }
            }
        }
    }
    let h = dec.d_in;
    let mut bias = vec![0.0f64; n_out];
    let mut per_node = Vec::with_capacity(nodes);
    for node in 0..nodes {
        let mut d = vec![0.0f64; h * n_out];
        for k in 0..width {
            let prow = &p[(node * width + k) * n_out..(node * width + k + 1) * n_out];
            for (o, &pv) in prow.iter().enumerate() {
                bias[o] += f64::from(dec.b[k]) * pv;
                for i in 0..h {
                    d[i * n_out + o] += f64::from(dec.w[i * width + k]) * pv;
                }
            }
        }
        let d: Vec<f32> = d.into_iter().map(|v| v as f32).collect();
        per_node.push(PackedWeight::new(&d, h, n_out));
    }
    (
        per_node,
        bias.into_iter().map(|v| v as f32).collect(),
        n_out,
    )
}
