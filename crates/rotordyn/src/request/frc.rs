//! The request of a frequency-response curve by harmonic balance (`rotordyn frc`, Python's
//! `System.frc()`): the method (periodic `hbm` or the torus `qp`), what is swept, the range,
//! the truncation, the stability and the continuation's limits.

use super::limits::{bound, check_list, FieldBound, FieldError, Range};
use super::sweep::OMEGA_BAR;
use crate::analysis::frc::{FrcOptions, FrcSweep, StabilityMethod};
use crate::analysis::torus::TorusOptions;
use crate::numerics::qphbm::Truncation;

/// Largest harmonic count of the harmonic-balance solver (`harmonics`, `max_harmonics`).
pub const MAX_HARMONICS: i64 = 60;

/// The bounds of [`FrcRequest`]'s numeric fields, one row each.
pub const BOUNDS: &[FieldBound] = &[
    FieldBound::real("omega_from", OMEGA_BAR, "first value of the swept ω̄ (or Ω̄)"),
    FieldBound::real("omega_to", OMEGA_BAR, "last value of the swept ω̄ (or Ω̄)"),
    FieldBound::int(
        "harmonics",
        1,
        MAX_HARMONICS,
        "harmonics H of the periodic balance",
    ),
    FieldBound::int(
        "oversampling",
        2,
        64,
        "AFT samples per period as a multiple of 2H + 1 (3 at least for qp)",
    ),
    FieldBound::int(
        "stability_stride",
        1,
        1_000_000,
        "stability on every N-th point",
    ),
    FieldBound::real(
        "harmonic_tolerance",
        Range::above(0.0, 0.1),
        "share of the highest harmonics below which H is enough",
    ),
    FieldBound::int(
        "max_harmonics",
        1,
        MAX_HARMONICS,
        "upper limit of the raised H",
    ),
    FieldBound::int("max_points", 2, 10_000_000, "points over all branches"),
    FieldBound::int(
        "max_branches",
        1,
        1000,
        "branches traced to cover the range",
    ),
    FieldBound::real("omega_bars", OMEGA_BAR, "each ω̄ of the qp point list"),
    FieldBound::int(
        "spin_harmonics",
        0,
        20,
        "largest harmonic of Ω in the qp box",
    ),
    FieldBound::int(
        "support_harmonics",
        1,
        40,
        "largest harmonic of ω in the qp box",
    ),
    FieldBound::int(
        "diamond_order",
        1,
        30,
        "largest |k₁| + |k₂| of the qp diamond",
    ),
    FieldBound::int(
        "time_checks",
        0,
        10_000,
        "qp points confirmed by time integration",
    ),
];

/// A frequency-response curve as asked. [`Default`] is the command line's defaults.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct FrcRequest {
    /// `hbm` (periodic harmonic balance) or `qp` (the torus of the joint excitation).
    pub method: String,
    /// `frequency` (support vibration, ω swept) or `spin` (unbalance, Ω swept).
    pub sweep: String,
    /// Both excitations with ω = r·Ω, r = `p/q` or a decimal.
    pub lock_ratio: Option<String>,
    /// First value of the swept variable (ω̄, or Ω̄ for a spin sweep); `None`: the
    /// configuration's `sweep.omega_bar_from`.
    pub omega_from: Option<f64>,
    /// Last value; `None`: `sweep.omega_bar_to`.
    pub omega_to: Option<f64>,
    /// Harmonics H (hbm).
    pub harmonics: usize,
    /// AFT samples per period as a multiple of 2H + 1.
    pub oversampling: usize,
    /// Compute the stability.
    pub stability: bool,
    /// `monodromy` or `hill` (hbm).
    pub stability_method: String,
    /// Stability on every N-th point (and where the verdict changes).
    pub stability_stride: usize,
    /// Raise H until the share of the highest harmonics is below this (hbm).
    pub harmonic_tolerance: Option<f64>,
    /// Upper limit of the raised H.
    pub max_harmonics: usize,
    /// Largest number of points over all branches (hbm).
    pub max_points: usize,
    /// Largest number of branches traced to cover the range (hbm).
    pub max_branches: usize,
    /// Succeed even if part of the range is left uncovered.
    pub allow_partial: bool,
    /// (qp) Solve at exactly these ω̄ instead of continuing over the range.
    pub omega_bars: Option<Vec<f64>>,
    /// (qp) `box` or `diamond`.
    pub truncation: String,
    /// (qp) Largest harmonic of Ω in the box.
    pub spin_harmonics: usize,
    /// (qp) Largest harmonic of ω in the box.
    pub support_harmonics: usize,
    /// (qp) Largest order of the diamond.
    pub diamond_order: usize,
    /// (qp) Points confirmed by a direct time integration.
    pub time_checks: usize,
}

