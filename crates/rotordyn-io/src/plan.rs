//! What an analysis computes, planned from its request ([`rotordyn::request`]) and the
//! configuration: the engine's options, with the defaults a request leaves open taken from
//! `[sweep]`. Every error is the user's ([`ConfigError`]) and names each field as the front
//! end shows it: `name` maps a request's field (`omega_from`) to the user's word for it (the
//! CLI's `--from`, the bindings' `omega_from`); a field the request left to the configuration
//! is shown by its key (`sweep.omega_bar_from`).

use crate::config::SweepConfig;
use crate::context::Context;
use crate::error::{field_error, ConfigError};
use anyhow::Result;
use rotordyn::analysis::frc::{FrcOptions, FrcSweep};
use rotordyn::analysis::orbit::OrbitOptions;
use rotordyn::analysis::resonance::StudyOptions;
use rotordyn::analysis::steady::SteadyOptions;
use rotordyn::analysis::sweep::SweepOptions;
use rotordyn::analysis::torus::TorusOptions;
use rotordyn::request::frc::FrcRequest;
use rotordyn::request::limits::FieldError;
use rotordyn::request::sweep::SweepRequest;

/// How a front end names a request's field in its messages.
pub type Name<'a> = &'a dyn Fn(&str) -> String;

/// The sweep of a request, falling back on the `[sweep]` configuration: the engine's options,
/// both directions in parallel and nothing resumed (the runners set those).
///
/// # Errors
///
/// A [`ConfigError`] naming the field by `name`, or the configuration key of a default.
pub fn sweep(ctx: &Context, req: &SweepRequest, name: Name<'_>) -> Result<SweepOptions> {
    let cfg = &ctx.loaded.config.sweep;
    let s = &ctx.system;
    let opts = ctx.steady_options()?;
    let given = |f: &str| match f {
        "omega_from" => req.omega_from.is_some(),
        "omega_to" => req.omega_to.is_some(),
        "points" => req.points.is_some(),
        _ => true,
    };
    let grid = req
        .grid(&cfg.defaults(), s.omega1())
        .map_err(|e| field_error(&e, |f| SweepConfig::shown(f, given(f), name)))?;
    Ok(SweepOptions {
        omegas_rad_s: grid.omegas_rad_s,
        directions: grid.directions,
        start: grid.start,
        steady: opts,
        parallel: true,
        resume: Vec::new(),
    })
}

/// The periodic harmonic balance's options (`frc --method hbm`), the range's defaults from
/// `[sweep]`.
///
/// # Errors
///
/// A [`ConfigError`] naming the field by `name`, or the configuration key of a default.
pub fn frc(ctx: &Context, req: &FrcRequest, name: Name<'_>) -> Result<(FrcSweep, FrcOptions)> {
    let cfg = &ctx.loaded.config.sweep;
    req.hbm_options((cfg.omega_bar_from, cfg.omega_bar_to))
        .map_err(|e| frc_error(req, &e, name).into())
}

/// The torus's options (`frc --method qp`) and the explicit ω̄ list if any, the range's
/// defaults from `[sweep]`; a zero spin is refused (the response is periodic).
///
/// # Errors
///
/// A [`ConfigError`] naming the field by `name`, or the configuration key of a default.
pub fn torus(
    ctx: &Context,
    req: &FrcRequest,
    name: Name<'_>,
) -> Result<(TorusOptions, Option<Vec<f64>>)> {
    let cfg = &ctx.loaded.config.sweep;
    let (opts, bars) = req
        .torus_options((cfg.omega_bar_from, cfg.omega_bar_to))
        .map_err(|e| frc_error(req, &e, name))?;
    if ctx.system.spin() == 0.0 {
        let method = name("method");
        return Err(ConfigError(format!(
            "{method} qp: the spin is zero, the response is periodic: use {method} hbm"
        ))
        .into());
    }
    Ok((opts, bars))
}

/// A response-curve request's error: a field the request left to `[sweep]` by its key, the
/// others by `name`.
pub fn frc_error(req: &FrcRequest, e: &FieldError, name: Name<'_>) -> ConfigError {
    let given = |f: &str| match f {
        "omega_from" => req.omega_from.is_some(),
        "omega_to" => req.omega_to.is_some(),
        _ => true,
    };
    field_error(e, |f| SweepConfig::shown(f, given(f), name))
}

/// The resonance study's options: the configured steady-state options, the orbit records of
/// the report (16384 samples over eight windows) and `threads` worker threads.
pub fn resonance_study(threads: usize, steady: SteadyOptions) -> StudyOptions {
    StudyOptions {
        orbit: OrbitOptions {
            steady,
            ..OrbitOptions::default()
        },
        threads: threads.clamp(1, 1024),
        ..StudyOptions::default()
    }
}

/// `threads`, or all cores when `None` (the default of `--threads`).
pub fn threads_or_all(threads: Option<usize>) -> usize {
    threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |x| x.get()))
}
