//! Errors at the library's boundary: building a model, and stepping it.

use thiserror::Error;

/// Something in the description of a model is not acceptable.
///
/// `field` names the offending parameter with the path a scene file would use
/// (for example `cloth[0].mass`), so front ends can map it back to a location.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A parameter is out of its valid range or not finite.
    #[error("{field}: {expected}, got {got}")]
    InvalidParameter {
        field: String,
        expected: String,
        got: String,
    },
    /// The mesh is unusable as a cloth (no triangles, bad index, degenerate parts...).
    #[error("{field}: {message}")]
    InvalidMesh { field: String, message: String },
    /// A pin selects something that does not exist.
    #[error("{field}: {message}")]
    InvalidPin { field: String, message: String },
    /// A collider is unusable (open mesh, negative size...).
    #[error("{field}: {message}")]
    InvalidCollider { field: String, message: String },
    /// Guaranteed contact cannot start from this state (it already intersects).
    #[error("{field}: {message}")]
    InvalidContact { field: String, message: String },
}

impl ModelError {
    pub(crate) fn param(field: impl Into<String>, expected: impl Into<String>, got: impl std::fmt::Display) -> Self {
        ModelError::InvalidParameter { field: field.into(), expected: expected.into(), got: got.to_string() }
    }
    pub(crate) fn mesh(field: impl Into<String>, message: impl Into<String>) -> Self {
        ModelError::InvalidMesh { field: field.into(), message: message.into() }
    }
    pub(crate) fn contact(message: impl Into<String>) -> Self {
        ModelError::InvalidContact { field: "contact".into(), message: message.into() }
    }
    pub(crate) fn pin(field: impl Into<String>, message: impl Into<String>) -> Self {
        ModelError::InvalidPin { field: field.into(), message: message.into() }
    }
    /// The field path this error refers to.
    pub fn field(&self) -> &str {
        match self {
            ModelError::InvalidParameter { field, .. }
            | ModelError::InvalidMesh { field, .. }
            | ModelError::InvalidPin { field, .. }
            | ModelError::InvalidCollider { field, .. }
            | ModelError::InvalidContact { field, .. } => field,
        }
    }
}

/// Why a step failed: the blow-up guard found a state that cannot be trusted
/// (the state is left as it was at the end of the offending step and must
/// not be written out), or the step's inputs were refused before it began.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StepError {
    #[error(
        "simulation blew up at step {step} (t = {time:.6} s): {cause} at vertex {vertex}; hint: {hint}"
    )]
    BlowUp {
        /// Index of the step that produced the bad state (0 = first step).
        step: u64,
        /// Simulated time at the end of that step [s].
        time: f64,
        /// A vertex where the problem was found.
        vertex: u32,
        /// What was wrong ("non-finite position", "spring stretched 12.3x its rest length").
        cause: String,
        /// What usually fixes it.
        hint: &'static str,
    },
    /// A [`crate::Control`] that does not fit the model.
    #[error("control: {0}")]
    InvalidControl(String),
    /// Solver settings out of their range (an implicit integrator's tolerance or iteration cap).
    #[error("solver settings: {0}")]
    InvalidSettings(String),
    /// A time step that is not a positive finite number.
    #[error("time step must be a positive finite number of seconds, got {0}")]
    InvalidTimeStep(f32),
}

/// The hint the guard gives for an unstable spring system.
pub(crate) const BLOWUP_HINT: &str =
    "use a smaller time step (more substeps per frame), more damping, softer springs, or (with an explicit integrator) backward-euler";

/// The worker threads of a solver could not be started.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cannot start the worker threads: {0}")]
pub struct ThreadsError(pub String);
