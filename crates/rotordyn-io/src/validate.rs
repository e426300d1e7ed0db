//! One validation for everything a command reads: a table of rules, one per configuration key
//! (its admissible range, with the reason), checks that relate several keys, parsers for the
//! numerical command-line options, and the checks of derived quantities after the system is
//! assembled. A command validates all of it before it writes anything; `rotordyn check` runs
//! the same validation, so what `check` accepts every command accepts.
//!
//! **Adding a key:** add the field to the engine type its section is read into (`config.rs`
//! says which; a key of the TOML layout alone is read there by name), its default to
//! `examples/paper.toml`, and one line to [`RULES`] below, in its section. The test
//! `every_numeric_key_of_the_default_has_a_rule` fails until the line is there.

use crate::error::ConfigError;
use toml::{Table, Value};

pub use rotordyn::request::limits::{show, Range};

/// What one key must be.
#[derive(Debug, Clone, Copy)]
pub enum Kind {
    /// A real number in the range (also every element of an array).
    Real(Range),
    /// An integer in `[lo, hi]`.
    Int(i64, i64),
}

/// One row of the table: key path, kind, and the reason for the limits (with its unit).
#[derive(Debug, Clone, Copy)]
pub struct Rule {
    /// Dotted key path.
    pub key: &'static str,
    /// Type and range.
    pub kind: Kind,
    /// Why: the unit and where the limits come from.
    pub why: &'static str,
}

const fn real(key: &'static str, range: Range, why: &'static str) -> Rule {
    Rule {
        key,
        kind: Kind::Real(range),
        why,
    }
}

const fn int(key: &'static str, lo: i64, hi: i64, why: &'static str) -> Rule {
    Rule {
        key,
        kind: Kind::Int(lo, hi),
        why,
    }
}

/// The rules, section by section. Limits are physical (a rotor between a watch and a turbine
/// generator) or numerical (where the methods work); the physical validity of the bearing
/// (Hertz range, balls on the pitch circle, groove conformity) is checked by the engine, with
/// the numbers, when the system is assembled.
#[rustfmt::skip]
pub const RULES: &[Rule] = &[
    // [rotor]
    real("rotor.shaft_length_m", Range::closed(1e-3, 100.0), "m, a rotor between 1 mm and 100 m"),
    real("rotor.shaft_diameter_m", Range::closed(1e-4, 10.0), "m"),
    real("rotor.shaft_density_kg_m3", Range::closed(500.0, 23_000.0), "kg/m³, the densities of solids: light woods ≈ 500 to osmium ≈ 22,590"),
    real("rotor.disk_position_m", Range::closed(0.0, 100.0), "m, between the bearings"),
    real("rotor.disk_mass_kg", Range::closed(1e-6, 1e6), "kg"),
    real("rotor.disk_diametral_inertia_kg_m2", Range::closed(1e-12, 1e6), "kg·m²"),
    real("rotor.disk_polar_inertia_kg_m2", Range::closed(1e-12, 1e6), "kg·m²"),
    // [bearing]
    real("bearing.outer_race_radius_m", Range::closed(1e-4, 1.0), "m"),
    real("bearing.inner_race_radius_m", Range::closed(1e-4, 1.0), "m"),
    real("bearing.groove_radius_m", Range::closed(1e-5, 1.0), "m"),
    real("bearing.ball_diameter_m", Range::closed(1e-4, 1.0), "m"),
    int("bearing.ball_count", 3, 1000, "balls; at least 3 centre the rings"),
    real("bearing.youngs_modulus_pa", Range::closed(1e8, 1.2e12), "Pa, polymers to diamond"),
    real("bearing.poisson_ratio", Range::open(-1.0, 0.5), "thermodynamic limits"),
    real("bearing.free_contact_angle_deg", Range::below(0.0, 90.0), "degrees"),
    real("bearing.kn_n_per_m1_5", Range::closed(1e5, 1e14), "N/m^1.5"),
    real("bearing.cage_phase_deg", Range::closed(-360.0, 360.0), "degrees"),
    real("bearing.radial_stiffness_n_m", Range::closed(1.0, 1e13), "N/m"),
    real("bearing.axial_stiffness_n_m", Range::closed(1.0, 1e13), "N/m"),
    // [preload]
    real("preload.force_n", Range::closed(1e-3, 1e7), "N per bearing"),
    real("preload.axial_approach_m", Range::closed(1e-9, 1e-2), "m"),
    real("preload.contact_angle_deg", Range::open(0.0, 90.0), "degrees, above the free contact angle"),
    // [damping]
    real("damping.coefficient_n_s_m", Range::closed(0.0, 1e8), "N·s/m"),
    // [excitation]
    real("excitation.unbalance_eccentricity_m", Range::closed(0.0, 1e-2), "m"),
    real("excitation.support_acceleration_m_s2", Range::closed(-1e4, 1e4), "m/s², at most about 1000 g"),
    real("excitation.spin_bar", Range::closed(-100.0, 100.0), "Ω/ω₁"),
    real("excitation.spin_rad_s", Range::closed(-1e6, 1e6), "rad/s"),
    // [gravity] (checked even when off, so that a typo does not wait for the day it is on)
    real("gravity.acceleration_m_s2", Range::closed(0.0, 1e3), "m/s²"),
    real("gravity.direction", Range::closed(-1e3, 1e3), "a direction, normalised on use"),
    // [campbell]
    real("campbell.spin_bar_from", Range::closed(0.0, 100.0), "Ω/ω₁"),
    real("campbell.spin_bar_to", Range::above(0.0, 100.0), "Ω/ω₁"),
    int("campbell.points", 2, 10_000, "spins"),
    // [sweep] — new keys of the sweep go here, one line each
    real("sweep.omega_bar_from", OMEGA_BAR, "ω/ω₁"),
    real("sweep.omega_bar_to", OMEGA_BAR, "ω/ω₁"),
    int("sweep.points", 1, 100_000, "points per direction"),
    real("sweep.rtol", Range::closed(1e-14, 0.1), "relative tolerance of DOP853"),
    real("sweep.atol", Range::closed(1e-20, 1e-6), "m and m/s, absolute tolerance of DOP853"),
    real("sweep.window_periods", Range::closed(1.0, 1e4), "periods of the slower excitation"),
    real("sweep.max_window_periods", Range::closed(1.0, 1e5), "periods"),
    real("sweep.steady_tolerance", Range::closed(1e-12, 0.1), "relative estimated p2p error"),
    real("sweep.error_floor", Range::closed(0.0, 1.0), "fraction of the largest p2p"),
    real("sweep.min_decay_times", Range::closed(0.0, 1000.0), "time constants of the slowest mode"),
    real("sweep.phase_resolution_deg", Range::closed(0.1, 360.0), "degrees of relative phase"),
    int("sweep.lock_max_denominator", 0, 64, "denominator q of a locked ratio p/q"),
    int("sweep.max_windows", 2, 100_000, "windows"),
    real("sweep.displacement_bound_z0", Range::closed(1.0, 1e6), "units of z0"),
];

