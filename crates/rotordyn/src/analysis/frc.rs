//! Frequency-response curves of the rotor by periodic harmonic balance and pseudo-arclength
//! continuation, with stability by Hill's method and the bifurcations located.
//!
//! Three periodic cases (the joint excitation is quasi-periodic unless the frequencies are
//! locked):
//! - [`FrcSweep::Frequency`] — support vibration only, swept in ω at the configured spin
//!   (gyroscopic terms on); the base frequency is ω.
//! - [`FrcSweep::Spin`] — unbalance only, swept in Ω (the classic unbalance response); the
//!   base frequency is Ω, and the gyroscopic matrix and the unbalance force follow it.
//! - [`FrcSweep::Locked`] — both, with `ω = (p/q) Ω` (p, q coprime), swept together; the base
//!   frequency is `Ω/q = ω/p`, so the unbalance is harmonic `q` and the support vibration
//!   harmonic `p` of the response.
//!
//! The HBM needs a time-invariant restoring force apart from the excitation phase: the fixed
//! cage (the paper's model). Displacements are scaled by the reference length z0 and the
//! parameter by ω₁ for the arclength.

use crate::model::pair::Cage;
use crate::model::system::{RotorBearingSystem, Support};
use crate::numerics::continuation::{trace, ContinuationOptions, ObserverControl, StopReason};
use crate::numerics::hbm::{FrequencyDerivative, HarmonicBalance, PeriodicallyForced};
use crate::numerics::small::Vec5;
use crate::numerics::stability::bifurcation::Bifurcation;
use crate::numerics::stability::floquet::FloquetSpectrum;
use crate::numerics::stability::hill::{hill_stability, HillOptions};
use crate::numerics::SecondOrderSystem;
use thiserror::Error;

/// Which periodic case is continued.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrcSweep {
    /// Support vibration only, swept in ω at fixed Ω.
    Frequency,
    /// Unbalance only, swept in Ω.
    Spin,
    /// Both with `ω = (p/q) Ω`, swept together.
    Locked {
        /// Numerator of the ratio ω/Ω.
        p: u32,
        /// Denominator of the ratio ω/Ω.
        q: u32,
    },
}

impl FrcSweep {
    /// `(support harmonic, spin harmonic)` of the base frequency: ω = a·base, Ω = b·base.
    fn multiples(self) -> (f64, f64) {
        match self {
            FrcSweep::Frequency => (1.0, 0.0),
            FrcSweep::Spin => (0.0, 1.0),
            FrcSweep::Locked { p, q } => (p as f64, q as f64),
        }
    }
}

/// Failure of a continuation set-up or run.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum FrcError {
    /// The excitation is not periodic in the requested case.
    #[error("{0}")]
    NotPeriodic(String),
    /// The model is outside what the harmonic balance handles.
    #[error("{0}")]
    Unsupported(String),
    /// The continuation could not start or failed.
    #[error("continuation failed: {0}")]
    Continuation(String),
}

/// The rotor as a periodically forced system for the harmonic balance.
#[derive(Debug, Clone)]
pub struct RotorHbm {
    system: RotorBearingSystem,
    sweep: FrcSweep,
    base: f64,
}

