//! The request of an orbit at one ω̄ (`rotordyn orbit`, Python's `System.orbit()`): the method,
//! the point, how it is approached and how much of the steady motion is recorded.

use super::limits::{bound, FieldBound, FieldError};
use super::sweep::OMEGA_BAR;

/// The bounds of [`OrbitRequest`]'s numeric fields, one row each.
pub const BOUNDS: &[FieldBound] = &[
    FieldBound::real("omega_bar", OMEGA_BAR, "support frequency ω̄ = ω/ω₁"),
    FieldBound::real(
        "approach_from",
        OMEGA_BAR,
        "ω̄ where the approach sweep starts",
    ),
    FieldBound::int("approach_steps", 1, 10_000, "points of the approach sweep"),
    FieldBound::int(
        "samples",
        64,
        4_000_000,
        "samples of the recorded history (eight steady windows)",
    ),
    FieldBound::int("plot_periods", 1, 1000, "periods 2π/ω in the orbit plot"),
];

/// An orbit as asked. [`Default`] is the command line's defaults at ω̄ = 1.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct OrbitRequest {
    /// `time` (time integration) or `qp` (the torus).
    pub method: String,
    /// Support frequency ω̄ = ω/ω₁.
    pub omega_bar: f64,
    /// Journal whose orbit is plotted: `A` or `B` (either case).
    pub journal: String,
    /// Approach the point by a short up sweep from this ω̄; `None`: from rest.
    pub approach_from: Option<f64>,
    /// Points of the approach sweep.
    pub approach_steps: usize,
    /// Samples of the recorded history.
    pub samples: usize,
    /// Periods 2π/ω in the orbit plot.
    pub plot_periods: usize,
}

impl Default for OrbitRequest {
    fn default() -> Self {
        OrbitRequest {
            method: "time".into(),
            omega_bar: 1.0,
            journal: "B".into(),
            approach_from: None,
            approach_steps: 10,
            samples: 65536,
            plot_periods: 4,
        }
    }
}

impl OrbitRequest {
    /// Checks every field against [`BOUNDS`], the method and the journal.
    ///
    /// # Errors
    ///
    /// The first bad field, by its field name.
    pub fn validate(&self) -> Result<(), FieldError> {
        if !matches!(self.method.as_str(), "time" | "qp") {
            return Err(FieldError::new(
                "method",
                format!("`{}` is not one of time, qp", self.method),
            ));
        }
        bound(BOUNDS, "omega_bar").check_real(self.omega_bar)?;
        if let Some(a) = self.approach_from {
            bound(BOUNDS, "approach_from").check_real(a)?;
        }
        for (field, v) in [
            ("approach_steps", self.approach_steps),
            ("samples", self.samples),
            ("plot_periods", self.plot_periods),
        ] {
            bound(BOUNDS, field).check_int(i64::try_from(v).unwrap_or(i64::MAX))?;
        }
        self.journal_index().map(|_| ())
    }

    /// The plotted journal: 0 = A, 1 = B.
    ///
    /// # Errors
    ///
    /// Neither `A` nor `B`.
    pub fn journal_index(&self) -> Result<usize, FieldError> {
        match self.journal.to_ascii_uppercase().as_str() {
            "A" => Ok(0),
            "B" => Ok(1),
            other => Err(FieldError::new(
                "journal",
                format!("must be A or B, got {other}"),
            )),
        }
    }

    /// The approach: its first ω̄ and its number of points, if asked.
    pub fn approach(&self) -> Option<(f64, usize)> {
        self.approach_from.map(|a| (a, self.approach_steps.max(1)))
    }
}
