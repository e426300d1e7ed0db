//! Python bindings of rotordyn: the module `rotordyn._rotordyn`, re-exported by the Python
//! package `rotordyn` (`python/rotordyn/__init__.py`).
//!
//! A thin layer over the engine (`rotordyn`: its requests validate every keyword argument,
//! named by the same field names as the CLI's flags) and over `rotordyn-io`, which the
//! command-line tool uses too: the same configuration loading (embedded default, a TOML file
//! laid over it, `--set` overrides), the same validation, the same plans of the analyses and the
//! same tables and JSON summaries as the CSV and JSON files, so that
//! `pandas.DataFrame(system.sweep(...))` is `sweep.csv`. The GIL is released around every
//! computation ([`Python::detach`]); an observer takes it back briefly after every point to let
//! Ctrl-C stop the call (`Interrupt`).

use numpy::PyArray1;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use rotordyn::analysis::observe::{Flow, Observer, Progress};
use rotordyn::analysis::sweep::Start;
use rotordyn::analysis::sweep::{run_sweep_pulsed, PointDone, SweepOptions, SweepPoint};
use rotordyn::request::frc::FrcRequest;
use rotordyn::request::limits::{self, FieldBound, FieldError};
use rotordyn::request::orbit::OrbitRequest;
use rotordyn::request::sweep::{Directions, SweepRequest};
use rotordyn_io::artefacts::{
    frc as frc_files, orbit as orbit_files, sweep as sweep_files, torus as torus_files,
};
use rotordyn_io::context::{self, Context};
use rotordyn_io::error;
use rotordyn_io::plan::{self, threads_or_all};
use rotordyn_io::table::{Table, Values};
use rotordyn_io::validate;
use rotordyn_io::wording;
use std::cell::{Cell, RefCell};
use std::ffi::CString;
use std::path::PathBuf;
use std::time::{Duration, Instant};

create_exception!(
    rotordyn,
    ConfigError,
    PyValueError,
    "A configuration error: an unknown or ill-typed key, a value out of range, an inconsistent \
     combination, or a bad keyword argument. The message names the key (e.g. \
     `bearing.ball_count`) or the argument (e.g. `omega_from`)."
);
create_exception!(
    rotordyn,
    RotordynError,
    PyRuntimeError,
    "A failure of a computation on a valid configuration (e.g. a continuation that leaves part \
     of the range uncovered without allow_partial=True, or an orbit that cannot be recorded)."
);

/// An error as a Python exception: a [`error::ConfigError`] anywhere in the chain is the
/// user's ([`ConfigError`]), anything else a [`RotordynError`]. Every message names a keyword
/// argument by its own name (the request's field, [`keyword`]).
fn to_py_err(e: anyhow::Error) -> PyErr {
    let message = format!("{e:#}");
    if e.downcast_ref::<error::ConfigError>().is_some() {
        ConfigError::new_err(message)
    } else {
        RotordynError::new_err(message)
    }
}

/// How the bindings name a request's field: by the keyword argument, the field's own name.
fn keyword(field: &str) -> String {
    field.to_string()
}

fn config_err(message: impl Into<String>) -> PyErr {
    ConfigError::new_err(message.into())
}

/// Checks a keyword argument with one of the CLI's value parsers (the same ranges as the flag).
fn checked<T>(
    name: &str,
    value: impl std::fmt::Display,
    parse: fn(&str) -> Result<T, String>,
) -> PyResult<T> {
    parse(&value.to_string()).map_err(|e| config_err(format!("{name}: {e}")))
}

/// Deepest nesting of lists and dicts accepted in an override value (the configuration's
/// deepest key, `excitation.support_acceleration_m_s2`, is one list; 32 leaves room for any
/// table a key path may take). A list that contains itself ends here too.
const MAX_OVERRIDE_DEPTH: usize = 32;

/// Most elements of one list (or entries of one dict) accepted in an override value: the
/// tool's largest lists, `sweep.points` and `--points`, have at most 100,000 elements.
const MAX_OVERRIDE_LEN: usize = 100_000;

/// A Python value as a TOML value (for `overrides`): bool, int, float, str, list/tuple, dict,
/// and NumPy scalars and arrays (through `tolist()`). Nesting is bounded by
/// [`MAX_OVERRIDE_DEPTH`] (so a self-referential list is an error, not a stack overflow) and
/// each list and dict by [`MAX_OVERRIDE_LEN`]; errors name `key`.
fn to_toml(key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    to_toml_at(key, v, 0)
}

