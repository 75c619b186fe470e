//! The trainer's JSON reports (what `--json` prints) as Python dicts, read by Python's own
//! `json` module so numbers, lists and nulls map as `json.loads` maps them.

use pyo3::prelude::*;

/// `value` as the Python object `json.loads` makes of its text.
pub fn to_python<'py>(py: Python<'py>, value: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?
        .call_method1("loads", (value.to_string(),))
}
