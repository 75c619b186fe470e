//! Contact labels from a foot force: a threshold with hysteresis in ticks, so a force that
//! flickers around the threshold does not flicker the label.

/// Contact (`true`) per tick of one foot's force `values`: contact starts once `on_n`
/// consecutive ticks are at or above `threshold`, and ends once `off_n` consecutive ticks are
/// below it. The first tick's state is its own reading.
pub fn hysteresis(values: &[f64], threshold: f64, on_n: usize, off_n: usize) -> Vec<bool> {
    let mut h = Hysteresis::new(threshold, on_n, off_n);
    values.iter().map(|&v| h.step(v)).collect()
}

/// [`hysteresis`] one tick at a time, so that a long log is labelled in blocks with the state
/// carried from one block to the next.
#[derive(Debug, Clone)]
pub struct Hysteresis {
    threshold: f64,
    on_n: usize,
    off_n: usize,
    state: Option<bool>,
    run: usize,
}

impl Hysteresis {
    /// Before the first tick.
    pub fn new(threshold: f64, on_n: usize, off_n: usize) -> Self {
        Self {
            threshold,
            on_n,
            off_n,
            state: None,
            run: 0,
        }
    }

    /// The label of the next tick, whose force is `v`.
    pub fn step(&mut self, v: f64) -> bool {
        let above = v >= self.threshold;
        let state = *self.state.get_or_insert(above);
        if above != state {
            self.run += 1;
            if self.run >= if state { self.off_n } else { self.on_n } {
                self.state = Some(!state);
                self.run = 0;
            }
        } else {
            self.run = 0;
        }
        self.state.unwrap_or(above)
    }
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
