//! The baselines on the host: every kind (MLP, MLP-Aug, EMLP, CNN, CNN-Aug, ECNN) read out of
//! Burn once as a [`plan`] of host operations, trained by [`BaselinePass`] (forward, backward
//! and Burn's Adam on host buffers, one worker per core) and run by [`HostBaseline`].
//!
//! # Why
//!
//! On Burn's autodiff the baselines trained at about half PyTorch's rate on the same two cores
//! (the CNN's step: per-op allocations, the `swap_dims` copies of the convolutions, and Adam's
//! ten tensor operations per parameter). Here every convolution is one product over a strided
//! view of the padded input (no im2col copy; [`ops`]), every layer's backward is two products,
//! and Adam is one loop per parameter. At inference the weights are prepared once: fully
//! connected layers packed into panels, convolutions transformed for Winograd's F(4, 3)
//! ([`winograd`]), half the multiplications of the direct product.
//!
//! # Same function
//!
//! The plan's forward is the Burn modules' (`Cnn::forward`, `Ecnn::forward`, `Mlp::forward`,
//! `Emlp::forward`), its backward their exact gradient, its losses [`crate::task_loss`]'s.
//! Equivariant layers are assembled from their basis coefficients once per step and run as the
//! dense layer; their coefficients' gradients come back through the basis map's adjoint
//! ([`source`]). Tests compare the loss, every parameter's gradient and the outputs with Burn
//! to 1e-5 for every kind and shipped group.
//!
//! # What differs
//!
//! Dropout's masks: drawn from ChaCha8 streams keyed by the run's seed, the step and the
//! sample ([`ops::MaskKey`]), not from Burn's device generator. The same seed gives the same
//! masks, whatever the number of threads, and a resumed run draws the masks it would have.

pub(crate) mod frozen;
pub(crate) mod ops;
pub(crate) mod pass;
pub(crate) mod plan;
pub(crate) mod source;
pub(crate) mod train;
pub(crate) mod winograd;

pub use frozen::HostBaseline;
pub use train::BaselinePass;
