//! The back-to-back preloaded pair of identical ball bearings, and the isotropic linear support
//! used to compare with linear codes.
//!
//! # Conventions
//! Bearing A sits at ζ = 0, bearing B at ζ = l. Both local frames share the global x, y and the
//! ball azimuth φ (from +x towards +y); B's frame is mirrored in z. With the shaft coordinates
//! `q = [x1, y1, x2, y2, z]` and tilts `θx = (y1 − y2)/l`, `θy = (x2 − x1)/l`:
//!
//! - bearing A: `u_A = (x1, y1, z0 + z, θx, θy)`;
//! - bearing B: `u_B = (x2, y2, z0 − z, −θx, −θy)`;
//!
//! so that +z closes A and opens B, and each load line meets the shaft axis outside the span
//! (back-to-back, "O" arrangement). `z0` is the axial approach of each bearing under the preload,
//! from the touching position. With `tilt = false` ("point bearings") the rings do not tilt:
//! `θ` is dropped from both.
//!
//! The restoring force on the shaft is `K(q) = ∂(U_A + U_B)/∂q − K(0)`: the preload is internal
//! (a spacer or nut holds it), and subtracting the balance at `q = 0` (zero to round-off for a
//! full ball set) makes `q = 0` the preloaded equilibrium without gravity.
//!
//! Rotating cage: ball azimuths `φ_j(t) = φ0 + ω_c t + 2πj/N_B` with
//! `ω_c = Ω (1 − dB cos α0 / dm) / 2` (inner ring rotating, outer fixed, pure rolling).

use super::bearing::{BallBearing, BallBearingSpec};
use super::error::{finite, positive, Field, ModelError};
use super::hertz::{hertz_load, hertz_load_in_contact};
use crate::numerics::linalg::{Mat5, Vec5, ZERO5};

/// How the preload is given.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Preload {
    /// Axial force of each bearing `Fa0` (N). (serde: `force_n`)
    #[cfg_attr(feature = "serde", serde(rename = "force_n"))]
    ForceN(f64),
    /// Axial approach of each bearing from the touching position `z0` (m). (serde:
    /// `axial_approach_m`)
    #[cfg_attr(feature = "serde", serde(rename = "axial_approach_m"))]
    AxialApproachM(f64),
    /// Contact angle under the preload `α0` (deg). (serde: `contact_angle_deg`)
    #[cfg_attr(feature = "serde", serde(rename = "contact_angle_deg"))]
    ContactAngleDeg(f64),
}

/// Ball positions in time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Cage {
    /// Balls at fixed azimuths (the seed paper's model: `K` depends on `q` only).
    Fixed,
    /// Cage turning at `ω_c`: adds the varying-compliance excitation at `N_B ω_c`.
    Rotating,
}

/// Data of the preloaded pair.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct PairSpec {
    /// The bearing (both are identical).
    pub bearing: BallBearingSpec,
    /// The preload.
    pub preload: Preload,
    /// Whether the inner rings tilt with the shaft (moment stiffness); `false` = point bearings.
    pub tilt: bool,
    /// Fixed or rotating cage.
    pub cage: Cage,
    /// Azimuth of ball 0 at t = 0 (deg).
    pub cage_phase_deg: f64,
}

impl PairSpec {
    /// The seed paper's pair: its bearing, 15° contact angle under preload, tilting rings,
    /// fixed cage.
    pub fn paper() -> Self {
        PairSpec {
            bearing: BallBearingSpec::paper(),
            preload: Preload::ContactAngleDeg(15.0),
            tilt: true,
            cage: Cage::Fixed,
            cage_phase_deg: 0.0,
        }
    }
}

/// The preloaded state of each bearing of the pair (pure thrust, rings centred).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PreloadState {
    /// Axial force `Fa0` (N).
    pub force_n: f64,
    /// Axial approach `z0` from the touching position (m).
    pub axial_approach_m: f64,
    /// Contact angle `α0` (rad).
    pub contact_angle_rad: f64,
    /// Load of each ball `Q0` (N).
    pub ball_load_n: f64,
    /// Elastic deformation of each ball `δ0` (m).
    pub deformation_m: f64,
}

/// The contact of one ball at an instant, by the kinematics of the force law
/// ([`PreloadedPair::force`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallContact {
    /// Azimuth φ of the ball (rad, from +x towards +y, in `[0, 2π)`).
    pub azimuth_rad: f64,
    /// Signed deflection `δ = A − A0` (m): the elastic deformation when `δ > 0` (in contact),
    /// minus the gap between ball and races when `δ ≤ 0` (no contact).
    pub deflection_m: f64,
    /// Its rate `dδ/dt` (m/s): the approach speed of the contact (positive closing), with the
    /// motion of the ball's azimuth in a rotating cage.
    pub deflection_rate_m_s: f64,
    /// Normal load `Q = Kn δ^{3/2}` for `δ > 0`, 0 otherwise (N).
    pub load_n: f64,
    /// Contact angle `α = atan2(Aa, Ar)` (rad).
    pub contact_angle_rad: f64,
}

