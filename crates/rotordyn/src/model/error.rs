//! The error type of the model layer.

use thiserror::Error;

/// The field of the specification ([`crate::model::system::SystemSpec`] and the structs it
/// holds) that an error is about. `Display` gives its engine path (`Type::field`); a front end
/// maps it to its own name for the value (the command-line tool to its TOML key).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Field {
    /// Shaft length. (`RotorGeometry::shaft_length_m`)
    ShaftLength,
    /// Shaft diameter. (`RotorGeometry::shaft_diameter_m`)
    ShaftDiameter,
    /// Shaft density. (`RotorGeometry::shaft_density_kg_m3`)
    ShaftDensity,
    /// Disk mass. (`RotorGeometry::disk_mass_kg`)
    DiskMass,
    /// Disk position. (`RotorGeometry::disk_position_m`)
    DiskPosition,
    /// Disk diametral moment of inertia. (`RotorGeometry::disk_diametral_inertia_kg_m2`)
    DiskDiametralInertia,
    /// Disk polar moment of inertia. (`RotorGeometry::disk_polar_inertia_kg_m2`)
    DiskPolarInertia,
    /// The rotor as a whole (its mass matrix). (`SystemSpec::rotor`)
    Rotor,
    /// The bearings as a whole (the stiffness they give). (`SystemSpec::bearing`)
    Bearing,
    /// Inner race radius. (`BallBearingSpec::inner_race_radius_m`)
    InnerRaceRadius,
    /// Outer race radius. (`BallBearingSpec::outer_race_radius_m`)
    OuterRaceRadius,
    /// Groove radius. (`BallBearingSpec::groove_radius_m`)
    GrooveRadius,
    /// Ball diameter. (`BallBearingSpec::ball_diameter_m`)
    BallDiameter,
    /// Number of balls. (`BallBearingSpec::ball_count`)
    BallCount,
    /// Young's modulus. (`BallBearingSpec::youngs_modulus_pa`)
    YoungsModulus,
    /// Poisson's ratio. (`BallBearingSpec::poisson_ratio`)
    PoissonRatio,
    /// Free contact angle. (`BallBearingSpec::free_contact_angle_deg`)
    FreeContactAngle,
    /// Hertz constant override. (`BallBearingSpec::kn_override_n_per_m1_5`)
    HertzConstant,
    /// Cage phase. (`PairSpec::cage_phase_deg`)
    CagePhase,
    /// Linear radial stiffness. (`BearingSpec::Linear::radial_stiffness_n_m`)
    RadialStiffness,
    /// Linear axial stiffness. (`BearingSpec::Linear::axial_stiffness_n_m`)
    AxialStiffness,
    /// Preload given as an axial force. (`Preload::ForceN`)
    PreloadForce,
    /// Preload given as an axial approach. (`Preload::AxialApproachM`)
    PreloadApproach,
    /// Preload given as a contact angle. (`Preload::ContactAngleDeg`)
    PreloadContactAngle,
    /// Viscous damping coefficient. (`SystemSpec::damping_n_s_m`)
    Damping,
    /// Unbalance eccentricity. (`SystemSpec::unbalance_eccentricity_m`)
    UnbalanceEccentricity,
    /// Support acceleration amplitudes. (`SystemSpec::support_acceleration_m_s2`)
    SupportAcceleration,
    /// Spin given as Ω̄. (`Spin::Bar`)
    SpinBar,
    /// Spin given in rad/s. (`Spin::RadPerS`)
    SpinRadPerS,
    /// Gravity magnitude. (`Gravity::acceleration_m_s2`)
    GravityAcceleration,
    /// Gravity direction. (`Gravity::direction`)
    GravityDirection,
}

