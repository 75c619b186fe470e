//! Running a model over windows and turning predictions into the paper's metrics.

use crate::dataset::{Dataset, WindowRef};
use crate::metrics::{
    contact_metrics, mean_cosine, mse, reference_com_metrics, rmse, ByName, ComMetrics,
    ContactMetrics, GrfMetrics, Metrics,
};
use burn::tensor::{Device, Tensor, TensorData};
use mshgnn_model::baselines::Augmenter;
use mshgnn_model::{task_loss, AnyModel, HostBaseline, HostInputs, ModelInputs, Network, Task};
use rand_chacha::ChaCha8Rng;

/// Predictions and targets of a set of windows, with the mean loss.
#[derive(Debug, Clone)]
pub struct Predictions {
    /// `[n, n_out]` physical predictions (standardised units for momentum).
    pub pred: Vec<f32>,
    /// `[n, target_width]` targets (standardised for momentum).
    pub truth: Vec<f32>,
    /// Mean task loss.
    pub loss: f64,
    /// Every output node's prediction on its physical branch, `[n, nodes, node_width]` (the
    /// reference's momentum metrics read each base node's), and `nodes`.
    pub instances: (Vec<f32>, usize),
}

/// A batch prepared on the host: the model's inputs and `[batch, target_width]` targets.
#[derive(Debug, Clone)]
pub struct HostData {
    /// Encoded inputs (graph networks) or normalised windows (baselines).
    pub inputs: HostInputs,
    /// Targets, row-major.
    pub targets: Vec<f32>,
    /// Target columns.
    pub target_width: usize,
}

impl HostData {
    /// The input and target tensors on `device`.
    pub fn into_tensors(self, device: &Device) -> (ModelInputs, Tensor<2>) {
        let rows = self.targets.len() / self.target_width.max(1);
        let targets = Tensor::<2>::from_data(
            TensorData::new(self.targets, [rows, self.target_width]),
            device,
        );
        (self.inputs.into_tensors(device), targets)
    }
}

/// Assembles, normalises and encodes a batch of windows on the host (no device work, so a
/// second thread can prepare the next batch while one trains).
pub fn batch_host(
    net: &Network,
    data: &Dataset,
    windows: &[WindowRef],
    buf: &mut Vec<f32>,
) -> HostData {
    batch_host_augmented(net, data, windows, buf, None)
}

/// [`batch_host`], with the batch's windows and targets transformed by `augment`'s group
/// elements (drawn from its generator) before they are normalised and encoded: the training
/// batches of MLP-Aug and CNN-Aug.
pub fn batch_host_augmented(
    net: &Network,
    data: &Dataset,
    windows: &[WindowRef],
    buf: &mut Vec<f32>,
    augment: Option<(&Augmenter, &mut ChaCha8Rng)>,
) -> HostData {
    buf.clear();
    let per = data.history * data.width();
    for w in windows {
        data.window_into(*w, buf);
    }
    let mut targets = Vec::with_capacity(windows.len() * data.target_width());
    for w in windows {
        data.target_into(*w, &mut targets);
    }
    if let Some((augmenter, rng)) = augment {
        augmenter.apply(buf, &mut targets, rng);
    }
    let refs: Vec<&[f32]> = buf.chunks(per).collect();
    let inputs = HostInputs::of(net, &refs);
    HostData {
        inputs,
        targets,
        target_width: data.target_width(),
    }
}

/// Builds the input and target tensors of a batch of windows.
pub fn batch_tensors(
    net: &Network,
    data: &Dataset,
    windows: &[WindowRef],
    device: &Device,
    buf: &mut Vec<f32>,
) -> (ModelInputs, Tensor<2>) {
    batch_host(net, data, windows, buf).into_tensors(device)
}

/// Runs an inference model over `windows` in batches: a baseline on its host path (the same
/// function as Burn's to 1e-5, in a fraction of the time), a graph network on Burn.
pub fn predict(
    net: &Network,
    model: &AnyModel,
    data: &Dataset,
    windows: &[WindowRef],
    batch: usize,
    device: &Device,
) -> Predictions {
    if let Ok(Some(host)) = model.host_baseline(net) {
        if let Some(p) = predict_host(net, host.with_threads(2), data, windows, batch) {
            return p;
        }
    }
    let mut pred = Vec::with_capacity(windows.len() * net.decoder.n_out);
    let mut truth = Vec::with_capacity(windows.len() * data.target_width());
    let mut loss = 0.0;
    let mut buf = Vec::new();
    let mut instances = Vec::new();
    // Base nodes per sample: the decoder's for a graph network, one for a baseline.
    let mut nodes = 1;
    for chunk in windows.chunks(batch.max(1)) {
        let (inputs, targets) = batch_tensors(net, data, chunk, device, &mut buf);
        let out = model.forward(inputs);
        let l: f64 = task_loss(net.spec.task, &out, targets.clone()).into_scalar::<f32>() as f64;
        loss += l * chunk.len() as f64;
        pred.extend(out.prediction.try_into_vec_as::<f32>().unwrap_or_default());
        if net.spec.task == Task::Com {
            nodes = out.instances.dims()[1];
            instances.extend(out.instances.try_into_vec_as::<f32>().unwrap_or_default());
        }
        truth.extend(targets.try_into_vec_as::<f32>().unwrap_or_default());
    }
    Predictions {
        pred,
        truth,
        loss: loss / windows.len().max(1) as f64,
        instances: (instances, nodes),
    }
}

