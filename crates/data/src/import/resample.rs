//! The one clock and each signal aligned to it. Times are integer nanoseconds, so a log whose
//! stamps fall on the clock's ticks is read back exactly (a linear weight of 0 gives the sample
//! itself).

use super::mapping::Align;

/// A signal's samples: times (ns, non-decreasing) and `width` values per sample.
#[derive(Debug, Clone, Default)]
pub struct Series {
    /// Sample times, ns.
    pub times: Vec<i64>,
    /// Values, `width` per sample, sample-major.
    pub values: Vec<f64>,
    /// Values per sample.
    pub width: usize,
}

impl Series {
    /// An empty series of `width` values per sample.
    pub fn new(width: usize) -> Self {
        Self {
            times: Vec::new(),
            values: Vec::new(),
            width,
        }
    }

    /// How many samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether it has no samples.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The samples with times in `[from, to]`.
    pub fn slice(&self, from: i64, to: i64) -> Series {
        let a = self.times.partition_point(|&t| t < from);
        let b = self.times.partition_point(|&t| t <= to);
        Series {
            times: self.times[a..b].to_vec(),
            values: self.values[a * self.width..b * self.width].to_vec(),
            width: self.width,
        }
    }
}

/// The ticks `start + round(k * 1e9 / rate_hz)` ns that are at most `end`.
pub fn clock(start: i64, end: i64, rate_hz: f64) -> Vec<i64> {
    let mut ticks = Vec::new();
    if end < start {
        return ticks;
    }
    let mut k: u64 = 0;
    loop {
        let t = tick(start, k, rate_hz);
        if t > end {
            break;
        }
        ticks.push(t);
        k += 1;
    }
    ticks
}

/// Tick `k` of the clock from `start`: `start + round(k * 1e9 / rate_hz)` ns.
pub fn tick(start: i64, k: u64, rate_hz: f64) -> i64 {
    start + (k as f64 * (1e9 / rate_hz)).round() as i64
}

/// A tick whose nearest usable sample is farther than the tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Miss {
    /// The tick's time, ns.
    pub tick: i64,
    /// How far the sample it would use is, ns (`i64::MAX` when there is none).
    pub distance: i64,
}

/// `series` aligned to `ticks` by `align`: `ticks.len() * series.width` values, or the first tick
/// farther than `tolerance` ns from the sample(s) it would use.
pub fn align(series: &Series, ticks: &[i64], how: Align, tolerance: i64) -> Result<Vec<f64>, Miss> {
    let w = series.width;
    let t = &series.times;
    let row = |i: usize| &series.values[i * w..(i + 1) * w];
    let mut out = Vec::with_capacity(ticks.len() * w);
    // `i`: the last sample at or before the tick (advanced monotonically).
    let mut i: Option<usize> = None;
    for &c in ticks {
        let mut next = i.map_or(0, |i| i + 1);
        while next < t.len() && t[next] <= c {
            i = Some(next);
            next += 1;
        }
        // Among equal stamps, the later sample is used.
        let before = i;
        let after = (next < t.len()).then_some(next);
        let miss = |distance: i64| Miss { tick: c, distance };
        match how {
            Align::Hold => {
                let b = before.ok_or(miss(i64::MAX))?;
                let d = c - t[b];
                if d > tolerance {
                    return Err(miss(d));
                }
                out.extend_from_slice(row(b));
            }
            Align::Nearest => {
                let pick = match (before, after) {
                    (Some(b), Some(a)) if t[a] - c < c - t[b] => a,
                    (Some(b), _) => b,
                    (None, Some(a)) => a,
                    (None, None) => return Err(miss(i64::MAX)),
                };
                let d = (t[pick] - c).abs();
                if d > tolerance {
                    return Err(miss(d));
                }
                out.extend_from_slice(row(pick));
            }
            Align::Linear => match (before, after) {
                (Some(b), _) if t[b] == c => out.extend_from_slice(row(b)),
                (Some(b), Some(a)) => {
                    let d = (c - t[b]).min(t[a] - c);
                    if d > tolerance {
                        return Err(miss(d));
                    }
                    let x = (c - t[b]) as f64 / (t[a] - t[b]) as f64;
                    for (&p, &q) in row(b).iter().zip(row(a)) {
                        out.push(p + (q - p) * x);
                    }
                }
                (Some(b), None) => return Err(miss(c - t[b])),
                (None, Some(a)) => return Err(miss(t[a] - c)),
                (None, None) => return Err(miss(i64::MAX)),
            },
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(times: &[i64], values: &[f64]) -> Series {
        Series {
            times: times.to_vec(),
            values: values.to_vec(),
            width: 1,
        }
    }

    #[test]
    fn the_clock_runs_from_start_to_end_inclusive_in_whole_nanoseconds() {
        assert_eq!(
            clock(0, 3_000_000, 1000.0),
            [0, 1_000_000, 2_000_000, 3_000_000]
        );
        assert_eq!(clock(10, 10 + 999_999, 1000.0), [10]);
        assert_eq!(clock(0, 1_000_000, 3.0).len(), 1);
        assert!(clock(5, 4, 1000.0).is_empty());
    }

    #[test]
    fn hold_nearest_and_linear_differ_between_samples() {
        let s = series(&[0, 10], &[0.0, 1.0]);
        let ticks = [0, 4, 6, 10];
        assert_eq!(
            align(&s, &ticks, Align::Hold, 100),
            Ok(vec![0.0, 0.0, 0.0, 1.0])
        );
        assert_eq!(
            align(&s, &ticks, Align::Nearest, 100),
            Ok(vec![0.0, 0.0, 1.0, 1.0])
        );
        assert_eq!(
            align(&s, &ticks, Align::Linear, 100),
            Ok(vec![0.0, 0.4, 0.6, 1.0])
        );
    }

    #[test]
    fn a_tick_beyond_the_tolerance_is_a_miss_naming_the_tick() {
        let s = series(&[0, 100], &[0.0, 1.0]);
        assert_eq!(
            align(&s, &[0, 50], Align::Hold, 10),
            Err(Miss {
                tick: 50,
                distance: 50
            })
        );
        assert_eq!(
            align(&s, &[40], Align::Linear, 10),
            Err(Miss {
                tick: 40,
                distance: 40
            })
        );
        assert!(align(&s, &[5, 95], Align::Nearest, 5).is_ok());
    }
}
