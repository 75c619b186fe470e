//! A trained network as an ONNX file, for runtimes other than this crate (onnxruntime, tract,
//! TensorRT): `mshgnn export` writes what [`to_onnx`] (a frozen graph network) or
//! [`baseline_to_onnx`] (a baseline's host plan, `onnx/baseline.rs`) returns.
//!
//! The graph is built from the network's [`Plan`](crate::Plan) and the frozen path's folded
//! weights, as one more executor of the plan (`onnx/lower.rs`), not by tracing Burn. It holds the
//! whole path from physical windows to physical predictions: the input standardisation of the
//! run (history-1 runs), the per-window normalisation, the morphological encoder, every plan
//! step, the folded decoder and the inverse of the target standardisation (momentum runs).
//!
//! - input `windows`: float32 `[batch, history, width]`, `batch` dynamic (`dim_param`), in the
//!   column order of [`OnnxExport::metadata`]'s `input_columns`;
//! - output `prediction`: float32 `[batch, n_out]`, named and with units in `outputs` and
//!   `output_units`.
//!
//! Opset 17, IR version 8 (<https://onnx.ai/onnx/repo-docs/Versioning.html>).

mod error;
mod names;
pub(crate) mod onnx;

pub use error::ExportError;
pub use onnx::ir::Dim;

use crate::checkpoint::{manifest, Checkpoint, RunManifest};
use crate::frozen::FrozenNet;
use crate::hgnn::encoder::InputEncoder;
use crate::hgnn::network::Network;
use crate::kinds::any_model::AnyModel;
use crate::spec::ModelSpec;
use crate::standardize::SavedStandardization;
use mshgnn_morphology::Robot;
use onnx::builder::Builder;
use onnx::ir::{Model, ValueInfo};
use serde::Serialize;

/// The name of the dynamic batch dimension.
pub const BATCH: &str = "batch";

/// What to export: the frozen network and what the file says about it.
#[derive(Debug, Clone, Copy)]
pub struct ExportSource<'a> {
    /// The network.
    pub frozen: &'a FrozenNet,
    /// Its spec (task, kind, group, history).
    pub spec: &'a ModelSpec,
    /// The robot it was built on (names of joints and feet).
    pub robot: &'a Robot,
    /// The run's standardisation, built into the graph.
    pub standardization: &'a SavedStandardization,
    /// The SHA-256 (hex) of the weights file, recorded in the metadata.
    pub weights_sha256: &'a str,
}

/// A graph input or output: name and shape.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct TensorSpec {
    /// The name in the graph.
    pub name: String,
    /// Dimensions: a size, or the name of a dynamic one.
    pub shape: Vec<Dim>,
}

/// An encoded ONNX model and what it holds.
#[derive(Debug, Clone)]
pub struct OnnxExport {
    /// The `ModelProto` bytes, ready to write.
    pub bytes: Vec<u8>,
    /// The graph's input (`windows`).
    pub input: TensorSpec,
    /// The graph's output (`prediction`).
    pub output: TensorSpec,
    /// The `metadata_props`, in the file's order.
    pub metadata: Vec<(String, String)>,
}

impl OnnxExport {
    /// The metadata value of `key`.
    pub fn meta(&self, key: &str) -> Option<&str> {
        self.metadata
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }
}

fn check_width(
    which: &'static str,
    s: Option<&crate::standardize::Standardizer>,
    expected: usize,
) -> Result<(), ExportError> {
    match s {
        Some(s) if s.mean.len() != expected || s.scale.len() != expected => {
            Err(ExportError::StandardizationWidth {
                which,
                expected,
                actual: s.mean.len().min(s.scale.len()),
            })
        }
        _ => Ok(()),
    }
}

/// Builds the ONNX model of `src`.
///
/// # Errors
///
/// [`ExportError::StandardizationWidth`] when a saved standardisation does not fit the network.
pub fn to_onnx(src: &ExportSource<'_>) -> Result<OnnxExport, ExportError> {
    let net = src.frozen.folded();
    let enc = net.input_encoder();
    let n_out = src.frozen.n_out();
    let std = src.standardization;
    check_width("input", std.inputs.as_ref(), enc.layout.width)?;
    check_width("target", std.targets.as_ref(), n_out)?;
    let mut b = Builder::default();
    onnx::lower::lower(&mut b, net, std.inputs.as_ref(), std.targets.as_ref());
    let about = About {
        spec: src.spec,
        robot: src.robot,
        enc,
        n_out,
        weights_sha256: src.weights_sha256,
    };
    Ok(finish(b, &about))
}

/// What to export of a baseline: the model with its network, and what the file says about it.
#[derive(Debug, Clone, Copy)]
pub struct BaselineSource<'a> {
    /// The baseline (MLP, MLP-Aug, EMLP, CNN, CNN-Aug, ECNN).
    pub model: &'a AnyModel,
    /// Its network (the encoder's layout and normalisation).
    pub net: &'a Network,
    /// The robot it was built on.
    pub robot: &'a Robot,
    /// The run's standardisation, built into the graph.
    pub standardization: &'a SavedStandardization,
    /// The SHA-256 (hex) of the weights file.
    pub weights_sha256: &'a str,
}

