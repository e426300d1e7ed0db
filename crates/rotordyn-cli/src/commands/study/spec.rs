//! The study file: which analysis, its options (as on its command line) and the grid of varied
//! configuration keys, validated key by key.
//!
//! ```toml
//! [study]
//! analysis = "sweep"              # sweep | frc | orbit | modes
//! [study.options]                 # the analysis's own options, names as on its command line
//! omega_bars = [2.9, 3.0]         # (`_` or `-`), lists joined by commas, `true` for a flag
//! direction = "up"
//! [study.vary]                    # configuration key paths: a list, or {from, to, points}
//! "excitation.spin_bar" = [0.3, 0.5]
//! "preload.force_n" = { from = 200.0, to = 300.0, points = 2 }
//! ```
//!
//! **Canonical order.** The grid is the Cartesian product of the varied keys in the order the
//! file writes them, the last key fastest (row-major): with keys k₁ … k_m of n₁ … n_m values,
//! point `study_index = Σ i_j · Π_{l>j} n_l` (0-based) has value `i_j` of every key `k_j`.
//! Shards are contiguous blocks of this order.

use crate::cli::run::App;
use rotordyn_io::error::ConfigError;
use rotordyn_io::validate::{Kind, MAX_LIST, RULES};
use serde::de::{MapAccess, Visitor};
use serde::{Deserialize, Deserializer};
use std::fmt;
use std::path::Path;
use toml::Value;

/// The analyses a study can run, each through its own command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Analysis {
    /// `rotordyn sweep`: rows of `sweep.csv`.
    Sweep,
    /// `rotordyn frc` (`method = "hbm"` or `"qp"`): rows of `frc.csv`.
    Frc,
    /// `rotordyn orbit`: rows of the spectral lines `orbit_X_lines.csv` (`orbit_X_qp_lines.csv`).
    Orbit,
    /// `rotordyn modes`: one row per mode, as `modes --format csv`.
    Modes,
}

impl Analysis {
    /// The subcommand's name.
    pub fn as_str(self) -> &'static str {
        match self {
            Analysis::Sweep => "sweep",
            Analysis::Frc => "frc",
            Analysis::Orbit => "orbit",
            Analysis::Modes => "modes",
        }
    }

    /// The analysis named `s` (`sweep`, `frc`, `orbit`, `modes`).
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "sweep" => Analysis::Sweep,
            "frc" => Analysis::Frc,
            "orbit" => Analysis::Orbit,
            "modes" => Analysis::Modes,
            _ => return None,
        })
    }
}

/// One varied key and its values, in the order they are run.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// The key as written: a configuration key path, optionally with an element index of an
    /// array key (`excitation.support_acceleration_m_s2[1]`).
    pub key: String,
    /// The configuration key path without the index.
    pub path: String,
    /// The element index, for an array key.
    pub element: Option<usize>,
    /// The values (in the key's own unit).
    pub values: Vec<f64>,
    /// The key is an integer (`bearing.ball_count`, …): the values are whole numbers.
    pub integer: bool,
}

impl Vary {
    /// A value as text for `--set` (TOML) and for the CSV.
    pub fn show(&self, v: f64) -> String {
        if self.integer {
            format!("{}", v as i64)
        } else {
            // the shortest text that reads back to the same number
            format!("{v}")
        }
    }
}

/// A parsed, validated study file.
#[derive(Debug, Clone)]
pub struct Study {
    /// The analysis.
    pub analysis: Analysis,
    /// `[study.options]` in the order written.
    pub options: Vec<(String, Value)>,
    /// The options as command-line arguments of the analysis's command (after its name).
    pub option_args: Vec<String>,
    /// `[study.vary]` in the order written.
    pub vary: Vec<Vary>,
}

impl Study {
    /// Number of study points (the product of the value counts; 1 without varied keys).
    /// A parsed study has at most [`MAX_STUDY_POINTS`](rotordyn_io::validate::MAX_STUDY_POINTS);
    /// the product saturates rather than wrap.
    pub fn len(&self) -> usize {
        self.vary
            .iter()
            .try_fold(1usize, |acc, v| acc.checked_mul(v.values.len()))
            .unwrap_or(usize::MAX)
    }