/// The kinematics of one ball's contact ([`PreloadedPair::contact_kinematics`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BallKinematics {
    /// Signed deflection `A − A0` (m).
    pub deflection_m: f64,
    /// Its rate (m/s).
    pub deflection_rate_m_s: f64,
    /// Radial component `Ar` of the groove-centre distance (m).
    pub radial_m: f64,
    /// Axial component `Aa` (m).
    pub axial_m: f64,
}

impl BallContact {
    /// The Hertz maximum contact pressure of this ball, the larger of its inner and outer
    /// contacts, `p_max = 3Q / (2π a b)` (Pa) with the contact ellipses of `bearing` at the
    /// ball's contact angle ([`BallBearing::max_contact_pressure_pa`]); 0 out of contact.
    pub fn max_contact_pressure_pa(&self, bearing: &BallBearing) -> f64 {
        bearing.max_contact_pressure_pa(self.contact_angle_rad, self.load_n)
    }
}

/// The preloaded back-to-back pair.
#[derive(Debug, Clone, PartialEq)]
pub struct PreloadedPair {
    bearing: BallBearing,
    preload: PreloadState,
    span_m: f64,
    tilt: bool,
    cage: Cage,
    cage_phase_rad: f64,
    cage_speed_ratio: f64,
    balance: Vec5,
}

impl PreloadedPair {
    /// Builds the pair for a shaft of span `span_m` (m): validates, resolves the preload (the
    /// Hertz constant is evaluated at the loaded contact angle α0) and balances `K(0) = 0`.
    pub fn new(spec: &PairSpec, span_m: f64) -> Result<Self, ModelError> {
        let mut bearing = BallBearing::new(spec.bearing.clone())?;
        let phase = finite(Field::CagePhase, spec.cage_phase_deg)?.to_radians();
        let preload = resolve_preload(&mut bearing, spec.preload)?;
        let cage_speed_ratio = 0.5
            * (1.0
                - spec.bearing.ball_diameter_m * preload.contact_angle_rad.cos()
                    / bearing.pitch_diameter_m());
        let mut pair = PreloadedPair {
            bearing,
            preload,
            span_m,
            tilt: spec.tilt,
            cage: spec.cage,
            cage_phase_rad: phase,
            cage_speed_ratio,
            balance: [0.0; 5],
        };
        // the balance is taken with the fast kernel, so that K(0) = 0 exactly on the hot path
        pair.balance = pair.force(&[0.0; 5], phase);
        Ok(pair)
    }

    /// One bearing of the pair.
    pub fn bearing(&self) -> &BallBearing {
        &self.bearing
    }
    /// The preload state.
    pub fn preload(&self) -> &PreloadState {
        &self.preload
    }
    /// Whether the rings tilt with the shaft.
    pub fn tilt(&self) -> bool {
        self.tilt
    }
    /// The cage model.
    pub fn cage(&self) -> Cage {
        self.cage
    }
    /// Cage speed per unit spin, `ω_c / Ω` (the fundamental train frequency ratio).
    pub fn cage_speed_ratio(&self) -> f64 {
        self.cage_speed_ratio
    }

    /// Azimuth of ball 0 at time `t` (s) for spin `spin` (rad/s).
    pub fn cage_angle(&self, spin: f64, t: f64) -> f64 {
        match self.cage {
            Cage::Fixed => self.cage_phase_rad,
            Cage::Rotating => self.cage_phase_rad + self.cage_speed_ratio * spin * t,
        }
    }

    /// Angular speed of the cage `dφ/dt` (rad/s) at spin `spin` (rad/s): `ω_c` for a rotating
    /// cage, 0 for a fixed one.
    pub fn cage_rate(&self, spin: f64) -> f64 {
        match self.cage {
            Cage::Fixed => 0.0,
            Cage::Rotating => self.cage_speed_ratio * spin,
        }
    }

    /// Visits the contact of every ball of both bearings for the shaft state `q` (m),
    /// `v = q̇` (m/s), with ball 0 at azimuth `cage_angle` (rad) turning at `cage_rate`
    /// (rad/s, [`PreloadedPair::cage_rate`]): `visit(bearing, ball, contact)` with bearing 0 = A
    /// and 1 = B, balls in the order of the force law.
    ///
    /// The deflection is the force law's own, `δ = (dr (2 A0 cos α_f + dr) + da (2 A0 sin α_f +
    /// da)) / (A + A0)` (see [`super::bearing`]), with
    /// `dr = x cos φ + y sin φ` and `da = ±(z0 + z) ± Ri/l ((x1 − x2) cos φ + (y1 − y2) sin φ)`
    /// as in [`PreloadedPair::force`]; its rate is `dA/dt = (Ar dAr/dt + Aa dAa/dt) / A`, where
    /// `dAr/dt` and `dAa/dt` include the turning azimuth, `dφ/dt = cage_rate`. Allocates
    /// nothing.
    pub fn for_each_ball_contact(
        &self,
        q: &Vec5,
        v: &Vec5,
        cage_angle: f64,
        cage_rate: f64,
        mut visit: impl FnMut(usize, usize, &BallContact),
    ) {
        let kn = self.bearing.kn();
        let n = self.bearing.ball_count() as f64;
        let tau = 2.0 * std::f64::consts::PI;
        self.contact_kinematics(q, v, cage_angle, cage_rate, |side, j, k| {
            let contact = BallContact {
                azimuth_rad: (cage_angle + tau * j as f64 / n).rem_euclid(tau),
                deflection_m: k.deflection_m,
                deflection_rate_m_s: k.deflection_rate_m_s,
                load_n: hertz_load(kn, k.deflection_m),
                contact_angle_rad: k.axial_m.atan2(k.radial_m),
            };
            visit(side, j, &contact);
        });
    }

