//! The crate's integration tests, one module per file, linked into one test binary: one link of
//! the dependencies instead of one per file keeps a clean build's disk use and link time down.

mod graph_shapes;
mod many_classes;
mod render;