/// [`to_toml`] of a value nested `depth` lists or dicts deep.
fn to_toml_at(key: &str, v: &Bound<'_, PyAny>, depth: usize) -> PyResult<toml::Value> {
    // bool first: a Python bool is also an int
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if v.is_instance_of::<PyInt>() {
        let i: i64 = v
            .extract()
            .map_err(|_| config_err(format!("{key}: the integer {v} does not fit in 64 bits")))?;
        return Ok(toml::Value::Integer(i));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(toml::Value::String(s.extract::<String>()?));
    }
    let nested = v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>();
    if nested || v.is_instance_of::<PyDict>() {
        if depth >= MAX_OVERRIDE_DEPTH {
            return Err(config_err(format!(
                "{key}: lists and dicts nested more than {MAX_OVERRIDE_DEPTH} deep (or one \
                 that contains itself)"
            )));
        }
        let len = v.len()?;
        if len > MAX_OVERRIDE_LEN {
            return Err(config_err(format!(
                "{key}: a list or dict of {len} elements; at most {MAX_OVERRIDE_LEN}"
            )));
        }
    }
    if nested {
        let items: Vec<Bound<'_, PyAny>> = v.try_iter()?.collect::<PyResult<_>>()?;
        return Ok(toml::Value::Array(
            items
                .iter()
                .map(|x| to_toml_at(key, x, depth + 1))
                .collect::<PyResult<_>>()?,
        ));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, x) in d.iter() {
            let k: String = k
                .extract()
                .map_err(|_| config_err(format!("{key}: table keys must be strings")))?;
            t.insert(k, to_toml_at(key, &x, depth + 1)?);
        }
        return Ok(toml::Value::Table(t));
    }
    // NumPy arrays and scalars: as the Python values they stand for (an array's size is
    // checked before `tolist()` builds it)
    if v.hasattr("tolist")? {
        if let Some(size) = v
            .getattr("size")
            .ok()
            .and_then(|s| s.extract::<usize>().ok())
        {
            if size > MAX_OVERRIDE_LEN {
                return Err(config_err(format!(
                    "{key}: an array of {size} elements; at most {MAX_OVERRIDE_LEN}"
                )));
            }
        }
        let plain = v.call_method0("tolist")?;
        if !plain.is(v) && !plain.hasattr("tolist")? {
            return to_toml_at(key, &plain, depth);
        }
    }
    // other integers (objects with __index__), then other numbers
    if let Ok(i) = v.extract::<i64>() {
        return Ok(toml::Value::Integer(i));
    }
    if let Ok(x) = v.extract::<f64>() {
        return Ok(toml::Value::Float(x));
    }
    Err(config_err(format!(
        "{key}: cannot take a value of type {} (use bool, int, float, str, or a list of them)",
        v.get_type().name()?
    )))
}

/// A JSON value as Python objects (dict, list, float/int, str, bool, None).
fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value as J;
    Ok(match v {
        J::Null => py.None().into_bound(py),
        J::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        J::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        J::String(s) => PyString::new(py, s).into_any(),
        J::Array(a) => {
            let list = PyList::empty(py);
            for x in a {
                list.append(json_to_py(py, x)?)?;
            }
            list.into_any()
        }
        J::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A table as a `rotordyn.Result`: a dict of NumPy arrays keyed by the CSV column names
/// (numbers float64 or int64, a missing number NaN; flags bool; optional flags and text object
/// arrays, a missing flag None), with the summary as `.meta` and `["meta"]` (without its
/// `files`: nothing was written).
fn result_dict<'py>(
    py: Python<'py>,
    table: &Table,
    mut meta: serde_json::Value,
) -> PyResult<Bound<'py, PyAny>> {
    let d = PyDict::new(py);
    for c in table.columns() {
        let array = match &c.values {
            Values::Float(v) => {
                let x: Vec<f64> = v.iter().map(|x| x.unwrap_or(f64::NAN)).collect();
                PyArray1::from_vec(py, x).into_any()
            }
            Values::Int(v) => PyArray1::from_slice(py, v).into_any(),
            Values::Bool(v) => PyArray1::from_slice(py, v).into_any(),
            Values::OptBool(v) => {
                let x: Vec<Py<PyAny>> = v
                    .iter()
                    .map(|b| match b {
                        Some(b) => PyBool::new(py, *b).to_owned().into_any().unbind(),
                        None => py.None(),
                    })
                    .collect();
                PyArray1::from_vec(py, x).into_any()
            }
            Values::Text(v) => {
                let x: Vec<Py<PyAny>> = v
                    .iter()
                    .map(|s| PyString::new(py, s).into_any().unbind())
                    .collect();
                PyArray1::from_vec(py, x).into_any()
            }
        };
        d.set_item(&c.name, array)?;
    }
    if let Some(m) = meta.as_object_mut() {
        m.remove("files");
    }
    let result = py
        .import("rotordyn._result")?
        .getattr("Result")?
        .call1((d, json_to_py(py, &meta)?))?;
    Ok(result)
}