/// The rule of `key`, if it has one.
#[cfg(test)]
pub fn rule(key: &str) -> Option<&'static Rule> {
    RULES.iter().find(|r| r.key == key)
}

fn get<'a>(t: &'a Table, path: &str) -> Option<&'a Value> {
    let mut parts = path.split('.');
    let mut v = t.get(parts.next()?)?;
    for p in parts {
        v = v.as_table()?.get(p)?;
    }
    Some(v)
}

fn check_value(rule: &Rule, key: &str, v: &Value) -> Result<(), ConfigError> {
    let bad = |got: String, want: String| {
        Err(ConfigError(format!(
            "{key}: must be {want} ({}), got {got}",
            rule.why
        )))
    };
    match (rule.kind, v) {
        (Kind::Real(range), Value::Float(x)) if !range.contains(*x) => {
            bad(show(*x), format!("a finite number in {}", range.describe()))
        }
        (Kind::Real(range), Value::Integer(i)) if !range.contains(*i as f64) => bad(
            show(*i as f64),
            format!("a finite number in {}", range.describe()),
        ),
        (Kind::Int(lo, hi), Value::Integer(i)) if !(lo..=hi).contains(i) => {
            bad(format!("{i}"), format!("an integer in [{lo}, {hi}]"))
        }
        (_, Value::Array(items)) => {
            for (i, item) in items.iter().enumerate() {
                check_value(rule, &format!("{key}[{i}]"), item)?;
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

/// Checks every key of the merged table against [`RULES`]. A value of the wrong type passes
/// here: reading the table into [`Config`](crate::config::Config) names it.
pub fn check_rules(table: &Table) -> Result<(), ConfigError> {
    for rule in RULES {
        if let Some(v) = get(table, rule.key) {
            check_value(rule, rule.key, v)?;
        }
    }
    Ok(())
}

/// A sweep grid: `0 < from ≤ to`, one point when `from = to`, at least two otherwise. Each
/// value comes with the name of where it came from (a key or a flag), which the message blames.
pub fn grid_check(
    from: (&str, f64),
    to: (&str, f64),
    points: (&str, i64),
) -> Result<(), ConfigError> {
    if to.1 < from.1 {
        return Err(ConfigError(format!(
            "{}: must be ≥ {} = {}, got {}",
            to.0, from.0, from.1, to.1
        )));
    }
    if points.1 == 1 && to.1 != from.1 {
        return Err(ConfigError(format!(
            "{}: a range {}…{} needs at least 2 points, got 1",
            points.0, from.1, to.1
        )));
    }
    if points.1 > 1 && to.1 == from.1 {
        return Err(ConfigError(format!(
            "{}: {} = {} = {}: one point, got {}",
            points.0, from.0, to.0, from.1, points.1
        )));
    }
    Ok(())
}

/// The most values one list may hold, wherever it is given: `--omega-bars` (of `sweep`,
/// `resonances` and `frc --method qp`, and the bindings' `omega_bars=`, which go through the
/// same plan), a list in a study's `[study.options]` and a `[study.vary]` list or
/// range. As many as `--points` may ask for.
pub use rotordyn::request::limits::MAX_LIST;

/// The most points a study's grid may have (the product of its `[study.vary]` value counts):
/// the point folders are named by six digits (`points/000000` … `points/999999`), and every
/// point is a process of its own.
pub const MAX_STUDY_POINTS: usize = 1_000_000;

/// A list of `len` values given as `name` must hold at most [`MAX_LIST`].
pub fn list_len(name: &str, len: usize) -> Result<(), ConfigError> {
    if len > MAX_LIST {
        return Err(ConfigError(format!(
            "{name}: {len} values, more than the limit of {MAX_LIST}"
        )));
    }
    Ok(())
}

/// The number of points of a grid whose keys (`(name, number of values)`, in order) vary
/// together: the product of the counts, computed without overflow, at most [`MAX_STUDY_POINTS`];
/// the error names every key with its count and the limit. `what` names the grid
/// (`study.vary`).
pub fn grid_size(what: &str, keys: &[(&str, usize)]) -> Result<usize, ConfigError> {
    let total = keys
        .iter()
        .try_fold(1usize, |acc, (_, n)| acc.checked_mul(*n));
    match total {
        Some(t) if t <= MAX_STUDY_POINTS => Ok(t),
        _ => {
            let shown = match total {
                Some(t) => t.to_string(),
                // past usize, the order of magnitude
                None => format!(
                    "about {:.3e}",
                    keys.iter().map(|(_, n)| *n as f64).product::<f64>()
                ),
            };
            let each: Vec<String> = keys
                .iter()
                .map(|(k, n)| format!("{k} ({n} values)"))
                .collect();
            Err(ConfigError(format!(
                "{what}: the grid has {shown} points, more than the limit of {MAX_STUDY_POINTS}: \
                 {}; vary fewer values or split the study",
                each.join(" × ")
            )))
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The global `--threads` flag, the one option no request covers: a clap value parser, so that
// a bad value is a usage error (exit 2) that names the flag. The analyses' options are checked
// by their requests (`rotordyn::request`).

/// Admissible ω̄ of a sweep or an orbit: below 1e-3 one window of the support period lasts
/// thousands of periods of the rotor's modes.
pub use rotordyn::request::sweep::OMEGA_BAR;

/// An integer count in `[LO, HI]`.
pub fn count<const LO: i64, const HI: i64>(s: &str) -> Result<i64, String> {
    let v: i64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not an integer"))?;
    if (LO..=HI).contains(&v) {
        Ok(v)
    } else {
        Err(format!("must be an integer in [{LO}, {HI}]"))
    }
}

/// An integer count in `[LO, HI]`, as `usize`.
pub fn ucount<const LO: i64, const HI: i64>(s: &str) -> Result<usize, String> {
    count::<LO, HI>(s).map(|v| v as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn numeric_keys(prefix: &str, t: &Table, out: &mut Vec<String>) {
        for (k, v) in t {
            let key = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match v {
                Value::Table(sub) => numeric_keys(&key, sub, out),
                Value::Float(_) | Value::Integer(_) => out.push(key),
                Value::Array(a) if a.iter().all(|x| x.is_float() || x.is_integer()) => {
                    out.push(key)
                }
                _ => {}
            }
        }
    }

    #[test]
    fn every_numeric_key_of_the_default_has_a_rule() {
        let t: Table = crate::config::DEFAULT_TOML.parse().unwrap();
        let mut keys = Vec::new();
        numeric_keys("", &t, &mut keys);
        assert!(keys.len() > 30, "{keys:?}");
        for k in keys {
            assert!(rule(&k).is_some(), "`{k}` has no rule in validate::RULES");
        }
    }

    #[test]
    fn the_default_passes_and_every_rule_admits_its_default() {
        let l = crate::config::load(None, &[]).unwrap();
        crate::config::validate_config(&l.table, &l.config).unwrap();
    }

    #[test]
    fn ranges_describe_and_contain() {
        let r = Range::above(0.0, 0.1);
        assert!(!r.contains(0.0) && r.contains(0.1) && !r.contains(f64::NAN));
        assert_eq!(r.describe(), "(0, 0.1]");
        assert_eq!(
            count::<1, 5>("0"),
            Err("must be an integer in [1, 5]".into())
        );
    }
}
