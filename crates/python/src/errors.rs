//! How the library's errors become Python exceptions: each carries the message the command line
//! prints, the causes joined with ": ".

use mshgnn_model::error::error_chain;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::PyErr;

pyo3::create_exception!(
    mshgnn,
    Error,
    PyRuntimeError,
    "A failed train, eval, robot or equivariance check: the command line's message."
);

/// A run folder that does not load (missing, changed since training, damaged): `OSError`.
pub fn load_error(e: &dyn std::error::Error) -> PyErr {
    PyOSError::new_err(error_chain(e))
}

/// A bad window or a non-finite prediction: `ValueError`.
pub fn value_error(e: &dyn std::error::Error) -> PyErr {
    PyValueError::new_err(error_chain(e))
}

/// A failure of the trainer's library (a config, a store, a robot file): `mshgnn.Error`.
pub fn trainer_error(e: &anyhow::Error) -> PyErr {
    Error::new_err(mshgnn_trainer::output::error_message(e))
}