/// An observer that lets Ctrl-C through a long computation: after every item (a sweep point,
/// an FRC point, a torus point or its stability, a recomputed steady state) it briefly takes
/// the GIL and runs Python's signal handlers; when one raises (`KeyboardInterrupt` for SIGINT)
/// it stops the loop and keeps the exception, which [`Interrupt::check`] raises when the call
/// returns. As a [`Pulse`] (between the integration steps of one long item, an orbit's record)
/// it does the same at most every [`PULSE_INTERVAL`]. The calls come on the thread that called
/// into the bindings, Python's main thread for Ctrl-C (signal handlers run only there).
struct Interrupt {
    raised: RefCell<Option<PyErr>>,
    last: Cell<Instant>,
}

/// Shortest time between two checks of Python's signals from a pulse (a GIL round trip costs
/// microseconds; an integration step a few).
const PULSE_INTERVAL: Duration = Duration::from_millis(20);

impl Default for Interrupt {
    fn default() -> Self {
        Interrupt {
            raised: RefCell::new(None),
            last: Cell::new(Instant::now()),
        }
    }
}

impl Interrupt {
    /// Runs Python's signal handlers (once one has raised, no more): whether to go on.
    fn poll(&self) -> Flow {
        if self.raised.borrow().is_none() {
            self.last.set(Instant::now());
            if let Err(e) = Python::attach(|py| py.check_signals()) {
                *self.raised.borrow_mut() = Some(e);
            }
        }
        if self.raised.borrow().is_some() {
            Flow::Stop
        } else {
            Flow::Continue
        }
    }

    /// [`Interrupt::poll`] when [`PULSE_INTERVAL`] has passed since the last check.
    fn beat(&self) -> Flow {
        if self.raised.borrow().is_some() {
            Flow::Stop
        } else if self.last.get().elapsed() >= PULSE_INTERVAL {
            self.poll()
        } else {
            Flow::Continue
        }
    }

    /// Whether a signal handler has raised.
    fn raised(&self) -> bool {
        self.raised.borrow().is_some()
    }

    /// The exception that stopped the call, else `result`.
    fn check<T>(self, result: PyResult<T>) -> PyResult<T> {
        match self.raised.into_inner() {
            Some(e) => Err(e),
            None => result,
        }
    }
}

impl<T: ?Sized> Observer<T> for Interrupt {
    fn item(&mut self, _: &T, _: Progress<'_>) -> Flow {
        self.poll()
    }
}

/// After a computation, before its result is built: a signal that came after the last check
/// (e.g. during the last integration step) raises here, as `KeyboardInterrupt`, rather than in
/// the middle of building the result.
fn finished(py: Python<'_>) -> PyResult<()> {
    py.check_signals()
}

/// The `threads` keyword argument, checked as `--threads` is.
fn threads_arg(threads: Option<i64>) -> PyResult<Option<usize>> {
    threads
        .map(|v| checked("threads", v, validate::ucount::<1, 1024>))
        .transpose()
}

/// A request's error as a Python `ConfigError`, each field by its keyword (the same name).
fn request_err(e: &FieldError) -> PyErr {
    config_err(e.render(keyword))
}

/// A count keyword argument as `usize`; a negative one fails as the request's bound of `field`
/// in `table` says.
fn count(table: &[FieldBound], field: &'static str, v: i64) -> PyResult<usize> {
    if v < 0 {
        limits::bound(table, field)
            .check_int(v)
            .map_err(|e| request_err(&e))?;
    }
    usize::try_from(v).map_err(|_| config_err(format!("{field}: too large, got {v}")))
}

/// The sweep's keyword arguments as the engine's request, validated.
fn sweep_request(
    omega_bars: Option<Vec<f64>>,
    omega_from: Option<f64>,
    omega_to: Option<f64>,
    points: Option<i64>,
    direction: &str,
    start: &str,
) -> PyResult<SweepRequest> {
    let req = SweepRequest {
        omega_from,
        omega_to,
        points,
        omega_bars,
        direction: Some(match direction {
            "up" => Directions::Up,
            "down" => Directions::Down,
            "both" => Directions::Both,
            other => {
                return Err(config_err(format!(
                    "direction: `{other}` is not one of up, down, both"
                )))
            }
        }),
        start: Some(match start {
            "continue" => Start::Continue,
            "rest" => Start::Rest,
            other => {
                return Err(config_err(format!(
                    "start: `{other}` is not one of continue, rest"
                )))
            }
        }),
    };
    req.validate().map_err(|e| request_err(&e))?;
    Ok(req)
}

/// The sweep of `plan` as the CLI runs it (without checkpoint), up and down at once with two
/// threads or more, stopped by Ctrl-C through `interrupt`: the points in canonical order (up,
/// then down) and the wall time (s).
fn sweep_points(
    ctx: &Context,
    plan: &SweepOptions,
    threads: usize,
    interrupt: &mut Interrupt,
) -> anyhow::Result<(Vec<SweepPoint>, f64)> {
    let clock = Instant::now();
    let study = SweepOptions {
        parallel: threads >= 2,
        ..plan.clone()
    };
    // the signals are checked after every point and, while points compute, every 20 ms
    let interrupt: &Interrupt = interrupt;
    let mut observer = |_: &PointDone, _: Progress<'_>| interrupt.poll();
    let mut pulse = || interrupt.beat();
    let mut points = run_sweep_pulsed(&ctx.system, &study, &mut observer, &mut pulse)
        .map_err(|e| error::ConfigError(e.to_string()))?
        .points;
    points.sort_by_key(|p| (p.direction, p.index));
    Ok((points, clock.elapsed().as_secs_f64()))
}

