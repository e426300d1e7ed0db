//! One angular-contact ball bearing: geometry, Hertz constant and the quasi-static contact
//! forces with their analytic tangent stiffness (rigid rings, Hertz point contacts, no ball
//! centrifugal or gyroscopic effects).
//!
//! # Geometry (from the seed paper's data)
//! - `R2` outer-race (groove bottom) radius, `R1` inner-race radius, `RK` groove radius of both
//!   races, `dB` ball diameter, `N_B` balls.
//! - pitch diameter `dm = R1 + R2`; distance between the groove curvature centres when both
//!   touch the ball, `A0 = 2 RK − dB`; diametral clearance `Pd = 2 (R2 − R1 − dB)`;
//!   free contact angle `cos α_f = 1 − Pd / (2 A0)`; inner-groove centre radius `Ri = R1 + RK`.
//!
//! # Local frame and force law
//! The inner ring is displaced by `u = (x, y, z, θx, θy)` (m, m, m, rad, rad) relative to the
//! outer ring; `+z` closes the contacts (it pushes the inner groove centre away from the outer
//! one along the bearing axis). Ball `j` sits at azimuth `φ_j = φ_cage + 2πj/N_B`, measured from
//! +x towards +y. The vector between the groove curvature centres of ball `j` has radial and
//! axial components
//!
//! `Ar = A0 cos α_f + x cos φ + y sin φ`,
//! `Aa = A0 sin α_f + z + Ri (θx sin φ − θy cos φ)`,
//!
//! length `A = |(Ar, Aa)|`, deformation `δ = max(0, A − A0)` and contact angle
//! `tan α = Aa / Ar`. The normal load is `Q = Kn δ^{3/2}`, derived from the potential
//! `U = Σ (2/5) Kn δ^{5/2}`. This module returns the *restoring force* `∂U/∂u` (the force the
//! inner ring must be held with; the bearing pushes the inner ring with `−∂U/∂u`) and the tangent
//! stiffness `∂²U/∂u²`, analytically, including the term of the turning contact angle (`Q/A`).
//! `A − A0` is formed as `(2 A0 cos α_f dr + dr² + 2 A0 sin α_f da + da²)/(A + A0)` so that a
//! micrometre deformation of a 0.35 mm distance keeps its digits.
//!
//! # References
//! - A. B. Jones, *A general theory for elastically constrained ball and radial roller
//!   bearings under arbitrary load and speed conditions*, J. Basic Eng. 82 (1960) 309–320.
//! - T. A. Harris, M. N. Kotzalas, *Rolling Bearing Analysis*, 5th ed., CRC 2007, ch. 2 and 7.
//! - J. M. de Mul, J. M. Vree, D. A. Maas, *Equilibrium and associated load distribution in ball
//!   and roller bearings loaded in five degrees of freedom*, J. Tribology 111 (1989) 142–148.

use super::error::{positive, Field, ModelError};
use super::hertz::{
    contact_ellipse, contact_modulus, hertz_energy, hertz_load,
    hertz_load_and_stiffness_in_contact, series, solve_point_contact, ContactEllipse,
};
use crate::numerics::linalg::{Mat5, Vec5, ZERO5};
use std::f64::consts::PI;

/// Input data of one ball bearing (SI units).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct BallBearingSpec {
    /// Outer-race groove-bottom radius `R2` (m).
    pub outer_race_radius_m: f64,
    /// Inner-race groove-bottom radius `R1` (m).
    pub inner_race_radius_m: f64,
    /// Groove (cross-section) radius of both races `RK` (m).
    pub groove_radius_m: f64,
    /// Ball diameter `dB` (m).
    pub ball_diameter_m: f64,
    /// Number of balls `N_B` (≥ 3).
    pub ball_count: usize,
    /// Young's modulus of balls and rings (Pa).
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio of balls and rings, in (−1, 0.5).
    pub poisson_ratio: f64,
    /// Interpretation B of the catalogue contact angle: take this as the *free* contact angle
    /// (deg) and let `R2` give way (`R2 = R1 + dB + A0 (1 − cos α_f)`). `None` (the default,
    /// interpretation A) derives the free angle from the data.
    pub free_contact_angle_deg: Option<f64>,
    /// Measured or catalogue load–deflection constant of one ball (N/m^1.5), replacing the
    /// computed Hertz value. (serde and TOML: `kn_n_per_m1_5`)
    #[cfg_attr(feature = "serde", serde(rename = "kn_n_per_m1_5"))]
    pub kn_override_n_per_m1_5: Option<f64>,
}

impl BallBearingSpec {
    /// The seed paper's bearing (GOST 831-75 medium series): R2 = 27.5167 mm, R1 = 16.000 mm,
    /// RK = 5.930 mm, dB = 11.510 mm, 7 balls, E = 2.1e11 Pa, ν = 0.3.
    pub fn paper() -> Self {
        BallBearingSpec {
            outer_race_radius_m: 27.5167e-3,
            inner_race_radius_m: 16.000e-3,
            groove_radius_m: 5.930e-3,
            ball_diameter_m: 11.510e-3,
            ball_count: 7,
            youngs_modulus_pa: 2.1e11,
            poisson_ratio: 0.3,
            free_contact_angle_deg: None,
            kn_override_n_per_m1_5: None,
        }
    }
}

/// Which reading of the catalogue contact angle is in force.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ContactAngleInterpretation {
    /// A: the free angle follows from the race data; the catalogue angle is reached under preload.
    FreeAngleFromGeometry,
    /// B: the catalogue angle is the free angle; the outer-race radius `R2` is recomputed.
    GivenFreeAngleOuterRadiusAdjusted,
}

