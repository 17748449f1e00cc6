//! How the library's errors reach Python: bad input is a `ValueError` (a
//! missing file a `FileNotFoundError`) with the CLI's one-line message; a
//! blow-up is a `drape.SimulationError` that carries where it happened.

use drape::StepError;
use drape_io::{ExportError, SceneError};
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    drape,
    SimulationError,
    PyRuntimeError,
    "A step failed: the blow-up guard found a state that cannot be trusted. Attributes: step (int), time (float, s), vertex (int), cause (str), hint (str)."
);

pub fn scene_error(e: SceneError) -> PyErr {
    match &e {
        SceneError::Read { error, .. } if error.kind() == std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(e.to_string()),
        SceneError::Read { .. } => PyOSError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

pub fn step_error(py: Python<'_>, e: StepError) -> PyErr {
    match &e {
        StepError::BlowUp { step, time, vertex, cause, hint } => {
            let err = SimulationError::new_err(e.to_string());
            let value = err.value(py);
            // Setting attributes on a fresh exception object cannot fail.
            let _ = value.setattr("step", *step);
            let _ = value.setattr("time", *time);
            let _ = value.setattr("vertex", *vertex);
            let _ = value.setattr("cause", cause.as_str());
            let _ = value.setattr("hint", *hint);
            err
        }
        _ => PyValueError::new_err(e.to_string()),
    }
}

pub fn export_error(e: ExportError) -> PyErr {
    PyOSError::new_err(e.to_string())
}

pub fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}
