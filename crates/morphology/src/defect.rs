//! How symmetric a robot description is under a symmetry file's generators.

use crate::error::{MorphologyError, Result};
use crate::group::Group;
use crate::representation::Representation;
use crate::robot::Robot;
use nalgebra::DVector;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// For each generator, the largest relative momentum-equivariance error over random states:
/// `|h(rho_Q q, rho_Q dq) - (R_g (+) det(R_g) R_g) h(q, dq)| / |h(q, dq)|`.
///
/// A momentum, error or ratio that is not finite is an error naming the generator: `f64::max`
/// drops a NaN, so an overflow would otherwise report a badly asymmetric robot as exact.
pub fn symmetry_defect(
    robot: &Robot,
    group: &Group,
    samples: usize,
    seed: u64,
) -> Result<Vec<(String, f64)>> {
    if samples == 0 {
        return Err(MorphologyError::NoSamples);
    }
    let tree = &robot.tree;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let states: Vec<_> = (0..samples).map(|_| tree.sample_state(&mut rng)).collect();
    group
        .generator_names
        .iter()
        .zip(&group.generators)
        .map(|(name, &g)| {
            let rep = Representation::new(&group.elements[g].action, tree);
            let mut worst = 0.0_f64;
            for (k, (q, dq)) in states.iter().enumerate() {
                let h = tree.centroidal_momentum(q, dq)?;
                let gq = rep.act_joints(&DVector::from_column_slice(q));
                let gdq = rep.act_joints(&DVector::from_column_slice(dq));
                let hg = tree.centroidal_momentum(gq.as_slice(), gdq.as_slice())?;
                let expect = rep.act_momentum(&h);
                let num: f64 = hg
                    .iter()
                    .zip(&expect)
                    .map(|(a, b)| (a - b).powi(2))
                    .sum::<f64>()
                    .sqrt();
                let den: f64 = h.iter().map(|a| a * a).sum::<f64>().sqrt().max(1e-300);
                let ratio = num / den;
                let checks = [
                    ("the momentum h(q, dq)", h.iter().all(|v| v.is_finite())),
                    (
                        "the momentum h(g.q, g.dq) of the transformed state",
                        hg.iter().all(|v| v.is_finite()),
                    ),
                    ("the error norm |h(g.x) - g.h(x)|", num.is_finite()),
                    ("the momentum norm |h(x)|", den.is_finite()),
                    ("the relative error", ratio.is_finite()),
                ];
                if let Some((what, _)) = checks.iter().find(|(_, finite)| !finite) {
                    return Err(non_finite(robot, name, what, k));
                }
                worst = worst.max(ratio);
            }
            Ok((name.clone(), worst))
        })
        .collect()
}

fn non_finite(robot: &Robot, generator: &str, what: &str, sample: usize) -> MorphologyError {
    MorphologyError::NonFiniteDefect {
        path: robot.tree.description.path.clone(),
        generator: generator.to_string(),
        problem: format!(
            "{what} of sample {sample} is not finite; the description's lengths, masses or \
             inertias are likely too large for f64 arithmetic"
        ),
    }
}