    /// The value index of every varied key at point `index` of the canonical order (last key
    /// fastest).
    pub fn digits(&self, index: usize) -> Vec<usize> {
        let mut rest = index;
        let mut d = vec![0; self.vary.len()];
        for (k, v) in self.vary.iter().enumerate().rev() {
            d[k] = rest % v.values.len();
            rest /= v.values.len();
        }
        d
    }

    /// The varied values at point `index`, in key order.
    pub fn values(&self, index: usize) -> Vec<f64> {
        self.digits(index)
            .iter()
            .zip(&self.vary)
            .map(|(&i, v)| v.values[i])
            .collect()
    }

    /// The study as JSON, canonical: what the configuration hash covers besides the merged
    /// configuration.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "analysis": self.analysis.as_str(),
            "options": self.options.iter().map(|(k, v)| serde_json::json!([k, v])).collect::<Vec<_>>(),
            "command": std::iter::once(self.analysis.as_str().to_string()).chain(self.option_args.iter().cloned()).collect::<Vec<_>>(),
            "vary": self.vary.iter().map(|v| serde_json::json!({"key": v.key, "values": v.values})).collect::<Vec<_>>(),
        })
    }
}

/// Options a study sets itself (or that belong to `rotordyn study`), not per analysis.
const RESERVED: &[(&str, &str)] = &[
    (
        "out",
        "the study writes each point into its own folder under --out",
    ),
    ("config", "give --config to `rotordyn study`"),
    (
        "set",
        "give --set to `rotordyn study`, or vary the key in [study.vary]",
    ),
    ("format", "the study reads the analysis's CSV"),
    ("quiet", "give --quiet to `rotordyn study`"),
    ("threads", "give --threads to `rotordyn study`"),
    ("resume", "give --resume to `rotordyn study`"),
];

/// A table's entries in the order the file writes them (`toml::Table` sorts its keys).
#[derive(Debug, Default)]
struct Ordered(Vec<(String, Value)>);

impl<'de> Deserialize<'de> for Ordered {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Ordered;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a table")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Ordered, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = map.next_entry::<String, Value>()? {
                    out.push((k, v));
                }
                Ok(Ordered(out))
            }
        }
        d.deserialize_map(V)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileDe {
    study: StudyDe,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyDe {
    analysis: String,
    #[serde(default)]
    options: Ordered,
    #[serde(default)]
    vary: Ordered,
}

fn err(msg: impl Into<String>) -> ConfigError {
    ConfigError(msg.into())
}

/// `study.vary."key"` as messages name it.
pub fn vary_key(key: &str) -> String {
    format!("study.vary.\"{key}\"")
}

/// Reads and validates the study file `path`; `base` is the merged configuration (default,
/// `--config`, `--set`) that array elements are varied in.
pub fn load(path: &Path, base: &toml::Table, app: &App) -> Result<Study, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        err(format!(
            "{}: cannot read the study file: {e}",
            path.display()
        ))
    })?;
    parse(&text, base, app).map_err(|e| err(format!("{}: {}", path.display(), e.0)))
}

/// [`load`] on the text of a study file; `app` is the command line whose commands run the
/// points (their options are checked against it).
pub fn parse(text: &str, base: &toml::Table, app: &App) -> Result<Study, ConfigError> {
    let de = toml::Deserializer::new(text);
    let file: FileDe = serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner().to_string();
        let inner = inner
            .lines()
            .filter(|l| !l.trim_start().starts_with("in `"))
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect::<Vec<_>>()
            .join(" ");
        if path == "." || path.is_empty() {
            err(inner)
        } else {
            err(format!("{path}: {inner}"))
        }
    })?;
    let s = file.study;
    let analysis = Analysis::parse(&s.analysis).ok_or_else(|| {
        err(format!(
            "study.analysis: unknown analysis `{}`; use sweep, frc, orbit or modes",
            s.analysis
        ))
    })?;
    let option_args = option_args(analysis, &s.options.0, app)?;
    let mut vary = Vec::new();
    for (key, value) in &s.vary.0 {
        if vary.iter().any(|v: &Vary| v.key == *key) {
            return Err(err(format!("{}: given twice", vary_key(key))));
        }
        vary.push(parse_vary(key, value, base)?);
    }
    let names: Vec<String> = vary.iter().map(|v| vary_key(&v.key)).collect();
    let counts: Vec<(&str, usize)> = names
        .iter()
        .zip(&vary)
        .map(|(n, v)| (n.as_str(), v.values.len()))
        .collect();
    rotordyn_io::validate::grid_size("study.vary", &counts)?;
    Ok(Study {
        analysis,
        options: s.options.0,
        option_args,
        vary,
    })
}