/// A rotor on two preloaded angular-contact ball bearings, as configured.
///
/// `System(config=None, overrides=None)`: `config` is a TOML file path laid over the embedded
/// default (the seed paper's case; `None`: the default alone), `overrides` a dict
/// `{"preload.force_n": 200, "bearing.model": "linear", ...}` applied after it with the
/// semantics of `rotordyn --set key=value` (values of any TOML type: bool, int, float, str,
/// lists). The whole configuration is validated and the system assembled at construction;
/// errors raise `ConfigError` naming the key. Regime warnings (legal cases at the edge of the
/// model) are issued as `UserWarning`.
///
/// Units are SI; peak-to-peak values are in units of z0 (the preload's axial approach; 1 µm for
/// linear bearings), frequencies as ω̄ = ω/ω₁ (ω₁ the lowest undamped natural frequency at rest).
/// Coordinates are `xA, yA, xB, yB, zA`: the journal centres at bearings A and B and the axial
/// displacement.
#[pyclass(module = "rotordyn", frozen)]
struct System {
    ctx: Context,
}

#[pymethods]
impl System {
    #[new]
    #[pyo3(signature = (config=None, overrides=None))]
    fn new(
        py: Python<'_>,
        config: Option<PathBuf>,
        overrides: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let mut set = Vec::new();
        if let Some(o) = overrides {
            let d = o.cast::<PyDict>().map_err(|_| {
                config_err(format!(
                    "overrides: must be a dict {{\"key.path\": value}}, got {}",
                    o.get_type().name().map_or("?".into(), |n| n.to_string())
                ))
            })?;
            for (k, v) in d.iter() {
                let key: String = k
                    .extract()
                    .map_err(|_| config_err(format!("overrides: keys must be strings, got {k}")))?;
                if key.contains('=') {
                    return Err(config_err(format!("overrides: `{key}` is not a key path")));
                }
                set.push(format!("{key}={}", to_toml(&key, &v)?));
            }
        }
        let ctx = py
            .detach(|| context::setup(config.as_deref(), &set, true))
            .map_err(to_py_err)?;
        let system = System { ctx };
        for w in context::regime_warnings(&system.ctx.system) {
            let message = CString::new(w).unwrap_or_default();
            PyErr::warn(py, &py.get_type::<PyUserWarning>(), &message, 1)?;
        }
        Ok(system)
    }