/// The Hertz constants of one ball at a given contact angle (N/m^1.5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallStiffness {
    /// Ball–inner-race contact.
    pub inner: f64,
    /// Ball–outer-race contact.
    pub outer: f64,
    /// Both contacts in series.
    pub combined: f64,
    /// Ellipticity of the inner contact.
    pub inner_ellipticity: f64,
    /// Ellipticity of the outer contact.
    pub outer_ellipticity: f64,
}

/// State of one ball: azimuth, deformation, load and contact angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallState {
    /// Azimuth φ (rad).
    pub azimuth_rad: f64,
    /// Total elastic deformation δ (m); 0 when out of contact.
    pub deformation_m: f64,
    /// Normal load Q (N).
    pub load_n: f64,
    /// Contact angle α (rad).
    pub contact_angle_rad: f64,
}

/// One ball bearing with its derived geometry and (set) Hertz constant.
#[derive(Debug, Clone, PartialEq)]
pub struct BallBearing {
    spec: BallBearingSpec,
    outer_race_radius_m: f64,
    pitch_diameter_m: f64,
    a0_m: f64,
    clearance_m: f64,
    free_contact_angle_rad: f64,
    inner_groove_centre_radius_m: f64,
    interpretation: ContactAngleInterpretation,
    kn: f64,
    a0c: f64,
    a0s: f64,
    cos_phi: Vec<f64>,
    sin_phi: Vec<f64>,
}

/// The largest ball count that fits on a pitch circle of diameter `dm` (m) with balls of
/// diameter `db` (m): the largest N with `dm sin(π/N) > db`.
fn max_balls(dm: f64, db: f64) -> usize {
    if db >= dm {
        return 0;
    }
    let n = (PI / (db / dm).asin()).ceil() as usize;
    (1..=n)
        .rev()
        .find(|&k| dm * (PI / k as f64).sin() > db)
        .unwrap_or(0)
}

/// The checks of the ball and groove data in the order of the fields: positive radii, ball
/// diameter and modulus, Poisson's ratio in (−1, 0.5), at least 3 balls, a groove larger than
/// the ball and conforming to it. Returns `(R1, RK, dB)` (m).
fn checked_ball_and_groove(spec: &BallBearingSpec) -> Result<(f64, f64, f64), ModelError> {
    let r1 = positive(Field::InnerRaceRadius, spec.inner_race_radius_m)?;
    let rk = positive(Field::GrooveRadius, spec.groove_radius_m)?;
    let db = positive(Field::BallDiameter, spec.ball_diameter_m)?;
    positive(Field::YoungsModulus, spec.youngs_modulus_pa)?;
    let nu = spec.poisson_ratio;
    if !nu.is_finite() || nu <= -1.0 || nu >= 0.5 {
        return Err(ModelError::invalid(
            Field::PoissonRatio,
            format!("must lie in (−1, 0.5), got {nu}"),
        ));
    }
    if spec.ball_count < 3 {
        return Err(ModelError::invalid(
            Field::BallCount,
            format!(
                "a bearing needs at least 3 balls to centre its rings, got {}",
                spec.ball_count
            ),
        ));
    }
    if rk <= db / 2.0 {
        return Err(ModelError::invalid(
            Field::GrooveRadius,
            format!(
                "the groove radius RK = {rk} m must exceed the ball radius dB/2 = {} m",
                db / 2.0
            ),
        ));
    }
    if rk > super::limits::MAX_CONFORMITY * db {
        return Err(ModelError::invalid(
            Field::GrooveRadius,
            format!(
                "the groove radius RK = {rk} m is {:.3} ball diameters; an angular-contact \
                 groove conforms to the ball (RK/dB between 0.5 and {}, in practice 0.515 … \
                 0.58)",
                rk / db,
                super::limits::MAX_CONFORMITY
            ),
        ));
    }
    Ok((r1, rk, db))
}

/// The outer-race radius `R2` in use (m) and how the free contact angle was read: `R2` of the
/// data, or the radius that gives the stated free contact angle for `A0 = 2 RK − dB`.
fn outer_race_radius(
    spec: &BallBearingSpec,
    r1: f64,
    db: f64,
    a0: f64,
) -> Result<(f64, ContactAngleInterpretation), ModelError> {
    Ok(match spec.free_contact_angle_deg {
        None => (
            positive(Field::OuterRaceRadius, spec.outer_race_radius_m)?,
            ContactAngleInterpretation::FreeAngleFromGeometry,
        ),
        Some(deg) => {
            if !deg.is_finite() || !(0.0..90.0).contains(&deg) {
                return Err(ModelError::invalid(
                    Field::FreeContactAngle,
                    format!("must lie in [0, 90) degrees, got {deg}"),
                ));
            }
            let pd = 2.0 * a0 * (1.0 - deg.to_radians().cos());
            (
                r1 + db + pd / 2.0,
                ContactAngleInterpretation::GivenFreeAngleOuterRadiusAdjusted,
            )
        }
    })
}

