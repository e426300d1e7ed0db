//! The TOML configuration: the embedded default (the seed paper's case), files laid over it,
//! `--set key.path=value` overrides, validation with the key path in every message.

use rotordyn::model::bearing::BallBearingSpec;
use rotordyn::model::pair::{Cage, PairSpec, Preload};
use rotordyn::model::rotor::RotorGeometry;
use rotordyn::model::system::{BearingSpec, Gravity, Spin, SystemSpec};
use rotordyn::model::{Field, ModelError};
use serde::Deserialize;
use std::fmt;
use std::path::Path;
use toml::{Table, Value};

/// The commented default configuration, compiled into the binary.
pub const DEFAULT_TOML: &str = include_str!("../../../examples/paper.toml");

/// Keys of which a file (or the command line) gives at most one: setting one replaces the others.
const EXCLUSIVE: &[&[&str]] = &[
    &[
        "preload.force_n",
        "preload.axial_approach_m",
        "preload.contact_angle_deg",
    ],
    &["excitation.spin_bar", "excitation.spin_rad_s"],
];

/// A user's configuration error: exit code 2.
#[derive(Debug)]
pub struct ConfigError(pub String);

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ConfigError {}

/// The TOML key of an engine spec field.
pub fn toml_key(field: Field) -> &'static str {
    match field {
        Field::ShaftLength => "rotor.shaft_length_m",
        Field::ShaftDiameter => "rotor.shaft_diameter_m",
        Field::ShaftDensity => "rotor.shaft_density_kg_m3",
        Field::DiskMass => "rotor.disk_mass_kg",
        Field::DiskPosition => "rotor.disk_position_m",
        Field::DiskDiametralInertia => "rotor.disk_diametral_inertia_kg_m2",
        Field::DiskPolarInertia => "rotor.disk_polar_inertia_kg_m2",
        Field::Rotor => "rotor",
        Field::Bearing => "bearing",
        Field::InnerRaceRadius => "bearing.inner_race_radius_m",
        Field::OuterRaceRadius => "bearing.outer_race_radius_m",
        Field::GrooveRadius => "bearing.groove_radius_m",
        Field::BallDiameter => "bearing.ball_diameter_m",
        Field::BallCount => "bearing.ball_count",
        Field::YoungsModulus => "bearing.youngs_modulus_pa",
        Field::PoissonRatio => "bearing.poisson_ratio",
        Field::FreeContactAngle => "bearing.free_contact_angle_deg",
        Field::HertzConstant => "bearing.kn_n_per_m1_5",
        Field::CagePhase => "bearing.cage_phase_deg",
        Field::RadialStiffness => "bearing.radial_stiffness_n_m",
        Field::AxialStiffness => "bearing.axial_stiffness_n_m",
        Field::PreloadForce => "preload.force_n",
        Field::PreloadApproach => "preload.axial_approach_m",
        Field::PreloadContactAngle => "preload.contact_angle_deg",
        Field::Damping => "damping.coefficient_n_s_m",
        Field::UnbalanceEccentricity => "excitation.unbalance_eccentricity_m",
        Field::SupportAcceleration => "excitation.support_acceleration_m_s2",
        Field::SpinBar => "excitation.spin_bar",
        Field::SpinRadPerS => "excitation.spin_rad_s",
        Field::GravityAcceleration => "gravity.acceleration_m_s2",
        Field::GravityDirection => "gravity.direction",
        // a field added to the engine without a key here: its engine path
        other => other.path(),
    }
}

impl From<ModelError> for ConfigError {
    /// The engine's message with the field named by its TOML key.
    fn from(e: ModelError) -> Self {
        match e.field() {
            Some(field) => ConfigError(format!("{}: {}", toml_key(field), e.reason())),
            None => ConfigError(e.to_string()),
        }
    }
}

