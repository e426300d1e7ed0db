//! The error type of the model layer.

use thiserror::Error;

/// A model parameter that makes no physical sense, or a state that cannot be reached.
///
/// `key` is the dotted configuration path of the offending value (e.g. `rotor.shaft_length_m`),
/// so that the command-line tool can report it as is.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A value outside its physical range.
    #[error("{key}: {reason}")]
    Invalid {
        /// Dotted configuration key path.
        key: &'static str,
        /// Why the value is rejected, with the numbers involved.
        reason: String,
    },
    /// A nonlinear solve (preload, static equilibrium) that did not converge.
    #[error("{what} did not converge after {iterations} iterations (residual {residual:.3e})")]
    NoConvergence {
        /// What was being solved.
        what: &'static str,
        /// Iterations made.
        iterations: usize,
        /// Final residual norm.
        residual: f64,
    },
}

impl ModelError {
    /// Shorthand for [`ModelError::Invalid`].
    pub fn invalid(key: &'static str, reason: impl Into<String>) -> Self {
        ModelError::Invalid {
            key,
            reason: reason.into(),
        }
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(key: &'static str, value: f64) -> Result<f64, ModelError> {
    if !value.is_finite() {
        return Err(ModelError::invalid(
            key,
            format!("must be a finite number, got {value}"),
        ));
    }
    if value <= 0.0 {
        return Err(ModelError::invalid(
            key,
            format!("must be positive, got {value}"),
        ));
    }
    Ok(value)
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(key: &'static str, value: f64) -> Result<f64, ModelError> {
    if !value.is_finite() {
        return Err(ModelError::invalid(
            key,
            format!("must be a finite number, got {value}"),
        ));
    }
    if value < 0.0 {
        return Err(ModelError::invalid(
            key,
            format!("must not be negative, got {value}"),
        ));
    }
    Ok(value)
}

/// Checks that `value` is finite.
pub(crate) fn finite(key: &'static str, value: f64) -> Result<f64, ModelError> {
    if !value.is_finite() {
        return Err(ModelError::invalid(
            key,
            format!("must be a finite number, got {value}"),
        ));
    }
    Ok(value)
}
