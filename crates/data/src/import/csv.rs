//! Signals read from a CSV file: one header row, then one row per sample. Two layouts are read:
//! a plain header (`time` in seconds, then columns such as `q.FR_hip_joint`) and the
//! `rostopic echo -p` export (`%time` in nanoseconds, then `field.position0`,
//! `field.linear_acceleration.x`; ROS wiki rostopic). Columns are found by the mapping's pattern
//! before any row is read; a row is read whole but only the mapped columns are kept.

use super::error::ImportError;
use super::mapping::{CsvOptions, QuatOrder};
use super::plan::{Elem, Plan, PlannedSignal};
use super::read::{Origin, Read};
use super::resample::Series;
use std::io::BufRead;
use std::path::Path;

/// The largest CSV file read (the limit guards against a device or a runaway file).
pub const MAX_CSV_BYTES: u64 = 1 << 40;

fn header_err(file: &Path, column: &str, problem: impl Into<String>) -> ImportError {
    ImportError::Csv {
        file: file.to_path_buf(),
        location: String::new(),
        column: column.to_string(),
        problem: problem.into(),
    }
}

/// The column names a signal's pattern expands to, in the signal's value order.
fn expand(
    pattern: &str,
    sig: &PlannedSignal,
    plan: &Plan,
    file: &Path,
) -> Result<Vec<String>, ImportError> {
    let axes = ["x", "y", "z", "w"];
    let logged = |c: usize| match (sig.comps, sig.spec.order.unwrap_or_default()) {
        (4, QuatOrder::Wxyz) => [1, 2, 3, 0][c],
        _ => c,
    };
    let placeholder = format!("{{{}}}", sig.elem.word());
    if sig.comps > 1 && !pattern.contains("{axis}") && !pattern.contains("{c}") {
        return Err(header_err(
            file,
            pattern,
            format!(
                "[signals.{}]: the pattern needs {{axis}} (x, y, z{}) or {{c}} (0..{}) for its {} components",
                sig.name,
                if sig.comps == 4 { ", w" } else { "" },
                sig.comps,
                sig.comps
            ),
        ));
    }
    if sig.elem != Elem::Base && !pattern.contains(&placeholder) && !pattern.contains("{i}") {
        return Err(header_err(
            file,
            pattern,
            format!(
                "[signals.{}]: the pattern needs {placeholder} (the {} name) or {{i}} (its position in elements)",
                sig.name,
                sig.elem.word()
            ),
        ));
    }
    let mut out = Vec::with_capacity(sig.width());
    for e in 0..sig.elements {
        let index = match &sig.listed {
            Some(list) => list.iter().position(|x| *x == Some(e)),
            None => None,
        };
        if pattern.contains("{i}") && index.is_none() {
            return Err(header_err(
                file,
                pattern,
                format!(
                    "[signals.{}]: {{i}} needs elements = [...] (the log's order)",
                    sig.name
                ),
            ));
        }
        for (c, axis) in axes.iter().enumerate().take(sig.comps) {
            out.push(
                pattern
                    .replace(&placeholder, &plan.log_name(sig.elem, e))
                    .replace("{i}", &index.unwrap_or(0).to_string())
                    .replace("{axis}", axis)
                    .replace("{c}", &logged(c).to_string()),
            );
        }
    }
    Ok(out)
}

