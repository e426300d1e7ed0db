//! The TOML configuration: the embedded default (the seed paper's case), files laid over it,
//! `--set key.path=value` overrides, validation with the key path in every message.
//!
//! # Where each section goes in the engine
//! The merged table is read into the engine's own types through their serde derives (the
//! engine's `serde` feature; its serde names are these TOML keys), section by section, each
//! key read once ([`Config::from_table`]):
//!
//! | TOML | engine |
//! |---|---|
//! | `[rotor]` | [`RotorGeometry`], the whole table |
//! | `[bearing]` ball keys (`outer_race_radius_m` … `kn_n_per_m1_5`) | [`BallBearingSpec`] (`kn_n_per_m1_5` is `kn_override_n_per_m1_5`) |
//! | `bearing.model` | which [`BearingSpec`] variant: `"ball"` builds [`BearingSpec::Ball`] |
//! | `bearing.tilt`, `cage`, `cage_phase_deg` | [`PairSpec`]'s fields ([`Cage`] by its serde name) |
//! | `bearing.radial_stiffness_n_m`, `axial_stiffness_n_m` | [`BearingSpec::Linear`], required when `model = "linear"` |
//! | `[preload]` | [`Preload`], the whole table: exactly one of its variants' names |
//! | `damping.coefficient_n_s_m` | [`SystemSpec::damping_n_s_m`] |
//! | `excitation.unbalance_eccentricity_m`, `support_acceleration_m_s2` | the [`SystemSpec`] fields of the same names |
//! | `excitation.spin_bar` / `spin_rad_s` | [`Spin`], exactly one |
//! | `[gravity]` but `enabled` | [`Gravity`]; [`SystemSpec::gravity`] is `Some` when `enabled` |
//! | `[campbell]` | [`CampbellOptions`], the whole table, checked by its `validate` |
//! | `sweep.omega_bar_from`, `omega_bar_to`, `points`, `direction`, `start` | the grid of `rotordyn sweep` ([`SweepConfig`]) |
//! | the other `[sweep]` keys (`steady_tolerance` is `tolerance`) | [`SteadyOptions`], checked by its `validate` |
//! | `sweep.displacement_bound_z0` | [`SteadyOptions::displacement_bound_m`] `= displacement_bound_z0 · z0` ([`SweepConfig::steady_options`]) |
//!
//! A key that no part reads is refused with its path and the keys of its section. The
//! admissible ranges are `validate::RULES`, checked on the table before it is read; the errors
//! of the engine's checks name the TOML key ([`toml_key`] for a [`Field`], the option's field
//! mapped for an `InvalidOption`).

use crate::error::ConfigError;
use rotordyn::analysis::campbell::CampbellOptions;
use rotordyn::analysis::steady::SteadyOptions;
use rotordyn::analysis::sweep::Start;
use rotordyn::model::bearing::BallBearingSpec;
use rotordyn::model::pair::{Cage, PairSpec, Preload};
use rotordyn::model::rotor::RotorGeometry;
use rotordyn::model::system::{BearingSpec, Gravity, Spin, SystemSpec};
use rotordyn::model::{Field, ModelError};
use rotordyn::request::sweep::{Directions, SweepDefaults};
use serde::de::DeserializeOwned;
use serde::Deserialize;
use std::convert::Infallible;
use std::fmt;
use std::path::Path;
use toml::{Table, Value};

/// The commented default configuration, compiled into the binary.
pub const DEFAULT_TOML: &str = include_str!("../../../examples/paper.toml");

/// Keys of which a file (or the command line) gives at most one: setting one replaces the
/// others. They are the variants of the engine's enums that a section holds as keys.
fn exclusive() -> [Vec<String>; 2] {
    let keys = |section: &str, names: &[&str]| {
        names
            .iter()
            .map(|n| format!("{section}.{n}"))
            .collect::<Vec<_>>()
    };
    [
        keys("preload", serde_names::<Preload>()),
        keys("excitation", serde_names::<Spin>()),
    ]
}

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