impl RotorHbm {
    /// Wraps `system` for `sweep`; checks that the case is periodic.
    pub fn new(system: &RotorBearingSystem, sweep: FrcSweep) -> Result<Self, FrcError> {
        if let Support::Ball(p) = system.support() {
            if p.cage() == Cage::Rotating {
                return Err(FrcError::Unsupported(
                    "harmonic balance needs bearing.cage = \"fixed\": a rotating cage adds the \
                     incommensurate ball-pass excitation; use `rotordyn sweep` for it"
                        .into(),
                ));
            }
        }
        let unbalance = system.spec().unbalance_eccentricity_m > 0.0;
        let support = system
            .spec()
            .support_acceleration_m_s2
            .iter()
            .any(|a| *a != 0.0);
        match sweep {
            FrcSweep::Frequency if unbalance && system.spin() != 0.0 => {
                return Err(FrcError::NotPeriodic(
                    "unbalance and support vibration together are not periodic unless their \
                     frequencies are locked: give --lock-ratio r (ω = r·Ω), or switch one off \
                     (--set excitation.unbalance_eccentricity_m=0); the quasi-periodic case is \
                     computed by `rotordyn sweep`"
                        .into(),
                ))
            }
            FrcSweep::Spin if support => {
                return Err(FrcError::NotPeriodic(
                    "a spin sweep with support vibration is not periodic unless the frequencies \
                     are locked: give --lock-ratio r (ω = r·Ω), or switch the support vibration \
                     off (--set excitation.support_acceleration_m_s2=[0,0,0,0,0])"
                        .into(),
                ))
            }
            FrcSweep::Locked { p, q } if p == 0 || q == 0 => {
                return Err(FrcError::NotPeriodic(
                    "--lock-ratio must be positive".into(),
                ))
            }
            _ => {}
        }
        let mut s = system.clone();
        s.set_support_phase(0.0);
        Ok(RotorHbm {
            system: s,
            sweep,
            base: 0.0,
        })
    }

    /// The wrapped system at the current frequency.
    pub fn system(&self) -> &RotorBearingSystem {
        &self.system
    }
}

impl SecondOrderSystem for RotorHbm {
    fn dim(&self) -> usize {
        5
    }
    fn mass(&self, out: &mut [f64]) {
        self.system.mass(out)
    }
    fn velocity_matrix(&self, out: &mut [f64]) {
        self.system.velocity_matrix(out)
    }
    fn restoring_force(&self, t: f64, q: &[f64], f: &mut [f64]) {
        self.system.restoring_force(t, q, f)
    }
    fn restoring_force_and_stiffness(&self, t: f64, q: &[f64], f: &mut [f64], k: &mut [f64]) {
        self.system.restoring_force_and_stiffness(t, q, f, k)
    }
    fn excitation(&self, t: f64, p: &mut [f64]) {
        SecondOrderSystem::excitation(&self.system, t, p)
    }
}

impl PeriodicallyForced for RotorHbm {
    fn set_frequency(&mut self, omega: f64) {
        self.base = omega;
        let (a, b) = self.sweep.multiples();
        if a > 0.0 {
            self.system.set_support_frequency(a * omega);
        }
        if b > 0.0 {
            self.system.set_spin(b * omega);
        }
    }
    fn frequency(&self) -> f64 {
        self.base
    }
}

/// Settings of a rotor continuation.
#[derive(Debug, Clone, PartialEq)]
pub struct FrcOptions {
    /// Harmonics H of the base frequency.
    pub harmonics: usize,
    /// AFT samples per period = oversampling · (2H + 1), rounded to an FFT-friendly size.
    pub oversampling: usize,
    /// Range of the swept variable in units of ω₁: ω̄ for `Frequency` and `Locked`, Ω̄ for
    /// `Spin`.
    pub from_bar: f64,
    /// End of the range (same units).
    pub to_bar: f64,
    /// Initial, minimum and maximum arclength steps (scaled units: z0 and ω₁).
    pub ds: (f64, f64, f64),
    /// Largest number of points.
    pub max_points: usize,
    /// Compute stability by Hill's method.
    pub stability: bool,
    /// Hill's method on every `stability_stride`-th point, at folds and determinant sign
    /// changes and their neighbours, and on every point of an interval whose two ends differ in
    /// their number of unstable exponents; the points between two evaluated points that agree
    /// take their verdict (`stability_inferred`). 1 evaluates every point.
    pub stability_stride: usize,
}

impl Default for FrcOptions {
    fn default() -> Self {
        FrcOptions {
            harmonics: 15,
            oversampling: 4,
            from_bar: 0.2,
            to_bar: 7.0,
            ds: (0.01, 1e-6, 0.08),
            max_points: 20_000,
            stability: true,
            stability_stride: 4,
        }
    }
}