/// Builds the ONNX model of a baseline (`onnx/baseline.rs`): the host path's function, a CNN's
/// contact states as per-foot log-marginal pairs.
///
/// # Errors
///
/// [`ExportError::NotBaseline`] for a graph network (export it with [`to_onnx`]);
/// [`ExportError::Freeze`] when its weights cannot be read;
/// [`ExportError::StandardizationWidth`] when a saved standardisation does not fit.
pub fn baseline_to_onnx(src: &BaselineSource<'_>) -> Result<OnnxExport, ExportError> {
    let host = match src.model.host_baseline(src.net) {
        Ok(Some(host)) => host,
        Ok(None) => return Err(ExportError::NotBaseline),
        Err(source) => {
            return Err(ExportError::Freeze {
                path: std::path::PathBuf::from(src.weights_sha256),
                source,
            })
        }
    };
    let plan = host.plan();
    let enc = &src.net.encoder;
    let n_out = match plan.output {
        crate::baselines::host::plan::Output::States { feet } => 2 * feet,
        crate::baselines::host::plan::Output::Values => plan.n_out,
    };
    let std = src.standardization;
    check_width("input", std.inputs.as_ref(), enc.layout.width)?;
    check_width("target", std.targets.as_ref(), n_out)?;
    let mut b = Builder::default();
    onnx::baseline::lower_baseline(&mut b, plan, enc, std.inputs.as_ref(), std.targets.as_ref());
    let about = About {
        spec: &src.net.spec,
        robot: src.robot,
        enc,
        n_out,
        weights_sha256: src.weights_sha256,
    };
    Ok(finish(b, &about))
}

/// What the file says about the network it holds.
struct About<'a> {
    spec: &'a ModelSpec,
    robot: &'a Robot,
    enc: &'a InputEncoder,
    n_out: usize,
    weights_sha256: &'a str,
}

/// The graph's input, output and metadata around the lowered nodes, encoded.
fn finish(mut b: Builder, about: &About<'_>) -> OnnxExport {
    let About {
        spec,
        robot,
        enc,
        n_out,
        weights_sha256,
    } = *about;
    let (history, width) = (enc.history, enc.layout.width);
    let input = TensorSpec {
        name: onnx::lower::INPUT.into(),
        shape: vec![
            Dim::Named(BATCH.into()),
            Dim::Fixed(history),
            Dim::Fixed(width),
        ],
    };
    let output = TensorSpec {
        name: onnx::lower::OUTPUT.into(),
        shape: vec![Dim::Named(BATCH.into()), Dim::Fixed(n_out)],
    };
    let value = |t: &TensorSpec| ValueInfo {
        name: t.name.clone(),
        dims: t.shape.clone(),
    };
    b.graph.name = format!("{}_{}", spec.kind.name(), spec.task.name());
    b.graph.inputs = vec![value(&input)];
    b.graph.outputs = vec![value(&output)];
    let tree = &robot.tree;
    let outputs = names::outputs(spec, tree);
    let json = |v: Vec<&str>| serde_json::Value::from(v).to_string();
    let metadata: Vec<(String, String)> = [
        ("robot", robot.name().to_string()),
        ("group", spec.group.clone().unwrap_or_default()),
        ("task", spec.task.name().to_string()),
        ("model", spec.kind.name().to_string()),
        ("history", history.to_string()),
        ("width", width.to_string()),
        (
            "input_columns",
            json(
                names::input_columns(&enc.layout, tree)
                    .iter()
                    .map(String::as_str)
                    .collect(),
            ),
        ),
        (
            "outputs",
            json(outputs.iter().map(|(n, _)| n.as_str()).collect()),
        ),
        (
            "output_units",
            json(outputs.iter().map(|(_, u)| *u).collect()),
        ),
        ("weights_sha256", weights_sha256.to_string()),
        ("mshgnn_version", env!("CARGO_PKG_VERSION").to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    let model = Model {
        graph: b.graph,
        producer_version: env!("CARGO_PKG_VERSION").into(),
        doc: format!(
            "MS-HGNN project: {} {} network of {} (docs/export.md)",
            spec.kind.name(),
            spec.task.name(),
            robot.name()
        ),
        metadata: metadata.clone(),
    };
    OnnxExport {
        bytes: model.encode(),
        input,
        output,
        metadata,
    }
}

/// Builds the ONNX model of a loaded run: its frozen network, standardisation and robot, with
/// the weights file's checksum from the run's manifest (or computed, for a folder without one).
///
/// # Errors
///
/// [`ExportError::Freeze`] when the network cannot be frozen (or a baseline's weights read); as
/// [`to_onnx`] and [`baseline_to_onnx`]; [`ExportError::Checkpoint`] when the manifest or weights
/// cannot be read.
pub fn checkpoint_to_onnx(c: &Checkpoint) -> Result<OnnxExport, ExportError> {
    let listed = RunManifest::read(&c.run_dir)?.and_then(|m| {
        let name = c
            .weights
            .strip_prefix(&c.run_dir)
            .ok()?
            .to_str()?
            .to_string();
        m.files.get(&name).cloned()
    });
    let sha = match listed {
        Some(sha) => sha,
        None => manifest::sha256_hex(&crate::checkpoint::read_limited(&c.weights)?),
    };
    if !c.spec.kind.is_graph() {
        return baseline_to_onnx(&BaselineSource {
            model: &c.model,
            net: &c.net,
            robot: &c.robot,
            standardization: &c.standardization,
            weights_sha256: &sha,
        })
        .map_err(|e| match e {
            ExportError::Freeze { source, .. } => ExportError::Freeze {
                path: c.weights.clone(),
                source,
            },
            other => other,
        });
    }
    let frozen = c.frozen().map_err(|source| ExportError::Freeze {
        path: c.weights.clone(),
        source,
    })?;
    to_onnx(&ExportSource {
        frozen: &frozen,
        spec: &c.spec,
        robot: &c.robot,
        standardization: &c.standardization,
        weights_sha256: &sha,
    })
}