fn err(msg: impl Into<String>) -> ConfigError {
    ConfigError(msg.into())
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    pub rotor: RotorCfg,
    pub bearing: BearingCfg,
    pub preload: PreloadCfg,
    pub damping: DampingCfg,
    pub excitation: ExcitationCfg,
    pub gravity: GravityCfg,
    pub campbell: CampbellCfg,
    pub sweep: SweepCfg,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum DirectionCfg {
    Up,
    Down,
    Both,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum StartCfg {
    Continue,
    Rest,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepCfg {
    pub omega_bar_from: f64,
    pub omega_bar_to: f64,
    pub points: i64,
    pub direction: DirectionCfg,
    pub start: StartCfg,
    pub rtol: f64,
    pub atol: f64,
    pub window_periods: f64,
    pub max_window_periods: f64,
    pub steady_tolerance: f64,
    pub error_floor: f64,
    pub min_decay_times: f64,
    pub phase_resolution_deg: f64,
    pub shooting: bool,
    pub lock_max_denominator: i64,
    pub max_windows: i64,
    pub displacement_bound_z0: f64,
}

impl SweepCfg {
    /// The engine's steady-state options, validated; `z0` is the reference length (m).
    pub fn steady_options(
        &self,
        z0: f64,
    ) -> Result<rotordyn::analysis::steady::SteadyOptions, ConfigError> {
        let pos = |key: &str, v: f64| -> Result<f64, ConfigError> {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(err(format!(
                    "sweep.{key}: must be a positive finite number, got {v}"
                )))
            }
        };
        let rtol = pos("rtol", self.rtol)?;
        let atol = pos("atol", self.atol)?;
        if !(1e-14..=0.1).contains(&rtol) {
            return Err(err(format!(
                "sweep.rtol: must lie in [1e-14, 0.1], got {rtol}"
            )));
        }
        let window_periods = pos("window_periods", self.window_periods)?;
        let max_window_periods = pos("max_window_periods", self.max_window_periods)?;
        if max_window_periods < window_periods {
            return Err(err(format!(
                "sweep.max_window_periods: must be ≥ sweep.window_periods = {window_periods}, got {max_window_periods}"
            )));
        }
        let tolerance = pos("steady_tolerance", self.steady_tolerance)?;
        if tolerance > 0.1 {
            return Err(err(format!(
                "sweep.steady_tolerance: must lie in (0, 0.1], got {tolerance}"
            )));
        }
        if !(self.error_floor.is_finite() && (0.0..=1.0).contains(&self.error_floor)) {
            return Err(err(format!(
                "sweep.error_floor: must lie in [0, 1], got {}",
                self.error_floor
            )));
        }
        if !(self.min_decay_times.is_finite() && (0.0..=1000.0).contains(&self.min_decay_times)) {
            return Err(err(format!(
                "sweep.min_decay_times: must lie in [0, 1000], got {}",
                self.min_decay_times
            )));
        }
        let res = self.phase_resolution_deg;
        if !(res.is_finite() && (0.1..=360.0).contains(&res)) {
            return Err(err(format!(
                "sweep.phase_resolution_deg: must lie in [0.1, 360], got {res}"
            )));
        }
        if !(2..=100_000).contains(&self.max_windows) {
            return Err(err(format!(
                "sweep.max_windows: must be between 2 and 100000, got {}",
                self.max_windows
            )));
        }
        Ok(rotordyn::analysis::steady::SteadyOptions {
            rtol,
            atol,
            window_periods,
            max_window_periods,
            tolerance,
            error_floor: self.error_floor,
            min_decay_times: self.min_decay_times,
            phase_resolution_deg: res,
            shooting: self.shooting,
            lock_max_denominator: match self.lock_max_denominator {
                q @ 0..=64 => q as u64,
                q => {
                    return Err(err(format!(
                        "sweep.lock_max_denominator: must be between 0 and 64, got {q}"
                    )))
                }
            },
            max_windows: self.max_windows as usize,
            displacement_bound_m: pos("displacement_bound_z0", self.displacement_bound_z0)? * z0,
        })
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorCfg {
    pub shaft_length_m: f64,
    pub shaft_diameter_m: f64,
    pub shaft_density_kg_m3: f64,
    pub disk_position_m: f64,
    pub disk_mass_kg: f64,
    pub disk_diametral_inertia_kg_m2: f64,
    pub disk_polar_inertia_kg_m2: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BearingModel {
    Ball,
    Linear,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CageCfg {
    Fixed,
    Rotating,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingCfg {
    pub model: BearingModel,
    pub outer_race_radius_m: f64,
    pub inner_race_radius_m: f64,
    pub groove_radius_m: f64,
    pub ball_diameter_m: f64,
    pub ball_count: i64,
    pub youngs_modulus_pa: f64,
    pub poisson_ratio: f64,
    pub free_contact_angle_deg: Option<f64>,
    pub kn_n_per_m1_5: Option<f64>,
    pub tilt: bool,
    pub cage: CageCfg,
    pub cage_phase_deg: f64,
    pub radial_stiffness_n_m: Option<f64>,
    pub axial_stiffness_n_m: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PreloadCfg {
    pub force_n: Option<f64>,
    pub axial_approach_m: Option<f64>,
    pub contact_angle_deg: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingCfg {
    pub coefficient_n_s_m: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExcitationCfg {
    pub unbalance_eccentricity_m: f64,
    pub support_acceleration_m_s2: [f64; 5],
    pub spin_bar: Option<f64>,
    pub spin_rad_s: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GravityCfg {
    pub enabled: bool,
    pub acceleration_m_s2: f64,
    pub direction: [f64; 3],
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampbellCfg {
    pub spin_bar_from: f64,
    pub spin_bar_to: f64,
    pub points: i64,
}

/// Where the configuration came from, for messages and reports.
#[derive(Debug, Clone)]
pub struct Loaded {
    pub config: Config,
    /// The merged table (what was actually used), for `summary.json`-style echoes.
    pub table: Table,
    pub source: String,
}

/// Loads the default, lays `file` over it, then applies `sets` in order.
pub fn load(file: Option<&Path>, sets: &[String]) -> Result<Loaded, ConfigError> {
    let mut table: Table = DEFAULT_TOML
        .parse()
        .map_err(|e| err(format!("embedded default configuration: {e}")))?;
    let mut source = "embedded default (examples/paper.toml)".to_string();
    if let Some(path) = file {
        let text = std::fs::read_to_string(path).map_err(|e| {
            err(format!(
                "{}: cannot read the configuration file: {e}",
                path.display()
            ))
        })?;
        let overlay: Table = text
            .parse()
            .map_err(|e| err(format!("{}: {e}", path.display())))?;
        for group in EXCLUSIVE {
            let given: Vec<&str> = group
                .iter()
                .copied()
                .filter(|k| get_path(&overlay, k).is_some())
                .collect();
            if given.len() > 1 {
                return Err(err(format!(
                    "{}: `{}` and `{}` are both given; give exactly one of {}",
                    path.display(),
                    given[0],
                    given[1],
                    group
                        .iter()
                        .map(|k| format!("`{k}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
            if !given.is_empty() {
                for k in group.iter() {
                    remove_path(&mut table, k);
                }
            }
        }
        merge(&mut table, overlay);
        source = path.display().to_string();
    }
    for set in sets {
        apply_set(&mut table, set)?;
    }
    if !sets.is_empty() {
        source.push_str(&format!(" with {} --set override(s)", sets.len()));
    }
    let config: Config =
        serde_path_to_error::deserialize(Value::Table(table.clone())).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner().to_string();
            // toml appends "in `path`" on its own line; the path leads our message already
            let inner = inner
                .lines()
                .filter(|l| !l.trim_start().starts_with("in `"))
                .collect::<Vec<_>>()
                .join(" ");
            if path == "." || path.is_empty() {
                err(format!("configuration: {inner}"))
            } else {
                err(format!("{path}: {inner}"))
            }
        })?;
    check_exclusive(&config)?;
    crate::validate::validate_config(&table, &config)?;
    Ok(Loaded {
        config,
        table,
        source,
    })
}

fn check_exclusive(c: &Config) -> Result<(), ConfigError> {
    let p = &c.preload;
    let n = [
        p.force_n.is_some(),
        p.axial_approach_m.is_some(),
        p.contact_angle_deg.is_some(),
    ]
    .iter()
    .filter(|b| **b)
    .count();
    if n != 1 {
        return Err(err(
            "preload: give exactly one of `preload.force_n`, `preload.axial_approach_m`, \
             `preload.contact_angle_deg`",
        ));
    }
    let e = &c.excitation;
    if e.spin_bar.is_some() == e.spin_rad_s.is_some() {
        return Err(err(
            "excitation: give exactly one of `excitation.spin_bar`, `excitation.spin_rad_s`",
        ));
    }
    Ok(())
}

fn get_path<'a>(t: &'a Table, path: &str) -> Option<&'a Value> {
    let mut parts = path.split('.');
    let first = parts.next()?;
    let mut v = t.get(first)?;
    for p in parts {
        v = v.as_table()?.get(p)?;
    }
    Some(v)
}

fn remove_path(t: &mut Table, path: &str) {
    let parts: Vec<&str> = path.split('.').collect();
    let mut cur = t;
    for p in &parts[..parts.len() - 1] {
        match cur.get_mut(*p).and_then(Value::as_table_mut) {
            Some(next) => cur = next,
            None => return,
        }
    }
    cur.remove(parts[parts.len() - 1]);
}

fn merge(base: &mut Table, overlay: Table) {
    for (k, v) in overlay {
        match (base.get_mut(&k), v) {
            (Some(Value::Table(b)), Value::Table(o)) => merge(b, o),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}

/// Applies one `key.path=value`; the value is TOML (`0.5`, `"linear"`, `[0, 1, 0, 1, 0]`,
/// `true`); a bare word that is not TOML is taken as a string.
fn apply_set(table: &mut Table, set: &str) -> Result<(), ConfigError> {
    let (key, raw) = set
        .split_once('=')
        .ok_or_else(|| err(format!("--set {set}: expected key.path=value")))?;
    let key = key.trim();
    if key.is_empty() || key.split('.').any(|p| p.is_empty()) {
        return Err(err(format!("--set {set}: `{key}` is not a key path")));
    }
    let raw = raw.trim();
    let value = match format!("v = {raw}").parse::<Table>() {
        Ok(mut t) => t.remove("v").expect("parsed key"),
        Err(_) => Value::String(raw.to_string()),
    };
    for group in EXCLUSIVE {
        if group.contains(&key) {
            for k in group.iter() {
                remove_path(table, k);
            }
        }
    }
    let parts: Vec<&str> = key.split('.').collect();
    let mut cur = &mut *table;
    for (i, p) in parts[..parts.len() - 1].iter().enumerate() {
        let entry = cur
            .entry(p.to_string())
            .or_insert_with(|| Value::Table(Table::new()));
        cur = entry.as_table_mut().ok_or_else(|| {
            err(format!(
                "--set {set}: `{}` is a value, not a table",
                parts[..=i].join(".")
            ))
        })?;
    }
    cur.insert(parts[parts.len() - 1].to_string(), value);
    Ok(())
}

impl Config {
    /// The engine's specification.
    pub fn to_spec(&self) -> Result<SystemSpec, ConfigError> {
        let r = &self.rotor;
        let b = &self.bearing;
        let ball_count = usize::try_from(b.ball_count).map_err(|_| {
            err(format!(
                "bearing.ball_count: must be a positive integer, got {}",
                b.ball_count
            ))
        })?;
        let preload = match (
            self.preload.force_n,
            self.preload.axial_approach_m,
            self.preload.contact_angle_deg,
        ) {
            (Some(f), _, _) => Preload::ForceN(f),
            (_, Some(z), _) => Preload::AxialApproachM(z),
            (_, _, Some(a)) => Preload::ContactAngleDeg(a),
            _ => unreachable!("checked on load"),
        };
        let bearing = match b.model {
            BearingModel::Ball => BearingSpec::Ball(PairSpec {
                bearing: BallBearingSpec {
                    outer_race_radius_m: b.outer_race_radius_m,
                    inner_race_radius_m: b.inner_race_radius_m,
                    groove_radius_m: b.groove_radius_m,
                    ball_diameter_m: b.ball_diameter_m,
                    ball_count,
                    youngs_modulus_pa: b.youngs_modulus_pa,
                    poisson_ratio: b.poisson_ratio,
                    free_contact_angle_deg: b.free_contact_angle_deg,
                    kn_override_n_per_m1_5: b.kn_n_per_m1_5,
                },
                preload,
                tilt: b.tilt,
                cage: match b.cage {
                    CageCfg::Fixed => Cage::Fixed,
                    CageCfg::Rotating => Cage::Rotating,
                },
                cage_phase_deg: b.cage_phase_deg,
            }),
            BearingModel::Linear => BearingSpec::Linear {
                radial_stiffness_n_m: b.radial_stiffness_n_m.ok_or_else(|| {
                    err("bearing.radial_stiffness_n_m: required when bearing.model = \"linear\"")
                })?,
                axial_stiffness_n_m: b.axial_stiffness_n_m.ok_or_else(|| {
                    err("bearing.axial_stiffness_n_m: required when bearing.model = \"linear\"")
                })?,
            },
        };
        // gravity is checked even when off, so that a typo does not wait for the day it is on
        let g = &self.gravity;
        if !(g.acceleration_m_s2.is_finite() && g.acceleration_m_s2 >= 0.0) {
            return Err(err(format!(
                "gravity.acceleration_m_s2: must be a finite number ≥ 0, got {}",
                g.acceleration_m_s2
            )));
        }
        let norm = g.direction.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !norm.is_finite() || norm == 0.0 {
            return Err(err(format!(
                "gravity.direction: must be a non-zero finite vector, got {:?}",
                g.direction
            )));
        }
        let e = &self.excitation;
        let spin = match (e.spin_bar, e.spin_rad_s) {
            (Some(s), _) => Spin::Bar(s),
            (_, Some(w)) => Spin::RadPerS(w),
            _ => unreachable!("checked on load"),
        };
        Ok(SystemSpec {
            rotor: RotorGeometry {
                shaft_length_m: r.shaft_length_m,
                shaft_diameter_m: r.shaft_diameter_m,
                shaft_density_kg_m3: r.shaft_density_kg_m3,
                disk_position_m: r.disk_position_m,
                disk_mass_kg: r.disk_mass_kg,
                disk_diametral_inertia_kg_m2: r.disk_diametral_inertia_kg_m2,
                disk_polar_inertia_kg_m2: r.disk_polar_inertia_kg_m2,
            },
            bearing,
            damping_n_s_m: self.damping.coefficient_n_s_m,
            unbalance_eccentricity_m: e.unbalance_eccentricity_m,
            support_acceleration_m_s2: e.support_acceleration_m_s2,
            spin,
            gravity: self.gravity.enabled.then_some(Gravity {
                acceleration_m_s2: self.gravity.acceleration_m_s2,
                direction: self.gravity.direction,
            }),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_the_engines_paper_case() {
        let l = load(None, &[]).unwrap();
        assert_eq!(l.config.to_spec().unwrap(), SystemSpec::paper_default());
    }

    #[test]
    fn set_replaces_the_other_preload_key() {
        let l = load(None, &["preload.force_n=300".into()]).unwrap();
        assert_eq!(l.config.preload.force_n, Some(300.0));
        assert_eq!(l.config.preload.contact_angle_deg, None);
        let l = load(None, &["excitation.spin_rad_s=100".into()]).unwrap();
        assert_eq!(l.config.excitation.spin_bar, None);
    }

    #[test]
    fn unknown_keys_and_wrong_types_name_the_path() {
        let e = load(None, &["rotor.shaft_lenght_m=1".into()])
            .unwrap_err()
            .0;
        assert!(e.starts_with("rotor"), "{e}");
        assert!(e.contains("shaft_lenght_m"), "{e}");
        let e = load(None, &["bearing.ball_count=\"seven\"".into()])
            .unwrap_err()
            .0;
        assert!(e.starts_with("bearing.ball_count"), "{e}");
        let e = load(
            None,
            &["excitation.support_acceleration_m_s2=[1, 2]".into()],
        )
        .unwrap_err()
        .0;
        assert!(e.starts_with("excitation.support_acceleration_m_s2"), "{e}");
    }
}
