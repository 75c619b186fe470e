//! The ONNX side of the export: the protobuf wire format (`proto`), the ONNX messages (`ir`), a
//! graph builder (`builder`), and the graph network (`lower`) or a baseline (`baseline`) lowered
//! onto it.

pub(crate) mod baseline;
pub(crate) mod builder;
pub(crate) mod ir;
pub(crate) mod lower;
pub(crate) mod proto;