impl Field {
    /// The engine path of the field: the spec type and its field (or variant).
    pub fn path(self) -> &'static str {
        match self {
            Field::ShaftLength => "RotorGeometry::shaft_length_m",
            Field::ShaftDiameter => "RotorGeometry::shaft_diameter_m",
            Field::ShaftDensity => "RotorGeometry::shaft_density_kg_m3",
            Field::DiskMass => "RotorGeometry::disk_mass_kg",
            Field::DiskPosition => "RotorGeometry::disk_position_m",
            Field::DiskDiametralInertia => "RotorGeometry::disk_diametral_inertia_kg_m2",
            Field::DiskPolarInertia => "RotorGeometry::disk_polar_inertia_kg_m2",
            Field::Rotor => "SystemSpec::rotor",
            Field::Bearing => "SystemSpec::bearing",
            Field::InnerRaceRadius => "BallBearingSpec::inner_race_radius_m",
            Field::OuterRaceRadius => "BallBearingSpec::outer_race_radius_m",
            Field::GrooveRadius => "BallBearingSpec::groove_radius_m",
            Field::BallDiameter => "BallBearingSpec::ball_diameter_m",
            Field::BallCount => "BallBearingSpec::ball_count",
            Field::YoungsModulus => "BallBearingSpec::youngs_modulus_pa",
            Field::PoissonRatio => "BallBearingSpec::poisson_ratio",
            Field::FreeContactAngle => "BallBearingSpec::free_contact_angle_deg",
            Field::HertzConstant => "BallBearingSpec::kn_override_n_per_m1_5",
            Field::CagePhase => "PairSpec::cage_phase_deg",
            Field::RadialStiffness => "BearingSpec::Linear::radial_stiffness_n_m",
            Field::AxialStiffness => "BearingSpec::Linear::axial_stiffness_n_m",
            Field::PreloadForce => "Preload::ForceN",
            Field::PreloadApproach => "Preload::AxialApproachM",
            Field::PreloadContactAngle => "Preload::ContactAngleDeg",
            Field::Damping => "SystemSpec::damping_n_s_m",
            Field::UnbalanceEccentricity => "SystemSpec::unbalance_eccentricity_m",
            Field::SupportAcceleration => "SystemSpec::support_acceleration_m_s2",
            Field::SpinBar => "Spin::Bar",
            Field::SpinRadPerS => "Spin::RadPerS",
            Field::GravityAcceleration => "Gravity::acceleration_m_s2",
            Field::GravityDirection => "Gravity::direction",
        }
    }
}

impl std::fmt::Display for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.path())
    }
}

/// A model parameter that makes no physical sense, or a state that cannot be reached.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A value outside its physical range.
    #[error("{field}: {reason}")]
    Invalid {
        /// The offending field of the spec.
        field: Field,
        /// Why the value is rejected, with the numbers involved.
        reason: String,
    },
    /// A nonlinear solve (preload, static equilibrium) that did not converge.
    #[error("{what} did not converge after {iterations} iterations (residual {residual:.3e})")]
    NoConvergence {
        /// What was being solved.
        what: &'static str,
        /// Iterations made.
        iterations: usize,
        /// Final residual norm.
        residual: f64,
    },
}

impl ModelError {
    /// The field an [`ModelError::Invalid`] is about.
    pub fn field(&self) -> Option<Field> {
        match self {
            ModelError::Invalid { field, .. } => Some(*field),
            ModelError::NoConvergence { .. } => None,
        }
    }

    /// Why, without the field: the reason of [`ModelError::Invalid`], the whole message
    /// otherwise.
    pub fn reason(&self) -> String {
        match self {
            ModelError::Invalid { reason, .. } => reason.clone(),
            other => other.to_string(),
        }
    }

    /// Shorthand for [`ModelError::Invalid`].
    pub fn invalid(field: Field, reason: impl Into<String>) -> Self {
        ModelError::Invalid {
            field,
            reason: reason.into(),
        }
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(key: Field, value: f64) -> Result<f64, ModelError> {
    if !value.is_finite() {
        return Err(ModelError::invalid(
            key,
            format!("must be a finite number, got {value}"),
        ));
    }
    if value <= 0.0 {
        return Err(ModelError::invalid(
            key,
            format!("must be positive, got {value}"),
        ));
    }
    Ok(value)
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(key: Field, value: f64) -> Result<f64, ModelError> {
    if !value.is_finite() {
        return Err(ModelError::invalid(
            key,
            format!("must be a finite number, got {value}"),
        ));
    }
    if value < 0.0 {
        return Err(ModelError::invalid(
            key,
            format!("must not be negative, got {value}"),
        ));
    }
    Ok(value)
}

/// Checks that `value` is finite.
pub(crate) fn finite(key: Field, value: f64) -> Result<f64, ModelError> {
    if !value.is_finite() {
        return Err(ModelError::invalid(
            key,
            format!("must be a finite number, got {value}"),
        ));
    }
    Ok(value)
}
