//! The ONNX side of the export: the protobuf wire format (`proto`), the ONNX messages (`ir`), a
//! graph builder (`builder`) and the network lowered onto it (`lower`).

pub(crate) mod builder;
pub(crate) mod ir;
pub(crate) mod lower;
pub(crate) mod proto;