impl Default for FrcRequest {
    fn default() -> Self {
        FrcRequest {
            method: "hbm".into(),
            sweep: "frequency".into(),
            lock_ratio: None,
            omega_from: None,
            omega_to: None,
            harmonics: 15,
            oversampling: 4,
            stability: true,
            stability_method: "monodromy".into(),
            stability_stride: 1,
            harmonic_tolerance: None,
            max_harmonics: 31,
            max_points: 20_000,
            max_branches: 8,
            allow_partial: false,
            omega_bars: None,
            truncation: "box".into(),
            spin_harmonics: 2,
            support_harmonics: 8,
            diamond_order: 8,
            time_checks: 4,
        }
    }
}

impl FrcRequest {
    /// Whether the method is the torus (`qp`).
    pub fn is_qp(&self) -> bool {
        self.method == "qp"
    }

    /// Checks every field against [`BOUNDS`] and the relations between them.
    ///
    /// # Errors
    ///
    /// The first field out of bounds or in a broken relation, by its field name.
    pub fn validate(&self) -> Result<(), FieldError> {
        if !matches!(self.method.as_str(), "hbm" | "qp") {
            return Err(FieldError::new(
                "method",
                format!(
                    "`{}` is not available; use hbm or qp (the time-domain response is \
                     `rotordyn sweep`)",
                    self.method
                ),
            ));
        }
        for (field, v) in [
            ("omega_from", self.omega_from),
            ("omega_to", self.omega_to),
            ("harmonic_tolerance", self.harmonic_tolerance),
        ] {
            if let Some(v) = v {
                bound(BOUNDS, field).check_real(v)?;
            }
        }
        for (field, v) in [
            ("harmonics", self.harmonics),
            ("oversampling", self.oversampling),
            ("stability_stride", self.stability_stride),
            ("max_harmonics", self.max_harmonics),
            ("max_points", self.max_points),
            ("max_branches", self.max_branches),
            ("spin_harmonics", self.spin_harmonics),
            ("support_harmonics", self.support_harmonics),
            ("diamond_order", self.diamond_order),
            ("time_checks", self.time_checks),
        ] {
            bound(BOUNDS, field).check_int(i64::try_from(v).unwrap_or(i64::MAX))?;
        }
        if let Some(r) = &self.lock_ratio {
            parse_ratio(r)?;
        }
        if self.sweep != "frequency" && self.sweep != "spin" {
            return Err(FieldError::new(
                "sweep",
                format!("`{}` is not one of frequency, spin", self.sweep),
            ));
        }
        self.stability_method()?;
        self.truncation()?;
        if self.harmonic_tolerance.is_some() && self.max_harmonics < self.harmonics {
            return Err(FieldError::relation(
                "max_harmonics",
                "harmonics",
                format!(
                    "must be ≥ {{other}} = {}, got {}",
                    self.harmonics, self.max_harmonics
                ),
            ));
        }
        if let (Some(from), Some(to)) = (self.omega_from, self.omega_to) {
            if to <= from {
                return Err(FieldError::relation(
                    "omega_to",
                    "omega_from",
                    format!("must exceed {{other}} = {from}, got {to}"),
                ));
            }
        }
        if let Some(list) = &self.omega_bars {
            check_list("omega_bars", list, OMEGA_BAR)?;
            if let Some(other) = [("omega_from", self.omega_from), ("omega_to", self.omega_to)]
                .iter()
                .find_map(|(f, v)| v.map(|_| *f))
            {
                return Err(FieldError::relation(
                    "omega_bars",
                    other,
                    "give either the list or the range ({other}), not both",
                ));
            }
        }
        if self.is_qp() && self.lock_ratio.is_some() {
            return Err(FieldError::relation(
                "lock_ratio",
                "method",
                "a locked ratio is periodic; use {other} hbm with it",
            ));
        }
        if self.is_qp() && self.oversampling < 3 {
            return Err(FieldError::new(
                "oversampling",
                format!(
                    "with method qp must be between 3 and 64 (the Hertz law is not smooth), \
                     got {}",
                    self.oversampling
                ),
            ));
        }
        Ok(())
    }

    /// What is swept.
    ///
    /// # Errors
    ///
    /// A bad `lock_ratio` or `sweep`.
    pub fn swept(&self) -> Result<FrcSweep, FieldError> {
        match (&self.lock_ratio, self.sweep.as_str()) {
            (Some(r), _) => parse_ratio(r).map(|(p, q)| FrcSweep::Locked { p, q }),
            (None, "spin") => Ok(FrcSweep::Spin),
            (None, "frequency") => Ok(FrcSweep::Frequency),
            (None, other) => Err(FieldError::new(
                "sweep",
                format!("`{other}` is not one of frequency, spin"),
            )),
        }
    }

    /// The stability method.
    ///
    /// # Errors
    ///
    /// A name that is not `monodromy` or `hill`.
    pub fn stability_method(&self) -> Result<StabilityMethod, FieldError> {
        match self.stability_method.as_str() {
            "monodromy" => Ok(StabilityMethod::Monodromy),
            "hill" => Ok(StabilityMethod::Hill),
            other => Err(FieldError::new(
                "stability_method",
                format!("`{other}` is not available; use monodromy or hill"),
            )),
        }
    }

