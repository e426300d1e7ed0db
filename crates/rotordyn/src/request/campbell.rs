//! The request of a Campbell diagram (`rotordyn campbell`): the spin range and its points,
//! each optional where the configuration's `[campbell]` gives a default.

use super::limits::{bound, FieldBound, FieldError, Range};

/// The bounds of [`CampbellRequest`]'s fields, one row each.
pub const BOUNDS: &[FieldBound] = &[
    FieldBound::real(
        "spin_bar_from",
        Range::closed(0.0, 100.0),
        "first spin Ω̄ = Ω/ω₁",
    ),
    FieldBound::real("spin_bar_to", Range::closed(0.0, 100.0), "last spin Ω̄"),
    FieldBound::int("points", 2, 10_000, "number of spins"),
];

/// A Campbell diagram as asked; `None` takes the configuration's value.
#[derive(Debug, Clone, Default, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct CampbellRequest {
    /// First spin Ω̄.
    pub spin_bar_from: Option<f64>,
    /// Last spin Ω̄.
    pub spin_bar_to: Option<f64>,
    /// Number of spins.
    pub points: Option<i64>,
}

impl CampbellRequest {
    /// Checks every given field against [`BOUNDS`] and, when both ends are given, that the
    /// range is not empty.
    ///
    /// # Errors
    ///
    /// The first bad field, by its field name.
    pub fn validate(&self) -> Result<(), FieldError> {
        for (field, v) in [
            ("spin_bar_from", self.spin_bar_from),
            ("spin_bar_to", self.spin_bar_to),
        ] {
            if let Some(v) = v {
                bound(BOUNDS, field).check_real(v)?;
            }
        }
        if let Some(n) = self.points {
            bound(BOUNDS, "points").check_int(n)?;
        }
        if let (Some(from), Some(to)) = (self.spin_bar_from, self.spin_bar_to) {
            if to <= from {
                return Err(FieldError::relation(
                    "spin_bar_to",
                    "spin_bar_from",
                    format!("must exceed {{other}} = {from}, got {to}"),
                ));
            }
        }
        Ok(())
    }
}