    /// The derived quantities, as `rotordyn check --format json`: geometry (dm, A0, Pd, free
    /// contact angle, Kn), the preload state (`preload.force_n`, `axial_approach_m`,
    /// `contact_angle_deg`, `ball_load_n`, `max_contact_pressure_pa`), M, G₁, the linearised
    /// stiffness `stiffness_n_per_m` (5×5, N/m), `omega1_rad_s`, `inputs` (the merged
    /// configuration) and `modes`. Returns a dict.
    fn check<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = &self.ctx.system;
        let v = py
            .detach(|| {
                rotordyn::analysis::modes::modal_analysis(s, s.spin(), None).map(|modes| {
                    rotordyn_io::summary::summary_json(
                        s,
                        &modes,
                        &self.ctx.loaded.source,
                        &self.ctx.loaded.table,
                    )
                })
            })
            .map_err(|e| RotordynError::new_err(e.to_string()))?;
        json_to_py(py, &v)
    }

    /// The natural frequencies at the configured spin, as `rotordyn modes --format json` (the
    /// same object as `check()`): `modes` is a list sorted by frequency of dicts with `index`,
    /// `omega_rad_s`, `freq_hz`, `omega_bar`, `damping_ratio`, `shape` (axial / cylindrical /
    /// conical), `whirl` (forward / backward / none), ….
    fn modes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.check(py)
    }

    /// The frequency response by time integration (`rotordyn sweep`): at each ω̄ the steady
    /// response, up and/or down in ω̄.
    ///
    /// Either `omega_bars` (a list of ω̄) or a grid `omega_from`…`omega_to` with `points` per
    /// direction (each defaulting to the configuration's `sweep.omega_bar_from`, `omega_bar_to`,
    /// `points`); `direction` "up", "down" or "both"; `start` "continue" (from the previous
    /// point's state) or "rest"; `threads` ≥ 2 runs the up and down sweeps at once (default: all
    /// cores).
    ///
    /// Returns a dict of NumPy arrays keyed by the columns of `sweep.csv` (`direction`, `index`,
    /// `omega_bar`, `omega_rad_s`, `p2p_xA` … `p2p_zA` in z0, `steady`, `outcome`, …, `message`;
    /// a failed point's p2p is NaN), up sweep then down, with the summary of `sweep.json` under
    /// `"meta"`.
    #[pyo3(signature = (omega_bars=None, omega_from=None, omega_to=None, points=None, direction="both", start="continue", threads=None))]
    #[allow(clippy::too_many_arguments)]
    fn sweep<'py>(
        &self,
        py: Python<'py>,
        omega_bars: Option<Vec<f64>>,
        omega_from: Option<f64>,
        omega_to: Option<f64>,
        points: Option<i64>,
        direction: &str,
        start: &str,
        threads: Option<i64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let req = sweep_request(omega_bars, omega_from, omega_to, points, direction, start)?;
        let threads = threads_or_all(threads_arg(threads)?);
        let ctx = &self.ctx;
        let mut interrupt = Interrupt::default();
        let done = py.detach(|| -> anyhow::Result<_> {
            let plan = plan::sweep(ctx, &req, &keyword)?;
            let s = &ctx.system;
            let (points, wall) = sweep_points(ctx, &plan, threads, &mut interrupt)?;
            let modes = rotordyn::analysis::modes::modal_analysis(s, s.spin(), None)?;
            let info = sweep_files::RunInfo {
                wall_s: wall,
                threads,
                complete: true,
                resumed: false,
            };
            let meta = sweep_files::meta(s, &plan, &points, &modes, &info, &[]);
            Ok((
                sweep_files::table(&points, s.omega1(), s.reference_length_m()),
                meta,
            ))
        });
        let (table, meta) = interrupt.check(done.map_err(to_py_err))?;
        finished(py)?;
        result_dict(py, &table, meta)
    }

    /// The resonances of a sweep (`rotordyn resonances`): the sweep of `sweep()` with the same
    /// arguments, then every candidate peak named by the tone that grows there (ω̄ₖ, ω̄ₖ/n,
    /// n·ω̄ₖ or a combination with Ω̄) with its evidence, soft/hard character and the loops of
    /// its orbit.
    ///
    /// Returns the object of `rotordyn resonances --format json` as a dict: `resonances` and
    /// `unexplained` (lists of dicts with `omega_bar`, `label`, `kind`, `mode`, `n`, `shape`,
    /// `whirl`, `character`, `loops`, the evidence, `note`, …) and `candidates` (the number of
    /// candidate peaks examined).
    #[pyo3(signature = (omega_bars=None, omega_from=None, omega_to=None, points=None, direction="both", start="continue", threads=None))]
    #[allow(clippy::too_many_arguments)]
    fn resonances<'py>(
        &self,
        py: Python<'py>,
        omega_bars: Option<Vec<f64>>,
        omega_from: Option<f64>,
        omega_to: Option<f64>,
        points: Option<i64>,
        direction: &str,
        start: &str,
        threads: Option<i64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let req = sweep_request(omega_bars, omega_from, omega_to, points, direction, start)?;
        let threads = threads_arg(threads)?;
        let threads = threads_or_all(threads);
        let ctx = &self.ctx;
        let mut interrupt = Interrupt::default();
        let done = py.detach(|| -> anyhow::Result<_> {
            let plan = plan::sweep(ctx, &req, &keyword)?;
            let s = &ctx.system;
            let (points, _) = sweep_points(ctx, &plan, threads, &mut interrupt)?;
            if interrupt.raised() {
                return Ok(serde_json::Value::Null);
            }
            let modes = rotordyn::analysis::modes::modal_analysis(s, s.spin(), None)?;
            let opts = plan::resonance_study(threads, plan.steady);
            let st = rotordyn::analysis::resonance::study(
                s,
                &points,
                &modes.modes,
                &opts,
                &mut interrupt,
            )
            .map_err(|e| error::ConfigError(e.to_string()))?;
            Ok(rotordyn_io::artefacts::resonances::study_json(
                &st,
                s.reference_length_m(),
            ))
        });
        let v = interrupt.check(done.map_err(to_py_err))?;
        finished(py)?;
        json_to_py(py, &v)
    }

    /// Frequency-response curves by harmonic balance and continuation (`rotordyn frc`), with
    /// stability, the keyword arguments standing for the CLI's options.
    ///
    /// `method="hbm"` (periodic): `sweep` "frequency" (support vibration only, in ω̄ at the
    /// configured spin) or "spin" (unbalance only, in Ω̄), or `lock_ratio` "p/q" (both, ω = r·Ω);
    /// `harmonics` H, `oversampling`, `stability` (False: skip), `stability_method`
    /// "monodromy"/"hill", `stability_stride`, `harmonic_tolerance` with `max_harmonics` (raise H
    /// by 4 until the share of the highest harmonics is below it), `max_points`, `max_branches`,
    /// `allow_partial` (False: a range left partly uncovered raises `RotordynError`).
    ///
    /// `method="qp"` (the joint excitation as a 2-torus): `omega_bars` (solve exactly there) or
    /// the range, `truncation` "box" (`spin_harmonics`, `support_harmonics`) or "diamond"
    /// (`diamond_order`), `oversampling` (≥ 3; the CLI's default 4), `stability`,
    /// `stability_stride`, `time_checks`.
    ///
    /// `omega_from`/`omega_to` default to the configuration's `sweep.omega_bar_from`/`to`.
    /// Returns a dict of NumPy arrays keyed by the columns of `frc.csv` of that method, with
    /// the summary of `frc.json` under `"meta"`.
    #[pyo3(signature = (method="hbm", sweep="frequency", omega_from=None, omega_to=None, harmonics=15, *, lock_ratio=None, oversampling=4, stability=true, stability_method="monodromy", stability_stride=1, harmonic_tolerance=None, max_harmonics=31, max_points=20_000, max_branches=8, allow_partial=false, omega_bars=None, truncation="box", spin_harmonics=2, support_harmonics=8, diamond_order=8, time_checks=4))]
    #[allow(clippy::too_many_arguments)]
    fn frc<'py>(
        &self,
        py: Python<'py>,
        method: &str,
        sweep: &str,
        omega_from: Option<f64>,
        omega_to: Option<f64>,
        harmonics: i64,
        lock_ratio: Option<String>,
        oversampling: i64,
        stability: bool,
        stability_method: &str,
        stability_stride: i64,
        harmonic_tolerance: Option<f64>,
        max_harmonics: i64,
        max_points: i64,
        max_branches: i64,
        allow_partial: bool,
        omega_bars: Option<Vec<f64>>,
        truncation: &str,
        spin_harmonics: i64,
        support_harmonics: i64,
        diamond_order: i64,
        time_checks: i64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let b = rotordyn::request::frc::BOUNDS;
        let req = FrcRequest {
            method: method.to_string(),
            sweep: sweep.to_string(),
            lock_ratio,
            omega_from,
            omega_to,
            harmonics: count(b, "harmonics", harmonics)?,
            oversampling: count(b, "oversampling", oversampling)?,
            stability,
            stability_method: stability_method.to_string(),
            stability_stride: count(b, "stability_stride", stability_stride)?,
            harmonic_tolerance,
            max_harmonics: count(b, "max_harmonics", max_harmonics)?,
            max_points: count(b, "max_points", max_points)?,
            max_branches: count(b, "max_branches", max_branches)?,
            allow_partial,
            omega_bars,
            truncation: truncation.to_string(),
            spin_harmonics: count(b, "spin_harmonics", spin_harmonics)?,
            support_harmonics: count(b, "support_harmonics", support_harmonics)?,
            diamond_order: count(b, "diamond_order", diamond_order)?,
            time_checks: count(b, "time_checks", time_checks)?,
        };
        req.validate().map_err(|e| request_err(&e))?;
        let ctx = &self.ctx;
        let mut interrupt = Interrupt::default();
        let done = if req.is_qp() {
            py.detach(|| frc_torus(ctx, &req, &mut interrupt))
        } else {
            py.detach(|| frc_hbm(ctx, &req, &mut interrupt))
        };
        let (table, meta) = interrupt.check(done.map_err(to_py_err))?;
        finished(py)?;
        result_dict(py, &table, meta)
    }

    /// A steady time history at ω̄ = `omega_bar` (`rotordyn orbit`): from rest, or approached
    /// by a short up-sweep of `approach_steps` points from ω̄ = `approach_from` (to pick a
    /// branch); `samples` samples over eight steady windows; `plot_periods` periods 2π/ω of the
    /// support vibration for the loop count of the summary's plot.
    ///
    /// Returns a dict of NumPy arrays keyed by the columns of `orbit_X.csv`: `t_s` (s), `tau`
    /// (ω₁t), `xA`, `yA`, `xB`, `yB`, `zA` (z0), with the summary of `orbit --format json`
    /// (outcome, method, stability, p2p, loops per period, labelled spectral lines) under
    /// `"meta"`.
    #[pyo3(signature = (omega_bar, approach_from=None, approach_steps=10, samples=65536, plot_periods=4))]
    fn orbit<'py>(
        &self,
        py: Python<'py>,
        omega_bar: f64,
        approach_from: Option<f64>,
        approach_steps: i64,
        samples: i64,
        plot_periods: i64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let b = rotordyn::request::orbit::BOUNDS;
        let req = OrbitRequest {
            omega_bar,
            approach_from,
            approach_steps: count(b, "approach_steps", approach_steps)?,
            samples: count(b, "samples", samples)?,
            plot_periods: count(b, "plot_periods", plot_periods)?,
            ..OrbitRequest::default()
        };
        req.validate().map_err(|e| request_err(&e))?;
        let (approach, samples, plot_periods) = (req.approach(), req.samples, req.plot_periods);
        let s = &self.ctx.system;
        let opts = self.ctx.steady_options().map_err(|e| to_py_err(e.into()))?;
        let mut interrupt = Interrupt::default();
        // a `&mut` crosses into the detached closure (an `Interrupt` is `Send`, not `Sync`)
        let it = &mut interrupt;
        let done = py.detach(move || -> anyhow::Result<_> {
            let orbit_opts = rotordyn::analysis::orbit::OrbitOptions {
                steady: opts,
                samples,
                plot_periods,
                ..Default::default()
            };
            // Ctrl-C ends the approach after a point, the steady state and the record within
            // a step (the pulse)
            let i: &Interrupt = it;
            let d = rotordyn::analysis::orbit::compute_pulsed(
                s,
                omega_bar,
                approach,
                &orbit_opts,
                &mut |_: &SweepPoint, _: Progress<'_>| i.poll(),
                &mut || i.beat(),
            )?;
            Ok((orbit_files::table(s, &d), orbit_files::info(s, &d, &[])))
        });
        let (table, meta) = interrupt.check(done.map_err(to_py_err))?;
        finished(py)?;
        result_dict(py, &table, meta)
    }

    /// A Poincaré section at ω̄ = `omega_bar` (`rotordyn poincare`): from rest, after the
    /// transient and `discard` more periods, the state strobed at `points` instants one period
    /// apart, of the support vibration (`strobe="support"`, 2π/ω) or of the spin ("spin",
    /// 2π/Ω).
    ///
    /// Returns a dict of NumPy arrays keyed by the columns of `poincare_X.csv` (`index`, `t_s`,
    /// `xA` … `zA` in z0, `vxA_m_s` … `vzA_m_s`), with the summary of `poincare_X.json` under
    /// `"meta"`: `shape` (`kind` periodic / curve / cloud / unresolved, `distinct_points`,
    /// `correlation_dimension`), the transient's outcome and the balls' `contact` per bearing.
    #[pyo3(signature = (omega_bar, strobe="support", points=400, discard=50))]
    fn poincare<'py>(
        &self,
        py: Python<'py>,
        omega_bar: f64,
        strobe: &str,
        points: i64,
        discard: i64,
    ) -> PyResult<Bound<'py, PyAny>> {
        use rotordyn::analysis::poincare::{
            section_pulsed, PoincareError, PoincareOptions, Strobe,
        };
        let strobe = match strobe {
            "support" => Strobe::Support,
            "spin" => Strobe::Spin,
            other => {
                return Err(config_err(format!(
                    "strobe: `{other}` is not one of support, spin"
                )))
            }
        };
        let nonnegative = |name: &str, v: i64| {
            usize::try_from(v)
                .map_err(|_| config_err(format!("{name}: must not be negative, got {v}")))
        };
        let s = &self.ctx.system;
        let steady = self.ctx.steady_options().map_err(|e| to_py_err(e.into()))?;
        let opts = PoincareOptions {
            steady,
            strobe,
            points: nonnegative("points", points)?,
            discard: nonnegative("discard", discard)?,
            ..PoincareOptions::default()
        };
        let mut interrupt = Interrupt::default();
        let it = &mut interrupt;
        let done = py.detach(move || -> anyhow::Result<_> {
            let i: &Interrupt = it;
            let start = rotordyn::analysis::steady::RunState::rest(s);
            let sec = section_pulsed(s, omega_bar, &start, &opts, &mut || i.beat()).map_err(
                |e| match e {
                    PoincareError::Invalid(e) => {
                        anyhow::Error::new(error::ConfigError(e.to_string()))
                    }
                    PoincareError::NoSpin => anyhow::Error::new(error::ConfigError(
                        "strobe: \"spin\" needs a nonzero spin (excitation.spin_bar)".into(),
                    )),
                    other => anyhow::anyhow!("{other}"),
                },
            )?;
            Ok((
                rotordyn_io::artefacts::poincare::table(s, &sec),
                rotordyn_io::artefacts::poincare::meta(s, &sec, &[]),
            ))
        });
        let (table, meta) = interrupt.check(done.map_err(to_py_err))?;
        finished(py)?;
        result_dict(py, &table, meta)
    }

    /// ω₁, the lowest undamped natural frequency at rest (rad/s): the unit of ω̄ and Ω̄.
    #[getter]
    fn omega1_rad_s(&self) -> f64 {
        self.ctx.system.omega1()
    }

    /// z0, the unit of the peak-to-peak values and orbits (m): the preload's axial approach, or
    /// 1 µm for linear bearings.
    #[getter]
    fn reference_length_m(&self) -> f64 {
        self.ctx.system.reference_length_m()
    }

    /// Where the configuration came from (the file, or the embedded default, and the number of
    /// overrides).
    #[getter]
    fn source(&self) -> String {
        self.ctx.loaded.source.clone()
    }

    fn __repr__(&self) -> String {
        let s = &self.ctx.system;
        format!(
            "rotordyn.System({}; ω₁ = {:.6e} rad/s, Ω̄ = {:.4})",
            self.ctx.loaded.source,
            s.omega1(),
            s.spin() / s.omega1()
        )
    }
}

