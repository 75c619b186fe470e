//! The `mshgnn` Python module (docs/bindings.md): a trained run folder's
//! [`mshgnn_model::Predictor`] on NumPy arrays, the robots and their groups, and `train`, `eval`
//! and the equivariance check through the trainer's library.
//!
//! Only conversion and error mapping live here: a run folder that does not load raises
//! `OSError`, a bad array or a non-finite prediction `ValueError`, a failed train or eval
//! `mshgnn.Error`, each with the library's message and its causes. `mshgnn.pyi` beside
//! `pyproject.toml` holds the type stubs that maturin ships in the wheel.

mod errors;
mod json;
mod predictor;
mod robot;
mod runs;

use pyo3::prelude::*;

/// Loads a run folder (or a `.bpk` weights file inside one): the same as `Predictor(path)`.
#[pyfunction]
fn load(path: std::path::PathBuf) -> PyResult<predictor::Predictor> {
    predictor::Predictor::load(&path)
}

/// The `mshgnn` module.
#[pymodule]
fn mshgnn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("Error", m.py().get_type::<errors::Error>())?;
    m.add_class::<predictor::Predictor>()?;
    m.add_class::<robot::Robot>()?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(robot::robots, m)?)?;
    m.add_function(wrap_pyfunction!(runs::train, m)?)?;
    m.add_function(wrap_pyfunction!(runs::eval_run, m)?)?;
    m.add_function(wrap_pyfunction!(runs::check_equivariance, m)?)?;
    Ok(())
}