/// The configuration as the engine's types.
#[derive(Debug, Clone)]
pub struct Config {
    /// `[rotor]`, `[bearing]`, `[preload]`, `[damping]`, `[excitation]` and `[gravity]`.
    pub spec: SystemSpec,
    /// `[campbell]`.
    pub campbell: CampbellOptions,
    /// `[sweep]`.
    pub sweep: SweepConfig,
}

/// `sweep.direction`: the directions of `rotordyn sweep` (`both` runs up and down in parallel).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum DirectionCfg {
    Up,
    Down,
    Both,
}

/// `sweep.start`: where each point of a sweep starts from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum StartCfg {
    Continue,
    Rest,
}

impl DirectionCfg {
    /// The engine's value.
    pub fn directions(self) -> Directions {
        match self {
            DirectionCfg::Up => Directions::Up,
            DirectionCfg::Down => Directions::Down,
            DirectionCfg::Both => Directions::Both,
        }
    }
}

impl StartCfg {
    /// The engine's value.
    pub fn start(self) -> Start {
        match self {
            StartCfg::Continue => Start::Continue,
            StartCfg::Rest => Start::Rest,
        }
    }
}

/// `bearing.model`: which variant of the engine's [`BearingSpec`] the `[bearing]` table gives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BearingModel {
    Ball,
    Linear,
}

/// `[sweep]`: the grid of `rotordyn sweep` beside the engine's [`SteadyOptions`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepConfig {
    /// `sweep.omega_bar_from`: first ω̄ = ω/ω₁ of the grid.
    pub omega_bar_from: f64,
    /// `sweep.omega_bar_to`: last ω̄ of the grid.
    pub omega_bar_to: f64,
    /// `sweep.points`: points per direction.
    pub points: i64,
    /// `sweep.direction`.
    pub direction: DirectionCfg,
    /// `sweep.start`.
    pub start: StartCfg,
    /// `sweep.displacement_bound_z0`: the displacement bound in reference lengths z0, which
    /// are known once the system is assembled.
    pub displacement_bound_z0: f64,
    /// The other keys: the engine's options under their serde names; the displacement bound
    /// in metres is not a key, [`SweepConfig::steady_options`] sets it.
    steady: SteadyOptions,
}

impl SweepConfig {
    /// What a sweep request leaves out: the grid, directions and start of `[sweep]`.
    pub fn defaults(&self) -> SweepDefaults {
        SweepDefaults {
            omega_from: self.omega_bar_from,
            omega_to: self.omega_bar_to,
            points: self.points,
            direction: self.direction.directions(),
            start: self.start.start(),
        }
    }

    /// The configuration key behind a sweep request's field, for a value the request left to
    /// the configuration.
    pub fn key_of(field: &str) -> Option<&'static str> {
        match field {
            "omega_from" => Some("sweep.omega_bar_from"),
            "omega_to" => Some("sweep.omega_bar_to"),
            "points" => Some("sweep.points"),
            "direction" => Some("sweep.direction"),
            "start" => Some("sweep.start"),
            _ => None,
        }
    }

    /// How a message shows a request's `field`: by its configuration key when the request
    /// left it to `[sweep]` (`given` is false), otherwise as the front end names it.
    pub fn shown(field: &str, given: bool, name: &dyn Fn(&str) -> String) -> String {
        match Self::key_of(field) {
            Some(key) if !given => key.to_string(),
            _ => name(field),
        }
    }

    /// The engine's steady-state options with the displacement bound `displacement_bound_z0 ·
    /// z0` (`z0`: the reference length, m), checked by [`SteadyOptions::validate`]; the error
    /// names the TOML key.
    pub fn steady_options(&self, z0: f64) -> Result<SteadyOptions, ConfigError> {
        let opts = SteadyOptions {
            displacement_bound_m: self.displacement_bound_z0 * z0,
            ..self.steady
        };
        opts.validate().map_err(|e| {
            let note = match e.field {
                "displacement_bound_m" => format!(" (displacement_bound_z0 · z0, z0 = {z0:e} m)"),
                _ => String::new(),
            };
            err(format!("{}: {}{note}", steady_key(e.field), e.reason))
        })?;
        Ok(opts)
    }
}

