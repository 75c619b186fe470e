//! A network's raw head to the physical columns of [`super::output_columns`].

/// Per-foot contact from the graph networks' head: two logits per foot (not in contact, in
/// contact). Writes `[probability, state]` per foot; the state is the larger logit's, as the
/// per-leg metrics read it.
pub fn contact_from_pairs(logits: &[f32], out: &mut [f32]) {
    for (pair, o) in logits.chunks_exact(2).zip(out.chunks_exact_mut(2)) {
        let d = f64::from(pair[1]) - f64::from(pair[0]);
        o[0] = (1.0 / (1.0 + (-d).exp())) as f32;
        o[1] = f32::from(u8::from(pair[1] > pair[0]));
    }
}

/// Per-foot contact from a contact-state head (CNN, ECNN): `2^feet` logits, bit `f` of a state
/// being foot `f` in contact. The probability of a foot is the softmax mass of the states it is
/// in contact in; its state is the bit of the argmax state, as the metrics read it.
pub fn contact_from_states(states: &[f32], feet: usize, out: &mut [f32]) {
    let max = states.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let weights: Vec<f64> = states
        .iter()
        .map(|&s| (f64::from(s) - f64::from(max)).exp())
        .collect();
    let total: f64 = weights.iter().sum();
    let best = states
        .iter()
        .enumerate()
        .fold((0, f32::NEG_INFINITY), |(bi, bv), (i, &v)| {
            if v > bv {
                (i, v)
            } else {
                (bi, bv)
            }
        })
        .0;
    for f in 0..feet {
        let on: f64 = weights
            .iter()
            .enumerate()
            .filter(|(s, _)| s >> f & 1 == 1)
            .map(|(_, w)| w)
            .sum();
        out[2 * f] = (on / total) as f32;
        out[2 * f + 1] = f32::from(u8::from(best >> f & 1 == 1));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_logits_give_an_even_chance_and_no_contact() {
        let mut out = [0.0; 4];
        contact_from_pairs(&[0.3, 0.3, -1.0, 2.0], &mut out);
        assert_eq!(out[0], 0.5);
        assert_eq!(out[1], 0.0);
        assert!((out[2] - 0.952_574_1).abs() < 1e-6, "{out:?}");
        assert_eq!(out[3], 1.0);
    }

    #[test]
    fn state_marginals_sum_the_states_a_foot_is_down_in() {
        // Two feet: states 00, 01 (foot 0 down), 10, 11; all mass on state 01 and 11 equally.
        let big = 40.0;
        let mut out = [0.0; 4];
        contact_from_states(&[-big, big, -big, big], 2, &mut out);
        assert!((out[0] - 1.0).abs() < 1e-6, "{out:?}");
        assert!((out[2] - 0.5).abs() < 1e-6, "{out:?}");
        // The first maximum wins: state 01.
        assert_eq!((out[1], out[3]), (1.0, 0.0));
    }
}
