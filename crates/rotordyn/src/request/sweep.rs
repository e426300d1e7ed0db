//! The request of a time-domain sweep (`rotordyn sweep`, `resonances`, `report`; Python's
//! `System.sweep()` and `resonances()`): the ω̄ grid, the directions and the start of each
//! point, each field optional where the configuration's `[sweep]` gives a default.

use super::limits::{bound, check_list, FieldBound, FieldError, Range};
use crate::analysis::sweep::{Direction, Start};

/// Admissible ω̄ = ω/ω₁ of a sweep or an orbit: below 1e-3 one window of the support period
/// lasts thousands of periods of the rotor's modes.
pub const OMEGA_BAR: Range = Range::closed(1e-3, 1000.0);

/// The bounds of [`SweepRequest`]'s fields, one row each.
pub const BOUNDS: &[FieldBound] = &[
    FieldBound::real("omega_from", OMEGA_BAR, "first ω̄ = ω/ω₁ of the grid"),
    FieldBound::real("omega_to", OMEGA_BAR, "last ω̄ of the grid"),
    FieldBound::int("points", 1, 100_000, "grid points per direction"),
    FieldBound::real("omega_bars", OMEGA_BAR, "each ω̄ of an explicit list"),
];

/// Which directions a sweep runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "lowercase")
)]
pub enum Directions {
    /// Increasing ω only.
    Up,
    /// Decreasing ω only.
    Down,
    /// Both, up first.
    #[default]
    Both,
}

impl Directions {
    /// The directions in the order they are run and reported.
    pub fn list(self) -> Vec<Direction> {
        match self {
            Directions::Up => vec![Direction::Up],
            Directions::Down => vec![Direction::Down],
            Directions::Both => vec![Direction::Up, Direction::Down],
        }
    }
}

/// What the configuration gives when the request leaves a field out (`[sweep]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepDefaults {
    /// First ω̄ of the grid.
    pub omega_from: f64,
    /// Last ω̄ of the grid.
    pub omega_to: f64,
    /// Points per direction.
    pub points: i64,
    /// Directions.
    pub direction: Directions,
    /// Start of each point.
    pub start: Start,
}

/// A sweep as asked: a linear grid `omega_from…omega_to` of `points`, or the explicit
/// `omega_bars` (ω̄ = ω/ω₁), in `direction`, each point started as `start`. `None` takes the
/// configuration's value.
#[derive(Debug, Clone, Default, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct SweepRequest {
    /// First ω̄ of the grid.
    pub omega_from: Option<f64>,
    /// Last ω̄ of the grid.
    pub omega_to: Option<f64>,
    /// Grid points per direction.
    pub points: Option<i64>,
    /// An explicit list of ω̄ instead of the grid (sorted ascending when run).
    pub omega_bars: Option<Vec<f64>>,
    /// Directions.
    pub direction: Option<Directions>,
    /// Start of each point.
    pub start: Option<Start>,
}

/// The grid, directions and start a [`SweepRequest`] resolves to.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepGrid {
    /// Support frequencies ω (rad/s), ascending.
    pub omegas_rad_s: Vec<f64>,
    /// Directions in order.
    pub directions: Vec<Direction>,
    /// Start of each point.
    pub start: Start,
}

impl SweepRequest {
    /// Checks every given field against [`BOUNDS`] and that an explicit list is not given
    /// with the grid's fields.
    ///
    /// # Errors
    ///
    /// The first field out of bounds, by its field name.
    pub fn validate(&self) -> Result<(), FieldError> {
        for (field, v) in [("omega_from", self.omega_from), ("omega_to", self.omega_to)] {
            if let Some(v) = v {
                bound(BOUNDS, field).check_real(v)?;
            }
        }
        if let Some(n) = self.points {
            bound(BOUNDS, "points").check_int(n)?;
        }
        if let Some(list) = &self.omega_bars {
            check_list("omega_bars", list, OMEGA_BAR)?;
            let grid = [
                ("omega_from", self.omega_from.is_some()),
                ("omega_to", self.omega_to.is_some()),
                ("points", self.points.is_some()),
            ];
            if let Some((other, _)) = grid.iter().find(|(_, given)| *given) {
                return Err(FieldError::relation(
                    "omega_bars",
                    other,
                    "give either the list or the grid ({other}), not both",
                ));
            }
        }
        Ok(())
    }

    /// The grid with the defaults filled in, in rad/s (`w1`: ω₁, rad/s): `0 < from ≤ to`, one
    /// point when `from = to`, at least two otherwise.
    ///
    /// # Errors
    ///
    /// [`validate`](Self::validate)'s errors, and a relation that fails, by the field that
    /// breaks it (the front end knows whether the user gave it or the configuration did).
    pub fn grid(&self, d: &SweepDefaults, w1: f64) -> Result<SweepGrid, FieldError> {
        self.validate()?;
        let omegas = match &self.omega_bars {
            Some(list) => {
                let mut l: Vec<f64> = list.iter().map(|w| w * w1).collect();
                l.sort_by(f64::total_cmp);
                l
            }
            None => {
                let from = self.omega_from.unwrap_or(d.omega_from);
                let to = self.omega_to.unwrap_or(d.omega_to);
                let n = self.points.unwrap_or(d.points);
                grid_relations(from, to, n)?;
                let n = n as usize;
                (0..n)
                    .map(|i| {
                        if n == 1 {
                            from
                        } else {
                            from + (to - from) * i as f64 / (n - 1) as f64
                        }
                    } * w1)
                    .collect()
            }
        };
        Ok(SweepGrid {
            omegas_rad_s: omegas,
            directions: self.direction.unwrap_or(d.direction).list(),
            start: self.start.unwrap_or(d.start),
        })
    }
}

/// `0 < from ≤ to`, one point when `from = to`, at least two otherwise.
fn grid_relations(from: f64, to: f64, points: i64) -> Result<(), FieldError> {
    if to < from {
        return Err(FieldError::relation(
            "omega_to",
            "omega_from",
            format!("must be ≥ {{other}} = {from}, got {to}"),
        ));
    }
    if points == 1 && to != from {
        return Err(FieldError::new(
            "points",
            format!("a range {from}…{to} needs at least 2 points, got 1"),
        ));
    }
    if points > 1 && to == from {
        return Err(FieldError::relation(
            "points",
            "omega_from",
            format!("{{other}} = {to}: one point, got {points}"),
        ));
    }
    Ok(())
}
