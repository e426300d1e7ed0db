//! The assembled rotor–bearing system `M q̈ + (Ω G₁ + C I) q̇ + K(q, t) = Q(t)`.
//!
//! [`RotorBearingSystem::new`] validates a [`SystemSpec`], builds the rotor and its support,
//! finds the static equilibrium (Newton with a backtracking line search; `q = 0` without
//! gravity), linearises there, and takes the reference frequency `ω₁` — the lowest undamped
//! natural frequency at Ω = 0, from the symmetric pencil `(K, M)` — to resolve a spin given as
//! `Ω̄ = Ω/ω₁`. It is immutable: the solvers integrate it at a run state (spin, support
//! frequency and phase) as a [`DrivenRotor`](super::drive::DrivenRotor), which implements
//! [`SecondOrderSystem`](crate::numerics::SecondOrderSystem).

use super::bearing::{BallBearing, BallBearingSpec};
use super::error::{finite, non_negative, Field, ModelError};
use super::excitation::Excitation;
use super::limits;
use super::pair::{BallContact, LinearSupport, PairSpec, PreloadState, PreloadedPair};
use super::rotor::{Rotor, RotorGeometry};
use crate::numerics::linalg::{
    generalized_symmetric_eigenvalues, mat_vec, solve5, Mat5, Vec5, ZERO5,
};

/// How the bearings are modelled.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(rename_all = "lowercase", deny_unknown_fields)
)]
pub enum BearingSpec {
    /// The preloaded pair of ball bearings (the physics of this crate).
    Ball(PairSpec),
    /// Isotropic linear springs: radial stiffness of each bearing and axial stiffness of the
    /// pair (N/m), no moment stiffness.
    Linear {
        /// Radial stiffness of each bearing (N/m).
        radial_stiffness_n_m: f64,
        /// Axial stiffness of the pair (N/m).
        axial_stiffness_n_m: f64,
    },
}

/// The spin of the rotor.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Spin {
    /// Ω̄ = Ω/ω₁ (dimensionless). (serde: `spin_bar`)
    #[cfg_attr(feature = "serde", serde(rename = "spin_bar"))]
    Bar(f64),
    /// Ω (rad/s). (serde: `spin_rad_s`)
    #[cfg_attr(feature = "serde", serde(rename = "spin_rad_s"))]
    RadPerS(f64),
}

/// Gravity: magnitude and direction.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Gravity {
    /// Magnitude `g` (m/s²).
    pub acceleration_m_s2: f64,
    /// Direction in the frame (x, y, z); normalised on use.
    pub direction: [f64; 3],
}

/// Everything that defines the system (SI units).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SystemSpec {
    /// Shaft and disk.
    pub rotor: RotorGeometry,
    /// Bearing model.
    pub bearing: BearingSpec,
    /// Viscous damping coefficient `C` of every coordinate (N·s/m).
    pub damping_n_s_m: f64,
    /// Disk unbalance eccentricity `a` (m).
    pub unbalance_eccentricity_m: f64,
    /// Support acceleration amplitudes `A_Π` in q order (m/s²).
    pub support_acceleration_m_s2: Vec5,
    /// Spin Ω.
    pub spin: Spin,
    /// Optional gravity.
    pub gravity: Option<Gravity>,
}

impl SystemSpec {
    /// The seed paper's case with the defaults for what it leaves out (DESIGN.md §2): contact
    /// angle 15° under preload, C = 500 N·s/m, a = 5 µm, `A_Π = [0, 10, 0, 10, 5]` m/s²,
    /// Ω̄ = 0.5, no gravity.
    pub fn paper_default() -> Self {
        SystemSpec {
            rotor: RotorGeometry::paper(),
            bearing: BearingSpec::Ball(PairSpec::paper()),
            damping_n_s_m: 500.0,
            unbalance_eccentricity_m: 5e-6,
            support_acceleration_m_s2: [0.0, 10.0, 0.0, 10.0, 5.0],
            spin: Spin::Bar(0.5),
            gravity: None,
        }
    }
}

/// The support of the shaft.
// The ball variant is large but is read in the hot loop: no box.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Support {
    /// The preloaded ball-bearing pair.
    Ball(PreloadedPair),
    /// Isotropic linear springs.
    Linear(LinearSupport),
}

/// The static equilibrium of the system under gravity (or `q = 0` without).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticState {
    /// Equilibrium displacement `q_s` (m).
    pub displacement_m: Vec5,
    /// Tangent stiffness there (N/m).
    pub stiffness_n_m: Mat5,
    /// Newton iterations used.
    pub iterations: usize,
}

/// The assembled system.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorBearingSystem {
    spec: SystemSpec,
    rotor: Rotor,
    support: Support,
    excitation: Excitation,
    damping: f64,
    spin: f64,
    statics: StaticState,
    omega1: f64,
}