    /// The kinematic kernel of [`PreloadedPair::for_each_ball_contact`]: the deflection, its
    /// rate and the components `(Ar, Aa)` of the groove-centre distance, without the load or
    /// the contact angle's `atan2`.
    #[inline]
    pub(crate) fn contact_kinematics(
        &self,
        q: &Vec5,
        v: &Vec5,
        cage_angle: f64,
        cage_rate: f64,
        mut visit: impl FnMut(usize, usize, &BallKinematics),
    ) {
        let b = &self.bearing;
        let (a0c, a0s, a0) = (b.a0c(), b.a0s(), b.a0_m());
        let r = if self.tilt {
            b.inner_groove_centre_radius_m() / self.span_m
        } else {
            0.0
        };
        let z0 = self.preload.axial_approach_m;
        let (dx, dy) = (q[0] - q[2], q[1] - q[3]);
        let (dvx, dvy) = (v[0] - v[2], v[1] - v[3]);
        let (sc, cc) = cage_angle.sin_cos();
        let (cos_phi, sin_phi) = b.azimuth_tables();
        for (j, (&c0, &s0)) in cos_phi.iter().zip(sin_phi).enumerate() {
            let (c, s) = (c0 * cc - s0 * sc, s0 * cc + c0 * sc);
            let tilt = r * (c * dx + s * dy);
            let tilt_rate = r * (c * dvx + s * dvy) + r * cage_rate * (c * dy - s * dx);
            let sides = [
                (
                    c * q[0] + s * q[1],
                    c * v[0] + s * v[1] + cage_rate * (c * q[1] - s * q[0]),
                    z0 + q[4] + tilt,
                    v[4] + tilt_rate,
                ),
                (
                    c * q[2] + s * q[3],
                    c * v[2] + s * v[3] + cage_rate * (c * q[3] - s * q[2]),
                    z0 - q[4] - tilt,
                    -v[4] - tilt_rate,
                ),
            ];
            for (side, (dr, dr_rate, da, da_rate)) in sides.into_iter().enumerate() {
                let excess = dr * (2.0 * a0c + dr) + da * (2.0 * a0s + da);
                let (ar, aa) = (a0c + dr, a0s + da);
                let a = (ar * ar + aa * aa).sqrt();
                let k = BallKinematics {
                    deflection_m: excess / (a + a0),
                    deflection_rate_m_s: (ar * dr_rate + aa * da_rate) / a,
                    radial_m: ar,
                    axial_m: aa,
                };
                visit(side, j, &k);
            }
        }
    }

    /// [`PreloadedPair::for_each_ball_contact`] collected: the contacts of the balls of
    /// bearing A and of bearing B.
    pub fn ball_contacts(
        &self,
        q: &Vec5,
        v: &Vec5,
        cage_angle: f64,
        cage_rate: f64,
    ) -> [Vec<BallContact>; 2] {
        let n = self.bearing.ball_count();
        let mut out = [Vec::with_capacity(n), Vec::with_capacity(n)];
        self.for_each_ball_contact(q, v, cage_angle, cage_rate, |side, _, c| out[side].push(*c));
        out
    }

