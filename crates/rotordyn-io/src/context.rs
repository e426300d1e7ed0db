//! What every analysis command starts from: the loaded configuration and the assembled system,
//! with the checks of derived quantities and the regime warnings.

use crate::config;
use crate::error::ConfigError;
use anyhow::Result;
use rotordyn::analysis::steady::SteadyOptions;
use rotordyn::model::system::RotorBearingSystem;
use std::path::Path;

/// What every analysis command starts from.
pub struct Context {
    pub system: RotorBearingSystem,
    pub loaded: config::Loaded,
}

/// Loads and validates the whole configuration (every section, whichever the command reads),
/// assembles the system and checks its derived quantities; every failure is the user's
/// (exit 2), and nothing has been written yet. `config` is a TOML file laid over the embedded
/// default, `set` the `key.path=value` overrides applied after it. Prints regime warnings on
/// standard error unless `quiet`.
pub fn setup(config: Option<&Path>, set: &[String], quiet: bool) -> Result<Context> {
    let loaded = config::load(config, set)?;
    let system = RotorBearingSystem::new(&loaded.config.spec).map_err(ConfigError::from)?;
    derived_checks(&system)?;
    let ctx = Context { system, loaded };
    ctx.steady_options()?;
    if !quiet {
        for w in regime_warnings(&ctx.system) {
            eprintln!("warning: {w}");
        }
    }
    Ok(ctx)
}

impl Context {
    /// The engine's steady-state options of `[sweep]`, with the displacement bound in units
    /// of this system's z0 ([`config::SweepConfig::steady_options`]); [`setup`] has checked
    /// them, so an error here names the same key it would have.
    pub fn steady_options(&self) -> Result<SteadyOptions, ConfigError> {
        self.loaded
            .config
            .sweep
            .steady_options(self.system.reference_length_m())
    }
}

/// Derived quantities must be finite and of a sane magnitude: the total mass, the linearised
/// stiffness and ω₁.
fn derived_checks(s: &RotorBearingSystem) -> Result<(), ConfigError> {
    let mass = s.rotor().total_mass_kg();
    if !(1e-6..=1e7).contains(&mass) {
        return Err(ConfigError(format!(
            "rotor: the total mass {mass:.4e} kg (from rotor.shaft_length_m, shaft_diameter_m, \
             shaft_density_kg_m3 and disk_mass_kg) is outside [1e-6, 1e7] kg"
        )));
    }
    let m = s.mass_matrix();
    let k = &s.statics().stiffness_n_m;
    if m.iter()
        .flatten()
        .chain(k.iter().flatten())
        .any(|v| !v.is_finite())
    {
        return Err(ConfigError(
            "rotor/bearing: the mass or stiffness matrix is not finite".into(),
        ));
    }
    let w1 = s.omega1();
    if !(1e-2..=1e8).contains(&w1) {
        return Err(ConfigError(format!(
            "bearing: the lowest natural frequency ω₁ = {w1:.4e} rad/s is outside [1e-2, 1e8] \
             rad/s"
        )));
    }
    // the modes at the configured spin: a NaN here would reach every output as a null
    let modal = rotordyn::analysis::modes::modal_analysis(s, s.spin(), None)
        .map_err(|e| ConfigError(format!("rotor/bearing: the modal analysis fails: {e}")))?;
    let finite_mode = |m: &rotordyn::analysis::modes::Mode| {
        m.omega_rad_s.is_finite()
            && m.damping_ratio.is_finite()
            && m.shape_vector
                .iter()
                .all(|c| c.re.is_finite() && c.im.is_finite())
    };
    if !modal.modes.iter().all(finite_mode) {
        return Err(ConfigError(
            "rotor/bearing: the natural frequencies or mode shapes are not finite".into(),
        ));
    }
    let spin = s.spin();
    if spin.abs() > 1e6 {
        return Err(ConfigError(format!(
            "excitation.spin_bar: the spin Ω = {spin:.4e} rad/s exceeds 1e6 rad/s"
        )));
    }
    Ok(())
}

/// Legal but outside the model's regime: the quasi-static journal deflection under the support
/// vibration and the unbalance, `|K⁻¹ M A_Π| + |K⁻¹ F_u|` (largest coordinate), against z0. At
/// more than z0 the balls lose contact for much of each period (the response is then dominated
/// by impacts), at more than 100 z0 the displacement bound of the sweep fails the points.
pub fn regime_warnings(s: &RotorBearingSystem) -> Vec<String> {
    use rotordyn::numerics::linalg::{mat_vec, solve5};
    let mut out = Vec::new();
    if s.preload().is_none() {
        return out;
    }
    let z0 = s.reference_length_m();
    let k = &s.statics().stiffness_n_m;
    let a = &s.spec().support_acceleration_m_s2;
    let support = solve5(k, &mat_vec(s.mass_matrix(), a)).unwrap_or([f64::INFINITY; 5]);
    let unb = s.excitation().unbalance_per_spin2;
    let w2 = s.spin() * s.spin();
    let f_u = [unb[0] * w2, 0.0, unb[1] * w2, 0.0, 0.0];
    let unbalance = solve5(k, &f_u).unwrap_or([f64::INFINITY; 5]);
    let big = |v: &[f64; 5]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let x = big(&support) + big(&unbalance);
    if x.is_nan() || x > z0 {
        out.push(format!(
            "the support vibration and the unbalance deflect the journals quasi-statically by \
             about {:.3} z0 (z0 = {:.4e} m, the preload's axial approach): the balls lose contact \
             for most of each period near resonance and beyond, where the quasi-static contact \
             model is at the edge of its regime (excitation.support_acceleration_m_s2, \
             excitation.unbalance_eccentricity_m)",
            x / z0,
            z0
        ));
    }
    out
}
