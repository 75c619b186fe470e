//! The frozen inference path: a trained [`MsHgnn`] read out of Burn once, its weights folded, and
//! run on plain buffers that are reused from call to call (a control loop's path).
//!
//! It executes the network's [`Plan`] and computes the same function as [`MsHgnn::forward`] on
//! [`encode_batch`](crate::encode_batch) inputs (tests check 1e-5 against Burn and against the
//! per-edge reference), with these folds:
//!
//! - per plan step, the `W_root_e` of its relations and their biases `b_e` are summed once
//!   (Burn's path sums them on every call);
//! - each message multiplies `W_rel_e` on the side the plan chose, and `A_e` is a sparse row list
//!   (it holds a handful of non-zeros);
//! - the output `Linear`, `rho(g_p)` of every output node and the averaging onto physical
//!   targets are one `[H, n_out]` matrix per output node and one bias: the decoder is linear;
//! - the products whose results never reach the decoder have no step in the plan and are not
//!   run.
//!
//! Rows are node-major, `node * batch + sample`, as in Burn's path, so a `Linear` shared by a
//! node type is one product over all its nodes and samples.
//!
//! # Two threads
//!
//! `Workspace::with_threads(2)` is opt-in. It splits every product's output columns between the
//! calling thread and a helper thread (`helper.rs`, `forward.rs`); the price is a second core that
//! spins for [`HELPER_SPIN`] after every call, so a loop calling at 1 kHz keeps it busy all the
//! time. The tuning below ([`HELPER_PATIENCE`], the lateness debt, the one-thread spells) was
//! measured with `mshgnn bench --infer-threads 2` on a 2-vCPU VM, alternating runs; the figures
//! are in the repository's `docs/performance.md`.

mod folded;
mod forward;
mod helper;
mod meet;
mod net;
mod shared;
#[cfg(test)]
mod two_thread_tests;
mod workspace;

pub(crate) use folded::Folded;
pub use helper::SPIN as HELPER_SPIN;
pub use net::FrozenNet;
pub use workspace::{Workspace, HELPER_PATIENCE};
