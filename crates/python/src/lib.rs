//! The `mshgnn` Python module: [`mshgnn_model::Predictor`] on NumPy arrays (docs/bindings.md).
//!
//! Only conversion and error mapping live here: a load failure (a missing, changed or damaged
//! run folder) raises `OSError`, a bad array or a non-finite prediction `ValueError`, each with
//! the library's message and its sources.

use mshgnn_model::error::error_chain as chain;
use mshgnn_model::Predictor as Inner;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyOSError, PyValueError};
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
    inner: Inner,
}

#[pymethods]
impl Predictor {
    #[new]
    fn new(path: std::path::PathBuf) -> PyResult<Self> {
        Inner::load(&path)
            .map(|inner| Self { inner })
            .map_err(|e| PyOSError::new_err(chain(&e)))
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

    /// The names of one time step's columns, in order (`q.FL_hip_joint`, `imu_acc.x`, ...).
    #[getter]
    fn input_columns(&self) -> Vec<String> {
        self.inner.input_columns().to_vec()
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
        windows: PyReadonlyArrayDyn<'py, f32>,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let (history, width) = (self.inner.history(), self.inner.width());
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
        let inner = &mut self.inner;
        let out = py
            .detach(|| inner.predict_flat(flat).map(<[f32]>::to_vec))
            .map_err(|e| PyValueError::new_err(chain(&e)))?;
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

/// The `mshgnn` module: `Predictor`.
#[pymodule]
fn mshgnn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Predictor>()?;
    Ok(())
}