/// The shaft must pass through the inner rings with a ring left around it: its radius `d/2`
/// (m) at most the inner race radius `R1` less the thinnest ring wall under the groove,
/// [`limits::MIN_INNER_RING_WALL_TO_BALL_DIAMETER`] ball diameters (`d/2 ≤ R1 − 0.2 dB`). The
/// paper's case (d = 25 mm, R1 = 16 mm, dB = 11.51 mm) leaves 3.5 mm against the 2.3 mm needed.
/// Values that are not positive are left to the checks of their own fields.
fn shaft_fits_the_bore(rotor: &RotorGeometry, bearing: &BallBearingSpec) -> Result<(), ModelError> {
    let (d, r1, db) = (
        rotor.shaft_diameter_m,
        bearing.inner_race_radius_m,
        bearing.ball_diameter_m,
    );
    if !(d > 0.0 && r1 > 0.0 && db > 0.0) {
        return Ok(());
    }
    let wall = limits::MIN_INNER_RING_WALL_TO_BALL_DIAMETER * db;
    let bore = r1 - wall;
    if d / 2.0 > bore {
        return Err(ModelError::invalid(
            Field::ShaftDiameter,
            format!(
                "the shaft does not fit in the inner rings: its radius d/2 = {} m must not \
                 exceed the inner race radius R1 = {r1} m less a ring wall of {} ball \
                 diameters (dB = {db} m), R1 − {}·dB = {bore:.6} m",
                d / 2.0,
                limits::MIN_INNER_RING_WALL_TO_BALL_DIAMETER,
                limits::MIN_INNER_RING_WALL_TO_BALL_DIAMETER,
            ),
        ));
    }
    Ok(())
}

impl RotorBearingSystem {
    /// Validates and assembles the system (see the module docs).
    pub fn new(spec: &SystemSpec) -> Result<Self, ModelError> {
        let rotor = Rotor::new(spec.rotor.clone())?;
        let l = rotor.geometry().shaft_length_m;
        let support = match &spec.bearing {
            BearingSpec::Ball(pair) => {
                shaft_fits_the_bore(&spec.rotor, &pair.bearing)?;
                Support::Ball(PreloadedPair::new(pair, l)?)
            }
            BearingSpec::Linear {
                radial_stiffness_n_m,
                axial_stiffness_n_m,
            } => Support::Linear(LinearSupport::new(
                *radial_stiffness_n_m,
                *axial_stiffness_n_m,
            )?),
        };
        let damping = non_negative(Field::Damping, spec.damping_n_s_m)?;
        let ecc = non_negative(Field::UnbalanceEccentricity, spec.unbalance_eccentricity_m)?;
        for a in spec.support_acceleration_m_s2 {
            finite(Field::SupportAcceleration, a)?;
        }
        let gravity = match spec.gravity {
            None => None,
            Some(g) => {
                let mag = non_negative(Field::GravityAcceleration, g.acceleration_m_s2)?;
                let d = g.direction;
                let norm = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if !norm.is_finite() || norm == 0.0 {
                    return Err(ModelError::invalid(
                        Field::GravityDirection,
                        format!("must be a non-zero finite vector, got {d:?}"),
                    ));
                }
                Some((mag, [d[0] / norm, d[1] / norm, d[2] / norm]))
            }
        };
        let g = rotor.geometry();
        let excitation = Excitation::new(
            rotor.mass_matrix(),
            g.disk_mass_kg,
            ecc,
            g.disk_position_m / g.shaft_length_m,
            &spec.support_acceleration_m_s2,
            gravity,
        );
        let mut system = RotorBearingSystem {
            spec: spec.clone(),
            rotor,
            support,
            excitation,
            damping,
            spin: 0.0,
            statics: StaticState {
                displacement_m: [0.0; 5],
                stiffness_n_m: ZERO5,
                iterations: 0,
            },
            omega1: 0.0,
        };
        system.statics = system.solve_static_equilibrium()?;
        let w2 = generalized_symmetric_eigenvalues(
            &system.statics.stiffness_n_m,
            system.rotor.mass_matrix(),
        )
        .ok_or_else(|| {
            ModelError::invalid(Field::Rotor, "the mass matrix is not positive definite")
        })?;
        if w2[0] <= 0.0 || !w2[0].is_finite() {
            return Err(ModelError::invalid(
                Field::Bearing,
                format!(
                    "the linearised system has no positive lowest stiffness eigenvalue \
                     (ω₁² = {:.4e}): the rotor is not held",
                    w2[0]
                ),
            ));
        }
        system.omega1 = w2[0].sqrt();
        system.spin = match spec.spin {
            Spin::Bar(b) => finite(Field::SpinBar, b)? * system.omega1,
            Spin::RadPerS(w) => finite(Field::SpinRadPerS, w)?,
        };
        Ok(system)
    }

