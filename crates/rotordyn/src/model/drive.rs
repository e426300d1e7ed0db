//! The excitation state of a run — spin Ω, support frequency ω and support phase ψ — and the
//! rotor driven at it.
//!
//! [`RotorBearingSystem`] is immutable: it holds what the configuration defines (geometry,
//! bearings, damping, excitation amplitudes, the static equilibrium). What a study varies from
//! point to point lives in a [`Drive`], owned by the runner (the sweep's steady-state runner,
//! the harmonic-balance problems); [`DrivenRotor`] pairs the two and is the
//! [`SecondOrderSystem`] the solvers integrate.

use super::system::RotorBearingSystem;
use crate::numerics::integrate::second_order::FixedSizeSystem;
use crate::numerics::linalg::{flatten_into, Mat5, Vec5};
use crate::numerics::SecondOrderSystem;

/// Spin, support frequency and support phase of one run (SI: rad/s, rad/s, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Drive {
    /// Spin Ω (rad/s).
    pub spin_rad_s: f64,
    /// Support-vibration frequency ω (rad/s).
    pub support_frequency_rad_s: f64,
    /// Phase ψ of the support vibration `sin(ωt + ψ)` (rad).
    pub support_phase_rad: f64,
}

impl Drive {
    /// The spin configured for `system`, no support frequency or phase yet.
    pub fn configured(system: &RotorBearingSystem) -> Self {
        Drive {
            spin_rad_s: system.spin(),
            support_frequency_rad_s: 0.0,
            support_phase_rad: 0.0,
        }
    }
}

/// A rotor–bearing system at a [`Drive`]: the equations of motion
/// `M q̈ + (Ω G₁ + C I) q̇ + K(q, t) = Q(t)` with Ω, ω and ψ fixed.
#[derive(Debug, Clone, PartialEq)]
pub struct DrivenRotor {
    system: RotorBearingSystem,
    drive: Drive,
}

impl DrivenRotor {
    /// `system` (cloned) driven at `drive`.
    pub fn new(system: &RotorBearingSystem, drive: Drive) -> Self {
        DrivenRotor {
            system: system.clone(),
            drive,
        }
    }

    /// `system` (cloned) at its configured spin, without support vibration.
    pub fn configured(system: &RotorBearingSystem) -> Self {
        Self::new(system, Drive::configured(system))
    }

    /// The (immutable) model.
    pub fn system(&self) -> &RotorBearingSystem {
        &self.system
    }
    /// The drive.
    pub fn drive(&self) -> &Drive {
        &self.drive
    }
    /// Replaces the drive.
    pub fn set_drive(&mut self, drive: Drive) {
        self.drive = drive;
    }
    /// Spin Ω (rad/s).
    pub fn spin(&self) -> f64 {
        self.drive.spin_rad_s
    }
    /// Support-vibration frequency ω (rad/s).
    pub fn support_frequency(&self) -> f64 {
        self.drive.support_frequency_rad_s
    }
    /// Support phase ψ (rad).
    pub fn support_phase(&self) -> f64 {
        self.drive.support_phase_rad
    }
    /// Whether the unbalance excites the rotor (non-zero eccentricity and spin).
    pub fn unbalance_active(&self) -> bool {
        self.system.unbalance_active_at(self.drive.spin_rad_s)
    }
    /// The velocity matrix `D = Ω G₁ + C I` (N·s/m) at the drive's spin.
    pub fn velocity_matrix5(&self) -> Mat5 {
        self.system.velocity_matrix_at(self.drive.spin_rad_s)
    }
    /// Azimuth of ball 0 at time `t` (rad); 0 for linear supports.
    #[inline]
    pub fn cage_angle(&self, t: f64) -> f64 {
        self.system.cage_angle(self.drive.spin_rad_s, t)
    }
    /// Restoring force `K(q, t)` (N).
    #[inline]
    pub fn force5(&self, t: f64, q: &Vec5) -> Vec5 {
        self.system.force_at_cage(q, self.cage_angle(t))
    }
    /// Restoring force and tangent stiffness (N, N/m).
    #[inline]
    pub fn force_and_stiffness5(&self, t: f64, q: &Vec5) -> (Vec5, Mat5) {
        self.system
            .force_and_stiffness_at_cage(q, self.cage_angle(t))
    }
    /// External force `Q(t)` (N) at the drive's Ω, ω and ψ.
    #[inline]
    pub fn excitation5(&self, t: f64) -> Vec5 {
        let d = &self.drive;
        self.system.excitation().force(
            d.spin_rad_s,
            d.support_frequency_rad_s,
            d.support_phase_rad,
            t,
        )
    }
}

/// The allocation-free fixed-size evaluation used by time marching.
impl FixedSizeSystem<5> for DrivenRotor {
    #[inline]
    fn restoring_force_fixed(&self, t: f64, q: &Vec5) -> Vec5 {
        self.force5(t, q)
    }
    #[inline]
    fn excitation_fixed(&self, t: f64) -> Vec5 {
        self.excitation5(t)
    }
}

impl SecondOrderSystem for DrivenRotor {
    fn dim(&self) -> usize {
        5
    }
    fn mass(&self, out: &mut [f64]) {
        flatten_into(self.system.mass_matrix(), out);
    }
    fn velocity_matrix(&self, out: &mut [f64]) {
        flatten_into(&self.velocity_matrix5(), out);
    }
    fn restoring_force(&self, t: f64, q: &[f64], f: &mut [f64]) {
        let q5: Vec5 = q.try_into().expect("rotor system has 5 coordinates");
        f.copy_from_slice(&self.force5(t, &q5));
    }
    fn restoring_force_and_stiffness(&self, t: f64, q: &[f64], f: &mut [f64], k: &mut [f64]) {
        let q5: Vec5 = q.try_into().expect("rotor system has 5 coordinates");
        let (f5, k5) = self.force_and_stiffness5(t, &q5);
        f.copy_from_slice(&f5);
        flatten_into(&k5, k);
    }
    fn excitation(&self, t: f64, p: &mut [f64]) {
        p.copy_from_slice(&self.excitation5(t));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::system::SystemSpec;

    #[test]
    fn the_drive_sets_the_excitation_and_the_model_stays_as_configured() {
        let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
        let w = 1.7 * s.omega1();
        let d = Drive {
            spin_rad_s: 0.3 * s.omega1(),
            support_frequency_rad_s: w,
            support_phase_rad: 0.4,
        };
        let r = DrivenRotor::new(&s, d);
        // support vibration only (the unbalance term cos Ωt, sin Ωt vanishes at Ωt = π/2 for x
        // and at 0 for y): compare with Q = M A_Π sin(ωt + ψ) directly
        let t = 0.37 / w;
        let q = r.excitation5(t);
        let pz = s.excitation().support_force_n[4] * (w * t + 0.4).sin();
        assert!((q[4] - pz).abs() <= 1e-12 * pz.abs().max(1.0));
        assert_eq!(r.system(), &s);
        assert_eq!(s.spin(), 0.5 * s.omega1());
        let d5 = r.velocity_matrix5();
        let g = s.gyroscopic_matrix();
        assert!((d5[0][2] - 0.3 * s.omega1() * g[0][2]).abs() <= 1e-12 * d5[0][2].abs().max(1.0));
    }
}
