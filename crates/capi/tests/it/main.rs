//! The C API: a C program's predictions equal the Rust `Predictor`'s, the committed header is
//! cbindgen's, errors come back as codes and messages, and a steady predict loop allocates
//! nothing.

mod alloc;
mod c_program;
mod common;
mod errors;
mod header;
