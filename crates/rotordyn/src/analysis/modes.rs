//! Modal analysis of the system linearised about its static equilibrium.
//!
//! The state-space eigenproblem of `M s² + D s + K = 0` (`D = Ω G₁ + C I`) is solved with
//! `faer`'s non-symmetric eigensolver on `A = [[0, I], [−M⁻¹K, −M⁻¹D]]`. Each conjugate pair
//! with `Im s > 0` is one mode: natural frequency `ω = Im s`, damping ratio `ζ = −Re s / |s|`.
//!
//! # Classification (from the journal motion `q(t) = Re(φ e^{st})`)
//! - **axial** when `|φ_z|²` exceeds the radial share `Σ |φ_{x,y}|²`;
//! - otherwise **cylindrical** when the journals move to the same side of the bearing axis,
//!   `Re(φ_A^H φ_B) > 0` (the mode's node lies outside the span), else **conical**;
//! - whirl from the complex radial amplitudes `p = φx + iφy` (forward, turning with Ω about +z)
//!   and `m = φx − iφy` (backward): `(Σ|p|² − Σ|m|²)/(Σ|p|² + Σ|m|²)` above `+10⁻³` is
//!   **forward**, below `−10⁻³` **backward**, otherwise **none** (planar or axial motion).
//!
//! A degenerate pair (equal frequencies, as for an isotropic rotor at Ω = 0) has no unique
//! eigenvectors; it is resolved into its forward and backward combinations by diagonalising the
//! Hermitian whirl form above on the pair's span, so that a Campbell diagram starts with
//! distinct forward and backward branches.

use super::options::InvalidOption;
use crate::model::system::RotorBearingSystem;
use crate::numerics::linalg::Mat5;
use faer::c64;
use thiserror::Error;

/// Shape class of a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ModeShape {
    /// Axial motion of the shaft.
    Axial,
    /// Journals on one side of the bearing axis (translation dominated).
    Cylindrical,
    /// Journals on opposite sides (tilt dominated).
    Conical,
}

impl ModeShape {
    /// Lower-case name used in outputs.
    pub fn as_str(self) -> &'static str {
        match self {
            ModeShape::Axial => "axial",
            ModeShape::Cylindrical => "cylindrical",
            ModeShape::Conical => "conical",
        }
    }
}

/// Whirl direction of a mode relative to the spin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Whirl {
    /// Orbit turning with the spin.
    Forward,
    /// Orbit turning against the spin.
    Backward,
    /// Planar or axial motion.
    None,
}

impl Whirl {
    /// Lower-case name used in outputs.
    pub fn as_str(self) -> &'static str {
        match self {
            Whirl::Forward => "forward",
            Whirl::Backward => "backward",
            Whirl::None => "none",
        }
    }
}

/// One mode of the linearised system.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Mode {
    /// 1-based rank by frequency.
    pub index: usize,
    /// Eigenvalue `s` (1/s): `(Re s, Im s)`.
    pub eigenvalue: (f64, f64),
    /// Natural frequency `ω = Im s` (rad/s).
    pub omega_rad_s: f64,
    /// Natural frequency (Hz).
    pub freq_hz: f64,
    /// `ω / ω₁`.
    pub omega_bar: f64,
    /// Damping ratio `−Re s / |s|`.
    pub damping_ratio: f64,
    /// Shape class.
    pub shape: ModeShape,
    /// Whirl direction.
    pub whirl: Whirl,
    /// Forward share `(Σ|p|² − Σ|m|²)/(Σ|p|² + Σ|m|²)` in [−1, 1].
    pub forward_fraction: f64,
    /// Displacement part of the eigenvector in q order, scaled so that its largest entry is 1.
    pub shape_vector: [c64; 5],
}

impl Mode {
    /// The coordinate (q index) in which the mode moves most.
    pub fn dominant_coordinate(&self) -> usize {
        (0..5)
            .max_by(|&a, &b| {
                self.shape_vector[a]
                    .norm()
                    .total_cmp(&self.shape_vector[b].norm())
            })
            .unwrap_or(0)
    }
}

