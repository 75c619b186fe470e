//! Per-call latency of one window: `Predictor::predict` called from Rust against the same
//! predictor behind the C API's `mshgnn_predict` (docs/bindings.md). A timing loop, not a test.
//!
//! `cargo run --release -p mshgnn-capi --example latency -- RUN_FOLDER [CALLS]`

use mshgnn_capi::{mshgnn_free, mshgnn_load, mshgnn_predict};
use mshgnn_model::Predictor;
use std::ffi::{c_char, CString};
use std::time::Instant;

/// Median and 99th percentile of `f`'s duration over `calls` calls, in microseconds, after a
/// warm-up of `calls / 10`.
fn time(calls: usize, mut f: impl FnMut()) -> (f64, f64) {
    for _ in 0..calls / 10 {
        f();
    }
    let mut us: Vec<f64> = (0..calls)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    us.sort_by(f64::total_cmp);
    let at = |q: f64| us[((us.len() - 1) as f64 * q) as usize];
    (at(0.5), at(0.99))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let run = args.next().ok_or("usage: latency RUN_FOLDER [CALLS]")?;
    let calls: usize = args.next().map_or(Ok(20_000), |s| s.parse())?;

    let mut rust = Predictor::load(run.as_ref())?;
    let window: Vec<f32> = (0..rust.window_len())
        .map(|i| 0.5 * (0.3 * i as f32).sin())
        .collect();
    let n_out = rust.n_out();

    let path = CString::new(run.clone())?;
    let mut err = [0 as c_char; 512];
    // SAFETY: `path` is a C string and `err` a local buffer of its length.
    let h = unsafe { mshgnn_load(path.as_ptr(), err.as_mut_ptr(), err.len()) };
    if h.is_null() {
        return Err(format!("{run}: cannot load through the C API").into());
    }
    let mut out = vec![0.0f32; n_out];

    // Interleaved rounds, so drift of the host hits both alike.
    let (mut r, mut c) = (Vec::new(), Vec::new());
    for _ in 0..3 {
        r.push(time(calls, || {
            let y = rust.predict(&[&window]).expect("a finite prediction");
            std::hint::black_box(y);
        }));
        c.push(time(calls, || {
            // SAFETY: `h` is live; `window` and `out` are what their lengths say.
            let rc = unsafe {
                mshgnn_predict(
                    h,
                    window.as_ptr(),
                    1,
                    out.as_mut_ptr(),
                    out.len(),
                    std::ptr::null_mut(),
                    0,
                )
            };
            assert_eq!(rc, 0);
            std::hint::black_box(&out);
        }));
    }
    // SAFETY: `h` is live and freed once.
    unsafe { mshgnn_free(h) };
    for (name, rounds) in [("Predictor::predict", &r), ("mshgnn_predict", &c)] {
        let p50: Vec<String> = rounds.iter().map(|(m, _)| format!("{m:.1}")).collect();
        let p99: Vec<String> = rounds.iter().map(|(_, q)| format!("{q:.1}")).collect();
        println!(
            "{name:20} p50 {} us, p99 {} us ({calls} calls per round)",
            p50.join(" / "),
            p99.join(" / ")
        );
    }
    Ok(())
}
