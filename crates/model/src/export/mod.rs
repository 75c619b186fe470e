//! The frozen graph network as an ONNX file, for runtimes other than this crate (onnxruntime,
//! tract, TensorRT): `mshgnn export` writes what [`to_onnx`] returns.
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
    let (history, width, n_out) = (enc.history, enc.layout.width, src.frozen.n_out());
    let std = src.standardization;
    check_width("input", std.inputs.as_ref(), width)?;
    check_width("target", std.targets.as_ref(), n_out)?;
    let mut b = Builder::default();
    onnx::lower::lower(&mut b, net, std.inputs.as_ref(), std.targets.as_ref());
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
    b.graph.name = format!("{}_{}", src.spec.kind.name(), src.spec.task.name());
    b.graph.inputs = vec![value(&input)];
    b.graph.outputs = vec![value(&output)];
    let tree = &src.robot.tree;
    let outputs = names::outputs(src.spec, tree);
    let json = |v: Vec<&str>| serde_json::Value::from(v).to_string();
    let metadata: Vec<(String, String)> = [
        ("robot", src.robot.name().to_string()),
        ("group", src.spec.group.clone().unwrap_or_default()),
        ("task", src.spec.task.name().to_string()),
        ("model", src.spec.kind.name().to_string()),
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
        ("weights_sha256", src.weights_sha256.to_string()),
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
            src.spec.kind.name(),
            src.spec.task.name(),
            src.robot.name()
        ),
        metadata: metadata.clone(),
    };
    Ok(OnnxExport {
        bytes: model.encode(),
        input,
        output,
        metadata,
    })
}

/// Builds the ONNX model of a loaded run: its frozen network, standardisation and robot, with
/// the weights file's checksum from the run's manifest (or computed, for a folder without one).
///
/// # Errors
///
/// [`ExportError::NotGraph`] for a baseline; [`ExportError::Freeze`] when the network cannot be
/// frozen; as [`to_onnx`]; [`ExportError::Checkpoint`] when the manifest or weights cannot be read.
pub fn checkpoint_to_onnx(c: &Checkpoint) -> Result<OnnxExport, ExportError> {
    if !c.spec.kind.is_graph() {
        return Err(ExportError::NotGraph {
            path: c.weights.clone(),
            kind: c.spec.kind.name(),
        });
    }
    let frozen = c.frozen().map_err(|source| ExportError::Freeze {
        path: c.weights.clone(),
        source,
    })?;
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
    to_onnx(&ExportSource {
        frozen: &frozen,
        spec: &c.spec,
        robot: &c.robot,
        standardization: &c.standardization,
        weights_sha256: &sha,
    })
}