/// All modes at one spin.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ModalResult {
    /// Spin Ω (rad/s).
    pub spin_rad_s: f64,
    /// Reference frequency ω₁ (rad/s).
    pub omega1_rad_s: f64,
    /// Oscillatory modes, sorted by frequency.
    pub modes: Vec<Mode>,
    /// Number of real (overdamped) eigenvalues.
    pub overdamped_eigenvalues: usize,
}

/// Failure of the modal analysis.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ModalError {
    /// An option out of range.
    #[error(transparent)]
    InvalidOption(#[from] InvalidOption),
    /// The eigensolver did not converge.
    #[error("the eigenvalue solver did not converge")]
    NoConvergence,
    /// The mass matrix could not be inverted.
    #[error("the mass matrix is singular")]
    SingularMass,
}

/// The modal analysis as a study: the spin (the configured one by default) and the stiffness
/// the system is linearised with (its static equilibrium's by default).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ModesOptions {
    /// Spin Ω (rad/s); `None`: the system's configured spin.
    pub spin_rad_s: Option<f64>,
    /// Tangent stiffness (N/m); `None`: the static equilibrium's.
    pub stiffness_n_m: Option<Mat5>,
}

impl ModesOptions {
    /// Checks that the spin and the stiffness are finite; the error names the field.
    pub fn validate(&self) -> Result<(), InvalidOption> {
        if let Some(w) = self.spin_rad_s.filter(|w| !w.is_finite()) {
            return Err(InvalidOption::new(
                "spin_rad_s",
                format!("must be a finite number, got {w}"),
            ));
        }
        if self
            .stiffness_n_m
            .is_some_and(|k| k.iter().flatten().any(|v| !v.is_finite()))
        {
            return Err(InvalidOption::new(
                "stiffness_n_m",
                "must have finite entries",
            ));
        }
        Ok(())
    }
}

/// The modal study: validates `opts`, then [`modal_analysis`] at its spin and stiffness.
///
/// ```
/// use rotordyn::analysis::modes::{modes_study, ModesOptions};
/// use rotordyn::model::system::{RotorBearingSystem, SystemSpec};
///
/// let system = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
/// let at_rest = modes_study(&system, &ModesOptions { spin_rad_s: Some(0.0), ..Default::default() })
///     .unwrap();
/// // ω₁ is the lowest undamped natural frequency at rest: the first mode is near ω̄ = 1
/// assert!((at_rest.modes[0].omega_bar - 1.0).abs() < 0.05);
/// ```
///
/// # Errors
///
/// [`ModalError::InvalidOption`] naming the field; the eigensolver's failures.
pub fn modes_study(
    system: &RotorBearingSystem,
    opts: &ModesOptions,
) -> Result<ModalResult, ModalError> {
    opts.validate()?;
    modal_analysis(
        system,
        opts.spin_rad_s.unwrap_or(system.spin()),
        opts.stiffness_n_m.as_ref(),
    )
}

/// Modes of `system` at spin `spin` (rad/s), linearised at its static equilibrium, or with the
/// given stiffness `k` instead.
pub fn modal_analysis(
    system: &RotorBearingSystem,
    spin: f64,
    k: Option<&Mat5>,
) -> Result<ModalResult, ModalError> {
    let k = k.unwrap_or(&system.statics().stiffness_n_m);
    let mut result = modes_of_matrices(
        system.mass_matrix(),
        &system.velocity_matrix_at(spin),
        k,
        system.omega1(),
    )?;
    result.spin_rad_s = spin;
    Ok(result)
}