/// The TOML key of a [`SteadyOptions`] field.
fn steady_key(field: &str) -> String {
    match field {
        "tolerance" => "sweep.steady_tolerance".into(),
        "displacement_bound_m" => "sweep.displacement_bound_z0".into(),
        other => format!("sweep.{other}"),
    }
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
        for group in exclusive() {
            let given: Vec<&String> = group
                .iter()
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
    // ranges first (they need only numbers), then the types into the engine's, then relations
    crate::validate::check_rules(&table)?;
    let config = Config::from_table(&table)?;
    cross_checks(&table, &config)?;
    Ok(Loaded {
        config,
        table,
        source,
    })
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
    for group in exclusive() {
        if group.iter().any(|k| k == key) {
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
    /// Reads the merged table section by section into the engine's types (see the module
    /// docs); every error names the key.
    pub fn from_table(table: &Table) -> Result<Self, ConfigError> {
        let mut root = Section::root(table.clone());

        let rotor: RotorGeometry = root.section("rotor")?.all()?;

        let mut b = root.section("bearing")?;
        let model: BearingModel = b.key("model")?;
        let ball: BallBearingSpec = b.fields(&[])?;
        let tilt: bool = b.key("tilt")?;
        let cage: Cage = b.key("cage")?;
        let cage_phase_deg: f64 = b.key("cage_phase_deg")?;
        let radial: Option<f64> = b.optional_key("radial_stiffness_n_m")?;
        let axial: Option<f64> = b.optional_key("axial_stiffness_n_m")?;
        b.finish()?;

        let preload: Preload = root.section("preload")?.all_one_of()?;

        let mut d = root.section("damping")?;
        let damping_n_s_m: f64 = d.key("coefficient_n_s_m")?;
        d.finish()?;

        let mut e = root.section("excitation")?;
        let unbalance_eccentricity_m: f64 = e.key("unbalance_eccentricity_m")?;
        let support_acceleration_m_s2: [f64; 5] = e.key("support_acceleration_m_s2")?;
        let spin: Spin = e.one_of()?;
        e.finish()?;

        let mut g = root.section("gravity")?;
        let enabled: bool = g.key("enabled")?;
        // read (and so checked) even when off, so that a typo does not wait for the day it is on
        let gravity: Gravity = g.fields(&[])?;
        g.finish()?;

        let campbell: CampbellOptions = root.section("campbell")?.all()?;

        let mut sw = root.section("sweep")?;
        let omega_bar_from: f64 = sw.key("omega_bar_from")?;
        let omega_bar_to: f64 = sw.key("omega_bar_to")?;
        let points: i64 = sw.key("points")?;
        let direction: DirectionCfg = sw.key("direction")?;
        let start: StartCfg = sw.key("start")?;
        let steady: SteadyOptions = sw.fields(&["displacement_bound_m"])?;
        let displacement_bound_z0: f64 = sw.key("displacement_bound_z0")?;
        sw.finish()?;
        root.finish()?;

        let bearing = match model {
            BearingModel::Ball => BearingSpec::Ball(PairSpec {
                bearing: ball,
                preload,
                tilt,
                cage,
                cage_phase_deg,
            }),
            BearingModel::Linear => BearingSpec::Linear {
                radial_stiffness_n_m: radial.ok_or_else(|| {
                    err("bearing.radial_stiffness_n_m: required when bearing.model = \"linear\"")
                })?,
                axial_stiffness_n_m: axial.ok_or_else(|| {
                    err("bearing.axial_stiffness_n_m: required when bearing.model = \"linear\"")
                })?,
            },
        };
        Ok(Config {
            spec: SystemSpec {
                rotor,
                bearing,
                damping_n_s_m,
                unbalance_eccentricity_m,
                support_acceleration_m_s2,
                spin,
                gravity: enabled.then_some(gravity),
            },
            campbell,
            sweep: SweepConfig {
                omega_bar_from,
                omega_bar_to,
                points,
                direction,
                start,
                displacement_bound_z0,
                steady,
            },
        })
    }

    /// The engine's specification (built and checked when the configuration was loaded).
    pub fn to_spec(&self) -> Result<SystemSpec, Infallible> {
        Ok(self.spec.clone())
    }
}

/// One table of the configuration, read part by part: single keys of the TOML layout, or the
/// keys of an engine type (its serde names) read as that type. What no part asked for is an
/// unknown key, refused by [`Section::finish`] with the keys that are known.
struct Section {
    /// The dotted path of the table (`""` for the root).
    path: String,
    table: Table,
    /// The keys asked for, in order, for the message about an unknown one.
    known: Vec<&'static str>,
}

impl Section {
    fn root(table: Table) -> Self {
        Section {
            path: String::new(),
            table,
            known: Vec::new(),
        }
    }

    /// `name.key` (or `key` at the root).
    fn at(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    /// The sub-table `name`.
    fn section(&mut self, name: &'static str) -> Result<Section, ConfigError> {
        let path = self.at(name);
        self.known.push(name);
        match self.table.remove(name) {
            Some(Value::Table(table)) => Ok(Section {
                path,
                table,
                known: Vec::new(),
            }),
            Some(other) => Err(err(format!(
                "{path}: invalid type: {} `{other}`, expected a table",
                other.type_str()
            ))),
            None => Err(err(format!("{}: missing table `{name}`", self.here()))),
        }
    }

    /// The path for a message about the table itself.
    fn here(&self) -> &str {
        if self.path.is_empty() {
            "configuration"
        } else {
            &self.path
        }
    }

    /// A required key of the layout.
    fn key<T: DeserializeOwned>(&mut self, key: &'static str) -> Result<T, ConfigError> {
        self.optional_key(key)?
            .ok_or_else(|| err(format!("{}: missing field `{key}`", self.here())))
    }

    /// An optional key of the layout.
    fn optional_key<T: DeserializeOwned>(
        &mut self,
        key: &'static str,
    ) -> Result<Option<T>, ConfigError> {
        self.known.push(key);
        self.table
            .remove(key)
            .map(|v| read_at(v, &self.at(key)))
            .transpose()
    }

    /// The keys of the engine struct `T` (its serde field names but `hidden`, fields that the
    /// layout gives otherwise), read as one `T`.
    fn fields<T: DeserializeOwned>(&mut self, hidden: &[&str]) -> Result<T, ConfigError> {
        let mut part = Table::new();
        for &name in serde_names::<T>() {
            if hidden.contains(&name) {
                continue;
            }
            self.known.push(name);
            if let Some(v) = self.table.remove(name) {
                part.insert(name.to_string(), v);
            }
        }
        read_at(Value::Table(part), &self.path)
    }

    /// The whole table as the engine struct `T`.
    fn all<T: DeserializeOwned>(mut self) -> Result<T, ConfigError> {
        let v = self.fields(&[])?;
        self.finish()?;
        Ok(v)
    }

    /// Exactly one of the keys of the engine enum `T` (its serde variant names, each holding
    /// the variant's value), read as that variant.
    fn one_of<T: DeserializeOwned>(&mut self) -> Result<T, ConfigError> {
        let names = serde_names::<T>();
        self.known.extend_from_slice(names);
        let given: Vec<&str> = names
            .iter()
            .copied()
            .filter(|n| self.table.contains_key(*n))
            .collect();
        if given.len() != 1 {
            return Err(err(format!(
                "{}: give exactly one of {}",
                self.here(),
                names
                    .iter()
                    .map(|n| format!("`{}`", self.at(n)))
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        let mut part = Table::new();
        part.insert(
            given[0].to_string(),
            self.table.remove(given[0]).expect("present"),
        );
        read_at(Value::Table(part), &self.path)
    }

    /// The whole table as one variant of the engine enum `T`.
    fn all_one_of<T: DeserializeOwned>(mut self) -> Result<T, ConfigError> {
        // an unknown key first: it may be the misspelt variant
        let names = serde_names::<T>();
        if let Some(key) = self.table.keys().find(|k| !names.contains(&k.as_str())) {
            self.known.extend_from_slice(names);
            return Err(self.unknown(key));
        }
        self.one_of()
    }

    /// Refuses the keys that no part asked for.
    fn finish(&self) -> Result<(), ConfigError> {
        match self.table.keys().next() {
            None => Ok(()),
            Some(key) => Err(self.unknown(key)),
        }
    }

    /// `key` is none of the known keys: serde's message for an unknown field.
    fn unknown(&self, key: &str) -> ConfigError {
        let quoted: Vec<String> = self.known.iter().map(|k| format!("`{k}`")).collect();
        let expected = match quoted.as_slice() {
            [] => "there are no fields".to_string(),
            [one] => format!("expected {one}"),
            [a, b] => format!("expected {a} or {b}"),
            many => format!("expected one of {}", many.join(", ")),
        };
        err(format!(
            "{}: unknown field `{key}`, {expected}",
            self.at(key)
        ))
    }
}

/// Deserialises `value` into `T`; the error is led by the key path, `at` then the path inside
/// `value`.
fn read_at<T: DeserializeOwned>(value: Value, at: &str) -> Result<T, ConfigError> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let inner_path = e.path().to_string();
        let inner = e.into_inner().to_string();
        // toml appends "in `path`" on its own line; the path leads our message already
        let inner = inner
            .lines()
            .filter(|l| !l.trim_start().starts_with("in `"))
            .collect::<Vec<_>>()
            .join(" ");
        let path = match (at, inner_path.as_str()) {
            ("", "." | "") => "configuration".to_string(),
            (at, "." | "") => at.to_string(),
            ("", p) => p.to_string(),
            (at, p) if p.starts_with('[') => format!("{at}{p}"),
            (at, p) => format!("{at}.{p}"),
        };
        err(format!("{path}: {inner}"))
    })
}

/// The serde names of the fields of a struct, or of the variants of an enum, as `T`'s derived
/// `Deserialize` declares them: a deserializer that records what it is asked for and stops.
fn serde_names<T: DeserializeOwned>() -> &'static [&'static str] {
    use serde::de::{self, Visitor};

    #[derive(Debug)]
    struct Names(&'static [&'static str]);
    impl fmt::Display for Names {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "names {:?}", self.0)
        }
    }
    impl std::error::Error for Names {}
    impl de::Error for Names {
        fn custom<M: fmt::Display>(_: M) -> Self {
            Names(&[])
        }
    }

    struct Probe;
    impl<'de> de::Deserializer<'de> for Probe {
        type Error = Names;
        fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Names> {
            Err(Names(&[]))
        }
        fn deserialize_struct<V: Visitor<'de>>(
            self,
            _: &'static str,
            fields: &'static [&'static str],
            _: V,
        ) -> Result<V::Value, Names> {
            Err(Names(fields))
        }
        fn deserialize_enum<V: Visitor<'de>>(
            self,
            _: &'static str,
            variants: &'static [&'static str],
            _: V,
        ) -> Result<V::Value, Names> {
            Err(Names(variants))
        }
        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes
            byte_buf option unit unit_struct newtype_struct seq tuple tuple_struct map
            identifier ignored_any
        }
    }

    match T::deserialize(Probe) {
        Err(Names(names)) => names,
        Ok(_) => &[],
    }
}