/// The diametral clearance `Pd = 2 (R2 − R1 − dB)` (m, a rounding-level negative clamped to 0)
/// and the free contact angle `α° = acos(1 − Pd/(2 A0))` (rad).
fn clearance_and_free_angle(r1: f64, r2: f64, db: f64, a0: f64) -> Result<(f64, f64), ModelError> {
    let pd = 2.0 * (r2 - r1 - db);
    if pd < -1e-15 {
        return Err(ModelError::invalid(
            Field::OuterRaceRadius,
            format!(
                "negative diametral clearance Pd = 2 (R2 − R1 − dB) = {pd:.4e} m: the balls do \
                 not fit between the races"
            ),
        ));
    }
    let pd = pd.max(0.0);
    let cos_af = 1.0 - pd / (2.0 * a0);
    if cos_af <= 0.0 {
        return Err(ModelError::invalid(
            Field::OuterRaceRadius,
            format!(
                "the clearance Pd = {pd:.4e} m exceeds 2·A0 = {:.4e} m: no contact angle \
                 below 90° exists",
                2.0 * a0
            ),
        ));
    }
    Ok((pd, cos_af.acos()))
}

/// The balls must fit on the pitch circle `dm`: the chord between neighbours, `dm sin(π/N)`,
/// must exceed the ball diameter (checked before the azimuth tables are allocated).
fn check_balls_fit(n: usize, db: f64, dm: f64) -> Result<(), ModelError> {
    let chord = dm * (PI / n as f64).sin();
    if chord.is_nan() || chord <= db {
        return Err(ModelError::invalid(
            Field::BallCount,
            format!(
                "{n} balls of dB = {db} m do not fit on the pitch circle dm = {dm:.6} m: the \
                 chord between neighbours dm·sin(π/N) = {chord:.4e} m must exceed dB \
                 (at most {} balls)",
                max_balls(dm, db)
            ),
        ));
    }
    Ok(())
}

impl BallBearing {
    /// Validates the data and derives the geometry. The Hertz constant is evaluated at the
    /// free contact angle until [`BallBearing::set_kn`] or the preload solver sets it at the
    /// loaded angle.
    pub fn new(spec: BallBearingSpec) -> Result<Self, ModelError> {
        let (r1, rk, db) = checked_ball_and_groove(&spec)?;
        let a0 = 2.0 * rk - db;
        let (r2, interpretation) = outer_race_radius(&spec, r1, db, a0)?;
        let (pd, af) = clearance_and_free_angle(r1, r2, db, a0)?;
        let n = spec.ball_count;
        check_balls_fit(n, db, r1 + r2)?;
        let (sin_phi, cos_phi) = (0..n)
            .map(|j| (2.0 * PI * j as f64 / n as f64).sin_cos())
            .unzip();
        let mut bearing = BallBearing {
            outer_race_radius_m: r2,
            pitch_diameter_m: r1 + r2,
            a0_m: a0,
            clearance_m: pd,
            free_contact_angle_rad: af,
            inner_groove_centre_radius_m: r1 + rk,
            interpretation,
            kn: 0.0,
            a0c: a0 * af.cos(),
            a0s: a0 * af.sin(),
            cos_phi,
            sin_phi,
            spec,
        };
        if let Some(kn) = bearing.spec.kn_override_n_per_m1_5 {
            bearing.kn = positive(Field::HertzConstant, kn)?;
        } else {
            bearing.kn = bearing.hertz_at(af).combined;
        }
        Ok(bearing)
    }

    /// The input data.
    pub fn spec(&self) -> &BallBearingSpec {
        &self.spec
    }
    /// Outer-race radius in use (m): `R2` of the data, or the adjusted one (interpretation B).
    pub fn outer_race_radius_m(&self) -> f64 {
        self.outer_race_radius_m
    }
    /// Pitch diameter `dm = R1 + R2` (m).
    pub fn pitch_diameter_m(&self) -> f64 {
        self.pitch_diameter_m
    }
    /// Distance between groove curvature centres at first touch, `A0 = 2RK − dB` (m).
    pub fn a0_m(&self) -> f64 {
        self.a0_m
    }
    /// Diametral clearance `Pd` (m).
    pub fn diametral_clearance_m(&self) -> f64 {
        self.clearance_m
    }
    /// Free (unloaded) contact angle `α_f` (rad).
    pub fn free_contact_angle_rad(&self) -> f64 {
        self.free_contact_angle_rad
    }
    /// Radius of the inner-groove curvature centre `Ri = R1 + RK` (m).
    pub fn inner_groove_centre_radius_m(&self) -> f64 {
        self.inner_groove_centre_radius_m
    }
    /// The contact-angle interpretation in force.
    pub fn interpretation(&self) -> ContactAngleInterpretation {
        self.interpretation
    }
    /// Number of balls.
    pub fn ball_count(&self) -> usize {
        self.cos_phi.len()
    }
    /// The load–deflection constant of one ball in use (N/m^1.5).
    pub fn kn(&self) -> f64 {
        self.kn
    }
    /// `A0 cos α_f` (m).
    pub fn a0c(&self) -> f64 {
        self.a0c
    }
    /// `A0 sin α_f` (m).
    pub fn a0s(&self) -> f64 {
        self.a0s
    }
    /// Cosines and sines of the ball azimuths `2πj/N_B` at cage angle 0.
    pub fn azimuth_tables(&self) -> (&[f64], &[f64]) {
        (&self.cos_phi, &self.sin_phi)
    }
    /// Whether the Hertz constant comes from the configuration rather than Hertz theory.
    pub fn kn_overridden(&self) -> bool {
        self.spec.kn_override_n_per_m1_5.is_some()
    }

    /// Sets the load–deflection constant (N/m^1.5) unless the configuration overrides it.
    pub fn set_kn(&mut self, kn: f64) {
        if !self.kn_overridden() {
            self.kn = kn;
        }
    }