/// One point of a continued curve.
#[derive(Debug, Clone, PartialEq)]
pub struct FrcPoint {
    /// Point number along the branch.
    pub index: usize,
    /// Support frequency ω (rad/s).
    pub omega_rad_s: f64,
    /// Spin Ω (rad/s).
    pub spin_rad_s: f64,
    /// Peak-to-peak of every coordinate over one period (m).
    pub p2p_m: Vec5,
    /// Stability by Hill's method (None when not computed or when it failed).
    pub stable: Option<bool>,
    /// Largest real part of the Floquet exponents (1/s), where Hill's method was evaluated.
    pub max_real_exponent: Option<f64>,
    /// The verdict is taken from the evaluated neighbours, which agree (see
    /// [`FrcOptions::stability_stride`]).
    pub stability_inferred: bool,
    /// Bifurcation located between the previous point and this one.
    pub bifurcation: Option<Bifurcation>,
    /// Whether this point is a located fold.
    pub fold: bool,
    /// Residual norm after correction (N, scaled by the residual scale).
    pub residual: f64,
    /// Newton iterations of the corrector.
    pub iterations: usize,
    /// Harmonics used.
    pub harmonics: usize,
    /// Share of the highest 20 % of harmonics in the solution norm (convergence monitor).
    pub harmonic_share: f64,
}

/// A continued curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Frc {
    /// Points in continuation order.
    pub points: Vec<FrcPoint>,
    /// Why the continuation stopped.
    pub stop: StopReason,
    /// AFT samples per period used.
    pub samples: usize,
}

