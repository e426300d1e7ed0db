//! The vocabulary of a request's checks: intervals, one bound per field, and the error that
//! names the field.
//!
//! A front end shows a field by its own name for it (the command line's flag, the Python
//! keyword): [`FieldError::render`] takes that naming as a function, so the message is composed
//! here once and no front end rewrites another's text.

use std::fmt;
use std::ops::Bound::{self, Excluded, Included};

/// An interval of admissible real values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    lo: Bound<f64>,
    hi: Bound<f64>,
}

impl Range {
    /// `[lo, hi]`.
    pub const fn closed(lo: f64, hi: f64) -> Self {
        Range {
            lo: Included(lo),
            hi: Included(hi),
        }
    }
    /// `(lo, hi]`.
    pub const fn above(lo: f64, hi: f64) -> Self {
        Range {
            lo: Excluded(lo),
            hi: Included(hi),
        }
    }
    /// `(lo, hi)`.
    pub const fn open(lo: f64, hi: f64) -> Self {
        Range {
            lo: Excluded(lo),
            hi: Excluded(hi),
        }
    }
    /// `[lo, hi)`.
    pub const fn below(lo: f64, hi: f64) -> Self {
        Range {
            lo: Included(lo),
            hi: Excluded(hi),
        }
    }

    /// Whether `v` is finite and lies in the range.
    pub fn contains(&self, v: f64) -> bool {
        let lo = match self.lo {
            Included(l) => v >= l,
            Excluded(l) => v > l,
            Bound::Unbounded => true,
        };
        let hi = match self.hi {
            Included(h) => v <= h,
            Excluded(h) => v < h,
            Bound::Unbounded => true,
        };
        v.is_finite() && lo && hi
    }

    /// `[a, b]`, `(a, b]`, … for messages.
    pub fn describe(&self) -> String {
        let (l, lv) = match self.lo {
            Included(l) => ("[", l),
            Excluded(l) => ("(", l),
            Bound::Unbounded => ("(", f64::NEG_INFINITY),
        };
        let (h, hv) = match self.hi {
            Included(h) => ("]", h),
            Excluded(h) => (")", h),
            Bound::Unbounded => (")", f64::INFINITY),
        };
        format!("{l}{}, {}{h}", show(lv), show(hv))
    }
}

/// A number for messages: plain when moderate, in exponent form when huge or tiny.
pub fn show(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// What the values of one field must be.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Limit {
    /// A real number in the range (every element, for a list).
    Real(Range),
    /// An integer in `[lo, hi]`.
    Int(i64, i64),
}

/// One row of a request's table of bounds: the field, its limit and why (unit, origin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldBound {
    /// The request's field (also the Python keyword; the flag is its kebab-case form unless
    /// the command line names it otherwise).
    pub field: &'static str,
    /// Its admissible values.
    pub limit: Limit,
    /// The unit and where the limits come from.
    pub why: &'static str,
}

impl FieldBound {
    /// A real field in `range`.
    pub const fn real(field: &'static str, range: Range, why: &'static str) -> Self {
        FieldBound {
            field,
            limit: Limit::Real(range),
            why,
        }
    }

    /// An integer field in `[lo, hi]`.
    pub const fn int(field: &'static str, lo: i64, hi: i64, why: &'static str) -> Self {
        FieldBound {
            field,
            limit: Limit::Int(lo, hi),
            why,
        }
    }

    /// Checks a real value of this field.
    pub fn check_real(&self, v: f64) -> Result<(), FieldError> {
        match self.limit {
            Limit::Real(r) if r.contains(v) => Ok(()),
            Limit::Real(r) => Err(FieldError::new(
                self.field,
                format!("must be a finite number in {}, got {v}", r.describe()),
            )),
            Limit::Int(..) => self.check_int(v as i64),
        }
    }

    /// Checks an integer value of this field.
    pub fn check_int(&self, v: i64) -> Result<(), FieldError> {
        match self.limit {
            Limit::Int(lo, hi) if (lo..=hi).contains(&v) => Ok(()),
            Limit::Int(lo, hi) => Err(FieldError::new(
                self.field,
                format!("must be an integer in [{lo}, {hi}], got {v}"),
            )),
            Limit::Real(_) => self.check_real(v as f64),
        }
    }
}

/// The bound of `field` in `table`.
///
/// # Panics
///
/// When the table has no row for `field`: a request checks only the fields its table lists.
pub fn bound(table: &[FieldBound], field: &str) -> FieldBound {
    *table
        .iter()
        .find(|b| b.field == field)
        .unwrap_or_else(|| panic!("no bound for the field `{field}`"))
}

/// The most values one list of a request may hold (`omega_bars`): as many as `points` may ask
/// for.
pub const MAX_LIST: usize = 100_000;

/// A request's field is outside its bounds or inconsistent with another field.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    /// The field the user must change.
    pub field: &'static str,
    /// Why, with the value; `{other}` in it stands for `other`'s name.
    reason: String,
    /// The other field of a relation (the message names it as the front end does).
    other: Option<&'static str>,
}

impl FieldError {
    /// An error on `field` for `reason`.
    pub fn new(field: &'static str, reason: impl Into<String>) -> Self {
        FieldError {
            field,
            reason: reason.into(),
            other: None,
        }
    }

    /// An error on `field` relating it to `other`: `reason` names it as `{other}`.
    pub fn relation(field: &'static str, other: &'static str, reason: impl Into<String>) -> Self {
        FieldError {
            field,
            reason: reason.into(),
            other: Some(other),
        }
    }

    /// The other field of a relation.
    pub fn other(&self) -> Option<&'static str> {
        self.other
    }

    /// The message with each field shown by `name` (the flag `--from`, the keyword
    /// `omega_from`, or a configuration key for a value that came from the configuration).
    pub fn render(&self, name: impl Fn(&str) -> String) -> String {
        let reason = match self.other {
            Some(o) => self.reason.replace("{other}", &name(o)),
            None => self.reason.clone(),
        };
        format!("{}: {reason}", name(self.field))
    }
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(|n| n.to_string()))
    }
}

impl std::error::Error for FieldError {}

/// Checks the length of a list field against [`MAX_LIST`] and each element against `range`.
pub fn check_list(field: &'static str, list: &[f64], range: Range) -> Result<(), FieldError> {
    if list.len() > MAX_LIST {
        return Err(FieldError::new(
            field,
            format!("{} values, more than the limit of {MAX_LIST}", list.len()),
        ));
    }
    if list.is_empty() {
        return Err(FieldError::new(field, "the list is empty"));
    }
    if let Some(v) = list.iter().find(|v| !range.contains(**v)) {
        return Err(FieldError::new(
            field,
            format!(
                "each value must be a finite number in {}, got {v}",
                range.describe()
            ),
        ));
    }
    Ok(())
}
