//! A relation's aggregation matrix `A` as sparse rows, applied to node-major rows.
//!
//! `A` (`[n_dst, n_src]`) holds a handful of non-zeros (one per edge, with the Add or Mean
//! weight), and in node-major rows (`node * batch + sample`, see `dense`) every node's rows are
//! one contiguous block, so `A x` is a few `axpy`s of whole blocks.

use crate::kernel::axpy;

/// Non-zeros of `A` per destination node: `(source node, weight)`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SparseRows {
    rows: Vec<Vec<(usize, f32)>>,
    n_src: usize,
}

impl SparseRows {
    /// The non-zeros of a dense row-major `[n_dst, n_src]` matrix.
    pub(crate) fn from_dense(a: &[f32], n_dst: usize, n_src: usize) -> Self {
        let rows = (0..n_dst)
            .map(|i| {
                (0..n_src)
                    .filter(|&j| a[i * n_src + j] != 0.0)
                    .map(|j| (j, a[i * n_src + j]))
                    .collect()
            })
            .collect();
        Self { rows, n_src }
    }

    /// The non-zeros of each destination node's row: `(source node, weight)`.
    pub(crate) fn rows(&self) -> &[Vec<(usize, f32)>] {
        &self.rows
    }

    /// Destination nodes.
    pub(crate) fn n_dst(&self) -> usize {
        self.rows.len()
    }

    /// Source nodes.
    pub(crate) fn n_src(&self) -> usize {
        self.n_src
    }

    /// `out = A x` (`out += A x` with `accumulate`), blocks of `block` values per node.
    pub(crate) fn apply(&self, x: &[f32], block: usize, out: &mut [f32], accumulate: bool) {
        debug_assert_eq!(x.len(), self.n_src * block);
        debug_assert_eq!(out.len(), self.rows.len() * block);
        for (row, o) in self.rows.iter().zip(out.chunks_exact_mut(block)) {
            if !accumulate {
                o.fill(0.0);
            }
            for &(j, a) in row {
                axpy(a, &x[j * block..(j + 1) * block], o);
            }
        }
    }

    /// `out += A^T y` (the backward of [`apply`](Self::apply)), blocks of `block` values.
    pub(crate) fn apply_transposed(&self, y: &[f32], block: usize, out: &mut [f32]) {
        debug_assert_eq!(y.len(), self.rows.len() * block);
        debug_assert_eq!(out.len(), self.n_src * block);
        for (row, yi) in self.rows.iter().zip(y.chunks_exact(block)) {
            for &(j, a) in row {
                axpy(a, yi, &mut out[j * block..(j + 1) * block]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transposed_application_is_the_adjoint() {
        // <A x, y> = <x, A^T y> for a matrix with a zero row and a repeated source.
        let a = [0.5, 0.0, 0.5, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0];
        let s = SparseRows::from_dense(&a, 3, 3);
        let block = 4;
        let x: Vec<f32> = (0..12).map(|i| (i as f32 * 0.7).sin()).collect();
        let y: Vec<f32> = (0..12).map(|i| (i as f32 * 1.3).cos()).collect();
        let mut ax = vec![7.0; 12];
        s.apply(&x, block, &mut ax, false);
        let mut aty = vec![0.0; 12];
        s.apply_transposed(&y, block, &mut aty);
        let lhs: f32 = ax.iter().zip(&y).map(|(a, b)| a * b).sum();
        let rhs: f32 = x.iter().zip(&aty).map(|(a, b)| a * b).sum();
        assert!((lhs - rhs).abs() < 1e-5, "{lhs} vs {rhs}");
        assert!(ax[4..8].iter().all(|v| *v == 0.0), "a zero row gives zeros");
    }
}
