//! The ONNX messages the export writes, as plain Rust values, and their encoding
//! (<https://onnx.ai/onnx/repo-docs/IR.html>; field numbers from `onnx/onnx.proto`).
//!
//! Only what a graph of constant weights and standard operators needs: a `ModelProto` with its
//! opset and `metadata_props`, a `GraphProto` of `NodeProto`s, `TensorProto` initializers (values
//! as little-endian `raw_data`) and `ValueInfoProto` inputs and outputs (float tensors whose
//! dimensions are fixed or named, `dim_param`).

use super::proto::Message;

/// The IR version of opset 17's release (ONNX 1.12): IR 8.
pub(crate) const IR_VERSION: i64 = 8;
/// The default-domain operator set the graph uses.
pub(crate) const OPSET: i64 = 17;

/// `TensorProto.DataType`.
const FLOAT: i64 = 1;
const INT64: i64 = 7;

/// An initializer: a named constant tensor.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Tensor {
    pub(crate) name: String,
    pub(crate) dims: Vec<i64>,
    pub(crate) data: TensorData,
}

/// The values of a [`Tensor`], row-major.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum TensorData {
    F32(Vec<f32>),
    I64(Vec<i64>),
}

impl Tensor {
    fn encode(&self) -> Message {
        let mut m = Message::new();
        m.packed_ints(1, &self.dims);
        let raw: Vec<u8> = match &self.data {
            TensorData::F32(v) => {
                m.int(2, FLOAT);
                v.iter().flat_map(|x| x.to_le_bytes()).collect()
            }
            TensorData::I64(v) => {
                m.int(2, INT64);
                v.iter().flat_map(|x| x.to_le_bytes()).collect()
            }
        };
        m.string(8, &self.name).bytes(9, &raw);
        m
    }
}

/// A node attribute's value (`AttributeProto.AttributeType`: INT 2, INTS 7).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum AttrValue {
    Int(i64),
    Ints(Vec<i64>),
}

/// A node: one operator application.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Node {
    pub(crate) op: &'static str,
    pub(crate) name: String,
    pub(crate) inputs: Vec<String>,
    pub(crate) outputs: Vec<String>,
    pub(crate) attrs: Vec<(&'static str, AttrValue)>,
}

impl Node {
    fn encode(&self) -> Message {
        let mut m = Message::new();
        for i in &self.inputs {
            m.string(1, i);
        }
        for o in &self.outputs {
            m.string(2, o);
        }
        m.string(3, &self.name).string(4, self.op);
        for (name, value) in &self.attrs {
            let mut a = Message::new();
            a.string(1, name);
            match value {
                AttrValue::Int(i) => {
                    a.int(3, *i).int(20, 2);
                }
                AttrValue::Ints(v) => {
                    a.packed_ints(8, v).int(20, 7);
                }
            }
            m.message(5, &a);
        }
        m
    }
}

/// A tensor dimension: fixed, or named (`dim_param`) and given at run time. In JSON a number
/// or a name.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
#[serde(untagged)]
pub enum Dim {
    /// A fixed size.
    Fixed(usize),
    /// A size chosen by the caller at run time, by name (`"batch"`).
    Named(String),
}

/// A graph input or output: a float tensor of a shape.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct ValueInfo {
    pub(crate) name: String,
    pub(crate) dims: Vec<Dim>,
}

impl ValueInfo {
    fn encode(&self) -> Message {
        let mut shape = Message::new();
        for d in &self.dims {
            let mut dim = Message::new();
            match d {
                Dim::Fixed(n) => dim.int(1, *n as i64),
                Dim::Named(s) => dim.string(2, s),
            };
            shape.message(1, &dim);
        }
        let mut tensor = Message::new();
        tensor.int(1, FLOAT).message(2, &shape);
        let mut ty = Message::new();
        ty.message(1, &tensor);
        let mut m = Message::new();
        m.string(1, &self.name).message(2, &ty);
        m
    }
}

/// A graph: nodes in an order where each input is computed before it is read.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Graph {
    pub(crate) name: String,
    pub(crate) nodes: Vec<Node>,
    pub(crate) initializers: Vec<Tensor>,
    pub(crate) inputs: Vec<ValueInfo>,
    pub(crate) outputs: Vec<ValueInfo>,
}

impl Graph {
    fn encode(&self) -> Message {
        let mut m = Message::new();
        for n in &self.nodes {
            m.message(1, &n.encode());
        }
        m.string(2, &self.name);
        for t in &self.initializers {
            m.message(5, &t.encode());
        }
        for i in &self.inputs {
            m.message(11, &i.encode());
        }
        for o in &self.outputs {
            m.message(12, &o.encode());
        }
        m
    }
}

/// A whole model file.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Model {
    pub(crate) graph: Graph,
    pub(crate) producer_version: String,
    pub(crate) doc: String,
    /// `metadata_props`, in order.
    pub(crate) metadata: Vec<(String, String)>,
}

impl Model {
    /// The `ModelProto` bytes.
    pub(crate) fn encode(&self) -> Vec<u8> {
        let mut m = Message::new();
        m.int(1, IR_VERSION)
            .string(2, "mshgnn")
            .string(3, &self.producer_version)
            .string(6, &self.doc)
            .message(7, &self.graph.encode());
        let mut opset = Message::new();
        opset.string(1, "").int(2, OPSET);
        m.message(8, &opset);
        for (k, v) in &self.metadata {
            let mut e = Message::new();
            e.string(1, k).string(2, v);
            m.message(14, &e);
        }
        m.into_bytes()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_float_initializer_holds_its_dims_type_name_and_raw_values() {
        let t = Tensor {
            name: "w".into(),
            dims: vec![2],
            data: TensorData::F32(vec![1.0, -2.0]),
        };
        let mut want = vec![0x0a, 0x01, 0x02, 0x10, 0x01, 0x42, 0x01, b'w', 0x4a, 0x08];
        want.extend_from_slice(&1.0f32.to_le_bytes());
        want.extend_from_slice(&(-2.0f32).to_le_bytes());
        assert_eq!(t.encode().into_bytes(), want);
    }

    #[test]
    fn a_named_dimension_is_written_as_dim_param() {
        let v = ValueInfo {
            name: "x".into(),
            dims: vec![Dim::Named("batch".into()), Dim::Fixed(3)],
        };
        let bytes = v.encode().into_bytes();
        // ... dim { dim_param: "batch" } dim { dim_value: 3 }
        let batch = [0x0a, 0x07, 0x12, 0x05, b'b', b'a', b't', b'c', b'h'];
        assert!(bytes.windows(batch.len()).any(|w| w == batch));
        assert!(bytes.ends_with(&[0x0a, 0x02, 0x08, 0x03]));
    }
}