    /// Hertz constants of the inner and outer contacts at contact angle `alpha` (rad).
    ///
    /// Relative curvatures with `γ = dB cos α / dm` and conformity `f = RK/dB`:
    /// inner `(2/dB)/(1 − γ)` (rolling) and `(2 − 1/f)/dB` (transverse); outer `(2/dB)/(1 + γ)`
    /// and `(2 − 1/f)/dB` (Harris & Kotzalas, ch. 2).
    pub fn hertz_at(&self, alpha: f64) -> BallStiffness {
        let db = self.spec.ball_diameter_m;
        let f = self.spec.groove_radius_m / db;
        let gamma = db * alpha.cos() / self.pitch_diameter_m;
        let e_star = contact_modulus(
            self.spec.youngs_modulus_pa,
            self.spec.poisson_ratio,
            self.spec.youngs_modulus_pa,
            self.spec.poisson_ratio,
        );
        let transverse = (2.0 - 1.0 / f) / db;
        let inner = solve_point_contact((2.0 / db) / (1.0 - gamma), transverse, e_star);
        let outer = solve_point_contact((2.0 / db) / (1.0 + gamma), transverse, e_star);
        BallStiffness {
            inner: inner.stiffness_n_per_m1_5,
            outer: outer.stiffness_n_per_m1_5,
            combined: series(inner.stiffness_n_per_m1_5, outer.stiffness_n_per_m1_5),
            inner_ellipticity: inner.ellipticity,
            outer_ellipticity: outer.ellipticity,
        }
    }

    /// The contact ellipses of the inner and outer contacts of a ball carrying `load_n` (N) at
    /// contact angle `alpha` (rad), by Hertz theory from the geometry (also when the
    /// load–deflection constant is overridden: the stresses are the theory's estimate).
    pub fn contact_ellipses_at(&self, alpha: f64, load_n: f64) -> (ContactEllipse, ContactEllipse) {
        let db = self.spec.ball_diameter_m;
        let f = self.spec.groove_radius_m / db;
        let gamma = db * alpha.cos() / self.pitch_diameter_m;
        let nu = self.spec.poisson_ratio;
        let e = self.spec.youngs_modulus_pa;
        let e_star = contact_modulus(e, nu, e, nu);
        let transverse = (2.0 - 1.0 / f) / db;
        let ellipse = |rolling: f64| {
            let c = solve_point_contact(rolling, transverse, e_star);
            contact_ellipse(&c, rolling, transverse, e_star, load_n)
        };
        (
            ellipse((2.0 / db) / (1.0 - gamma)),
            ellipse((2.0 / db) / (1.0 + gamma)),
        )
    }

    /// The Hertz maximum contact pressure of a ball carrying `load_n` (N) at contact angle
    /// `alpha` (rad): the larger of the inner and outer contacts' `p₀ = 3Q / (2π a b)` (Pa), from
    /// [`BallBearing::contact_ellipses_at`]; 0 for `load_n ≤ 0`.
    pub fn max_contact_pressure_pa(&self, alpha: f64, load_n: f64) -> f64 {
        if load_n <= 0.0 {
            return 0.0;
        }
        let (inner, outer) = self.contact_ellipses_at(alpha, load_n);
        inner.max_pressure_pa.max(outer.max_pressure_pa)
    }

    /// Deformation of a ball whose groove centres are `A0` apart at contact angle `α` (pure
    /// thrust geometry): `δ = A0 (cos α_f / cos α − 1)` (m), zero for `α ≤ α_f`.
    pub fn thrust_deformation_m(&self, alpha: f64) -> f64 {
        (self.a0_m * (self.free_contact_angle_rad.cos() / alpha.cos() - 1.0)).max(0.0)
    }

    /// Axial approach under pure thrust that gives contact angle `α`:
    /// `z = A0 sin(α − α_f) / cos α` (m), measured from the touching position.
    pub fn thrust_approach_m(&self, alpha: f64) -> f64 {
        self.a0_m * (alpha - self.free_contact_angle_rad).sin() / alpha.cos()
    }

    /// Contact angle under a pure axial approach `z` (m): `tan α = (A0 sin α_f + z)/(A0 cos α_f)`.
    pub fn thrust_contact_angle_rad(&self, z: f64) -> f64 {
        (self.a0s + z).atan2(self.a0c)
    }

    /// Restoring force `∂U/∂u` for the local displacement `u = (x, y, z, θx, θy)`.
    pub fn reaction(&self, u: &Vec5, cage_angle: f64) -> Vec5 {
        let mut f = [0.0; 5];
        let mut k = ZERO5;
        self.sum_contacts::<false, _>(
            |c, s| self.local_dirs(c, s),
            u,
            0.0,
            cage_angle,
            &mut f,
            &mut k,
        );
        f
    }

    /// Restoring force `∂U/∂u` and tangent stiffness `∂²U/∂u²` in one pass.
    pub fn reaction_and_stiffness(&self, u: &Vec5, cage_angle: f64) -> (Vec5, Mat5) {
        let mut f = [0.0; 5];
        let mut k = ZERO5;
        self.sum_contacts::<true, _>(
            |c, s| self.local_dirs(c, s),
            u,
            0.0,
            cage_angle,
            &mut f,
            &mut k,
        );
        (f, k)
    }

    /// Elastic potential `U = Σ (2/5) Kn δ^{5/2}` (J).
    pub fn potential(&self, u: &Vec5, cage_angle: f64) -> f64 {
        self.ball_states(u, cage_angle)
            .iter()
            .map(|b| hertz_energy(self.kn, b.deformation_m))
            .sum()
    }