fn number(key: &str, v: &Value) -> Result<f64, ConfigError> {
    let x = match v {
        Value::Integer(i) => *i as f64,
        Value::Float(x) => *x,
        other => {
            return Err(err(format!(
                "{key}: must be a number, got {} `{other}`",
                other.type_str()
            )))
        }
    };
    if !x.is_finite() {
        return Err(err(format!("{key}: must be a finite number, got {x}")));
    }
    Ok(x)
}

/// The values of a range `{ from, to, points }` of `study.vary` (`name`): `points` evenly
/// spaced from `from` to `to`, 1 … [`MAX_LIST`] of them.
fn range_values(name: &str, t: &toml::Table) -> Result<Vec<f64>, ConfigError> {
    for k in t.keys() {
        if !["from", "to", "points"].contains(&k.as_str()) {
            return Err(err(format!(
                "{name}.{k}: unknown key; a range is {{ from, to, points }}"
            )));
        }
    }
    let field = |k: &str| {
        t.get(k).ok_or_else(|| {
            err(format!(
                "{name}.{k}: missing; a range is {{ from, to, points }}"
            ))
        })
    };
    let from = number(&format!("{name}.from"), field("from")?)?;
    let to = number(&format!("{name}.to"), field("to")?)?;
    let points = match field("points")? {
        Value::Integer(n) if *n >= 1 && *n as u64 <= MAX_LIST as u64 => *n as usize,
        Value::Integer(n) => {
            return Err(err(format!(
                "{name}.points: must be between 1 and {MAX_LIST}, got {n}"
            )))
        }
        other => {
            return Err(err(format!(
                "{name}.points: must be an integer, got {} `{other}`",
                other.type_str()
            )))
        }
    };
    if points == 1 && from != to {
        return Err(err(format!(
            "{name}.points: 1 point needs from = to, got from = {from}, to = {to}"
        )));
    }
    Ok((0..points)
        .map(|i| {
            if points == 1 {
                from
            } else {
                from + (to - from) * i as f64 / (points - 1) as f64
            }
        })
        .collect())
}

