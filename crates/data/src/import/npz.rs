//! Signals read from a NumPy `.npz` archive (`numpy.savez` or `savez_compressed`): one array per
//! signal (or per joint or foot), its first axis the samples, and a time array or a fixed rate.
//! Arrays are found by the mapping's `array` pattern and every one is checked (present, its shape,
//! every value finite) before any is kept, with the same name rules as a CSV column pattern:
//!
//! - a pattern with `{joint}` or `{foot}` (the log name, after `[rename]`) or `{i}` (the
//!   position in `elements`) names one array per element, `[N]` or `[N, components]`;
//! - a pattern without names one array for the whole signal: `[N]` (one value per sample),
//!   `[N, elements * components]` or `[N, elements, components]`, its elements in the order of
//!   `elements = [...]` where given (checked against the URDF), else the robot's (URDF tree)
//!   order.
//!
//! Floats, integers and booleans are read (as f64). The arrays are read with the store's own
//! `.npy` decoder ([`crate::store::decode_npy`]), whose header checks come first.

use super::error::ImportError;
use super::mapping::{NpzOptions, QuatOrder};
use super::plan::{Elem, Plan, PlannedSignal};
use super::read::{Origin, Read};
use super::resample::Series;
use crate::store::{decode_npy, npz_entry, npz_keys};
use crate::DataError;
use ndarray::{ArrayD, IxDyn};
use ndarray_npy::npy::header::Header;
use std::path::Path;

/// The largest `.npz` file read (it is read whole).
pub const MAX_NPZ_BYTES: u64 = 1 << 36;

/// The default time array (seconds), when the mapping names neither one nor a rate.
pub const DEFAULT_TIME_ARRAY: &str = "time";

fn npz_err(file: &Path, array: &str, problem: impl Into<String>) -> ImportError {
    ImportError::Data(DataError::Npz {
        path: file.to_path_buf(),
        key: array.to_string(),
        problem: problem.into(),
    })
}

/// Array `key`'s shape and values (row-major, as f64).
fn numbers(file: &Path, bytes: &[u8], key: &str) -> Result<(Vec<usize>, Vec<f64>), ImportError> {
    let npy = npz_entry(file, bytes, key)?;
    let header = Header::from_reader(&mut std::io::Cursor::new(&npy[..]))
        .map_err(|e| npz_err(file, key, e.to_string()))?;
    // A simple dtype is a Python string literal (`'<f8'`); a structured one is a list.
    let literal = header.type_descriptor.to_string();
    let descr = literal.trim_matches(|c| c == '\'' || c == '"');
    fn to_f64<T: ndarray_npy::ReadableElement + Copy>(
        file: &Path,
        key: &str,
        npy: &[u8],
        f: impl Fn(T) -> f64,
    ) -> Result<(Vec<usize>, Vec<f64>), ImportError> {
        let a: ArrayD<T> = decode_npy::<T, IxDyn>(file, key, npy)?;
        Ok((a.shape().to_vec(), a.iter().map(|&x| f(x)).collect()))
    }
    // The dtype's kind and size (NumPy's array interface: `<f8`, `|b1`, `>i4`).
    let kind = descr.get(1..).unwrap_or_default();
    match kind {
        "f8" => to_f64::<f64>(file, key, &npy, |x| x),
        "f4" => to_f64::<f32>(file, key, &npy, f64::from),
        "i8" => to_f64::<i64>(file, key, &npy, |x| x as f64),
        "i4" => to_f64::<i32>(file, key, &npy, f64::from),
        "i2" => to_f64::<i16>(file, key, &npy, f64::from),
        "i1" => to_f64::<i8>(file, key, &npy, f64::from),
        "u8" => to_f64::<u64>(file, key, &npy, |x| x as f64),
        "u4" => to_f64::<u32>(file, key, &npy, f64::from),
        "u2" => to_f64::<u16>(file, key, &npy, f64::from),
        "u1" => to_f64::<u8>(file, key, &npy, f64::from),
        "b1" => to_f64::<bool>(file, key, &npy, |x| f64::from(u8::from(x))),
        _ => Err(npz_err(
            file,
            key,
            format!("dtype {descr}: the importer reads floats, integers and booleans"),
        )),
    }
}

/// An array's name and the logged column of each of the values it fills (signal order).
type Wanted = (String, Vec<usize>);