/// Continues the case `sweep` of `system` over `opts`' range, calling `observer` on every point
/// as it is found (stability and bifurcations are filled in afterwards in the result).
pub fn continue_frc(
    system: &RotorBearingSystem,
    sweep: FrcSweep,
    opts: &FrcOptions,
    mut observer: impl FnMut(&FrcPoint),
) -> Result<Frc, FrcError> {
    let rotor = RotorHbm::new(system, sweep)?;
    let w1 = system.omega1();
    let (a, b) = sweep.multiples();
    // the swept variable in units of ω₁ → base frequency
    let to_base = |bar: f64| match sweep {
        FrcSweep::Spin => bar * w1,
        _ => bar * w1 / a,
    };
    let h = opts.harmonics.max(1);
    let mut hb = HarmonicBalance::new(rotor, h, opts.oversampling.max(2));
    if matches!(sweep, FrcSweep::Spin | FrcSweep::Locked { .. }) {
        hb.set_frequency_derivative(FrequencyDerivative::CentralDifference {
            relative_step: 1e-6,
        });
    }
    let z0 = system.reference_length_m();
    let force_scale = system.preload().map_or(1.0, |p| p.force_n.max(1.0));
    hb.set_residual_scale(force_scale);
    let m = hb.unknowns();
    let copts = ContinuationOptions {
        lambda_min: to_base(opts.from_bar),
        lambda_max: to_base(opts.to_bar),
        ds_initial: opts.ds.0,
        ds_min: opts.ds.1,
        ds_max: opts.ds.2,
        max_points: opts.max_points,
        newton_tol: 1e-9,
        x_scale: vec![z0; m],
        lambda_scale: w1,
        ..Default::default()
    };
    let x0 = hb
        .linearized_guess(copts.lambda_min)
        .map_err(|e| FrcError::Continuation(format!("no starting point: {e}")))?;
    let hill = HillOptions::default();
    let mut spectra: Vec<Option<FloquetSpectrum>> = Vec::new();
    let mut points: Vec<FrcPoint> = Vec::new();
    let top = (h / 5).max(1);
    let stride = opts.stability_stride.max(1);
    let branch = trace(&mut hb, &x0, &copts, |hb, point| {
        let i = points.len();
        let spectrum = if opts.stability && (stride == 1 || i % stride == 0) {
            hill_stability(hb, &point.x, point.lambda, &hill).ok()
        } else {
            None
        };
        let p2p = hb.peak_to_peak(&point.x);
        let fp = FrcPoint {
            index: points.len(),
            omega_rad_s: a * point.lambda,
            spin_rad_s: if b > 0.0 {
                b * point.lambda
            } else {
                system.spin()
            },
            p2p_m: std::array::from_fn(|i| p2p[i]),
            stable: spectrum.as_ref().map(|s| s.stable),
            max_real_exponent: spectrum.as_ref().map(|s| s.max_real),
            stability_inferred: false,
            bifurcation: None,
            fold: point.fold.is_some(),
            residual: point.residual_norm,
            iterations: point.iterations,
            harmonics: h,
            harmonic_share: hb.harmonic_share(&point.x, top),
        };
        observer(&fp);
        points.push(fp);
        spectra.push(spectrum);
        ObserverControl::Continue
    })
    .map_err(|e| FrcError::Continuation(e.to_string()))?;
    let n = points.len();
    if opts.stability && n > 0 {
        let mut evaluate = |i: usize, spectra: &mut Vec<Option<FloquetSpectrum>>| {
            if spectra[i].is_none() {
                let p = &branch.points[i];
                spectra[i] = hill_stability(&mut hb, &p.x, p.lambda, &hill).ok();
            }
        };
        // the last point, folds and determinant sign changes with their neighbours
        evaluate(n - 1, &mut spectra);
        for i in 1..n {
            let (a, b) = (&branch.points[i - 1], &branch.points[i]);
            if b.fold.is_some() || a.det_sign * b.det_sign < 0.0 {
                for j in i.saturating_sub(1)..(i + 2).min(n) {
                    evaluate(j, &mut spectra);
                }
            }
        }
        // every interval whose ends disagree is evaluated in full
        let count = |s: &Option<FloquetSpectrum>| s.as_ref().map(|s| s.unstable_count);
        let mut i = 0;
        while i < n {
            let Some(j) = (i + 1..n).find(|&j| spectra[j].is_some()) else {
                break;
            };
            if j > i + 1
                && (count(&spectra[i]) != count(&spectra[j]) || count(&spectra[i]).is_none())
            {
                for k in i + 1..j {
                    evaluate(k, &mut spectra);
                }
            }
            i = j;
        }
        for (k, p) in points.iter_mut().enumerate() {
            match &spectra[k] {
                Some(sp) => {
                    p.stable = Some(sp.stable);
                    p.max_real_exponent = Some(sp.max_real);
                }
                None => {
                    let prev = (0..k).rev().find_map(|j| spectra[j].as_ref());
                    p.stable = prev.map(|s| s.stable);
                    p.stability_inferred = p.stable.is_some();
                }
            }
        }
        // bifurcations between consecutive evaluated points
        for k in 1..n {
            if let (Some(a), Some(b)) = (&spectra[k - 1], &spectra[k]) {
                let (pa, pb) = (&branch.points[k - 1], &branch.points[k]);
                points[k].bifurcation = crate::numerics::stability::bifurcation::classify(
                    a,
                    b,
                    pb.fold.is_some(),
                    pa.det_sign * pb.det_sign < 0.0,
                );
            } else if branch.points[k].fold.is_some() {
                points[k].bifurcation = Some(Bifurcation::Fold);
            }
        }
    } else {
        for (i, p) in branch.points.iter().enumerate() {
            if p.fold.is_some() {
                points[i].bifurcation = Some(Bifurcation::Fold);
            }
        }
    }
    Ok(Frc {
        points,
        stop: branch.stop,
        samples: hb.samples(),
    })
}

/// Text of a bifurcation kind for outputs.
pub fn bifurcation_name(b: Bifurcation) -> &'static str {
    match b {
        Bifurcation::Fold => "fold",
        Bifurcation::PeriodDoubling => "period_doubling",
        Bifurcation::NeimarkSacker => "neimark_sacker",
        Bifurcation::BranchPoint => "branch_point",
    }
}
