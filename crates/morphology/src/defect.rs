//! How symmetric a robot description is under a symmetry file's generators.

use crate::error::Result;
use crate::group::Group;
use crate::representation::Representation;
use crate::robot::Robot;
use nalgebra::DVector;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// For each generator, the largest relative momentum-equivariance error over random states:
/// `|h(rho_Q q, rho_Q dq) - (R_g (+) det(R_g) R_g) h(q, dq)| / |h(q, dq)|`.
pub fn symmetry_defect(
    robot: &Robot,
    group: &Group,
    samples: usize,
    seed: u64,
) -> Result<Vec<(String, f64)>> {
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
            for (q, dq) in &states {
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
                worst = worst.max(num / den);
            }
            Ok((name.clone(), worst))
        })
        .collect()
}
