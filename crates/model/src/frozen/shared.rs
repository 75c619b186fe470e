//! [`Shared`]: raw views of the buffers the two halves of a column-split forward write, handed
//! from the caller to the helper thread.

use mshgnn_graph::PerType;

/// Raw views of the buffers shared by the two halves of a column-split forward.
#[derive(Clone, Copy)]
pub(super) struct Shared {
    /// The node inputs (read only) and their lengths.
    pub(super) input: PerType<(*const f32, usize)>,
    pub(super) h: PerType<*mut f32>,
    pub(super) m: PerType<*mut f32>,
    pub(super) mlp: *mut f32,
}

impl Shared {
    /// No buffers (a helper's mailbox before its first job).
    pub(super) const NULL: Shared = Shared {
        input: PerType([(std::ptr::null(), 0); 3]),
        h: PerType([std::ptr::null_mut(); 3]),
        m: PerType([std::ptr::null_mut(); 3]),
        mlp: std::ptr::null_mut(),
    };
}

// SAFETY: the pointers are only dereferenced inside `Folded::half` (and, for a stage's complete
// input, by a caller that went on alone), where the two threads write disjoint column ranges and
// read only buffers that no thread writes in the same phase (the phases are separated by
// meetings); the buffers are the helper's own (`Helper::lent_mut`), which live as long as it.
unsafe impl Send for Shared {}
// SAFETY: as for `Send`.
unsafe impl Sync for Shared {}
