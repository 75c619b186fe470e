//! Layers equivariant under a robot's morphological symmetry group, built from the symmetry
//! file's representations, and the equivariant baselines of the paper's experiments: EMLP
//! (momentum) and ECNN (contact).
//!
//! - [`representation`]: [`GroupRep`], `rho(g)` as matrices, and the input, output and regular
//!   representations read from a [`crate::Network`];
//! - [`basis`]: [`EquivariantBasis`], the solutions of `rho_out(g) W = W rho_in(g)`;
//! - [`linear`]: [`EquivariantLinear`], a linear layer whose free parameters are the basis
//!   coefficients;
//! - [`copies`]: the same between copies of small representations (the hidden layers), by
//!   matrix products on the small block basis;
//! - [`conv`]: [`EquivariantConv1d`], a 1-D convolution over time whose every tap is such a map;
//! - [`emlp`]: [`Emlp`]; [`ecnn`]: [`Ecnn`], their parameters drawn and numbered in
//!   declaration order as [`crate::Network::init`] does, so a seed gives the same weights and record bytes.

pub mod basis;
pub mod conv;
pub mod copies;
pub mod ecnn;
pub mod emlp;
pub mod linear;
pub mod representation;

pub use basis::{character_dimension, EquivariantBasis};
pub use conv::EquivariantConv1d;
pub use ecnn::Ecnn;
pub use emlp::Emlp;
pub use linear::EquivariantLinear;
pub use representation::{GroupRep, NetworkReps};