/// Modes of `M s² + D s + K = 0` for 5×5 matrices; frequencies normalised by `omega1`.
pub fn modes_of_matrices(
    m: &Mat5,
    d: &Mat5,
    k: &Mat5,
    omega1: f64,
) -> Result<ModalResult, ModalError> {
    let n = 5;
    let mf = faer::Mat::<f64>::from_fn(n, n, |i, j| m[i][j]);
    let lu = mf.partial_piv_lu();
    let kf = faer::Mat::<f64>::from_fn(n, n, |i, j| k[i][j]);
    let df = faer::Mat::<f64>::from_fn(n, n, |i, j| d[i][j]);
    use faer::linalg::solvers::Solve;
    let mk = lu.solve(&kf);
    let md = lu.solve(&df);
    if mk
        .col_iter()
        .flat_map(|c| c.iter().copied().collect::<Vec<_>>())
        .any(|v| !v.is_finite())
    {
        return Err(ModalError::SingularMass);
    }
    let a = faer::Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => {
            if j - n == i {
                1.0
            } else {
                0.0
            }
        }
        (false, true) => -mk[(i - n, j)],
        (false, false) => -md[(i - n, j - n)],
    });
    let eig = a.eigen().map_err(|_| ModalError::NoConvergence)?;
    let s = eig.S().column_vector();
    let u = eig.U();
    let mut raw: Vec<(c64, [c64; 5])> = Vec::new();
    let mut overdamped = 0;
    for idx in 0..2 * n {
        let lam = s[idx];
        let mag = lam.norm();
        if lam.im > 1e-9 * mag.max(1e-300) {
            raw.push((lam, std::array::from_fn(|i| u[(i, idx)])));
        } else if lam.im.abs() <= 1e-9 * mag.max(1e-300) {
            overdamped += 1;
        }
    }
    raw.sort_by(|a, b| a.0.im.total_cmp(&b.0.im));
    resolve_degenerate_pairs(&mut raw);
    let modes = raw
        .iter()
        .enumerate()
        .map(|(i, (lam, v))| build_mode(i + 1, *lam, v, omega1))
        .collect();
    Ok(ModalResult {
        spin_rad_s: 0.0,
        omega1_rad_s: omega1,
        modes,
        overdamped_eigenvalues: overdamped,
    })
}

/// `(Σ|p|², Σ|m|²)` over both journals.
fn whirl_energies(v: &[c64; 5]) -> (f64, f64) {
    let i = c64::new(0.0, 1.0);
    let mut f = 0.0;
    let mut b = 0.0;
    for (x, y) in [(v[0], v[1]), (v[2], v[3])] {
        f += (x + i * y).norm_sqr();
        b += (x - i * y).norm_sqr();
    }
    (f, b)
}

/// Hermitian whirl form `w(a, b) = Σ conj(p_a) p_b − conj(m_a) m_b`.
fn whirl_form(a: &[c64; 5], b: &[c64; 5]) -> c64 {
    let i = c64::new(0.0, 1.0);
    let mut w = c64::new(0.0, 0.0);
    for (j1, j2) in [(0, 1), (2, 3)] {
        let (pa, ma) = (a[j1] + i * a[j2], a[j1] - i * a[j2]);
        let (pb, mb) = (b[j1] + i * b[j2], b[j1] - i * b[j2]);
        w += pa.conj() * pb - ma.conj() * mb;
    }
    w
}

/// Radial energy form `e(a, b) = Σ conj(p_a) p_b + conj(m_a) m_b` (the metric of the whirl ratio).
fn radial_form(a: &[c64; 5], b: &[c64; 5]) -> c64 {
    let i = c64::new(0.0, 1.0);
    let mut w = c64::new(0.0, 0.0);
    for (j1, j2) in [(0, 1), (2, 3)] {
        let (pa, ma) = (a[j1] + i * a[j2], a[j1] - i * a[j2]);
        let (pb, mb) = (b[j1] + i * b[j2], b[j1] - i * b[j2]);
        w += pa.conj() * pb + ma.conj() * mb;
    }
    w
}