/// The arrays a signal's pattern names: whether one per element, and each array.
fn expand(
    pattern: &str,
    sig: &PlannedSignal,
    plan: &Plan,
    file: &Path,
) -> Result<(bool, Vec<Wanted>), ImportError> {
    let placeholder = format!("{{{}}}", sig.elem.word());
    // Signal component c sits at this position of the logged components.
    let logged = |c: usize| match (sig.comps, sig.spec.order.unwrap_or_default()) {
        (4, QuatOrder::Wxyz) => [1, 2, 3, 0][c],
        _ => c,
    };
    let per_element =
        sig.elem != Elem::Base && (pattern.contains(&placeholder) || pattern.contains("{i}"));
    // Robot element e is at this position of the logged elements (`elements`, else robot order).
    let position = |e: usize| match &sig.listed {
        Some(list) => list.iter().position(|x| *x == Some(e)),
        None => Some(e),
    };
    if !per_element {
        let mut cols = vec![0; sig.width()];
        for e in 0..sig.elements {
            let p = position(e).unwrap_or(0);
            for c in 0..sig.comps {
                cols[e * sig.comps + c] = p * sig.comps + logged(c);
            }
        }
        return Ok((false, vec![(pattern.to_string(), cols)]));
    }
    let arrays = (0..sig.elements)
        .map(|e| {
            let index = position(e);
            if pattern.contains("{i}") && sig.listed.is_none() {
                return Err(npz_err(
                    file,
                    pattern,
                    format!(
                        "[signals.{}]: {{i}} needs elements = [...] (the log's order)",
                        sig.name
                    ),
                ));
            }
            let name = pattern
                .replace(&placeholder, &plan.log_name(sig.elem, e))
                .replace("{i}", &index.unwrap_or(0).to_string());
            Ok((name, (0..sig.comps).map(logged).collect()))
        })
        .collect::<Result<_, _>>()?;
    Ok((true, arrays))
}

/// The shapes an array of `n` samples may have for `logged` elements of `comps` components.
fn shapes(n: usize, logged: usize, comps: usize) -> Vec<Vec<usize>> {
    let mut out = vec![vec![n, logged * comps]];
    if logged * comps == 1 {
        out.insert(0, vec![n]);
    }
    if logged > 1 && comps > 1 {
        out.push(vec![n, logged, comps]);
    }
    out
}