/// Checks every key of the merged table against [`RULES`](crate::validate::RULES), then the relations between keys.
/// Types were checked by deserialising `config`.
pub fn validate_config(table: &Table, config: &Config) -> Result<(), ConfigError> {
    crate::validate::check_rules(table)?;
    cross_checks(table, config)
}

/// The relations between keys, and the options' own checks (the engine's `validate`, its field
/// named by the key).
pub fn cross_checks(table: &Table, c: &Config) -> Result<(), ConfigError> {
    let e = |m: String| Err(ConfigError(m));
    let r = &c.spec.rotor;
    if r.disk_position_m > r.shaft_length_m {
        return e(format!(
            "rotor.disk_position_m: the disk must lie between the bearings, 0 ≤ ζ_D ≤ l = {} m; \
             got {} m",
            r.shaft_length_m, r.disk_position_m
        ));
    }
    // from the table: gravity is checked even when off (the spec holds it only when on)
    let direction =
        get_path(table, "gravity.direction").and_then(|v| v.clone().try_into::<[f64; 3]>().ok());
    if let Some(d) = direction {
        if d.iter().all(|v| *v == 0.0) {
            return e(format!(
                "gravity.direction: must be a non-zero vector, got {d:?}"
            ));
        }
    }
    c.campbell
        .validate()
        .map_err(|err| ConfigError(format!("campbell.{}: {}", err.field, err.reason)))?;
    let s = &c.sweep;
    crate::validate::grid_check(
        ("sweep.omega_bar_from", s.omega_bar_from),
        ("sweep.omega_bar_to", s.omega_bar_to),
        ("sweep.points", s.points),
    )?;
    // SteadyOptions::validate, with the bound in units of z0 (the command checks it in metres
    // once the system gives z0)
    let steady = s.steady_options(1.0)?;
    if steady.max_window_periods < steady.window_periods {
        return e(format!(
            "sweep.max_window_periods: must be ≥ sweep.window_periods = {}, got {}",
            steady.window_periods, steady.max_window_periods
        ));
    }
    Ok(())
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
        let BearingSpec::Ball(pair) = &l.config.spec.bearing else {
            panic!("the default bearing is the ball pair")
        };
        assert_eq!(pair.preload, Preload::ForceN(300.0));
        let l = load(None, &["excitation.spin_rad_s=100".into()]).unwrap();
        assert_eq!(l.config.spec.spin, Spin::RadPerS(100.0));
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

    #[test]
    fn sections_read_into_the_engine_types() {
        let sets = [
            "bearing.model=\"linear\"",
            "bearing.radial_stiffness_n_m=1.5e8",
            "bearing.axial_stiffness_n_m=4e7",
            "gravity.enabled=true",
            "gravity.direction=[0, 0, -2]",
            "excitation.spin_rad_s=250",
            "campbell.points=7",
            "sweep.steady_tolerance=2e-4",
            "sweep.lock_max_denominator=5",
            "sweep.displacement_bound_z0=50",
        ];
        let l = load(None, &sets.map(String::from)).unwrap();
        let s = &l.config.spec;
        assert_eq!(
            s.bearing,
            BearingSpec::Linear {
                radial_stiffness_n_m: 1.5e8,
                axial_stiffness_n_m: 4e7
            }
        );
        assert_eq!(
            s.gravity,
            Some(Gravity {
                acceleration_m_s2: 9.81,
                direction: [0.0, 0.0, -2.0]
            })
        );
        assert_eq!(s.spin, Spin::RadPerS(250.0));
        assert_eq!(s.rotor, RotorGeometry::paper());
        assert_eq!(
            l.config.campbell,
            CampbellOptions {
                spin_bar_from: 0.0,
                spin_bar_to: 3.0,
                points: 7
            }
        );
        let z0 = 2.5e-5;
        let opts = l.config.sweep.steady_options(z0).unwrap();
        assert_eq!(
            opts,
            SteadyOptions {
                tolerance: 2e-4,
                lock_max_denominator: 5,
                displacement_bound_m: 50.0 * z0,
                ..SteadyOptions::default()
            }
        );
    }

    #[test]
    fn the_engines_checks_name_the_key() {
        // the displacement bound in metres is known with z0 only: the engine's check of it
        let l = load(None, &[]).unwrap();
        let e = l.config.sweep.steady_options(0.0).unwrap_err().0;
        assert!(e.starts_with("sweep.displacement_bound_z0: "), "{e}");
        // CampbellOptions::validate, its field named by the key
        let e = load(
            None,
            &[
                "campbell.spin_bar_from=2".into(),
                "campbell.spin_bar_to=1".into(),
            ],
        )
        .unwrap_err()
        .0;
        assert!(e.starts_with("campbell.spin_bar_to: "), "{e}");
    }

    #[test]
    fn a_section_refuses_what_no_part_reads_and_wants_one_preload_and_one_spin() {
        // an unknown key is listed with every key of its section, the layout's and the engine's
        let e = load(None, &["bearing.kn_override_n_per_m1_5=1e10".into()])
            .unwrap_err()
            .0;
        assert!(
            e.starts_with("bearing.kn_override_n_per_m1_5: unknown field"),
            "{e}"
        );
        for key in [
            "`model`",
            "`ball_count`",
            "`kn_n_per_m1_5`",
            "`tilt`",
            "`axial_stiffness_n_m`",
        ] {
            assert!(e.contains(key), "{key}: {e}");
        }
        // the metres of the engine's displacement bound are not a key
        let e = load(None, &["sweep.displacement_bound_m=1".into()])
            .unwrap_err()
            .0;
        assert!(
            e.starts_with("sweep.displacement_bound_m: unknown field"),
            "{e}"
        );
        let (_, expected) = e.split_once("expected one of").unwrap();
        assert!(!expected.contains("`displacement_bound_m`"), "{e}");
        assert!(expected.contains("`displacement_bound_z0`"), "{e}");
        // a table without a preload, or with two spins (a file can give neither by overlay)
        let mut t: Table = DEFAULT_TOML.parse().unwrap();
        remove_path(&mut t, "preload.contact_angle_deg");
        let e = Config::from_table(&t).unwrap_err().0;
        assert!(
            e.starts_with("preload: give exactly one of `preload.force_n`"),
            "{e}"
        );
        let mut t: Table = DEFAULT_TOML.parse().unwrap();
        apply_set(&mut t, "excitation.spin_bar=1").unwrap();
        t["excitation"]
            .as_table_mut()
            .unwrap()
            .insert("spin_rad_s".into(), Value::Float(10.0));
        let e = Config::from_table(&t).unwrap_err().0;
        assert!(
            e.starts_with("excitation: give exactly one of `excitation.spin_bar`"),
            "{e}"
        );
    }

    #[test]
    fn serde_names_are_the_keys_of_the_engine_types() {
        assert_eq!(
            serde_names::<Preload>(),
            ["force_n", "axial_approach_m", "contact_angle_deg"]
        );
        assert_eq!(serde_names::<Spin>(), ["spin_bar", "spin_rad_s"]);
        assert_eq!(serde_names::<Gravity>(), ["acceleration_m_s2", "direction"]);
        let ball = serde_names::<BallBearingSpec>();
        assert_eq!(ball.len(), 9);
        assert!(ball.contains(&"kn_n_per_m1_5"), "{ball:?}");
        let steady = serde_names::<SteadyOptions>();
        assert!(steady.contains(&"steady_tolerance"), "{steady:?}");
        // every key of the default file is read by some part: it loads, and its keys are known
        let t: Table = DEFAULT_TOML.parse().unwrap();
        assert!(Config::from_table(&t).is_ok());
        assert_eq!(
            exclusive()[0],
            [
                "preload.force_n",
                "preload.axial_approach_m",
                "preload.contact_angle_deg"
            ]
        );
    }
}