/// Within each degenerate pair, the combinations that extremise the forward share: the
/// generalised 2×2 Hermitian eigenproblem `W c = μ P c` with `W` the whirl form and `P` the
/// radial energy form on the pair's span.
fn resolve_degenerate_pairs(raw: &mut [(c64, [c64; 5])]) {
    let mut i = 0;
    while i + 1 < raw.len() {
        let (l1, l2) = (raw[i].0, raw[i + 1].0);
        if (l1 - l2).norm() > 1e-7 * l1.norm() {
            i += 1;
            continue;
        }
        let (a, b) = (raw[i].1, raw[i + 1].1);
        let w = [
            [whirl_form(&a, &a), whirl_form(&a, &b)],
            [whirl_form(&b, &a), whirl_form(&b, &b)],
        ];
        let p = [
            [radial_form(&a, &a), radial_form(&a, &b)],
            [radial_form(&b, &a), radial_form(&b, &b)],
        ];
        // det(W − μP) = 0: α μ² + β μ + γ = 0 (real coefficients for Hermitian W, P)
        let alpha = (p[0][0] * p[1][1] - p[0][1] * p[1][0]).re;
        let beta =
            -(w[0][0] * p[1][1] + p[0][0] * w[1][1] - w[0][1] * p[1][0] - p[0][1] * w[1][0]).re;
        let gamma = (w[0][0] * w[1][1] - w[0][1] * w[1][0]).re;
        let scale = (p[0][0].re * p[1][1].re).abs();
        if alpha.abs() <= 1e-10 * scale {
            // the two vectors are (nearly) parallel: nothing to resolve
            i += 2;
            continue;
        }
        let disc = (beta * beta - 4.0 * alpha * gamma).max(0.0).sqrt();
        let mut combos = Vec::new();
        for mu in [
            (-beta + disc) / (2.0 * alpha),
            (-beta - disc) / (2.0 * alpha),
        ] {
            let r = [
                [w[0][0] - p[0][0] * mu, w[0][1] - p[0][1] * mu],
                [w[1][0] - p[1][0] * mu, w[1][1] - p[1][1] * mu],
            ];
            // null vector from the larger row
            let (c1, c2) = if r[0][0].norm() + r[0][1].norm() >= r[1][0].norm() + r[1][1].norm() {
                (-r[0][1], r[0][0])
            } else {
                (-r[1][1], r[1][0])
            };
            let (c1, c2) = if c1.norm() + c2.norm() == 0.0 {
                (c64::new(1.0, 0.0), c64::new(0.0, 0.0))
            } else {
                (c1, c2)
            };
            combos.push(std::array::from_fn(|k| c1 * a[k] + c2 * b[k]));
        }
        // lower forward share first (backward, then forward) at the shared frequency
        raw[i].1 = combos[1];
        raw[i + 1].1 = combos[0];
        i += 2;
    }
}

