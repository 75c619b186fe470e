//! Node instances: base nodes, and the joints and feet of every branch instance `(p, q)`.

/// A base node: one per group element `p` (paper, step 4: the base orbit is completed to |G|).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BaseNode {
    /// Group element index `p`.
    pub element: usize,
}

/// A joint node of instance `(p, q)`: DOF `dof` of branch `g_p . b_q`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct JointNode {
    /// Group element index `p`.
    pub element: usize,
    /// Branch class (orbit) index `q`.
    pub class: usize,
    /// The physical branch `g_p . b_q` this instance reads from.
    pub branch: usize,
    /// Position of the DOF in its branch, base to foot.
    pub dof: usize,
    /// The physical joint (index in the robot's joint order).
    pub joint: usize,
}

/// A foot node of instance `(p, q)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FootNode {
    /// Group element index `p`.
    pub element: usize,
    /// Branch class (orbit) index `q`.
    pub class: usize,
    /// The physical branch `g_p . b_q`.
    pub branch: usize,
    /// The physical foot (index in the robot's foot order).
    pub foot: usize,
}

/// A branch class `q`: one orbit of branches under the group.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BranchClass {
    /// Name (the representative branch's name).
    pub name: String,
    /// The representative branch `b_q` (the orbit's first branch).
    pub representative: usize,
    /// The branches of the orbit.
    pub orbit: Vec<usize>,
}
