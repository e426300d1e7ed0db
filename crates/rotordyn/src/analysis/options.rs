//! The error of a study's options struct that fails its own validation: the engine field and
//! the reason, with the value.

use thiserror::Error;

/// An option outside its range. `field` is the field of the options struct (`tolerance`,
/// `steady.rtol`, …); a front end maps it to its own name for the value.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field}: {reason}")]
pub struct InvalidOption {
    /// The field of the options struct (dotted into nested options).
    pub field: &'static str,
    /// Why, with the value.
    pub reason: String,
}

impl InvalidOption {
    /// An error on `field` for `reason`.
    pub fn new(field: &'static str, reason: impl Into<String>) -> Self {
        InvalidOption {
            field,
            reason: reason.into(),
        }
    }
}

/// `value` must be finite and strictly positive.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<(), InvalidOption> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(InvalidOption::new(
            field,
            format!("must be a positive finite number, got {value}"),
        ))
    }
}

/// `value` must be a finite number above zero (an ω̄, a start of an approach): "must be a
/// positive number".
pub(crate) fn positive_number(field: &'static str, value: f64) -> Result<(), InvalidOption> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(InvalidOption::new(
            field,
            format!("must be a positive number, got {value}"),
        ))
    }
}

/// `value` must be finite and not negative.
pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<(), InvalidOption> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(InvalidOption::new(
            field,
            format!("must be a finite number ≥ 0, got {value}"),
        ))
    }
}
