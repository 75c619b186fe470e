//! A value per node type, indexed by [`NodeType`] instead of a bare `usize`.

use crate::types::NodeType;
use std::ops::{Index, IndexMut};

/// One `T` per node type, in [`NodeType::ALL`] order (`[base, joint, foot]`).
///
/// Per-type data (node counts, input widths, feature buffers) used to be `[T; 3]` indexed by
/// `t.index()`, with `for t in 0..3` loops that said nothing of what `t` was; here the index is
/// the type itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct PerType<T>(pub [T; 3]);

impl<T> PerType<T> {
    /// `f(t)` for every node type.
    pub fn from_fn(mut f: impl FnMut(NodeType) -> T) -> Self {
        Self(NodeType::ALL.map(&mut f))
    }

    /// `f` applied to every value.
    pub fn map<U>(self, f: impl FnMut(T) -> U) -> PerType<U> {
        PerType(self.0.map(f))
    }

    /// The values with their node types.
    pub fn iter(&self) -> impl Iterator<Item = (NodeType, &T)> {
        NodeType::ALL.into_iter().zip(self.0.iter())
    }

    /// The values, mutably, with their node types.
    pub fn iter_mut(&mut self) -> impl Iterator<Item = (NodeType, &mut T)> {
        NodeType::ALL.into_iter().zip(self.0.iter_mut())
    }

    /// The values in [`NodeType::ALL`] order.
    pub fn values(&self) -> &[T; 3] {
        &self.0
    }
}

impl<T> Index<NodeType> for PerType<T> {
    type Output = T;
    fn index(&self, t: NodeType) -> &T {
        &self.0[t.index()]
    }
}

impl<T> IndexMut<NodeType> for PerType<T> {
    fn index_mut(&mut self, t: NodeType) -> &mut T {
        &mut self.0[t.index()]
    }
}

impl<T> From<[T; 3]> for PerType<T> {
    fn from(values: [T; 3]) -> Self {
        Self(values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_found_by_their_node_type() {
        let mut counts = PerType::from_fn(|t| t.index() * 10);
        assert_eq!(counts[NodeType::Foot], 20);
        counts[NodeType::Base] = 4;
        assert_eq!(counts.0, [4, 10, 20]);
        let names: Vec<_> = counts.iter().map(|(t, n)| format!("{t}={n}")).collect();
        assert_eq!(names, ["base=4", "joint=10", "foot=20"]);
        assert_eq!(counts.map(|n| n > 5).0, [false, true, true]);
    }
}