fn build_mode(index: usize, lam: c64, v: &[c64; 5], omega1: f64) -> Mode {
    // normalise: largest entry real and 1
    let big = v
        .iter()
        .copied()
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
        .unwrap_or(c64::new(1.0, 0.0));
    let shape_vector: [c64; 5] = std::array::from_fn(|i| v[i] / big);
    let v = &shape_vector;
    let radial: f64 = v[..4].iter().map(|c| c.norm_sqr()).sum();
    let axial = v[4].norm_sqr();
    let (f, b) = whirl_energies(v);
    let forward_fraction = if f + b > 0.0 { (f - b) / (f + b) } else { 0.0 };
    let (shape, whirl) = if axial > radial {
        (ModeShape::Axial, Whirl::None)
    } else {
        let corr = (v[0].conj() * v[2] + v[1].conj() * v[3]).re;
        let shape = if corr > 0.0 {
            ModeShape::Cylindrical
        } else {
            ModeShape::Conical
        };
        let whirl = if forward_fraction > 1e-3 {
            Whirl::Forward
        } else if forward_fraction < -1e-3 {
            Whirl::Backward
        } else {
            Whirl::None
        };
        (shape, whirl)
    };
    let omega = lam.im;
    Mode {
        index,
        eigenvalue: (lam.re, lam.im),
        omega_rad_s: omega,
        freq_hz: omega / (2.0 * std::f64::consts::PI),
        omega_bar: omega / omega1,
        damping_ratio: -lam.re / lam.norm(),
        shape,
        whirl,
        forward_fraction,
        shape_vector,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::system::{BearingSpec, SystemSpec};
    use crate::numerics::linalg::{generalized_symmetric_eigenvalues, mat_vec};

    #[test]
    fn undamped_non_spinning_frequencies_match_the_symmetric_pencil() {
        let mut spec = SystemSpec::paper_default();
        spec.damping_n_s_m = 0.0;
        let s = RotorBearingSystem::new(&spec).unwrap();
        let r = modal_analysis(&s, 0.0, None).unwrap();
        let w2 =
            generalized_symmetric_eigenvalues(&s.statics().stiffness_n_m, s.mass_matrix()).unwrap();
        assert_eq!(r.modes.len(), 5);
        for (m, w2) in r.modes.iter().zip(&w2) {
            assert!((m.omega_rad_s - w2.sqrt()).abs() < 1e-8 * m.omega_rad_s);
            assert!(m.damping_ratio.abs() < 1e-9, "{}", m.damping_ratio);
        }
    }

    #[test]
    fn eigenpairs_reconstruct_the_quadratic_problem() {
        let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
        let spin = s.spin();
        let r = modal_analysis(&s, spin, None).unwrap();
        let (m, d, k) = (
            s.mass_matrix(),
            s.velocity_matrix_at(spin),
            s.statics().stiffness_n_m,
        );
        for mode in &r.modes {
            let lam = c64::new(mode.eigenvalue.0, mode.eigenvalue.1);
            let v = &mode.shape_vector;
            for i in 0..5 {
                let mut res = c64::new(0.0, 0.0);
                for j in 0..5 {
                    res += (lam * lam * m[i][j] + lam * d[i][j] + k[i][j]) * v[j];
                }
                let size = lam.norm_sqr() * crate::numerics::linalg::max_abs(m)
                    + lam.norm() * crate::numerics::linalg::max_abs(&d)
                    + crate::numerics::linalg::max_abs(&k);
                assert!(
                    res.norm() < 1e-7 * size,
                    "mode {}: residual {} of {size}",
                    mode.index,
                    res.norm()
                );
            }
        }
    }

    #[test]
    fn paper_case_has_the_papers_mode_order() {
        let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
        let r = modal_analysis(&s, s.spin(), None).unwrap();
        let labels: Vec<_> = r.modes.iter().map(|m| (m.shape, m.whirl)).collect();
        assert_eq!(
            labels,
            vec![
                (ModeShape::Axial, Whirl::None),
                (ModeShape::Cylindrical, Whirl::Backward),
                (ModeShape::Cylindrical, Whirl::Forward),
                (ModeShape::Conical, Whirl::Backward),
                (ModeShape::Conical, Whirl::Forward),
            ]
        );
        // damped frequency of the axial mode is ω₁ √(1 − ζ²)
        let z = r.modes[0].damping_ratio;
        assert!((r.modes[0].omega_bar - (1.0 - z * z).sqrt()).abs() < 1e-9);
    }

    /// Isotropic rigid rotor on linear springs without damping, in complex coordinates
    /// `r = x + iy` per journal: with `r(t) = ρ e^{iλt}` (λ > 0 forward, λ < 0 backward) the
    /// radial equations become `(−λ² M_r + λ Ω G_c + K_r) ρ = 0`, where `M_r` is the 2×2 mass
    /// block of one plane and `G_c` the real 2×2 matrix of the gyroscopic coupling. The
    /// characteristic polynomial `det(−λ² M_r + λ Ω G_c + K_r) = 0` is a quartic in λ whose
    /// positive roots are the forward and negative roots the backward frequencies; solved here
    /// by bisection on sign changes — independently of the state-space solver.
    #[test]
    fn linear_isotropic_rotor_matches_complex_coordinate_characteristic_polynomial() {
        let mut spec = SystemSpec::paper_default();
        spec.bearing = BearingSpec::Linear {
            radial_stiffness_n_m: 2.0e7,
            axial_stiffness_n_m: 1.0e7,
        };
        spec.damping_n_s_m = 0.0;
        let s = RotorBearingSystem::new(&spec).unwrap();
        let g = s.rotor().geometry().clone();
        let l = g.shaft_length_m;
        let m = s.mass_matrix();
        let mr = [[m[0][0], m[0][2]], [m[2][0], m[2][2]]];
        let ip = s.rotor().polar_inertia_kg_m2();
        // Derivation: Id θ̈x + Ip Ω θ̇y = Mx, Id θ̈y − Ip Ω θ̇x = My with θx = (y1 − y2)/l,
        // θy = (x2 − x1)/l. In complex form the gyroscopic force on r = (r1, r2) is
        // −i Ω (Ip/l²) [[1, −1], [−1, 1]] ṙ; with r = ρ e^{iλt}, ṙ = iλ r, it contributes
        // +λ Ω (Ip/l²) [[1, −1], [−1, 1]] ρ.
        let gc = [[ip / (l * l), -ip / (l * l)], [-ip / (l * l), ip / (l * l)]];
        let kr = 2.0e7;
        for spin in [0.0, 300.0, 1500.0] {
            let det = |lam: f64| {
                let a = |i: usize, j: usize| {
                    -lam * lam * mr[i][j] + lam * spin * gc[i][j] + if i == j { kr } else { 0.0 }
                };
                a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0)
            };
            let mut roots = Vec::new();
            let (lo, hi, n) = (-20000.0, 20000.0, 400_000);
            let h = (hi - lo) / n as f64;
            for i in 0..n {
                let (a, b) = (lo + i as f64 * h, lo + (i + 1) as f64 * h);
                if det(a) * det(b) < 0.0 {
                    let (mut a, mut b) = (a, b);
                    for _ in 0..100 {
                        let c = 0.5 * (a + b);
                        if det(a) * det(c) <= 0.0 {
                            b = c
                        } else {
                            a = c
                        }
                    }
                    roots.push(0.5 * (a + b));
                }
            }
            assert_eq!(roots.len(), 4, "spin {spin}: roots {roots:?}");
            let r = modal_analysis(&s, spin, None).unwrap();
            let radial: Vec<&Mode> = r
                .modes
                .iter()
                .filter(|m| m.shape != ModeShape::Axial)
                .collect();
            assert_eq!(radial.len(), 4);
            let mut forward: Vec<f64> = roots.iter().copied().filter(|x| *x > 0.0).collect();
            let mut backward: Vec<f64> = roots.iter().filter(|x| **x < 0.0).map(|x| -x).collect();
            forward.sort_by(f64::total_cmp);
            backward.sort_by(f64::total_cmp);
            let mut got_f: Vec<f64> = radial
                .iter()
                .filter(|m| m.whirl == Whirl::Forward)
                .map(|m| m.omega_rad_s)
                .collect();
            let mut got_b: Vec<f64> = radial
                .iter()
                .filter(|m| m.whirl == Whirl::Backward)
                .map(|m| m.omega_rad_s)
                .collect();
            got_f.sort_by(f64::total_cmp);
            got_b.sort_by(f64::total_cmp);
            assert_eq!(got_f.len(), 2, "spin {spin}");
            for (a, b) in got_f
                .iter()
                .zip(&forward)
                .chain(got_b.iter().zip(&backward))
            {
                assert!((a - b).abs() < 1e-7 * b, "spin {spin}: {a} vs {b}");
            }
            // the axial mode is sqrt(ka / m)
            let ax = r
                .modes
                .iter()
                .find(|m| m.shape == ModeShape::Axial)
                .unwrap();
            assert!(
                (ax.omega_rad_s - (1.0e7 / s.rotor().total_mass_kg()).sqrt()).abs()
                    < 1e-8 * ax.omega_rad_s
            );
        }
    }

    #[test]
    fn known_shapes_and_whirls() {
        // Symmetric rotor (disk at mid-span) on linear springs: the translation and tilt modes
        // decouple exactly; the translation is cylindrical with both journals equal.
        let mut spec = SystemSpec::paper_default();
        spec.rotor.disk_position_m = 0.25;
        spec.bearing = BearingSpec::Linear {
            radial_stiffness_n_m: 2.0e7,
            axial_stiffness_n_m: 1.0e7,
        };
        let s = RotorBearingSystem::new(&spec).unwrap();
        let r = modal_analysis(&s, 800.0, None).unwrap();
        let mt = s.rotor().total_mass_kg();
        // pure translation is unaffected by the gyroscopic terms: ω² ≈ 2kr/m (damping aside)
        let cyl: Vec<&Mode> = r
            .modes
            .iter()
            .filter(|m| m.shape == ModeShape::Cylindrical)
            .collect();
        assert_eq!(cyl.len(), 2);
        for m in &cyl {
            let v = &m.shape_vector;
            assert!(
                (v[0] - v[2]).norm() < 1e-8 && (v[1] - v[3]).norm() < 1e-8,
                "{v:?}"
            );
            let wn = (2.0 * 2.0e7 / mt).sqrt();
            assert!((m.eigenvalue.0.powi(2) + m.omega_rad_s.powi(2)).sqrt() / wn - 1.0 < 1e-8);
        }
        assert!(
            cyl.iter().any(|m| m.whirl == Whirl::Forward)
                && cyl.iter().any(|m| m.whirl == Whirl::Backward)
        );
        // conical modes: journals opposite, forward one above the backward one
        let con: Vec<&Mode> = r
            .modes
            .iter()
            .filter(|m| m.shape == ModeShape::Conical)
            .collect();
        assert_eq!(con.len(), 2);
        for m in &con {
            let v = &m.shape_vector;
            assert!((v[0] + v[2]).norm() < 1e-8 && (v[1] + v[3]).norm() < 1e-8);
        }
        let f = con.iter().find(|m| m.whirl == Whirl::Forward).unwrap();
        let b = con.iter().find(|m| m.whirl == Whirl::Backward).unwrap();
        assert!(f.omega_rad_s > b.omega_rad_s);
        // a forward mode's journal orbit turns with the spin: y lags x by 90°
        let v = f.shape_vector;
        let ratio = v[1] / v[0];
        assert!((ratio - c64::new(0.0, -1.0)).norm() < 1e-6, "{ratio}");
    }

    #[test]
    fn degenerate_pairs_at_rest_split_into_forward_and_backward() {
        let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
        let r = modal_analysis(&s, 0.0, None).unwrap();
        let cyl: Vec<&Mode> = r
            .modes
            .iter()
            .filter(|m| m.shape == ModeShape::Cylindrical)
            .collect();
        assert_eq!(cyl.len(), 2);
        assert!((cyl[0].omega_rad_s - cyl[1].omega_rad_s).abs() < 1e-6 * cyl[0].omega_rad_s);
        let mut w: Vec<Whirl> = cyl.iter().map(|m| m.whirl).collect();
        w.sort();
        assert_eq!(w, vec![Whirl::Forward, Whirl::Backward]);
        assert!(cyl.iter().all(|m| m.forward_fraction.abs() > 0.999));
        // static stiffness reproduces: K v = −s² M v − s D v checked elsewhere; here mass-normal
        let _ = mat_vec(s.mass_matrix(), &[0.0; 5]);
    }
}
