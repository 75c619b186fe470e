//! Autodiff: gradients reach every parameter, Adam lowers the loss, and the inference module
//! computes the same function.

use crate::common;

use crate::common::{random_inputs, to_vec, Rng};
use burn::module::{Module, ModuleVisitor, Param};
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Gradients, Tensor};
use mshgnn_graph::NodeType;
use mshgnn_model::{HgnnCore, Topology};
use std::collections::BTreeMap;

const IN: [usize; 3] = [6, 4, 5];

/// Collects, per parameter path, whether its gradient is non-zero.
struct GradCheck<'a> {
    grads: &'a Gradients,
    path: Vec<String>,
    nonzero: BTreeMap<String, bool>,
}

impl ModuleVisitor for GradCheck<'_> {
    fn enter_module(&mut self, name: &str, _container_type: &str) {
        self.path.push(name.to_string());
    }

    fn exit_module(&mut self, _name: &str, _container_type: &str) {
        self.path.pop();
    }

    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        let nonzero = param
            .grad(self.grads)
            .is_some_and(|g| to_vec(g).iter().any(|v| *v != 0.0));
        self.nonzero.insert(self.path.join("."), nonzero);
    }
}

/// Hops from each node (`[type][node]`) to the nearest `out` node along the relations' edges.
fn hops_to_output(topology: &Topology, out: usize) -> Vec<Vec<usize>> {
    let mut hops: Vec<Vec<usize>> = topology
        .counts
        .iter()
        .map(|&n| vec![usize::MAX; n])
        .collect();
    hops[out].iter_mut().for_each(|h| *h = 0);
    for _ in 0..topology.counts.iter().sum::<usize>() {
        for r in &topology.relations {
            let (s, d, n_src) = (r.src.index(), r.dst.index(), topology.counts[r.src.index()]);
            for (k, a) in r.adjacency.iter().enumerate() {
                let (i, j) = (k / n_src, k % n_src);
                if *a != 0.0 && hops[d][i] != usize::MAX {
                    hops[s][j] = hops[s][j].min(hops[d][i] + 1);
                }
            }
        }
    }
    hops
}

/// Which parameters can influence the output at all: the output only sees the nodes within
/// `layers - 1 - l` hops of an output node after layer `l`, so the last layers' convolutions
/// into node types far from the output get no gradient (true of the reference too).
fn live_parameters(topology: &Topology, layers: usize, base_mlp: bool) -> BTreeMap<String, bool> {
    let hops = hops_to_output(topology, NodeType::Foot.index());
    let near = |t: usize, r: usize| hops[t].iter().any(|h| *h <= r);
    let mut live = BTreeMap::new();
    for t in 0..3 {
        for p in ["weight", "bias"] {
            live.insert(format!("encoders.{t}.{p}"), near(t, layers));
        }
    }
    for l in 0..layers {
        let r = layers - 1 - l;
        for (e, rel) in topology.relations.iter().enumerate() {
            let d = rel.dst.index();
            let n_src = topology.counts[rel.src.index()];
            let fed = (0..topology.counts[d]).any(|i| {
                hops[d][i] <= r
                    && rel.adjacency[i * n_src..][..n_src]
                        .iter()
                        .any(|a| *a != 0.0)
            });
            let prefix = format!("layers.{l}.convs.{e}");
            live.insert(format!("{prefix}.rel.weight"), fed);
            live.insert(format!("{prefix}.rel.bias"), near(d, r));
            live.insert(format!("{prefix}.root.weight"), near(d, r));
        }
    }
    if base_mlp {
        for p in ["lin1.weight", "lin1.bias", "lin2.weight", "lin2.bias"] {
            live.insert(format!("base_mlp.{p}"), near(0, layers - 1));
        }
    }
    live.insert("decoder.weight".into(), true);
    live.insert("decoder.bias".into(), true);
    live
}

fn loss(model: &HgnnCore, inputs: [Tensor<3>; 3], target: Tensor<3>) -> Tensor<1> {
    let d = model.forward(inputs) - target;
    (d.clone() * d).mean()
}