    /// Restoring force `K(q)` (N) at cage angle `cage_angle` (rad).
    ///
    /// The hot path of time integration: both bearings in one pass over the shared ball
    /// azimuths, with the sparse structure of the direction vectors written out (see
    /// [`PreloadedPair::force_generic`] for the plain form it is tested against).
    #[inline]
    pub fn force(&self, q: &Vec5, cage_angle: f64) -> Vec5 {
        let b = &self.bearing;
        let (a0c, a0s, a0, kn) = (b.a0c(), b.a0s(), b.a0_m(), b.kn());
        let r = if self.tilt {
            b.inner_groove_centre_radius_m() / self.span_m
        } else {
            0.0
        };
        let z0 = self.preload.axial_approach_m;
        let (dx, dy) = (q[0] - q[2], q[1] - q[3]);
        let (za, zb) = (z0 + q[4], z0 - q[4]);
        let rotated = cage_angle != 0.0;
        let (sc, cc) = if rotated {
            cage_angle.sin_cos()
        } else {
            (0.0, 1.0)
        };
        // per bearing: Σ P c, Σ P s, Σ Q c, Σ Q s, Σ Q with P = Q_n Ar/A, Q = Q_n Aa/A
        let mut sa = [0.0; 5];
        let mut sb = [0.0; 5];
        let (cos_phi, sin_phi) = b.azimuth_tables();
        for (&c0, &s0) in cos_phi.iter().zip(sin_phi) {
            let (c, s) = if rotated {
                (c0 * cc - s0 * sc, s0 * cc + c0 * sc)
            } else {
                (c0, s0)
            };
            let tilt = r * (c * dx + s * dy);
            for (dr, da, acc) in [
                (c * q[0] + s * q[1], za + tilt, &mut sa),
                (c * q[2] + s * q[3], zb - tilt, &mut sb),
            ] {
                let excess = dr * (2.0 * a0c + dr) + da * (2.0 * a0s + da);
                if excess <= 0.0 {
                    continue;
                }
                let (ar, aa) = (a0c + dr, a0s + da);
                let a = (ar * ar + aa * aa).sqrt();
                let delta = excess / (a + a0);
                let load_over_a = hertz_load_in_contact(kn, delta) / a;
                let (p, qa) = (load_over_a * ar, load_over_a * aa);
                acc[0] += p * c;
                acc[1] += p * s;
                acc[2] += qa * c;
                acc[3] += qa * s;
                acc[4] += qa;
            }
        }
        let bal = &self.balance;
        [
            sa[0] + r * (sa[2] - sb[2]) - bal[0],
            sa[1] + r * (sa[3] - sb[3]) - bal[1],
            sb[0] - r * (sa[2] - sb[2]) - bal[2],
            sb[1] - r * (sa[3] - sb[3]) - bal[3],
            sa[4] - sb[4] - bal[4],
        ]
    }

    /// The restoring force by the general contact kernel (the reference for
    /// [`PreloadedPair::force`]).
    pub fn force_generic(&self, q: &Vec5, cage_angle: f64) -> Vec5 {
        let mut f = [0.0; 5];
        let mut k = ZERO5;
        self.accumulate::<false>(q, cage_angle, &mut f, &mut k);
        for (fi, b) in f.iter_mut().zip(&self.balance) {
            *fi -= b;
        }
        f
    }

    /// Restoring force `K(q)` (N) and tangent stiffness `∂K/∂q` (N/m) in one pass.
    pub fn force_and_stiffness(&self, q: &Vec5, cage_angle: f64) -> (Vec5, Mat5) {
        let mut f = [0.0; 5];
        let mut k = ZERO5;
        self.accumulate::<true>(q, cage_angle, &mut f, &mut k);
        for (fi, b) in f.iter_mut().zip(&self.balance) {
            *fi -= b;
        }
        (f, k)
    }

    /// Elastic potential of both bearings, minus the work of the balance force (J).
    pub fn potential(&self, q: &Vec5, cage_angle: f64) -> f64 {
        let (ua, ub) = self.local_displacements(q);
        self.bearing.potential(&ua, cage_angle) + self.bearing.potential(&ub, cage_angle)
            - self.balance.iter().zip(q).map(|(b, x)| b * x).sum::<f64>()
    }

    /// Local displacements `(u_A, u_B)` of the two bearings for shaft coordinates `q`.
    pub fn local_displacements(&self, q: &Vec5) -> (Vec5, Vec5) {
        let (tx, ty) = if self.tilt {
            ((q[1] - q[3]) / self.span_m, (q[2] - q[0]) / self.span_m)
        } else {
            (0.0, 0.0)
        };
        let z0 = self.preload.axial_approach_m;
        (
            [q[0], q[1], z0 + q[4], tx, ty],
            [q[2], q[3], z0 - q[4], -tx, -ty],
        )
    }

    #[inline(always)]
    fn accumulate<const WITH_K: bool>(&self, q: &Vec5, cage: f64, f: &mut Vec5, k: &mut Mat5) {
        let z0 = self.preload.axial_approach_m;
        if self.tilt {
            let r = self.bearing.inner_groove_centre_radius_m() / self.span_m;
            self.bearing.sum_contacts::<WITH_K, _>(
                |c, s| ([c, s, 0.0, 0.0, 0.0], [r * c, r * s, -r * c, -r * s, 1.0]),
                q,
                z0,
                cage,
                f,
                k,
            );
            self.bearing.sum_contacts::<WITH_K, _>(
                |c, s| ([0.0, 0.0, c, s, 0.0], [-r * c, -r * s, r * c, r * s, -1.0]),
                q,
                z0,
                cage,
                f,
                k,
            );
        } else {
            self.bearing.sum_contacts::<WITH_K, _>(
                |c, s| ([c, s, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 1.0]),
                q,
                z0,
                cage,
                f,
                k,
            );
            self.bearing.sum_contacts::<WITH_K, _>(
                |c, s| ([0.0, 0.0, c, s, 0.0], [0.0, 0.0, 0.0, 0.0, -1.0]),
                q,
                z0,
                cage,
                f,
                k,
            );
        }
    }
}