    /// The specification this system was built from.
    pub fn spec(&self) -> &SystemSpec {
        &self.spec
    }
    /// The rotor.
    pub fn rotor(&self) -> &Rotor {
        &self.rotor
    }
    /// The support.
    pub fn support(&self) -> &Support {
        &self.support
    }
    /// The ball bearing (one of the pair), if the support is the ball model.
    pub fn ball_bearing(&self) -> Option<&BallBearing> {
        match &self.support {
            Support::Ball(p) => Some(p.bearing()),
            Support::Linear(_) => None,
        }
    }
    /// The preload state, if the support is the ball model.
    pub fn preload(&self) -> Option<&PreloadState> {
        match &self.support {
            Support::Ball(p) => Some(p.preload()),
            Support::Linear(_) => None,
        }
    }
    /// The excitation amplitudes.
    pub fn excitation(&self) -> &Excitation {
        &self.excitation
    }
    /// Viscous damping coefficient `C` (N·s/m).
    pub fn damping(&self) -> f64 {
        self.damping
    }
    /// The spin Ω configured in the spec (rad/s): the spin of
    /// [`Drive::configured`](super::drive::Drive::configured). Studies that vary Ω or ω hold
    /// their own [`Drive`](super::drive::Drive).
    pub fn spin(&self) -> f64 {
        self.spin
    }
    /// Whether the unbalance excites the rotor at the configured spin (non-zero eccentricity and
    /// spin).
    pub fn unbalance_active(&self) -> bool {
        self.unbalance_active_at(self.spin)
    }
    /// Whether the unbalance excites the rotor at spin `spin_rad_s` (rad/s): a non-zero
    /// eccentricity and spin.
    pub fn unbalance_active_at(&self, spin_rad_s: f64) -> bool {
        self.spec.unbalance_eccentricity_m > 0.0 && spin_rad_s != 0.0
    }
    /// Whether the supports vibrate (a non-zero support acceleration amplitude).
    pub fn support_vibration_active(&self) -> bool {
        self.spec
            .support_acceleration_m_s2
            .iter()
            .any(|a| *a != 0.0)
    }
    /// Reference frequency ω₁ (rad/s): the lowest undamped natural frequency at Ω = 0.
    pub fn omega1(&self) -> f64 {
        self.omega1
    }
    /// The static equilibrium.
    pub fn statics(&self) -> &StaticState {
        &self.statics
    }
    /// The length that normalises displacements in the seed paper's plots: the preload
    /// approach `z0` for ball bearings, 1 µm for linear springs (m).
    pub fn reference_length_m(&self) -> f64 {
        self.preload().map_or(1e-6, |p| p.axial_approach_m)
    }
    /// Mass matrix `M` (kg).
    pub fn mass_matrix(&self) -> &Mat5 {
        self.rotor.mass_matrix()
    }
    /// Gyroscopic matrix per unit spin `G₁` (kg).
    pub fn gyroscopic_matrix(&self) -> &Mat5 {
        self.rotor.gyroscopic_matrix()
    }
    /// The velocity matrix `D = Ω G₁ + C I` (N·s/m) at spin `spin`.
    pub fn velocity_matrix_at(&self, spin: f64) -> Mat5 {
        let mut d = *self.rotor.gyroscopic_matrix();
        for (i, row) in d.iter_mut().enumerate() {
            for v in row.iter_mut() {
                *v *= spin;
            }
            row[i] += self.damping;
        }
        d
    }

    /// Azimuth of ball 0 at time `t` (s) for spin `spin` (rad/s); 0 for linear supports.
    #[inline]
    pub fn cage_angle(&self, spin: f64, t: f64) -> f64 {
        match &self.support {
            Support::Ball(p) => p.cage_angle(spin, t),
            Support::Linear(_) => 0.0,
        }
    }

    /// Every ball's contact in bearings A and B for the state `q` (m), `v = q̇` (m/s) at time
    /// `t` (s) and spin `spin` (rad/s), the cage at [`RotorBearingSystem::cage_angle`] and
    /// turning at its rate ([`PreloadedPair::for_each_ball_contact`]); `None` for linear
    /// supports.
    pub fn ball_contacts(
        &self,
        spin: f64,
        t: f64,
        q: &Vec5,
        v: &Vec5,
    ) -> Option<[Vec<BallContact>; 2]> {
        match &self.support {
            Support::Ball(p) => {
                Some(p.ball_contacts(q, v, p.cage_angle(spin, t), p.cage_rate(spin)))
            }
            Support::Linear(_) => None,
        }
    }