/// Splits a CSV line (commas; fields in double quotes may hold commas).
fn split(line: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut start = 0;
    let mut quoted = false;
    for (i, ch) in line.char_indices() {
        match ch {
            '"' => quoted = !quoted,
            ',' if !quoted => {
                out.push(line[start..i].trim().trim_matches('"'));
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(line[start..].trim().trim_matches('"'));
    out
}

/// Reads the mapped columns of a CSV file.
///
/// # Errors
/// [`ImportError::Csv`] naming the file, the row and the column: a column the header lacks, a row
/// with fewer cells than the header, a cell that is not a finite number, times going backwards.
pub fn read(
    file: &Path,
    plan: &Plan,
    options: &CsvOptions,
    signals: &[PlannedSignal],
) -> Result<Vec<Read>, ImportError> {
    let reader = std::io::BufReader::new(crate::fsutil::open_input_file(file, MAX_CSV_BYTES)?);
    let mut lines = reader.lines();
    let io = |e: std::io::Error| ImportError::Data(crate::DataError::io(file, "cannot read", e));
    let header_line = lines
        .next()
        .transpose()
        .map_err(io)?
        .ok_or_else(|| header_err(file, "(header)", "the file is empty"))?;
    let header: Vec<String> = split(header_line.trim_start_matches('\u{feff}'))
        .into_iter()
        .map(String::from)
        .collect();
    let find = |name: &str| header.iter().position(|h| h == name);
    let (time_col, time_name) = match &options.time_column {
        Some(t) => (
            find(t).ok_or_else(|| header_err(file, t, "the header has no such column (csv.time_column)"))?,
            t.clone(),
        ),
        None => match (find("time"), find("%time")) {
            (Some(i), _) => (i, "time".to_string()),
            (None, Some(i)) => (i, "%time".to_string()),
            _ => {
                return Err(header_err(
                    file,
                    "time",
                    "the header has neither time (seconds) nor %time (ns); name it with csv.time_column",
                ))
            }
        },
    };
    let scale = match options.time_unit.as_deref() {
        Some("s") => 1e9,
        Some("ns") => 1.0,
        Some(other) => {
            return Err(ImportError::Mapping {
                path: file.to_path_buf(),
                problem: format!("csv.time_unit = {other:?}: must be \"s\" or \"ns\""),
            })
        }
        None if time_name == "%time" => 1.0,
        None => 1e9,
    };
    // Every signal's columns, all checked before any row is read.
    let mut wanted: Vec<(usize, Vec<usize>)> = Vec::new();
    let mut missing = Vec::new();
    for (si, sig) in signals.iter().enumerate() {
        let Some(pattern) = &sig.spec.column else {
            return Err(ImportError::Mapping {
                path: file.to_path_buf(),
                problem: format!(
                    "[signals.{}] has no column, and this input is a CSV file (the mapping's topic applies to logs)",
                    sig.name
                ),
            });
        };
        let names = expand(pattern, sig, plan, file)?;
        let cols: Vec<usize> = names
            .iter()
            .filter_map(|n| {
                let c = find(n);
                if c.is_none() {
                    missing.push(n.clone());
                }
                c
            })
            .collect();
        wanted.push((si, cols));
    }
    if !missing.is_empty() {
        let shown: Vec<&str> = header.iter().take(40).map(String::as_str).collect();
        return Err(header_err(
            file,
            &missing.join(", "),
            format!(
                "not in the header (it has {}{})",
                shown.join(", "),
                if header.len() > 40 { ", ..." } else { "" }
            ),
        ));
    }
    let mut series: Vec<Series> = wanted.iter().map(|(_, c)| Series::new(c.len())).collect();
    let mut times: Vec<i64> = Vec::new();
    for (i, line) in lines.enumerate() {
        let line = line.map_err(io)?;
        let row = i + 2;
        if line.trim().is_empty() {
            continue;
        }
        let cells = split(&line);
        let cell = |c: usize| -> Result<f64, ImportError> {
            let text = cells.get(c).ok_or_else(|| ImportError::Csv {
                file: file.to_path_buf(),
                location: format!("row {row}: "),
                column: header[c].clone(),
                problem: format!(
                    "missing (the row has {} of {} columns)",
                    cells.len(),
                    header.len()
                ),
            })?;
            let x: f64 = text.parse().map_err(|_| ImportError::Csv {
                file: file.to_path_buf(),
                location: format!("row {row}: "),
                column: header[c].clone(),
                problem: format!("{text:?} is not a number"),
            })?;
            if !x.is_finite() {
                return Err(ImportError::Csv {
                    file: file.to_path_buf(),
                    location: format!("row {row}: "),
                    column: header[c].clone(),
                    problem: format!("value {x} is not finite"),
                });
            }
            Ok(x)
        };
        let t = (cell(time_col)? * scale).round() as i64;
        if let Some(&last) = times.last() {
            if t < last {
                return Err(ImportError::Csv {
                    file: file.to_path_buf(),
                    location: format!("row {row}: "),
                    column: time_name.clone(),
                    problem: format!(
                        "time goes backwards: {:.9} s after {:.9} s",
                        t as f64 * 1e-9,
                        last as f64 * 1e-9
                    ),
                });
            }
        }
        times.push(t);
        for ((_, cols), s) in wanted.iter().zip(&mut series) {
            for &c in cols {
                s.values.push(cell(c)?);
            }
        }
    }
    Ok(wanted
        .into_iter()
        .zip(series)
        .map(|((si, _), mut s)| {
            s.times = times.clone();
            Read {
                signal: si,
                dest: (0..s.width).collect(),
                series: s,
                topic: String::new(),
                field: signals[si].spec.column.clone().unwrap_or_default(),
                origin: Origin::Csv,
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::split;

    #[test]
    fn cells_split_on_commas_outside_quotes() {
        assert_eq!(split("1, \"a,b\" ,3"), ["1", "a,b", "3"]);
        assert_eq!(split("x"), ["x"]);
    }
}