fn show(shape: &[usize]) -> String {
    format!(
        "[{}]",
        shape
            .iter()
            .map(usize::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// The first value of `values` (rows of `width`) that is not finite, as `row R, column C`.
fn non_finite(values: &[f64], width: usize) -> Option<(usize, usize, f64)> {
    let i = values.iter().position(|x| !x.is_finite())?;
    Some((i / width.max(1), i % width.max(1), values[i]))
}

/// Reads the mapped arrays of an `.npz` file.
///
/// # Errors
/// [`ImportError::Data`] with [`DataError::Npz`] naming the file and the array: an array the
/// archive lacks (listing those it has), a shape that does not fit the signal or the time array,
/// a value that is not finite, times going backwards; [`ImportError::Mapping`] for a signal
/// without `array` or conflicting time options.
pub fn read(
    file: &Path,
    plan: &Plan,
    options: &NpzOptions,
    signals: &[PlannedSignal],
) -> Result<Vec<Read>, ImportError> {
    let bytes = crate::fsutil::read_input_file(file, MAX_NPZ_BYTES)?;
    let keys = npz_keys(file, &bytes)?;
    let listing = || {
        let shown: Vec<&str> = keys.iter().take(40).map(String::as_str).collect();
        format!(
            "{}{}",
            shown.join(", "),
            if keys.len() > 40 { ", ..." } else { "" }
        )
    };
    // Every signal's arrays, all named and found before any is read.
    let mut wanted = Vec::with_capacity(signals.len());
    let mut missing = Vec::new();
    for sig in signals {
        let Some(pattern) = &sig.spec.array else {
            return Err(ImportError::Mapping {
                path: file.to_path_buf(),
                problem: format!(
                    "[signals.{}] has no array, and this input is an .npz file (the mapping's topic applies to logs, column to CSV files)",
                    sig.name
                ),
            });
        };
        let (per_element, arrays) = expand(pattern, sig, plan, file)?;
        missing.extend(
            arrays
                .iter()
                .filter(|(a, _)| !keys.contains(a))
                .map(|(a, _)| a.clone()),
        );
        wanted.push((per_element, arrays));
    }
    let time_array = match (&options.time_array, options.rate_hz) {
        (Some(_), Some(_)) => {
            return Err(ImportError::Mapping {
                path: file.to_path_buf(),
                problem: "npz.time_array and npz.rate_hz exclude each other (times from an array, or a fixed rate)".into(),
            })
        }
        (Some(t), None) => Some(t.clone()),
        (None, Some(_)) => None,
        (None, None) => Some(DEFAULT_TIME_ARRAY.to_string()),
    };
    if let Some(t) = &time_array {
        if !keys.contains(t) {
            missing.insert(0, t.clone());
        }
    }
    if !missing.is_empty() {
        let hint = match &time_array {
            Some(t) if missing.contains(t) => {
                " (the times: name their array with npz.time_array, or give npz.rate_hz instead)"
            }
            _ => "",
        };
        return Err(npz_err(
            file,
            &missing.join(", "),
            format!("not in the archive (it has {}){hint}", listing()),
        ));
    }
    let scale = match options.time_unit.as_deref() {
        Some("s") | None => 1e9,
        Some("ns") => 1.0,
        Some(other) => {
            return Err(ImportError::Mapping {
                path: file.to_path_buf(),
                problem: format!("npz.time_unit = {other:?}: must be \"s\" or \"ns\""),
            })
        }
    };
    // The times: the time array, or k / rate_hz from 0.
    let times: Vec<i64> = match (&time_array, options.rate_hz) {
        (Some(t), _) => {
            let (shape, values) = numbers(file, &bytes, t)?;
            if !(shape.len() == 1 || (shape.len() == 2 && shape[1] == 1)) {
                return Err(npz_err(
                    file,
                    t,
                    format!(
                        "the time array has shape {}, not [N] (one time per sample)",
                        show(&shape)
                    ),
                ));
            }
            if let Some((row, _, x)) = non_finite(&values, 1) {
                return Err(npz_err(
                    file,
                    t,
                    format!("sample {row}: time {x} is not finite"),
                ));
            }
            let times: Vec<i64> = values.iter().map(|x| (x * scale).round() as i64).collect();
            if let Some(k) = times.windows(2).position(|w| w[1] < w[0]) {
                return Err(npz_err(
                    file,
                    t,
                    format!(
                        "sample {}: time goes backwards: {:.9} s after {:.9} s",
                        k + 1,
                        times[k + 1] as f64 * 1e-9,
                        times[k] as f64 * 1e-9
                    ),
                ));
            }
            times
        }
        (None, Some(rate)) => {
            if !(rate.is_finite() && rate > 0.0 && rate <= 1e6) {
                return Err(ImportError::Mapping {
                    path: file.to_path_buf(),
                    problem: format!("npz.rate_hz = {rate}: must be positive, at most 1e6"),
                });
            }
            // The samples: the first mapped array's first axis (every array is checked below).
            let first = wanted
                .first()
                .and_then(|(_, a)| a.first())
                .map(|(a, _)| a.clone())
                .unwrap_or_default();
            let npy = npz_entry(file, &bytes, &first)?;
            let header = Header::from_reader(&mut std::io::Cursor::new(&npy[..]))
                .map_err(|e| npz_err(file, &first, e.to_string()))?;
            let n = header.shape.first().copied().unwrap_or(0);
            let period = 1e9 / rate;
            (0..n).map(|k| (k as f64 * period).round() as i64).collect()
        }
        (None, None) => Vec::new(),
    };
    let n = times.len();
    let time_name = time_array.unwrap_or_else(|| "(npz.rate_hz)".into());
    let mut out = Vec::with_capacity(signals.len());
    for (si, (sig, (per_element, arrays))) in signals.iter().zip(wanted).enumerate() {
        let mut series = Series::new(sig.width());
        series.values = vec![0.0; n * sig.width()];
        for (e, (name, cols)) in arrays.iter().enumerate() {
            let (shape, values) = numbers(file, &bytes, name)?;
            let (logged, comps) = if per_element {
                (1, sig.comps)
            } else {
                (
                    sig.listed.as_ref().map_or(sig.elements, Vec::len),
                    sig.comps,
                )
            };
            let allowed = shapes(n, logged, comps);
            if !allowed.contains(&shape) {
                return Err(npz_err(
                    file,
                    name,
                    format!(
                        "[signals.{}]: shape {}, and the signal needs {} ({} samples as {time_name} has, {})",
                        sig.name,
                        show(&shape),
                        allowed.iter().map(|s| show(s)).collect::<Vec<_>>().join(" or "),
                        n,
                        if per_element {
                            format!("{comps} values for this {}", sig.elem.word())
                        } else if sig.elem == Elem::Base {
                            format!("{comps} values per sample")
                        } else {
                            format!("{logged} {}s of {comps} values", sig.elem.word())
                        }
                    ),
                ));
            }
            let width = logged * comps;
            if let Some((row, col, x)) = non_finite(&values, width) {
                return Err(npz_err(
                    file,
                    name,
                    format!("sample {row}, column {col}: value {x} is not finite"),
                ));
            }
            let offset = if per_element { e * sig.comps } else { 0 };
            let w = sig.width();
            for k in 0..n {
                let row = &values[k * width..(k + 1) * width];
                for (j, &c) in cols.iter().enumerate() {
                    series.values[k * w + offset + j] = row[c];
                }
            }
        }
        series.times = times.clone();
        out.push(Read {
            signal: si,
            dest: (0..sig.width()).collect(),
            series,
            topic: String::new(),
            field: sig.spec.array.clone().unwrap_or_default(),
            origin: Origin::Npz,
        });
    }
    Ok(out)
}