/// One `[study.vary]` entry: the key (a numeric configuration key, or an element of an array
/// key) and its values (a list of at most [`MAX_LIST`], or a range), checked.
fn parse_vary(key: &str, value: &Value, base: &toml::Table) -> Result<Vary, ConfigError> {
    let name = vary_key(key);
    // `path[i]`: one element of an array key
    let (path, element) = match key.strip_suffix(']').and_then(|k| k.split_once('[')) {
        Some((p, i)) => {
            let i: usize = i
                .trim()
                .parse()
                .map_err(|_| err(format!("{name}: `[{i}]` is not an element index (0, 1, …)")))?;
            (p.trim().to_string(), Some(i))
        }
        None => (key.trim().to_string(), None),
    };
    let rule = RULES.iter().find(|r| r.key == path).ok_or_else(|| {
        err(format!(
            "{name}: not a numeric key of the configuration (the keys are listed in the \
             README's Configuration table and in `rotordyn init`)"
        ))
    })?;
    let current = get(base, &path);
    match (element, current) {
        (Some(i), Some(Value::Array(a))) if i >= a.len() => {
            return Err(err(format!(
                "{name}: `{path}` has {} elements, no element {i}",
                a.len()
            )))
        }
        (Some(_), Some(Value::Array(_))) => {}
        (Some(_), _) => {
            return Err(err(format!(
                "{name}: `{path}` is not an array in the configuration; vary it without an index"
            )))
        }
        (None, Some(Value::Array(_))) => {
            return Err(err(format!(
                "{name}: `{path}` is an array; vary one element, e.g. `{path}[1]`"
            )))
        }
        _ => {}
    }
    let integer = matches!(rule.kind, Kind::Int(..));
    let values: Vec<f64> = match value {
        Value::Array(items) => {
            if items.is_empty() {
                return Err(err(format!("{name}: the list of values is empty")));
            }
            rotordyn_io::validate::list_len(&name, items.len())?;
            items
                .iter()
                .enumerate()
                .map(|(i, v)| number(&format!("{name}[{i}]"), v))
                .collect::<Result<_, _>>()?
        }
        Value::Table(t) => range_values(&name, t)?,
        other => {
            return Err(err(format!(
                "{name}: must be a list of numbers or {{ from, to, points }}, got {} `{other}`",
                other.type_str()
            )))
        }
    };
    if integer {
        if let Some(v) = values.iter().find(|v| v.fract() != 0.0) {
            return Err(err(format!("{name}: `{path}` is an integer key, got {v}")));
        }
    }
    let mut seen = values.clone();
    seen.sort_by(f64::total_cmp);
    if seen.windows(2).any(|w| w[0] == w[1]) {
        return Err(err(format!("{name}: a value is given twice")));
    }
    Ok(Vary {
        key: key.to_string(),
        path,
        element,
        values,
        integer,
    })
}

/// The value at a dotted key path of a table.
pub fn get<'a>(t: &'a toml::Table, path: &str) -> Option<&'a Value> {
    let mut parts = path.split('.');
    let mut v = t.get(parts.next()?)?;
    for p in parts {
        v = v.as_table()?.get(p)?;
    }
    Some(v)
}

/// The `--set` argument that gives `vary` the value `x` at a study point: the key, or for an
/// element the whole array of `base` with that element replaced.
pub fn set_arg(vary: &Vary, x: f64, base: &toml::Table) -> String {
    match vary.element {
        None => format!("{}={}", vary.path, toml_number(x, vary.integer)),
        Some(i) => {
            let items = match get(base, &vary.path) {
                Some(Value::Array(a)) => a.clone(),
                _ => Vec::new(),
            };
            let shown: Vec<String> = items
                .iter()
                .enumerate()
                .map(|(j, v)| {
                    if j == i {
                        toml_number(x, vary.integer)
                    } else {
                        v.to_string()
                    }
                })
                .collect();
            format!("{}=[{}]", vary.path, shown.join(", "))
        }
    }
}

/// A number in TOML syntax that reads back to the same f64.
fn toml_number(x: f64, integer: bool) -> String {
    if integer {
        format!("{}", x as i64)
    } else {
        // `{:?}` is the shortest text that round-trips, with a `.0` or an exponent: TOML floats
        format!("{x:?}")
    }
}

