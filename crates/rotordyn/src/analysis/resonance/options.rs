//! The settings of the identification and their ranges.

/// Settings of the identification; [`ResonanceOptions::validate`] checks them.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ResonanceOptions {
    /// Minimum ratio of a candidate peak to its higher neighbouring valley (recorded as the
    /// resonance's prominence; not a gate alone).
    pub min_prominence: f64,
    /// Minimum height relative to the coordinate's largest value.
    pub min_relative_height: f64,
    /// Relative width within which candidates with the same label are one resonance.
    pub cluster_width: f64,
    /// Multiple of the damping ratio in a mode's band.
    pub band_damping: f64,
    /// Largest nonlinear shift of a main resonance taken from the sweep (relative).
    pub max_shift: f64,
    /// Smallest share of the growth for a tone to name a resonance.
    pub min_share: f64,
    /// Smallest correlation of the growing part with the modes in band.
    pub min_correlation: f64,
    /// Largest multiple n of ω in the tones examined.
    pub max_n: usize,
    /// Largest multiple |m| of Ω in the tones examined.
    pub max_m: i32,
}

impl Default for ResonanceOptions {
    fn default() -> Self {
        ResonanceOptions {
            min_prominence: 1.03,
            min_relative_height: 0.01,
            cluster_width: 0.06,
            band_damping: 3.0,
            max_shift: 0.15,
            min_share: 0.25,
            min_correlation: 0.5,
            max_n: 6,
            max_m: 2,
        }
    }
}

/// An option of the identification out of its range (the field named as in
/// [`ResonanceOptions`] or [`StudyOptions`](super::study::StudyOptions)).
pub use crate::analysis::options::InvalidOption;

impl ResonanceOptions {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<(), InvalidOption> {
        let check = |ok: bool, field: &'static str, v: f64, range: &str| {
            if ok {
                Ok(())
            } else {
                Err(InvalidOption::new(
                    field,
                    format!("must be {range}, got {v}"),
                ))
            }
        };
        check(
            self.min_prominence >= 1.0 && self.min_prominence < 100.0,
            "min_prominence",
            self.min_prominence,
            "in [1, 100)",
        )?;
        check(
            (0.0..1.0).contains(&self.min_relative_height),
            "min_relative_height",
            self.min_relative_height,
            "in [0, 1)",
        )?;
        check(
            (0.0..1.0).contains(&self.cluster_width),
            "cluster_width",
            self.cluster_width,
            "in [0, 1)",
        )?;
        check(
            (0.0..=100.0).contains(&self.band_damping),
            "band_damping",
            self.band_damping,
            "in [0, 100]",
        )?;
        check(
            (0.0..1.0).contains(&self.max_shift),
            "max_shift",
            self.max_shift,
            "in [0, 1)",
        )?;
        check(
            (0.0..=1.0).contains(&self.min_share),
            "min_share",
            self.min_share,
            "in [0, 1]",
        )?;
        check(
            (0.0..=1.0).contains(&self.min_correlation),
            "min_correlation",
            self.min_correlation,
            "in [0, 1]",
        )?;
        check(
            (1..=12).contains(&self.max_n),
            "max_n",
            self.max_n as f64,
            "between 1 and 12",
        )?;
        check(
            (0..=6).contains(&self.max_m),
            "max_m",
            self.max_m as f64,
            "between 0 and 6",
        )
    }
}
