//! Node-major dense layout shared by the convolutions and the core.
//!
//! Inside the network the features of one node type are a rank-2 tensor of *rows*
//! `[n * batch, width]`, row `node * batch + sample`. In this layout
//!
//! - a `Linear` shared by all nodes of a type is one `[n * batch, d_in] @ [d_in, d_out]` GEMM;
//! - a relation's aggregation is one `[n_dst, n_src] @ [n_src, batch * width]` GEMM, because the
//!   rows of one node are contiguous, so `[n * batch, width]` reshapes for free to
//!   `[n, batch * width]`.

use crate::error::ModelError;
use burn::tensor::Tensor;

/// A tensor's values on the host (weights and fixed maps read out of Burn).
pub(crate) fn read_host<const D: usize>(tensor: Tensor<D>) -> Result<Vec<f32>, ModelError> {
    tensor
        .try_into_vec_as::<f32>()
        .map_err(ModelError::TensorRead)
}

/// Batch-major `[batch, n, width]` to node-major rows `[n * batch, width]`.
pub(crate) fn to_rows(x: Tensor<3>) -> Tensor<2> {
    let [batch, n, width] = x.dims();
    x.swap_dims(0, 1).reshape([n * batch, width])
}

/// Node-major rows `[n * batch, width]` back to batch-major `[batch, n, width]`.
pub(crate) fn from_rows(x: Tensor<2>, batch: usize) -> Tensor<3> {
    let [rows, width] = x.dims();
    x.reshape([rows / batch, batch, width]).swap_dims(0, 1)
}

/// Applies a fixed relation matrix to node-major rows.
///
/// `out[i * batch + b] = sum_j adjacency[i, j] * x[j * batch + b]`.
///
/// # Shapes
///
/// - `adjacency`: `[n_dst, n_src]`
/// - `x`: `[n_src * batch, width]`
/// - output: `[n_dst * batch, width]`
pub(crate) fn aggregate(adjacency: Tensor<2>, x: Tensor<2>, batch: usize) -> Tensor<2> {
    let [n_dst, n_src] = adjacency.dims();
    let [_, width] = x.dims();
    adjacency
        .matmul(x.reshape([n_src, batch * width]))
        .reshape([n_dst * batch, width])
}
