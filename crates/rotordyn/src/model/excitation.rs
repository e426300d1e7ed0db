//! External forces: disk unbalance, support vibration and gravity (seed eqs. 5–6).
//!
//! # Conventions
//! - Unbalance of eccentricity `a` on the disk at ζ_D, spin Ω about +z, the mass centre at angle
//!   `Ωt` from +x at t = 0: `Q_D = m0 a Ω² [(1−s) cos Ωt, (1−s) sin Ωt, s cos Ωt, s sin Ωt, 0]`,
//!   `s = ζ_D / l` (the virtual work of the centrifugal force through `u(ζ_D)`).
//! - Support vibration: `Q_Π = M · A_Π sin ωt` with `A_Π = [A_x1, A_y1, A_x2, A_y2, A_z]`
//!   (m/s²), with the seed paper's sign (a kinematic excitation written as a force on the
//!   relative coordinates; the opposite sign is a phase shift of π).
//! - Gravity (optional): `Q_g = M · g [d_x, d_y, d_x, d_y, d_z]` for a uniform field of
//!   magnitude `g` along the unit vector `d`: a rigid translation of the whole rotor.

use crate::numerics::linalg::{mat_vec, Mat5, Vec5};

/// Amplitudes of the two periodic excitations and the constant gravity load.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    /// Unbalance force amplitude per Ω², distributed to the journals: `m0 a [(1−s), s]` (kg·m).
    pub unbalance_per_spin2: [f64; 2],
    /// Support-vibration force amplitude `M A_Π` (N).
    pub support_force_n: Vec5,
    /// Generalised gravity force (N); zero when gravity is off.
    pub gravity_force_n: Vec5,
}

impl Excitation {
    /// Builds the excitation from the disk data and the mass matrix.
    pub fn new(
        mass: &Mat5,
        disk_mass_kg: f64,
        eccentricity_m: f64,
        disk_fraction: f64,
        support_acceleration_m_s2: &Vec5,
        gravity: Option<(f64, [f64; 3])>,
    ) -> Self {
        let me = disk_mass_kg * eccentricity_m;
        let gravity_force_n = match gravity {
            None => [0.0; 5],
            Some((g, d)) => mat_vec(mass, &[g * d[0], g * d[1], g * d[0], g * d[1], g * d[2]]),
        };
        Excitation {
            unbalance_per_spin2: [me * (1.0 - disk_fraction), me * disk_fraction],
            support_force_n: mat_vec(mass, support_acceleration_m_s2),
            gravity_force_n,
        }
    }

    /// `Q(t) = Q_D(Ω, t) + Q_Π(ω, t) + Q_g` (N), with the support vibration
    /// `sin(ωt + ψ)`: the phase `ψ` (rad) lets a frequency sweep change ω without a jump of the
    /// excitation (ψ = 0 is the seed paper's `sin ωt`).
    #[inline]
    pub fn force(&self, spin: f64, support_frequency: f64, support_phase: f64, t: f64) -> Vec5 {
        let (s, c) = (spin * t).sin_cos();
        let w2 = spin * spin;
        let (ua, ub) = (
            self.unbalance_per_spin2[0] * w2,
            self.unbalance_per_spin2[1] * w2,
        );
        let sw = (support_frequency * t + support_phase).sin();
        let p = &self.support_force_n;
        let g = &self.gravity_force_n;
        [
            ua * c + p[0] * sw + g[0],
            ua * s + p[1] * sw + g[1],
            ub * c + p[2] * sw + g[2],
            ub * s + p[3] * sw + g[3],
            p[4] * sw + g[4],
        ]
    }
}
