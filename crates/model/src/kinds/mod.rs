//! Every model kind behind one type, and what is asked of any of them.
//!
//! - [`any_model`]: [`AnyModel`](crate::AnyModel), the one place a [`ModelKind`](crate::ModelKind)
//!   maps to its constructor, with the inputs each kind reads;
//! - [`equivariance`]: the check `f(g . x) = g . f(x)` for every group element, on any kind.

pub mod any_model;
pub mod equivariance;