    /// Per-ball deformation, load and contact angle.
    pub fn ball_states(&self, u: &Vec5, cage_angle: f64) -> Vec<BallState> {
        let (sc, cc) = cage_angle.sin_cos();
        (0..self.ball_count())
            .map(|j| {
                let (c, s) = rotate(self.cos_phi[j], self.sin_phi[j], cc, sc);
                let (er, ea) = self.local_dirs(c, s);
                let dr = dot(&er, u);
                let da = dot(&ea, u);
                let (ar, aa) = (self.a0c + dr, self.a0s + da);
                let delta = self.deformation(dr, da, ar, aa);
                BallState {
                    azimuth_rad: s.atan2(c).rem_euclid(2.0 * PI),
                    deformation_m: delta,
                    load_n: hertz_load(self.kn, delta),
                    contact_angle_rad: aa.atan2(ar),
                }
            })
            .collect()
    }

    /// Ball direction vectors in the bearing's local `u` space: `∂Ar/∂u` and `∂Aa/∂u`.
    #[inline(always)]
    fn local_dirs(&self, c: f64, s: f64) -> (Vec5, Vec5) {
        let ri = self.inner_groove_centre_radius_m;
        ([c, s, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, ri * s, -ri * c])
    }

    #[inline(always)]
    fn deformation(&self, dr: f64, da: f64, ar: f64, aa: f64) -> f64 {
        let a = (ar * ar + aa * aa).sqrt();
        let excess = 2.0 * self.a0c * dr + dr * dr + 2.0 * self.a0s * da + da * da;
        (excess / (a + self.a0_m)).max(0.0)
    }

    /// The contact kernel shared by the single bearing and the preloaded pair.
    ///
    /// For every ball, `dirs(cos φ, sin φ)` returns the gradients `e_r = ∂Ar/∂q`,
    /// `e_a = ∂Aa/∂q` in whatever coordinates `q` the caller works in (both are constant in `q`:
    /// `Ar`, `Aa` are affine), and `axial_offset` is added to `Aa` (the preload approach).
    /// Accumulates `f += Σ Q ∂A/∂q` and, when `WITH_K`, `k += Σ ∂²U/∂q²` with
    /// `∂²U/∂q² = (3/2 Kn δ^{1/2} − Q/A) g gᵀ + (Q/A)(e_r e_rᵀ + e_a e_aᵀ)`, `g = ∂A/∂q`.
    #[inline(always)]
    pub(crate) fn sum_contacts<const WITH_K: bool, D: Fn(f64, f64) -> (Vec5, Vec5)>(
        &self,
        dirs: D,
        q: &Vec5,
        axial_offset: f64,
        cage_angle: f64,
        f: &mut Vec5,
        k: &mut Mat5,
    ) {
        let rotated = cage_angle != 0.0;
        let (sc, cc) = if rotated {
            cage_angle.sin_cos()
        } else {
            (0.0, 1.0)
        };
        for j in 0..self.cos_phi.len() {
            let (c, s) = if rotated {
                rotate(self.cos_phi[j], self.sin_phi[j], cc, sc)
            } else {
                (self.cos_phi[j], self.sin_phi[j])
            };
            let (er, ea) = dirs(c, s);
            let dr = dot(&er, q);
            let da = dot(&ea, q) + axial_offset;
            let ar = self.a0c + dr;
            let aa = self.a0s + da;
            let a2 = ar * ar + aa * aa;
            let a = a2.sqrt();
            let excess = 2.0 * self.a0c * dr + dr * dr + 2.0 * self.a0s * da + da * da;
            if excess <= 0.0 {
                continue;
            }
            let delta = excess / (a + self.a0_m);
            let (load, load_slope) = hertz_load_and_stiffness_in_contact(self.kn, delta);
            let inv_a = 1.0 / a;
            let (gr, ga) = (ar * inv_a, aa * inv_a);
            for i in 0..5 {
                f[i] += load * (gr * er[i] + ga * ea[i]);
            }
            if WITH_K {
                let c1 = load_slope - load * inv_a;
                let c2 = load * inv_a;
                let a_rr = c1 * gr * gr + c2;
                let a_ra = c1 * gr * ga;
                let a_aa = c1 * ga * ga + c2;
                let mut u = [0.0; 5];
                let mut w = [0.0; 5];
                for i in 0..5 {
                    u[i] = a_rr * er[i] + a_ra * ea[i];
                    w[i] = a_ra * er[i] + a_aa * ea[i];
                }
                for i in 0..5 {
                    for jj in 0..5 {
                        k[i][jj] += er[i] * u[jj] + ea[i] * w[jj];
                    }
                }
            }
        }
    }
}

#[inline(always)]
fn rotate(c0: f64, s0: f64, cc: f64, sc: f64) -> (f64, f64) {
    (c0 * cc - s0 * sc, s0 * cc + c0 * sc)
}