/// The analysis's command-line arguments from `[study.options]`, checked against the
/// command's own definition (names, flags, values) by clap itself.
fn option_args(
    analysis: Analysis,
    options: &[(String, Value)],
    app: &App,
) -> Result<Vec<String>, ConfigError> {
    let cmd = (app.definition)();
    let sub = cmd
        .find_subcommand(analysis.as_str())
        .expect("every analysis is a subcommand");
    let mut args = Vec::new();
    for (name, value) in options {
        let key = format!("study.options.{name}");
        let flag = name.replace('_', "-");
        if let Some((_, why)) = RESERVED.iter().find(|(r, _)| *r == flag) {
            return Err(err(format!(
                "{key}: not an option of a study point ({why})"
            )));
        }
        let Some(arg) = sub
            .get_arguments()
            .find(|a| a.get_long() == Some(flag.as_str()))
        else {
            let known: Vec<String> = sub
                .get_arguments()
                .filter_map(|a| a.get_long())
                .map(|l| l.replace('-', "_"))
                .collect();
            return Err(err(format!(
                "{key}: not an option of `rotordyn {}` (its options: {})",
                analysis.as_str(),
                if known.is_empty() {
                    "none".to_string()
                } else {
                    known.join(", ")
                }
            )));
        };
        let scalar = |v: &Value| -> Result<String, ConfigError> {
            match v {
                Value::String(s) => Ok(s.clone()),
                Value::Integer(i) => Ok(i.to_string()),
                Value::Float(x) if x.is_finite() => Ok(format!("{x}")),
                Value::Boolean(b) => Ok(b.to_string()),
                other => Err(err(format!(
                    "{key}: must be a string, a number, a boolean or a list of them, got {} `{other}`",
                    other.type_str()
                ))),
            }
        };
        if !arg.get_action().takes_values() {
            match value {
                Value::Boolean(true) => args.push(format!("--{flag}")),
                Value::Boolean(false) => {}
                other => {
                    return Err(err(format!(
                        "{key}: a flag, must be true or false, got {} `{other}`",
                        other.type_str()
                    )))
                }
            }
            continue;
        }
        let text = match value {
            Value::Array(items) => {
                if items.is_empty() {
                    return Err(err(format!("{key}: the list is empty")));
                }
                rotordyn_io::validate::list_len(&key, items.len())?;
                items
                    .iter()
                    .map(scalar)
                    .collect::<Result<Vec<_>, _>>()?
                    .join(",")
            }
            v => scalar(v)?,
        };
        args.push(format!("--{flag}={text}"));
    }
    // clap checks the values and the relations it knows (required options, conflicts)
    let mut argv = vec!["rotordyn".to_string(), analysis.as_str().to_string()];
    argv.extend(args.iter().cloned());
    if let Err(e) = (app.parse)(&argv) {
        let msg = e.to_string();
        let first = clap_message(&msg);
        let named = options
            .iter()
            .find(|(n, _)| msg.contains(&format!("--{}", n.replace('_', "-"))))
            .map_or("study.options".to_string(), |(n, _)| {
                format!("study.options.{n}")
            });
        return Err(err(format!("{named}: {first}")));
    }
    Ok(args)
}

/// A clap error on one line, without its usage and help hints.
pub fn clap_message(msg: &str) -> String {
    msg.lines()
        .map(|l| l.trim().trim_start_matches("error:").trim())
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base() -> toml::Table {
        rotordyn_io::config::load(None, &[]).unwrap().table
    }

    #[test]
    fn grid_is_row_major_in_file_order() {
        let s = parse(
            "[study]\nanalysis = \"modes\"\n[study.vary]\n\"rotor.disk_mass_kg\" = [10, 11]\n\
             \"excitation.spin_bar\" = { from = 0.1, to = 0.3, points = 3 }\n",
            &base(),
            &crate::cli::Cli::app(),
        )
        .unwrap();
        assert_eq!(s.len(), 6);
        assert_eq!(s.vary[0].key, "rotor.disk_mass_kg");
        let all: Vec<Vec<f64>> = (0..6).map(|i| s.values(i)).collect();
        assert_eq!(all[0], vec![10.0, 0.1]);
        assert_eq!(all[1], vec![10.0, 0.2]);
        assert_eq!(all[2], vec![10.0, 0.1 + (0.3 - 0.1) * 2.0 / 2.0]);
        assert_eq!(all[3], vec![11.0, 0.1]);
        assert_eq!(all[5][0], 11.0);
    }

    #[test]
    fn element_of_an_array_key_sets_the_whole_array() {
        let b = base();
        let s = parse(
            "[study]\nanalysis = \"modes\"\n[study.vary]\n\
             \"excitation.support_acceleration_m_s2[1]\" = [2.5]\n",
            &b,
            &crate::cli::Cli::app(),
        )
        .unwrap();
        let set = set_arg(&s.vary[0], 2.5, &b);
        assert_eq!(
            set,
            "excitation.support_acceleration_m_s2=[0.0, 2.5, 0.0, 10.0, 5.0]"
        );
    }
}
