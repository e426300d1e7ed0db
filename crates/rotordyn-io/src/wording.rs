//! The engine's errors in the user's words: the engine names its own types and fields
//! (`FrcSweep::Locked`, `PairSpec::cage`); the user wrote options and TOML keys (`--lock-ratio`
//! on the command line, `lock_ratio` in Python, `bearing.cage`), so these messages name those,
//! an option by the front end's `name` of the request's field. A case the engine cannot take is
//! the user's ([`ConfigError`], exit 2); a numerical failure is not (exit 1).

use crate::error::ConfigError;
use crate::plan::Name;
use rotordyn::analysis::frc::FrcError;
use rotordyn::analysis::torus::TorusError;

/// An engine error of the continuation in the user's words (the options as `name` shows the
/// request's fields, keys and commands in place of the engine's types and fields): a case it
/// cannot take is the user's ([`ConfigError`]).
pub fn frc_error(e: FrcError, name: Name<'_>) -> anyhow::Error {
    let (lock_ratio, harmonics) = (name("lock_ratio"), name("harmonics"));
    let message = match &e {
        FrcError::RotatingCage => "harmonic balance needs bearing.cage = \"fixed\": a rotating cage adds the incommensurate ball-pass excitation; use `rotordyn sweep` for it".to_string(),
        FrcError::JointExcitationNotLocked => format!("unbalance and support vibration together are not periodic unless their frequencies are locked: give {lock_ratio} r (ω = r·Ω), or switch one off (--set excitation.unbalance_eccentricity_m=0); the quasi-periodic case is computed by `rotordyn sweep`"),
        FrcError::SpinSweepWithSupport => format!("a spin sweep with support vibration is not periodic unless the frequencies are locked: give {lock_ratio} r (ω = r·Ω), or switch the support vibration off (--set excitation.support_acceleration_m_s2=[0,0,0,0,0])"),
        FrcError::LockRatioNotPositive { .. } => format!("{lock_ratio} must be positive"),
        FrcError::TooFewHarmonics { p, q, harmonics: h } => format!(
            "{lock_ratio} {p}/{q}: the support vibration is harmonic {p} and the unbalance harmonic {q} of the base frequency Ω/{q}, so the harmonic balance needs {harmonics} of at least {} (H = {h})",
            p.max(q)
        ),
        other => other.to_string(),
    };
    if e.is_input_error() {
        anyhow::Error::new(ConfigError(message))
    } else {
        anyhow::anyhow!("{message}")
    }
}

/// An engine error of the torus: a case or options it cannot take are the user's
/// ([`ConfigError`]).
pub fn torus_error(e: TorusError) -> anyhow::Error {
    if e == TorusError::RotatingCage {
        // the engine names its own field; the user wrote the TOML key
        return anyhow::Error::new(ConfigError(
            "quasi-periodic harmonic balance needs bearing.cage = \"fixed\": a rotating cage \
             adds a third, ball-pass frequency; use `rotordyn sweep` for it"
                .into(),
        ));
    }
    if e.is_input_error() {
        anyhow::Error::new(ConfigError(e.to_string()))
    } else {
        anyhow::anyhow!("{e}")
    }
}