    /// The torus's truncation set.
    ///
    /// # Errors
    ///
    /// A name that is not `box` or `diamond`.
    pub fn truncation(&self) -> Result<Truncation, FieldError> {
        match self.truncation.as_str() {
            "box" => Ok(Truncation::Box {
                h1: self.spin_harmonics,
                h2: self.support_harmonics,
            }),
            "diamond" => Ok(Truncation::Diamond {
                h: self.diamond_order,
            }),
            other => Err(FieldError::new(
                "truncation",
                format!("`{other}` is not one of box, diamond"),
            )),
        }
    }

    /// The range with the configuration's defaults (`default_range`: `sweep.omega_bar_from`,
    /// `sweep.omega_bar_to`), `0 < from < to`.
    ///
    /// # Errors
    ///
    /// A range that is empty once the defaults are filled in, on `omega_to`.
    pub fn range(&self, default_range: (f64, f64)) -> Result<(f64, f64), FieldError> {
        let from = self.omega_from.unwrap_or(default_range.0);
        let to = self.omega_to.unwrap_or(default_range.1);
        if !(from.is_finite() && to.is_finite() && from > 0.0 && to > from) {
            return Err(FieldError::relation(
                "omega_to",
                "omega_from",
                format!("must exceed {{other}} = {from}, got {to}"),
            ));
        }
        Ok((from, to))
    }

    /// The periodic method's options and what is swept.
    ///
    /// # Errors
    ///
    /// [`validate`](Self::validate)'s and [`range`](Self::range)'s.
    pub fn hbm_options(
        &self,
        default_range: (f64, f64),
    ) -> Result<(FrcSweep, FrcOptions), FieldError> {
        self.validate()?;
        let (from, to) = self.range(default_range)?;
        let opts = FrcOptions {
            harmonics: self.harmonics,
            oversampling: self.oversampling,
            from_bar: from,
            to_bar: to,
            stability: self.stability,
            stability_stride: self.stability_stride,
            stability_method: self.stability_method()?,
            max_points: self.max_points,
            max_branches: self.max_branches,
            ..Default::default()
        };
        Ok((self.swept()?, opts))
    }

    /// The torus's options and its explicit points, if any.
    ///
    /// # Errors
    ///
    /// [`validate`](Self::validate)'s and, without a list, [`range`](Self::range)'s.
    pub fn torus_options(
        &self,
        default_range: (f64, f64),
    ) -> Result<(TorusOptions, Option<Vec<f64>>), FieldError> {
        self.validate()?;
        let (from, to) = match &self.omega_bars {
            Some(_) => (
                self.omega_from.unwrap_or(default_range.0),
                self.omega_to.unwrap_or(default_range.1),
            ),
            None => self.range(default_range)?,
        };
        let opts = TorusOptions {
            truncation: self.truncation()?,
            oversampling: self.oversampling,
            from_bar: from,
            to_bar: to,
            stability: self.stability,
            stability_stride: self.stability_stride,
            time_checks: self.time_checks,
            ..Default::default()
        };
        Ok((opts, self.omega_bars.clone()))
    }
}

/// Parses a frequency ratio ω/Ω as `p/q` or a decimal that is one (to 1e-9, with q ≤ 12),
/// `p, q ≥ 1`, reduced.
///
/// # Errors
///
/// Anything else, on `lock_ratio`.
pub fn parse_ratio(s: &str) -> Result<(u32, u32), FieldError> {
    let bad = || {
        FieldError::new(
            "lock_ratio",
            format!("expected a positive ratio such as 2, 3/2 or 0.5, got `{s}`"),
        )
    };
    let (p, q) = if let Some((a, b)) = s.split_once('/') {
        (
            a.trim().parse::<u32>().map_err(|_| bad())?,
            b.trim().parse::<u32>().map_err(|_| bad())?,
        )
    } else {
        let r: f64 = s.trim().parse().map_err(|_| bad())?;
        if !(r.is_finite() && r > 0.0) {
            return Err(bad());
        }
        let (mut best, mut err) = ((1u32, 1u32), f64::INFINITY);
        for q in 1..=12u32 {
            let p = (r * q as f64).round().max(1.0) as u32;
            let e = (p as f64 / q as f64 - r).abs();
            if e < err - 1e-12 {
                best = (p, q);
                err = e;
            }
        }
        if err > 1e-9 * r {
            return Err(FieldError::new(
                "lock_ratio",
                format!(
                    "{r} is not a ratio of small integers; give it as p/q (nearest: {}/{})",
                    best.0, best.1
                ),
            ));
        }
        best
    };
    if p == 0 || q == 0 {
        return Err(bad());
    }
    let g = gcd(p, q);
    Ok((p / g, q / g))
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}
