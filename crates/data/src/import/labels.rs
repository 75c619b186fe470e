//! Contact labels from a foot force: a threshold with hysteresis in ticks, so a force that
//! flickers around the threshold does not flicker the label.

/// Contact (`true`) per tick of one foot's force `values`: contact starts once `on_n`
/// consecutive ticks are at or above `threshold`, and ends once `off_n` consecutive ticks are
/// below it. The first tick's state is its own reading.
pub fn hysteresis(values: &[f64], threshold: f64, on_n: usize, off_n: usize) -> Vec<bool> {
    let mut out = Vec::with_capacity(values.len());
    let Some(&first) = values.first() else {
        return out;
    };
    let mut state = first >= threshold;
    let mut run = 0;
    for &v in values {
        if (v >= threshold) != state {
            run += 1;
            if run >= if state { off_n } else { on_n } {
                state = !state;
                run = 0;
            }
        } else {
            run = 0;
        }
        out.push(state);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::hysteresis;

    #[test]
    fn a_short_spike_or_dip_does_not_change_the_label() {
        let f = [0.0, 30.0, 0.0, 30.0, 30.0, 30.0, 0.0, 30.0, 0.0, 0.0, 0.0];
        let c: Vec<u8> = hysteresis(&f, 20.0, 2, 3)
            .into_iter()
            .map(u8::from)
            .collect();
        assert_eq!(c, [0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 0]);
    }

    #[test]
    fn one_tick_each_way_is_a_plain_threshold() {
        let f = [0.0, 20.0, 19.9, 25.0];
        assert_eq!(hysteresis(&f, 20.0, 1, 1), [false, true, false, true]);
    }
}