/// `frc --method hbm` without files: the continuation (with harmonic convergence), its table
/// and summary; a range left uncovered is an error unless `allow_partial`.
fn frc_hbm(
    ctx: &Context,
    args: &FrcRequest,
    interrupt: &mut Interrupt,
) -> anyhow::Result<(Table, serde_json::Value)> {
    let s = &ctx.system;
    let (sweep, mut opts) = plan::frc(ctx, args, &keyword)?;
    let clock = Instant::now();
    let curve = match args.harmonic_tolerance {
        None => rotordyn::analysis::frc::continue_frc_observed(s, sweep, &opts, interrupt)
            .map_err(|e| wording::frc_error(e, &keyword))?,
        Some(tolerance) => {
            let convergence = rotordyn::analysis::frc::HarmonicConvergence {
                tolerance,
                max_harmonics: args.max_harmonics,
                increment: 4,
            };
            let done = rotordyn::analysis::frc::converge(s, sweep, &opts, &convergence, interrupt)
                .map_err(|e| wording::frc_error(e, &keyword))?;
            opts.harmonics = done.harmonics;
            done.frc
        }
    };
    let wall = clock.elapsed().as_secs_f64();
    let var = if matches!(sweep, rotordyn::analysis::frc::FrcSweep::Spin) {
        "Ω̄"
    } else {
        "ω̄"
    };
    if !args.allow_partial {
        if let Some(message) = frc_files::uncovered(&curve, (opts.from_bar, opts.to_bar), var) {
            anyhow::bail!("{message} (allow_partial=True accepts it)");
        }
    }
    let table = frc_files::table(&curve.points, s.omega1(), s.reference_length_m());
    Ok((table, frc_files::meta(s, sweep, &opts, &curve, wall)))
}