#[test]
fn backward_gives_a_nonzero_gradient_to_every_parameter_that_reaches_the_output() {
    let device = mshgnn_model::backend::ndarray().autodiff();
    let mut rng = Rng::new(21);
    for layers in [2, 3, 6, 8] {
        for (name, topology, config) in common::variants(IN, 16, layers) {
            let model = config.init(&topology, &device).unwrap();
            let (_, inputs) = random_inputs(&mut rng, &topology, IN, 4, &device);
            let out = model.forward(inputs);
            let grads = (out.clone() * out).sum().backward();
            let mut check = GradCheck {
                grads: &grads,
                path: Vec::new(),
                nonzero: BTreeMap::new(),
            };
            model.visit(&mut check);
            let live = live_parameters(&topology, layers, config.base_mlp);
            assert_eq!(check.nonzero, live, "{name}, {layers} layers");
            let dead: Vec<_> = live.iter().filter(|(_, l)| !**l).map(|(p, _)| p).collect();
            println!("{name}, {layers} layers: no gradient by construction: {dead:?}");
        }
    }
}

#[test]
fn live_parameter_prediction_is_not_vacuous_at_six_layers() {
    // Every encoder, the base MLP and all convolutions of the first two layers are live.
    for (name, topology, config) in common::variants(IN, 16, 6) {
        let live = live_parameters(&topology, 6, config.base_mlp);
        for (path, is_live) in &live {
            if path.starts_with("layers.0.")
                || path.starts_with("layers.1.")
                || !path.starts_with("layers.")
            {
                assert!(is_live, "{name}: {path}");
            }
        }
    }
}

#[test]
fn adam_training_lowers_the_loss_on_a_toy_target() {
    let device = mshgnn_model::backend::ndarray().autodiff();
    let mut rng = Rng::new(22);
    let batch = 32;
    for (name, topology, config) in common::variants(IN, 16, 2) {
        let mut model = config.init(&topology, &device).unwrap();
        let (host, inputs) = random_inputs(&mut rng, &topology, IN, batch, &device);
        // Toy target per foot: (mean of the foot's inputs, mean of its leg's calf inputs).
        let n_feet = topology.counts[2];
        let mut target = Vec::new();
        for b in 0..batch {
            for f in 0..n_feet {
                let foot = &host[2][(b * n_feet + f) * IN[2]..][..IN[2]];
                let calf = &host[1][(b * 12 + 3 * f + 2) * IN[1]..][..IN[1]];
                target.push(foot.iter().sum::<f32>() / IN[2] as f32);
                target.push(calf.iter().sum::<f32>() / IN[1] as f32);
            }
        }
        let target = Tensor::<3>::from_data(
            burn::tensor::TensorData::new(target, [batch, n_feet, 2]),
            &device,
        );
        let mut optim = AdamConfig::new().init();
        let mut losses = Vec::new();
        for _ in 0..60 {
            let l = loss(&model, inputs.clone(), target.clone());
            losses.push(to_vec(l.clone())[0]);
            let grads = GradientsParams::from_grads(l.backward(), &model);
            model = optim.step(1e-2, model, grads);
        }
        let (first, last) = (losses[0], *losses.last().unwrap());
        println!("{name}: loss {first:.4} -> {last:.4}");
        assert!(last < 0.5 * first, "{name}: loss {first} -> {last}");
    }
}

#[test]
fn inference_module_matches_the_autodiff_one() {
    let device = mshgnn_model::backend::ndarray();
    let mut rng = Rng::new(23);
    for (name, topology, config) in common::variants(IN, 16, 2) {
        let model = config.init(&topology, &device.clone().autodiff()).unwrap();
        let inference = model.valid();
        let (_, inputs) = random_inputs(&mut rng, &topology, IN, 3, &device);
        let ad_inputs = inputs.clone().map(|x| x.autodiff());
        let out = inference.forward(inputs);
        assert!(!out.is_autodiff(), "{name}");
        assert_eq!(to_vec(out), to_vec(model.forward(ad_inputs)), "{name}");
    }
}
