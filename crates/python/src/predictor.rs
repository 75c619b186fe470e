//! `mshgnn.Predictor`: a run folder's network on NumPy arrays, physical units in and out.

use crate::errors::{load_error, value_error};
use mshgnn_model::Predictor as Inner;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A trained run folder's network between physical windows and physical predictions.
///
/// `Predictor(path)` loads a run folder (or a .bpk weights file inside one), refusing files
/// changed since training (OSError). `predict(windows)` takes a float32 array
/// `[batch, history, width]` or `[history, width]` in the units and column order of
/// `input_columns`, and returns `[batch, n_out]` float32 in the units of `columns`.
#[pyclass(module = "mshgnn", name = "Predictor")]
pub struct Predictor {
    // Boxed: the frozen network's buffers are 64-byte aligned, and a Python object's memory
    // (where PyO3 places the struct) is aligned for Python's own needs only, 16 bytes. The
    // debug build's alignment check caught it (a misaligned pointer dereference in PyO3).
    inner: Box<Inner>,
}

impl Predictor {
    /// Loads a run folder or a weights file inside one; `OSError` when it does not load.
    pub fn load(path: &std::path::Path) -> PyResult<Self> {
        Inner::load(path)
            .map(|inner| Self {
                inner: Box::new(inner),
            })
            .map_err(|e| load_error(&e))
    }
}

#[pymethods]
impl Predictor {
    #[new]
    fn new(path: std::path::PathBuf) -> PyResult<Self> {
        Self::load(&path)
    }

    /// Time steps per window.
    #[getter]
    fn history(&self) -> usize {
        self.inner.history()
    }

    /// Columns per time step.
    #[getter]
    fn width(&self) -> usize {
        self.inner.width()
    }

    /// Floats per window: `history * width`.
    #[getter]
    fn window_len(&self) -> usize {
        self.inner.window_len()
    }

    /// Numbers per prediction row.
    #[getter]
    fn n_out(&self) -> usize {
        self.inner.n_out()
    }

    /// `(history, width)`: one window's shape; a batch is `[batch, history, width]`.
    #[getter]
    fn input_shape(&self) -> (usize, usize) {
        (self.inner.history(), self.inner.width())
    }

    /// The names of one time step's columns, in order (`q.FL_hip_joint`, `imu_acc.x`, ...).
    #[getter]
    fn input_columns(&self) -> Vec<String> {
        self.inner.input_columns().to_vec()
    }

    /// The same as `input_columns`.
    #[getter]
    fn input_names(&self) -> Vec<String> {
        self.input_columns()
    }

    /// The names of a prediction row's numbers, in order (`momentum.lin_x`, `FL_foot.contact_prob`).
    #[getter]
    fn output_names(&self) -> Vec<String> {
        self.inner
            .columns()
            .iter()
            .map(|c| c.name.clone())
            .collect()
    }

    /// The unit of each output, in order (`kg m/s`, `N`, `probability`, `state`).
    #[getter]
    fn output_units(&self) -> Vec<&'static str> {
        self.inner
            .columns()
            .iter()
            .map(|c| c.unit.symbol())
            .collect()
    }

    /// The output columns: dicts with `name`, `unit` and `frame` (None where a number has none).
    #[getter]
    fn columns<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.inner
            .columns()
            .iter()
            .map(|c| {
                let d = PyDict::new(py);
                d.set_item("name", &c.name)?;
                d.set_item("unit", c.unit.symbol())?;
                d.set_item("frame", c.frame)?;
                Ok(d)
            })
            .collect()
    }

    /// Predicts `windows` (`[batch, history, width]` or `[history, width]`, float32): returns
    /// `[batch, n_out]` float32 in physical units. The GIL is released while the network runs.
    fn predict<'py>(
        &mut self,
        py: Python<'py>,
        windows: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let (history, width) = (self.inner.history(), self.inner.width());
        // Anything but a float32 array (float64, a list, ...) is refused naming what is expected,
        // not converted: a silent cast would hide a caller's wrong units or layout.
        let windows: PyReadonlyArrayDyn<'py, f32> = windows.extract().map_err(|_| {
            let got = windows
                .getattr("dtype")
                .map(|d| format!("a {d} array"))
                .or_else(|_| windows.get_type().name().map(|n| format!("a {n}")))
                .unwrap_or_else(|_| "another object".to_string());
            PyValueError::new_err(format!(
                "windows must be a float32 numpy array of shape [batch, {history}, {width}] or \
                 [{history}, {width}], got {got}"
            ))
        })?;
        let shape = windows.shape();
        let batch = match *shape {
            [h, w] if (h, w) == (history, width) => 1,
            [b, h, w] if (h, w) == (history, width) && b > 0 => b,
            _ => {
                return Err(PyValueError::new_err(format!(
                    "windows have shape {shape:?}, expected [batch, {history}, {width}] or \
                     [{history}, {width}] (batch > 0; history x input_columns)"
                )))
            }
        };
        // A C-contiguous array is read in place; any other layout is copied once.
        let owned;
        let flat: &[f32] = match windows.as_slice() {
            Ok(s) => s,
            Err(_) => {
                owned = windows.as_array().iter().copied().collect::<Vec<f32>>();
                &owned
            }
        };
        // A non-finite input is refused by the Predictor (ModelError::NonFiniteInput).
        let inner = &mut *self.inner;
        let out = py
            .detach(|| inner.predict_flat(flat).map(<[f32]>::to_vec))
            .map_err(|e| value_error(&e))?;
        let n_out = out.len() / batch;
        PyArray1::from_vec(py, out).reshape([batch, n_out])
    }

    fn __repr__(&self) -> String {
        format!(
            "Predictor(history={}, width={}, n_out={})",
            self.inner.history(),
            self.inner.width(),
            self.inner.n_out()
        )
    }
}
