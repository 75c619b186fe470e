//! Building a [`Graph`] one operator at a time: unique value names, constants as initializers,
//! and one method per operator the export uses (semantics as in
//! <https://onnx.ai/onnx/operators/>, opset 17).

use super::ir::{AttrValue, Graph, Node, Tensor, TensorData};

/// A graph under construction. Every method returns the name of the value it defines.
#[derive(Debug, Default)]
pub(crate) struct Builder {
    pub(crate) graph: Graph,
    next: usize,
}

impl Builder {
    fn fresh(&mut self, hint: &str) -> String {
        self.next += 1;
        format!("{hint}_{}", self.next)
    }

    /// A float constant of shape `dims` (row-major values).
    pub(crate) fn constant(&mut self, hint: &str, dims: &[usize], values: Vec<f32>) -> String {
        debug_assert_eq!(dims.iter().product::<usize>(), values.len());
        let name = self.fresh(hint);
        self.graph.initializers.push(Tensor {
            name: name.clone(),
            dims: dims.iter().map(|&d| d as i64).collect(),
            data: TensorData::F32(values),
        });
        name
    }

    /// An `int64` vector constant (shapes, slice bounds).
    pub(crate) fn ints(&mut self, hint: &str, values: &[i64]) -> String {
        let name = self.fresh(hint);
        self.graph.initializers.push(Tensor {
            name: name.clone(),
            dims: vec![values.len() as i64],
            data: TensorData::I64(values.to_vec()),
        });
        name
    }

    /// A float scalar constant.
    pub(crate) fn scalar(&mut self, hint: &str, v: f32) -> String {
        self.constant(hint, &[], vec![v])
    }

    /// Applies `op` to `inputs`, with attributes, giving one output.
    pub(crate) fn op(
        &mut self,
        op: &'static str,
        inputs: &[&str],
        attrs: Vec<(&'static str, AttrValue)>,
    ) -> String {
        let out = self.fresh(&op.to_lowercase());
        self.graph.nodes.push(Node {
            op,
            name: format!("{out}_node"),
            inputs: inputs.iter().map(|s| s.to_string()).collect(),
            outputs: vec![out.clone()],
            attrs,
        });
        out
    }

    /// `Identity` into a chosen name (a graph output).
    pub(crate) fn rename(&mut self, x: &str, name: &str) {
        self.graph.nodes.push(Node {
            op: "Identity",
            name: format!("{name}_node"),
            inputs: vec![x.to_string()],
            outputs: vec![name.to_string()],
            attrs: Vec::new(),
        });
    }

    pub(crate) fn binary(&mut self, op: &'static str, a: &str, b: &str) -> String {
        self.op(op, &[a, b], Vec::new())
    }

    /// `a @ b` with numpy's broadcasting of leading dimensions.
    pub(crate) fn matmul(&mut self, a: &str, b: &str) -> String {
        self.binary("MatMul", a, b)
    }

    pub(crate) fn add(&mut self, a: &str, b: &str) -> String {
        self.binary("Add", a, b)
    }

    pub(crate) fn relu(&mut self, x: &str) -> String {
        self.op("Relu", &[x], Vec::new())
    }

    /// `x w + b` for a `[d_in, d_out]` weight: a `Linear` on the last axis.
    pub(crate) fn linear(&mut self, x: &str, w: &str, b: &str) -> String {
        let y = self.matmul(x, w);
        self.add(&y, b)
    }

    /// `Reshape` to `shape` (0 keeps that input dimension: the batch).
    pub(crate) fn reshape(&mut self, x: &str, shape: &[i64]) -> String {
        let s = self.ints("shape", shape);
        self.op("Reshape", &[x, &s], Vec::new())
    }
}
