//! Reproducible parameters for the baselines, as [`crate::Network::init`] does for MS-HGNN:
//! Burn draws a parameter's values when it is first read and gives it a random id, so without
//! this the weights would depend on what reads them first and two runs of one seed would write
//! records with different ids.

use burn::module::{Module, ModuleMapper, ModuleVisitor, Param, ParamId};
use burn::tensor::Tensor;

/// Draws every parameter in declaration order, then numbers them in that order.
pub fn settle<M: Module>(module: M) -> M {
    module.visit(&mut DrawAll);
    module.map(&mut NumberParams::default())
}

struct DrawAll;

impl ModuleVisitor for DrawAll {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        // Reading a lazy parameter materialises it; the value itself is not needed.
        let _ = param.val();
    }
}

#[derive(Default)]
struct NumberParams {
    next: u64,
}

impl ModuleMapper for NumberParams {
    fn map_float<const D: usize>(&mut self, mut param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        param.id = ParamId::from(self.next);
        self.next += 1;
        param
    }
}