    /// Restoring force `K(q)` (N) with ball 0 at azimuth `cage_angle` (rad).
    #[inline]
    pub fn force_at_cage(&self, q: &Vec5, cage_angle: f64) -> Vec5 {
        match &self.support {
            Support::Ball(p) => p.force(q, cage_angle),
            Support::Linear(s) => mat_vec(&s.stiffness(), q),
        }
    }

    /// Restoring force and tangent stiffness (N, N/m) with ball 0 at azimuth `cage_angle` (rad).
    #[inline]
    pub fn force_and_stiffness_at_cage(&self, q: &Vec5, cage_angle: f64) -> (Vec5, Mat5) {
        match &self.support {
            Support::Ball(p) => p.force_and_stiffness(q, cage_angle),
            Support::Linear(s) => {
                let k = s.stiffness();
                (mat_vec(&k, q), k)
            }
        }
    }

    /// Newton on `K(q) = Q_g` with a backtracking line search on `|K(q) − Q_g|`.
    fn solve_static_equilibrium(&self) -> Result<StaticState, ModelError> {
        let target = self.excitation.gravity_force_n;
        // the cage at t = 0, where its angle does not depend on the spin
        let cage = self.cage_angle(0.0, 0.0);
        let mut q = [0.0; 5];
        let residual = |q: &Vec5| -> (Vec5, f64) {
            let f = self.force_at_cage(q, cage);
            let r: Vec5 = std::array::from_fn(|i| f[i] - target[i]);
            (r, r.iter().map(|v| v * v).sum::<f64>().sqrt())
        };
        // forces of the model are of order newtons (preload, weight): 1e-9 N is round-off
        let scale = target.iter().map(|v| v.abs()).fold(0.0, f64::max).max(1.0);
        let (mut r, mut norm) = residual(&q);
        let mut iterations = 0;
        while norm > 1e-9 * scale {
            if iterations == 100 {
                return Err(ModelError::NoConvergence {
                    what: "static equilibrium",
                    iterations,
                    residual: norm,
                });
            }
            iterations += 1;
            let (_, k) = self.force_and_stiffness_at_cage(&q, cage);
            let dq = solve5(&k, &r).ok_or(ModelError::NoConvergence {
                what: "static equilibrium (singular stiffness)",
                iterations,
                residual: norm,
            })?;
            let mut step = 1.0;
            loop {
                let trial: Vec5 = std::array::from_fn(|i| q[i] - step * dq[i]);
                let (rt, nt) = residual(&trial);
                if nt < norm || step < 1e-6 {
                    q = trial;
                    r = rt;
                    norm = nt;
                    break;
                }
                step *= 0.5;
            }
        }
        let (_, stiffness) = self.force_and_stiffness_at_cage(&q, cage);
        Ok(StaticState {
            displacement_m: q,
            stiffness_n_m: stiffness,
            iterations,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_case_assembles_with_axial_reference_frequency() {
        let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
        let k = &s.statics().stiffness_n_m;
        // ω₁ is the axial mode: sqrt(Kzz / m_total)
        let axial = (k[4][4] / s.rotor().total_mass_kg()).sqrt();
        assert!(
            (s.omega1() - axial).abs() < 1e-9 * axial,
            "{} vs {axial}",
            s.omega1()
        );
        assert!((s.spin() - 0.5 * s.omega1()).abs() < 1e-12);
        assert_eq!(s.statics().displacement_m, [0.0; 5]);
    }

    #[test]
    fn gravity_sags_the_rotor_and_balances_its_weight() {
        let mut spec = SystemSpec::paper_default();
        spec.gravity = Some(Gravity {
            acceleration_m_s2: 9.81,
            direction: [0.0, -1.0, 0.0],
        });
        let s = RotorBearingSystem::new(&spec).unwrap();
        let q = s.statics().displacement_m;
        assert!(q[1] < 0.0 && q[3] < 0.0, "{q:?}");
        // the bearings carry the weight: vertical reactions add up to m g
        let f = s.force_at_cage(&q, s.cage_angle(s.spin(), 0.0));
        let w = s.rotor().total_mass_kg() * 9.81;
        assert!(
            ((f[1] + f[3]) + w).abs() < 1e-8 * w,
            "{} vs {}",
            f[1] + f[3],
            -w
        );
        // the disk is nearer to A, which carries more
        assert!(f[1] < f[3]);
    }

    #[test]
    fn linear_support_assembles() {
        let mut spec = SystemSpec::paper_default();
        spec.bearing = BearingSpec::Linear {
            radial_stiffness_n_m: 1e8,
            axial_stiffness_n_m: 1e7,
        };
        let s = RotorBearingSystem::new(&spec).unwrap();
        assert!(s.preload().is_none());
        let w1 = (1e7 / s.rotor().total_mass_kg()).sqrt();
        assert!((s.omega1() - w1).abs() < 1e-9 * w1);
    }
}