#[inline(always)]
fn dot(a: &Vec5, b: &Vec5) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::linalg::max_abs;

    fn bearing() -> BallBearing {
        BallBearing::new(BallBearingSpec::paper()).unwrap()
    }

    #[test]
    fn paper_geometry() {
        let b = bearing();
        assert!((b.pitch_diameter_m() - 43.5167e-3).abs() < 1e-12);
        assert!((b.a0_m() - 0.35e-3).abs() < 1e-12);
        assert!((b.diametral_clearance_m() - 13.4e-6).abs() < 1e-10);
        let af = b.free_contact_angle_rad().to_degrees();
        assert!((af - 11.23).abs() < 0.01, "free contact angle {af}");
    }

    #[test]
    fn hertz_constant_is_plausible_and_inner_is_stiffer_than_outer_in_compliance() {
        let b = bearing();
        let h = b.hertz_at(15f64.to_radians());
        // Inner race convex in rolling direction: more curvature, smaller K than the outer.
        assert!(h.inner < h.outer);
        assert!(h.combined < h.inner && h.combined > 0.3 * h.inner);
        // Order of magnitude for an 11.5 mm steel ball with 51.5 % conformity: ~1e10 N/m^1.5.
        assert!(h.combined > 3e9 && h.combined < 3e10, "{}", h.combined);
    }

    #[test]
    fn hamrock_brewe_closed_form_deflection_agrees() {
        // Hamrock & Brewe (1983) closed-form approximations for the deflection of an
        // elliptical contact: δ = ℱ [ (9/(2ℰR)) (W/(π k E'))² ]^{1/3}, with
        // k = 1.0339 (Ry/Rx)^0.636, ℰ = 1.0003 + 0.5968 Rx/Ry, ℱ = 1.5277 + 0.6023 ln(Ry/Rx),
        // 1/R = 1/Rx + 1/Ry, E' = 2 E*. Stated accuracy: a few per cent.
        let b = bearing();
        let alpha = 15f64.to_radians();
        let h = b.hertz_at(alpha);
        let db = b.spec().ball_diameter_m;
        let f = b.spec().groove_radius_m / db;
        let gamma = db * alpha.cos() / b.pitch_diameter_m();
        let e_prime = 2.0 * contact_modulus(2.1e11, 0.3, 2.1e11, 0.3);
        let kn_hb = |kx: f64, ky: f64| {
            let (rx, ry) = (1.0 / kx, 1.0 / ky); // Rx < Ry: rolling direction is more curved
            let r = 1.0 / (kx + ky);
            let k = 1.0339 * (ry / rx).powf(0.636);
            let e = 1.0003 + 0.5968 * rx / ry;
            let ff = 1.5277 + 0.6023 * (ry / rx).ln();
            // δ = ℱ (9/(2ℰR))^{1/3} (W/(π k E'))^{2/3}  ⇒  W = K δ^{3/2}
            let c = ff
                * (9.0 / (2.0 * e * r)).powf(1.0 / 3.0)
                * (1.0 / (PI * k * e_prime)).powf(2.0 / 3.0);
            c.powf(-1.5)
        };
        let transverse = (2.0 - 1.0 / f) / db;
        let ki = kn_hb((2.0 / db) / (1.0 - gamma), transverse);
        let ko = kn_hb((2.0 / db) / (1.0 + gamma), transverse);
        assert!(
            (h.inner / ki - 1.0).abs() < 0.04,
            "inner {} vs HB {}",
            h.inner,
            ki
        );
        assert!(
            (h.outer / ko - 1.0).abs() < 0.04,
            "outer {} vs HB {}",
            h.outer,
            ko
        );
    }

    #[test]
    fn contact_pressure_agrees_with_hamrock_brewe_closed_form() {
        // Hamrock & Brewe (1983): D_y = 2 (6 k² ℰ W R / (π E'))^{1/3},
        // D_x = 2 (6 ℰ W R / (π k E'))^{1/3}, p_max = 6 W / (π D_x D_y); a few per cent.
        let b = bearing();
        let alpha = 15f64.to_radians();
        let db = b.spec().ball_diameter_m;
        let f = b.spec().groove_radius_m / db;
        let gamma = db * alpha.cos() / b.pitch_diameter_m();
        let e_prime = 2.0 * contact_modulus(2.1e11, 0.3, 2.1e11, 0.3);
        let transverse = (2.0 - 1.0 / f) / db;
        let w = 156.0;
        let (inner, outer) = b.contact_ellipses_at(alpha, w);
        for (kx, ellipse) in [
            ((2.0 / db) / (1.0 - gamma), inner),
            ((2.0 / db) / (1.0 + gamma), outer),
        ] {
            let (rx, ry) = (1.0 / kx, 1.0 / transverse);
            let r = 1.0 / (kx + transverse);
            let k = 1.0339 * (ry / rx).powf(0.636);
            let e = 1.0003 + 0.5968 * rx / ry;
            let dy = 2.0 * (6.0 * k * k * e * w * r / (PI * e_prime)).cbrt();
            let dx = 2.0 * (6.0 * e * w * r / (PI * k * e_prime)).cbrt();
            let p = 6.0 * w / (PI * dx * dy);
            assert!(
                (ellipse.max_pressure_pa / p - 1.0).abs() < 0.03,
                "{} vs HB {p}",
                ellipse.max_pressure_pa
            );
            assert!((ellipse.semi_major_m / (dy / 2.0) - 1.0).abs() < 0.03);
            assert!((ellipse.semi_minor_m / (dx / 2.0) - 1.0).abs() < 0.03);
        }
        // the inner contact (more curved) carries the higher pressure
        assert!(inner.max_pressure_pa > outer.max_pressure_pa);
    }

    #[test]
    fn balls_fit_on_the_pitch_circle_up_to_the_chord_limit() {
        // paper bearing: dm = 43.517 mm, dB = 11.51 mm; dm sin(π/11) = 12.26 mm > dB,
        // dm sin(π/12) = 11.26 mm < dB
        for (n, fits) in [
            (3, true),
            (11, true),
            (12, false),
            (30, false),
            (usize::MAX, false),
        ] {
            let mut s = BallBearingSpec::paper();
            s.ball_count = n;
            let r = BallBearing::new(s);
            assert_eq!(r.is_ok(), fits, "{n} balls");
            if let Err(e) = r {
                assert_eq!(e.field(), Some(Field::BallCount), "{e}");
                assert!(e.to_string().contains("at most 11"), "{e}");
            }
        }
        assert_eq!(max_balls(43.517e-3, 11.51e-3), 11);
    }

    #[test]
    fn the_groove_must_conform_to_the_ball() {
        for (rk, ok) in [
            (5.76e-3, true),
            (11.5e-3, true),
            (11.52e-3, false),
            (1.0, false),
        ] {
            let mut s = BallBearingSpec::paper();
            s.groove_radius_m = rk;
            let r = BallBearing::new(s);
            assert_eq!(r.is_ok(), ok, "RK = {rk}: {r:?}");
            if let Err(e) = r {
                assert_eq!(e.field(), Some(Field::GrooveRadius), "{e}");
            }
        }
    }

    /// Central differences of `reaction` against the analytic stiffness.
    fn check_stiffness(b: &BallBearing, u: &Vec5, cage: f64) {
        let (_, k) = b.reaction_and_stiffness(u, cage);
        let scale = max_abs(&k);
        let steps = [1e-9, 1e-9, 1e-9, 1e-7, 1e-7];
        for j in 0..5 {
            let (mut up, mut dn) = (*u, *u);
            up[j] += steps[j];
            dn[j] -= steps[j];
            let (fu, fd) = (b.reaction(&up, cage), b.reaction(&dn, cage));
            for i in 0..5 {
                let fd_k = (fu[i] - fd[i]) / (2.0 * steps[j]);
                // compare per column against that column's scale (units differ by Ri)
                let col: f64 = (0..5)
                    .map(|r| k[r][j].abs())
                    .fold(0.0, f64::max)
                    .max(1e-6 * scale);
                assert!(
                    (fd_k - k[i][j]).abs() < 1e-6 * col,
                    "K[{i}][{j}]: analytic {} vs FD {fd_k} at u = {u:?}",
                    k[i][j]
                );
            }
        }
    }

    #[test]
    fn analytic_stiffness_matches_finite_differences() {
        let b = bearing();
        let z0 = b.thrust_approach_m(15f64.to_radians());
        // preloaded, centred
        check_stiffness(&b, &[0.0, 0.0, z0, 0.0, 0.0], 0.0);
        // small radial offset and tilt, all balls loaded
        check_stiffness(&b, &[2e-6, -1e-6, z0, 1e-5, 2e-5], 0.3);
        // beyond contact loss: radial displacement of order z0 unloads some balls
        let u = [1.2 * z0, 0.4 * z0, z0, 2e-4, -1e-4];
        let loaded = b
            .ball_states(&u, 0.1)
            .iter()
            .filter(|s| s.load_n > 0.0)
            .count();
        assert!(
            loaded > 0 && loaded < b.ball_count(),
            "{loaded} balls loaded"
        );
        check_stiffness(&b, &u, 0.1);
    }

    #[test]
    fn force_is_gradient_of_potential() {
        let b = bearing();
        let z0 = b.thrust_approach_m(15f64.to_radians());
        let u = [3e-6, 1e-6, z0, -4e-5, 3e-5];
        let f = b.reaction(&u, 0.2);
        let steps = [1e-9, 1e-9, 1e-9, 1e-7, 1e-7];
        for j in 0..5 {
            let (mut up, mut dn) = (u, u);
            up[j] += steps[j];
            dn[j] -= steps[j];
            let g = (b.potential(&up, 0.2) - b.potential(&dn, 0.2)) / (2.0 * steps[j]);
            assert!(
                (g - f[j]).abs() < 1e-5 * f.iter().map(|x| x.abs()).fold(0.0, f64::max),
                "{j}: {g} vs {}",
                f[j]
            );
        }
    }

    /// Harris & Kotzalas, *Rolling Bearing Analysis*, 5th ed., vol. 1, eqs. 7.37–7.39 (pure
    /// thrust on an angular-contact bearing): `Fa = N_B Kn (B D)^{3/2} sin α
    /// (cos α°/cos α − 1)^{3/2}` and `δa = B D sin(α − α°)/cos α`, with `B D = A0`. Solved for
    /// α here by Newton–Raphson as Harris does, independently of the vector model.
    #[test]
    fn pure_thrust_matches_harris_closed_form() {
        let b = bearing();
        let n = b.ball_count() as f64;
        let (kn, a0, af) = (b.kn(), b.a0_m(), b.free_contact_angle_rad());
        for &fa in &[50.0, 228.0, 1000.0, 5000.0] {
            let g = |a: f64| {
                n * kn * a0.powf(1.5) * a.sin() * (af.cos() / a.cos() - 1.0).powf(1.5) - fa
            };
            let mut alpha = af + 0.1;
            for _ in 0..60 {
                let h = 1e-7;
                let step = g(alpha) / ((g(alpha + h) - g(alpha - h)) / (2.0 * h));
                alpha -= step;
                if step.abs() < 1e-15 {
                    break;
                }
            }
            let dz = a0 * (alpha - af).sin() / alpha.cos();
            let f = b.reaction(&[0.0, 0.0, dz, 0.0, 0.0], 0.0);
            assert!(
                (f[2] - fa).abs() < 1e-9 * fa,
                "Fa = {fa}: vector model {}",
                f[2]
            );
            assert!(f[0].abs() < 1e-9 * fa && f[1].abs() < 1e-9 * fa);
            assert!(f[3].abs() < 1e-9 * fa && f[4].abs() < 1e-9 * fa);
            for s in b.ball_states(&[0.0, 0.0, dz, 0.0, 0.0], 0.0) {
                assert!((s.contact_angle_rad - alpha).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn ball_set_rotated_by_its_pitch_is_the_same_bearing() {
        let b = bearing();
        let z0 = b.thrust_approach_m(15f64.to_radians());
        let u = [8e-6, -5e-6, z0, 3e-5, -7e-5];
        let pitch = 2.0 * PI / b.ball_count() as f64;
        let (f0, k0) = b.reaction_and_stiffness(&u, 0.37);
        let (f1, k1) = b.reaction_and_stiffness(&u, 0.37 + pitch);
        let fs = f0.iter().map(|x| x.abs()).fold(0.0, f64::max);
        for i in 0..5 {
            assert!((f0[i] - f1[i]).abs() < 1e-10 * fs);
        }
        assert!(crate::numerics::linalg::max_abs_diff(&k0, &k1) < 1e-10 * max_abs(&k0));
    }

    #[test]
    fn rotating_load_and_balls_together_rotates_the_force() {
        let b = bearing();
        let z0 = b.thrust_approach_m(15f64.to_radians());
        let beta: f64 = 0.7;
        let (sb, cb) = beta.sin_cos();
        let u = [6e-6, 2e-6, z0, 4e-5, -1e-5];
        // rotate (x, y) and (θx, θy) by β about z
        let ur = [
            cb * u[0] - sb * u[1],
            sb * u[0] + cb * u[1],
            u[2],
            cb * u[3] - sb * u[4],
            sb * u[3] + cb * u[4],
        ];
        let f = b.reaction(&u, 0.1);
        let fr = b.reaction(&ur, 0.1 + beta);
        let expect = [
            cb * f[0] - sb * f[1],
            sb * f[0] + cb * f[1],
            f[2],
            cb * f[3] - sb * f[4],
            sb * f[3] + cb * f[4],
        ];
        for i in 0..5 {
            assert!((fr[i] - expect[i]).abs() < 1e-9 * f[2].abs(), "{i}");
        }
    }

    #[test]
    fn centred_preload_gives_isotropic_linear_stiffness() {
        let b = bearing();
        let z0 = b.thrust_approach_m(15f64.to_radians());
        for cage in [0.0, 0.2, 1.1] {
            let (_, k) = b.reaction_and_stiffness(&[0.0, 0.0, z0, 0.0, 0.0], cage);
            assert!((k[0][0] - k[1][1]).abs() < 1e-9 * k[0][0]);
            assert!(k[0][1].abs() < 1e-9 * k[0][0]);
            assert!((k[3][3] - k[4][4]).abs() < 1e-9 * k[3][3]);
        }
    }

    #[test]
    fn invalid_data_is_rejected_with_the_key() {
        type Case = (fn(&mut BallBearingSpec), Field);
        let cases: Vec<Case> = vec![
            (|s| s.ball_count = 2, Field::BallCount),
            (|s| s.groove_radius_m = 5.0e-3, Field::GrooveRadius),
            (|s| s.outer_race_radius_m = 27.0e-3, Field::OuterRaceRadius),
            (|s| s.poisson_ratio = 0.5, Field::PoissonRatio),
            (|s| s.youngs_modulus_pa = f64::NAN, Field::YoungsModulus),
            (
                |s| s.kn_override_n_per_m1_5 = Some(-1.0),
                Field::HertzConstant,
            ),
        ];
        for (mutate, field) in cases {
            let mut s = BallBearingSpec::paper();
            mutate(&mut s);
            let err = BallBearing::new(s).unwrap_err();
            assert_eq!(err.field(), Some(field), "{err}");
            assert!(err.to_string().starts_with(field.path()), "{err}");
        }
    }

    #[test]
    fn interpretation_b_adjusts_the_outer_radius() {
        let mut s = BallBearingSpec::paper();
        s.free_contact_angle_deg = Some(15.0);
        let b = BallBearing::new(s).unwrap();
        assert_eq!(
            b.interpretation(),
            ContactAngleInterpretation::GivenFreeAngleOuterRadiusAdjusted
        );
        assert!((b.free_contact_angle_rad().to_degrees() - 15.0).abs() < 1e-10);
        assert!(b.outer_race_radius_m() > 27.5167e-3);
    }
}

#[cfg(test)]
mod proptests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// With the rings pulled apart axially beyond the clearance no ball touches.
        #[test]
        fn no_force_inside_the_clearance(x in -2e-6f64..2e-6, y in -2e-6f64..2e-6, z in -1e-4f64..-7e-5, cage in 0.0f64..6.3) {
            let b = BallBearing::new(BallBearingSpec::paper()).unwrap();
            let (f, k) = b.reaction_and_stiffness(&[x, y, z, 0.0, 0.0], cage);
            prop_assert!(f.iter().all(|v| *v == 0.0));
            prop_assert!(k.iter().flatten().all(|v| *v == 0.0));
        }

        /// The tangent stiffness is symmetric (it is a Hessian) everywhere.
        #[test]
        fn stiffness_is_symmetric(x in -3e-5f64..3e-5, y in -3e-5f64..3e-5, z in -1e-5f64..5e-5, tx in -1e-3f64..1e-3, ty in -1e-3f64..1e-3) {
            let b = BallBearing::new(BallBearingSpec::paper()).unwrap();
            let (_, k) = b.reaction_and_stiffness(&[x, y, z, tx, ty], 0.0);
            let s = crate::numerics::linalg::max_abs(&k).max(1.0);
            for i in 0..5 { for j in 0..5 { prop_assert!((k[i][j] - k[j][i]).abs() <= 1e-12 * s); } }
        }
    }
}