/// `frc --method qp` without files: the torus continued (or solved at `omega_bars`), its table
/// and summary.
fn frc_torus(
    ctx: &Context,
    args: &FrcRequest,
    interrupt: &mut Interrupt,
) -> anyhow::Result<(Table, serde_json::Value)> {
    use rotordyn::analysis::torus::{torus_study, TorusStudy};
    let s = &ctx.system;
    let (opts, bars) = plan::torus(ctx, args, &keyword)?;
    let clock = Instant::now();
    let study = match bars {
        Some(list) => TorusStudy::points(opts, &list),
        None => TorusStudy::continuation(opts),
    };
    let curve = torus_study(s, &study, interrupt).map_err(wording::torus_error)?;
    let wall = clock.elapsed().as_secs_f64();
    let table = torus_files::table(
        &curve.points,
        curve.grid,
        s.omega1(),
        s.reference_length_m(),
    );
    Ok((table, torus_files::meta(s, &curve, wall)))
}

/// rotordyn: nonlinear dynamics of a rigid rotor on two axially preloaded angular-contact ball
/// bearings, excited by disk unbalance (spin Ω) and support vibration (frequency ω).
///
/// `System(config=None, overrides=None)` loads and validates a configuration (the embedded
/// default is the seed paper's case); its methods `check()`, `modes()`, `sweep()`, `frc()`,
/// `orbit()`, `poincare()` and `resonances()` return what the command-line tool writes: dicts (the JSON
/// summaries) and dicts of
/// NumPy arrays keyed by the CSV column names (`pandas.DataFrame(result)` is the CSV) with the
/// summary as `result.meta`, also `result["meta"]`. Configuration errors raise `ConfigError`
/// (a `ValueError`) naming the key or argument, other failures `RotordynError` (a
/// `RuntimeError`). The GIL is released while a computation runs; Ctrl-C stops a long call
/// after the point it is computing and raises `KeyboardInterrupt`.
#[pymodule]
fn _rotordyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // NumPy's C API is looked up on the first array, by running Python code (the version
    // check), and `numpy` panics if that raises: a Ctrl-C pending at the end of a process's
    // first computation became a `PanicException`. Looked up here, at import, once and for
    // all, with the imports it needs made first so that an interrupt raises from them.
    m.py().import("numpy")?;
    m.py().import("numpy.lib")?;
    m.py().check_signals()?;
    drop(PyArray1::<f64>::zeros(m.py(), 0, false));
    m.add_class::<System>()?;
    m.add("ConfigError", m.py().get_type::<ConfigError>())?;
    m.add("RotordynError", m.py().get_type::<RotordynError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