/// [`predict`] on a baseline's host path; `None` where a batch's targets do not fit its loss (then
/// Burn's path reports what it reports).
fn predict_host(
    net: &Network,
    mut host: HostBaseline,
    data: &Dataset,
    windows: &[WindowRef],
    batch: usize,
) -> Option<Predictions> {
    let mut pred = Vec::with_capacity(windows.len() * net.decoder.n_out);
    let mut truth = Vec::with_capacity(windows.len() * data.target_width());
    let mut loss = 0.0;
    let mut buf = Vec::new();
    for chunk in windows.chunks(batch.max(1)) {
        let host_data = batch_host(net, data, chunk, &mut buf);
        let HostInputs::Windows(w) = &host_data.inputs else {
            return None;
        };
        let (l, p) = host
            .evaluate(&w.data, chunk.len(), net.spec.task, &host_data.targets)
            .ok()?;
        loss += f64::from(l) * chunk.len() as f64;
        pred.extend_from_slice(&p);
        truth.extend_from_slice(&host_data.targets);
    }
    // A baseline's instances are its predictions, one base node's worth.
    let instances = if net.spec.task == Task::Com {
        (pred.clone(), 1)
    } else {
        (Vec::new(), 1)
    };
    Some(Predictions {
        pred,
        truth,
        loss: loss / windows.len().max(1) as f64,
        instances,
    })
}

/// The paper's metrics of a task on `windows` with predictions `p`.
pub fn metrics(
    net: &Network,
    data: &Dataset,
    windows: &[WindowRef],
    p: &Predictions,
    foot_names: &[&str],
) -> Metrics {
    match net.spec.task {
        Task::Contact => {
            let m = contact_metrics(&p.pred, &p.truth, foot_names.len());
            Metrics::Contact(ContactMetrics {
                f1_per_leg: ByName(
                    foot_names
                        .iter()
                        .zip(&m.f1_per_leg)
                        .map(|(n, f)| ((*n).to_string(), *f))
                        .collect(),
                ),
                f1_avg: m.f1_avg,
                state_acc: m.state_acc,
                loss: p.loss,
            })
        }
        Task::Grf => {
            let width = data.target_width();
            let mut per_seq: Vec<(String, Vec<f32>, Vec<f32>)> = Vec::new();
            for (i, w) in windows.iter().enumerate() {
                let name = data.sequence_name(*w);
                if per_seq.last().map(|s| s.0.as_str()) != Some(name) {
                    per_seq.push((name.to_string(), Vec::new(), Vec::new()));
                }
                if let Some(last) = per_seq.last_mut() {
                    last.1
                        .extend_from_slice(&p.pred[i * width..(i + 1) * width]);
                    last.2
                        .extend_from_slice(&p.truth[i * width..(i + 1) * width]);
                }
            }
            Metrics::Grf(GrfMetrics {
                rmse: rmse(&p.pred, &p.truth),
                rmse_per_sequence: ByName(
                    per_seq
                        .iter()
                        .map(|(n, a, b)| (n.clone(), rmse(a, b)))
                        .collect(),
                ),
                loss: p.loss,
            })
        }
        Task::Com => {
            let unstandardise = |x: &mut [f32]| {
                if let Some(s) = &data.target_std {
                    s.invert(x);
                }
            };
            let (mut pr, mut tr) = (p.pred.clone(), p.truth.clone());
            unstandardise(&mut pr);
            unstandardise(&mut tr);
            let (instances, nodes) = &p.instances;
            Metrics::Com(ComMetrics {
                lin_cos: mean_cosine(&pr, &tr, 6, 0),
                ang_cos: mean_cosine(&pr, &tr, 6, 3),
                mse: mse(&p.pred, &p.truth),
                loss: p.loss,
                reference: (instances.len() == p.truth.len() * nodes)
                    .then(|| reference_com_metrics(instances, *nodes, &p.truth, unstandardise)),
            })
        }
    }
}
