//! Graph convolution of one relation: PyG's `GraphConv(H, H)` on a fixed dense graph.

use crate::hgnn::dense::{aggregate, from_rows, to_rows};
use crate::hgnn::plan::ProductSide;
use burn::config::Config;
use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::tensor::module::linear;
use burn::tensor::{Device, Tensor};

/// Configuration of a [`RelationConv`].
#[derive(Config, Debug)]
pub struct RelationConvConfig {
    /// Feature width `H` of both the source and the destination nodes.
    pub hidden: usize,
}

impl RelationConvConfig {
    /// Creates a convolution with freshly initialised weights (Burn's default `Linear` init).
    pub fn init(&self, device: &Device) -> RelationConv {
        RelationConv {
            rel: LinearConfig::new(self.hidden, self.hidden).init(device),
            root: LinearConfig::new(self.hidden, self.hidden)
                .with_bias(false)
                .init(device),
        }
    }
}

/// PyG `GraphConv(H, H)` for one edge type (relation), with a fixed aggregation matrix `A`:
///
/// `out_i = W_rel * (sum_j A_ij x_j) + b + W_root * x_i`
///
/// (paper, Methodology: the message passing of each edge type of the heterogeneous graph,
/// eq. of the MI-HGNN layer; `A` already holds the Add or Mean normalisation.)
///
/// Parameters: `2 * H * H + H` (`W_rel` with bias, `W_root` without).
#[derive(Module, Debug)]
pub struct RelationConv {
    /// `W_rel` and `b`: applied to the aggregated neighbour features (`[H, H]`, with bias).
    pub rel: Linear,
    /// `W_root`: applied to the destination node's own features (`[H, H]`, no bias).
    pub root: Linear,
}

impl RelationConv {
    /// Full convolution of one relation, on its own (the core fuses the root terms instead).
    ///
    /// `out[b, i] = W_rel * (sum_j A_ij x_src[b, j]) + b + W_root * x_dst[b, i]`
    ///
    /// # Shapes
    ///
    /// - `x_src`: `[batch, n_src, H]`
    /// - `x_dst`: `[batch, n_dst, H]`
    /// - `adjacency`: `[n_dst, n_src]`
    /// - output: `[batch, n_dst, H]`
    pub fn forward(&self, x_src: Tensor<3>, x_dst: Tensor<3>, adjacency: Tensor<2>) -> Tensor<3> {
        let [batch, _, _] = x_src.dims();
        let [n_dst, n_src] = adjacency.dims();
        let side = ProductSide::for_counts(n_src, n_dst);
        let message = self.message_rows(to_rows(x_src), adjacency, batch, side);
        let root = linear(to_rows(x_dst), self.root.weight.val(), None);
        let bias = self
            .rel
            .bias
            .as_ref()
            .map(|b| b.val().unsqueeze_dim::<2>(0));
        let out = match bias {
            Some(bias) => message + root + bias,
            None => message + root,
        };
        from_rows(out, batch)
    }

    /// The relational term without its bias, `W_rel * (A x)`, on node-major rows.
    ///
    /// Computed as `(A x) W_rel` or `A (x W_rel)` as `side` says (the plan picks the side that
    /// multiplies `W_rel` with fewer rows; the two are equal). The bias is not included because
    /// it must come after `A`.
    ///
    /// # Shapes
    ///
    /// - `x_src`: `[n_src * batch, H]` (row `node * batch + sample`)
    /// - `adjacency`: `[n_dst, n_src]`
    /// - output: `[n_dst * batch, H]`
    pub(crate) fn message_rows(
        &self,
        x_src: Tensor<2>,
        adjacency: Tensor<2>,
        batch: usize,
        side: ProductSide,
    ) -> Tensor<2> {
        let weight = self.rel.weight.val();
        match side {
            ProductSide::WeightFirst => aggregate(adjacency, x_src.matmul(weight), batch),
            ProductSide::AggregateFirst => aggregate(adjacency, x_src, batch).matmul(weight),
        }
    }
}