/// Resolves the preload to the state of each bearing, and sets the Hertz constant at α0.
fn resolve_preload(
    bearing: &mut BallBearing,
    preload: Preload,
) -> Result<PreloadState, ModelError> {
    let af = bearing.free_contact_angle_rad();
    let n = bearing.ball_count() as f64;
    let alpha = match preload {
        Preload::ContactAngleDeg(deg) => {
            finite(Field::PreloadContactAngle, deg)?;
            let a = deg.to_radians();
            if a <= af || deg >= 90.0 {
                return Err(ModelError::invalid(
                    Field::PreloadContactAngle,
                    format!(
                        "a preload cannot reach {deg}°: the contact angle under preload must lie \
                         between the free contact angle {:.4}° and 90°",
                        af.to_degrees()
                    ),
                ));
            }
            a
        }
        Preload::AxialApproachM(z0) => {
            positive(Field::PreloadApproach, z0)?;
            bearing.thrust_contact_angle_rad(z0)
        }
        Preload::ForceN(fa) => {
            positive(Field::PreloadForce, fa)?;
            // Fa(α) = N Kn(α) δ(α)^{3/2} sin α is increasing on (α_f, π/2); bisect on α.
            let thrust = |b: &BallBearing, a: f64| {
                let kn = if b.kn_overridden() {
                    b.kn()
                } else {
                    b.hertz_at(a).combined
                };
                n * hertz_load(kn, b.thrust_deformation_m(a)) * a.sin()
            };
            let (mut lo, mut hi) = (af, std::f64::consts::FRAC_PI_2 - 1e-9);
            if thrust(bearing, hi) < fa {
                return Err(ModelError::invalid(
                    Field::PreloadForce,
                    format!("a preload of {fa} N cannot be reached below a 90° contact angle"),
                ));
            }
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if thrust(bearing, mid) < fa {
                    lo = mid;
                } else {
                    hi = mid;
                }
                if hi - lo < 1e-15 {
                    break;
                }
            }
            0.5 * (lo + hi)
        }
    };
    let kn = bearing.hertz_at(alpha).combined;
    bearing.set_kn(kn);
    let delta = bearing.thrust_deformation_m(alpha);
    let q0 = hertz_load(bearing.kn(), delta);
    let state = PreloadState {
        force_n: n * q0 * alpha.sin(),
        axial_approach_m: bearing.thrust_approach_m(alpha),
        contact_angle_rad: alpha,
        ball_load_n: q0,
        deformation_m: delta,
    };
    check_hertz_range(bearing, preload, &state)?;
    Ok(state)
}

/// The field of the spec a preload is given by.
fn preload_key(preload: Preload) -> Field {
    match preload {
        Preload::ForceN(_) => Field::PreloadForce,
        Preload::AxialApproachM(_) => Field::PreloadApproach,
        Preload::ContactAngleDeg(_) => Field::PreloadContactAngle,
    }
}

/// Rejects a preload state outside the elastic point-contact theory ([`super::limits`]): the
/// maximum Hertz pressure above the ISO 76 static-capacity pressure, a contact ellipse not small
/// against the ball, a non-finite state, or a state that does not reproduce the value given.
fn check_hertz_range(
    bearing: &BallBearing,
    preload: Preload,
    s: &PreloadState,
) -> Result<(), ModelError> {
    use super::limits::{MAX_CONTACT_PRESSURE_PA, MAX_SEMI_MINOR_TO_BALL_RADIUS};
    let key = preload_key(preload);
    let finite = [
        s.force_n,
        s.axial_approach_m,
        s.contact_angle_rad,
        s.ball_load_n,
        s.deformation_m,
    ]
    .iter()
    .all(|v| v.is_finite());
    if !finite || s.ball_load_n <= 0.0 {
        return Err(ModelError::invalid(
            key,
            format!(
                "the preload state is not finite and positive (Fa0 = {:e} N, z0 = {:e} m, \
                 ball load {:e} N)",
                s.force_n, s.axial_approach_m, s.ball_load_n
            ),
        ));
    }
    // the state must be the one asked for (the bisection and atan2 saturate near 90°)
    let (given, got, unit) = match preload {
        Preload::ForceN(f) => (f, s.force_n, "N"),
        Preload::AxialApproachM(z) => (z, s.axial_approach_m, "m"),
        Preload::ContactAngleDeg(a) => (a, s.contact_angle_rad.to_degrees(), "°"),
    };
    if (got - given).abs() > 1e-6 * given.abs() {
        return Err(ModelError::invalid(
            key,
            format!("{given} {unit} cannot be reached: the preload solve gives {got} {unit}"),
        ));
    }
    let (inner, outer) = bearing.contact_ellipses_at(s.contact_angle_rad, s.ball_load_n);
    let (p_max, race) = if inner.max_pressure_pa >= outer.max_pressure_pa {
        (inner.max_pressure_pa, "inner")
    } else {
        (outer.max_pressure_pa, "outer")
    };
    if p_max.is_nan() || p_max > MAX_CONTACT_PRESSURE_PA {
        return Err(ModelError::invalid(
            key,
            format!(
                "the preload (Fa0 = {:.4e} N, ball load Q0 = {:.4e} N, deformation δ0 = {:.4e} m) \
                 gives a maximum Hertz contact pressure of {:.3} GPa at the {race} race, above \
                 {:.1} GPa, the ISO 76 static-capacity pressure of bearing steel: the rings would \
                 deform plastically, outside the elastic Hertz theory",
                s.force_n,
                s.ball_load_n,
                s.deformation_m,
                p_max / 1e9,
                MAX_CONTACT_PRESSURE_PA / 1e9
            ),
        ));
    }
    let ball_radius = bearing.spec().ball_diameter_m / 2.0;
    let ratio = inner.semi_minor_m.max(outer.semi_minor_m) / ball_radius;
    if ratio.is_nan() || ratio > MAX_SEMI_MINOR_TO_BALL_RADIUS {
        return Err(ModelError::invalid(
            key,
            format!(
                "the preload (ball load Q0 = {:.4e} N, deformation δ0 = {:.4e} m) gives a contact \
                 ellipse whose semi-minor axis is {ratio:.3} of the ball radius, above \
                 {MAX_SEMI_MINOR_TO_BALL_RADIUS}: Hertz point-contact theory needs contacts small \
                 against the ball",
                s.ball_load_n, s.deformation_m
            ),
        ));
    }
    Ok(())
}

/// Isotropic linear springs at the journals, for comparison with linear codes: radial stiffness
/// `kr` at each bearing, axial stiffness `ka` of the pair, no moment stiffness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearSupport {
    /// Radial stiffness of each bearing (N/m).
    pub radial_stiffness_n_m: f64,
    /// Axial stiffness of the pair (N/m).
    pub axial_stiffness_n_m: f64,
}

impl LinearSupport {
    /// Validates the stiffnesses.
    pub fn new(radial: f64, axial: f64) -> Result<Self, ModelError> {
        Ok(LinearSupport {
            radial_stiffness_n_m: positive(Field::RadialStiffness, radial)?,
            axial_stiffness_n_m: positive(Field::AxialStiffness, axial)?,
        })
    }

    /// The constant stiffness matrix `diag(kr, kr, kr, kr, ka)` (N/m).
    pub fn stiffness(&self) -> Mat5 {
        let mut k = ZERO5;
        for (i, row) in k.iter_mut().enumerate().take(4) {
            row[i] = self.radial_stiffness_n_m;
        }
        k[4][4] = self.axial_stiffness_n_m;
        k
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::linalg::max_abs;

    fn pair(spec: &PairSpec) -> PreloadedPair {
        PreloadedPair::new(spec, 0.5).unwrap()
    }

    #[test]
    fn preload_keys_agree_with_each_other() {
        let by_angle = pair(&PairSpec::paper());
        let p = *by_angle.preload();
        assert!((p.contact_angle_rad.to_degrees() - 15.0).abs() < 1e-12);
        let mut s = PairSpec::paper();
        s.preload = Preload::ForceN(p.force_n);
        let by_force = pair(&s);
        assert!((by_force.preload().contact_angle_rad - p.contact_angle_rad).abs() < 1e-10);
        assert!((by_force.preload().axial_approach_m / p.axial_approach_m - 1.0).abs() < 1e-8);
        s.preload = Preload::AxialApproachM(p.axial_approach_m);
        let by_z = pair(&s);
        assert!((by_z.preload().force_n / p.force_n - 1.0).abs() < 1e-10);
        // the preload force is what each bearing carries at q = 0
        let (ua, _) = by_angle.local_displacements(&[0.0; 5]);
        let fa = by_angle.bearing().reaction(&ua, 0.0);
        assert!((fa[2] / p.force_n - 1.0).abs() < 1e-12);
    }

    #[test]
    fn zero_is_the_equilibrium_and_axial_is_decoupled() {
        let pr = pair(&PairSpec::paper());
        let (f, k) = pr.force_and_stiffness(&[0.0; 5], 0.0);
        assert!(f.iter().all(|v| v.abs() < 1e-9));
        for i in 0..4 {
            assert!(k[i][4].abs() < 1e-9 * k[4][4]);
        }
        // symmetric pair, symmetric mapping: K at q = 0 is symmetric in A ↔ B
        assert!((k[0][0] - k[2][2]).abs() < 1e-9 * k[0][0]);
    }

    #[test]
    fn pair_stiffness_matches_finite_differences_with_and_without_tilt() {
        for tilt in [true, false] {
            let mut s = PairSpec::paper();
            s.tilt = tilt;
            let pr = pair(&s);
            let z0 = pr.preload().axial_approach_m;
            for q in [
                [1e-6, -2e-6, 3e-6, 1e-6, 2e-6],
                [1.1 * z0, 0.3 * z0, -0.8 * z0, 0.9 * z0, 0.4 * z0],
            ] {
                let (_, k) = pr.force_and_stiffness(&q, 0.05);
                let h = 1e-10;
                for j in 0..5 {
                    let (mut up, mut dn) = (q, q);
                    up[j] += h;
                    dn[j] -= h;
                    let (fu, fd) = (pr.force(&up, 0.05), pr.force(&dn, 0.05));
                    for i in 0..5 {
                        let fd_k = (fu[i] - fd[i]) / (2.0 * h);
                        assert!(
                            (fd_k - k[i][j]).abs() < 1e-6 * max_abs(&k),
                            "tilt {tilt} K[{i}][{j}] {} vs {fd_k}",
                            k[i][j]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn fast_force_equals_the_general_kernel() {
        for (tilt, cage) in [(true, 0.0), (true, 0.83), (false, 0.0), (false, 2.1)] {
            let mut s = PairSpec::paper();
            s.tilt = tilt;
            let pr = pair(&s);
            let z0 = pr.preload().axial_approach_m;
            for q in [
                [1e-6, -2e-6, 3e-6, 1e-6, 2e-6],
                [1.1 * z0, 0.3 * z0, -0.8 * z0, 0.9 * z0, 0.4 * z0],
                [0.0, 0.0, 0.0, 0.0, -1.5 * z0],
            ] {
                let (a, b) = (pr.force(&q, cage), pr.force_generic(&q, cage));
                let (_, k) = pr.force_and_stiffness(&q, cage);
                for i in 0..5 {
                    assert!(
                        (a[i] - b[i]).abs() <= 1e-9 * pr.preload().force_n,
                        "{tilt} {cage} {q:?}: {a:?} vs {b:?}"
                    );
                    assert!(
                        (b[i] - pr.force_and_stiffness(&q, cage).0[i]).abs()
                            <= 1e-9 * pr.preload().force_n
                    );
                }
                assert!(k.iter().flatten().all(|v| v.is_finite()));
            }
        }
    }

    #[test]
    fn tilting_rings_add_moment_stiffness() {
        let with = pair(&PairSpec::paper());
        let mut s = PairSpec::paper();
        s.tilt = false;
        let without = pair(&s);
        let conical = [-1.0, 0.0, 1.0, 0.0, 0.0];
        let quad = |k: &Mat5| -> f64 {
            (0..5)
                .map(|i| {
                    (0..5)
                        .map(|j| conical[i] * k[i][j] * conical[j])
                        .sum::<f64>()
                })
                .sum()
        };
        let (_, kw) = with.force_and_stiffness(&[0.0; 5], 0.0);
        let (_, ko) = without.force_and_stiffness(&[0.0; 5], 0.0);
        assert!(quad(&kw) > quad(&ko));
        // translation is unaffected by ring tilt
        assert!((kw[0][0] + kw[0][2] - ko[0][0] - ko[0][2]).abs() < 1e-6 * ko[0][0]);
    }

    #[test]
    fn unreachable_preloads_are_rejected() {
        for (p, key) in [
            (Preload::ContactAngleDeg(10.0), Field::PreloadContactAngle),
            (Preload::ContactAngleDeg(90.0), Field::PreloadContactAngle),
            (Preload::ForceN(0.0), Field::PreloadForce),
            (Preload::AxialApproachM(-1e-6), Field::PreloadApproach),
        ] {
            let mut s = PairSpec::paper();
            s.preload = p;
            let e = PreloadedPair::new(&s, 0.5).unwrap_err();
            assert_eq!(e.field(), Some(key), "{e}");
        }
    }

    #[test]
    fn preloads_beyond_the_hertz_range_are_rejected_with_the_key_given() {
        // the ISO 76 limit lies between these: the default (15°) is far below it
        let mut s = PairSpec::paper();
        let p = pair(&s);
        let (inner, _) = p
            .bearing()
            .contact_ellipses_at(p.preload().contact_angle_rad, p.preload().ball_load_n);
        assert!(inner.max_pressure_pa > 0.5e9 && inner.max_pressure_pa < 2.0e9);
        // find the force at 4.2 GPa by bisection on the force, then check either side of it
        let pressure = |f: f64| {
            // the thrust state of force f, solved here without the range check
            let b = BallBearing::new(BallBearingSpec::paper()).unwrap();
            let n = b.ball_count() as f64;
            let (mut lo, mut hi) = (b.free_contact_angle_rad(), 1.5);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                let kn = b.hertz_at(mid).combined;
                if n * hertz_load(kn, b.thrust_deformation_m(mid)) * mid.sin() < f {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let kn = b.hertz_at(lo).combined;
            let q = hertz_load(kn, b.thrust_deformation_m(lo));
            b.contact_ellipses_at(lo, q).0.max_pressure_pa
        };
        let (mut lo, mut hi) = (100.0_f64, 1e6_f64);
        for _ in 0..60 {
            let mid = (lo * hi).sqrt();
            if pressure(mid) < crate::model::limits::MAX_CONTACT_PRESSURE_PA {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        s.preload = Preload::ForceN(lo * 0.99);
        assert!(PreloadedPair::new(&s, 0.5).is_ok());
        s.preload = Preload::ForceN(lo * 1.01);
        let e = PreloadedPair::new(&s, 0.5).unwrap_err();
        assert_eq!(e.field(), Some(Field::PreloadForce), "{e}");
        assert!(e.to_string().contains("GPa"), "{e}");
        // the same state given as an approach or an angle is blamed on that key
        for (p, key) in [
            (Preload::AxialApproachM(1.0), Field::PreloadApproach),
            (Preload::AxialApproachM(1e300), Field::PreloadApproach),
            (Preload::ContactAngleDeg(60.0), Field::PreloadContactAngle),
            (Preload::ForceN(1e9), Field::PreloadForce),
        ] {
            s.preload = p;
            let e = PreloadedPair::new(&s, 0.5).unwrap_err();
            assert_eq!(e.field(), Some(key), "{e}");
        }
    }

    /// The contacts of both bearings against the general kernel of one bearing in its local
    /// frame ([`BallBearing::ball_states`]) and its potential, with and without tilt, at a
    /// turned cage and at states that open some balls.
    #[test]
    fn ball_contacts_agree_with_the_bearing_kernel_and_its_potential() {
        for tilt in [true, false] {
            let mut s = PairSpec::paper();
            s.tilt = tilt;
            let pr = pair(&s);
            let z0 = pr.preload().axial_approach_m;
            for (q, cage) in [
                ([1e-6, -2e-6, 3e-6, 1e-6, 2e-6], 0.3),
                ([1.1 * z0, 0.3 * z0, -0.8 * z0, 0.9 * z0, 0.4 * z0], 1.7),
                ([0.0, 0.0, 0.0, 0.0, -1.5 * z0], 0.0),
            ] {
                let contacts = pr.ball_contacts(&q, &[0.0; 5], cage, 0.0);
                let (ua, ub) = pr.local_displacements(&q);
                let mut energy = 0.0;
                for (side, u) in [(0, ua), (1, ub)] {
                    let states = pr.bearing().ball_states(&u, cage);
                    assert_eq!(states.len(), contacts[side].len());
                    for (b, c) in states.iter().zip(&contacts[side]) {
                        assert!((b.azimuth_rad - c.azimuth_rad).abs() < 1e-12);
                        assert!((b.deformation_m - c.deflection_m.max(0.0)).abs() < 1e-15);
                        assert!((b.load_n - c.load_n).abs() <= 1e-9 * (1.0 + b.load_n));
                        assert!((b.contact_angle_rad - c.contact_angle_rad).abs() < 1e-12);
                        energy +=
                            crate::model::hertz::hertz_energy(pr.bearing().kn(), c.deflection_m);
                    }
                }
                let reference =
                    pr.bearing().potential(&ua, cage) + pr.bearing().potential(&ub, cage);
                assert!(
                    (energy - reference).abs() <= 1e-9 * reference,
                    "{energy} vs {reference}"
                );
            }
        }
    }

    /// The deflection rate by central finite differences along the motion `q + v t` with the
    /// cage turning at its rate (rotating cage, both bearings, with tilt).
    #[test]
    fn deflection_rate_matches_finite_differences_with_a_turning_cage() {
        let mut s = PairSpec::paper();
        s.cage = Cage::Rotating;
        let pr = pair(&s);
        let z0 = pr.preload().axial_approach_m;
        let q = [0.7 * z0, -0.4 * z0, 0.2 * z0, 0.5 * z0, 0.3 * z0];
        let v = [0.01, -0.02, 0.015, 0.005, -0.01];
        let spin = 1500.0;
        let rate = pr.cage_rate(spin);
        assert!((rate / spin - pr.cage_speed_ratio()).abs() < 1e-15);
        let cage = 0.9;
        let h = 1e-7;
        let at = |dt: f64| {
            let qt: Vec5 = std::array::from_fn(|i| q[i] + v[i] * dt);
            pr.ball_contacts(&qt, &v, cage + rate * dt, rate)
        };
        let (now, up, dn) = (at(0.0), at(h), at(-h));
        for side in 0..2 {
            for j in 0..now[side].len() {
                let fd = (up[side][j].deflection_m - dn[side][j].deflection_m) / (2.0 * h);
                let d = now[side][j].deflection_rate_m_s;
                assert!(
                    (fd - d).abs() < 1e-6 * d.abs().max(1e-3),
                    "{side} {j}: {d} vs {fd}"
                );
            }
        }
        // a fixed cage does not turn
        assert_eq!(pair(&PairSpec::paper()).cage_rate(spin), 0.0);
    }

    #[test]
    fn rotating_cage_turns_at_the_train_frequency() {
        let mut s = PairSpec::paper();
        s.cage = Cage::Rotating;
        let pr = pair(&s);
        let ratio = pr.cage_speed_ratio();
        assert!(ratio > 0.3 && ratio < 0.5);
        assert!((pr.cage_angle(100.0, 0.01) - ratio).abs() < 1e-12);
    }
}
