//! The steady-state runner: one rotor at a sequence of frequencies, by shooting for periodic
//! points and time marching otherwise.

use super::options::SteadyOptions;
use super::result::*;
use super::window::*;
use crate::analysis::observe::{Flow, Pulse, Quiet};
use crate::model::drive::{Drive, DrivenRotor};
use crate::model::system::RotorBearingSystem;
use crate::numerics::integrate::extremes::Extrema;
use crate::numerics::integrate::second_order::FixedFirstOrderForm;
use crate::numerics::integrate::{Control, DenseStep, Dop853, Dop853Options};
use crate::numerics::linalg::Vec5;
use crate::numerics::shooting::{PeriodMap, PeriodicOrbit, ShootingOptions};
use std::f64::consts::PI;

/// The rotor in first-order form `y = [q, q̇]`, `ẏ = [q̇, M⁻¹(Q(t) − K(q, t) − D q̇)]`: the
/// shared form's fixed-size fast path.
type RotorOde = FixedFirstOrderForm<DrivenRotor, 5>;

/// Integrates one rotor at a sequence of frequencies: owns the integrators and the first-order
/// forms, so a sweep allocates once.
pub struct SteadyStateRunner {
    form: RotorOde,
    integrator: Dop853,
    map: PeriodMap<DrivenRotor>,
    opts: SteadyOptions,
    last_h: Option<f64>,
}

/// A periodic point solved by shooting, one relative phase.
struct Shot {
    orbit: PeriodicOrbit,
    ext: Extrema,
    error: Vec5,
}

impl SteadyStateRunner {
    /// A runner for `system` (cloned) at its configured spin, with `opts`.
    pub fn new(system: &RotorBearingSystem, opts: SteadyOptions) -> Self {
        Self::with_spin(system, system.spin(), opts)
    }

    /// A runner for `system` (cloned) at spin `spin_rad_s` (rad/s), with `opts`.
    pub fn with_spin(system: &RotorBearingSystem, spin_rad_s: f64, opts: SteadyOptions) -> Self {
        let drive = Drive {
            spin_rad_s,
            ..Drive::configured(system)
        };
        let integrator = Dop853::new(
            10,
            Dop853Options {
                rtol: opts.rtol,
                atol: opts.atol,
                ..Default::default()
            },
        );
        let shooting = ShootingOptions {
            rtol: opts.rtol,
            atol: opts.atol,
            ..Default::default()
        };
        SteadyStateRunner {
            form: RotorOde::new(DrivenRotor::new(system, drive)),
            integrator,
            map: PeriodMap::new(DrivenRotor::new(system, drive), &shooting),
            opts,
            last_h: None,
        }
    }

    /// The system being integrated.
    pub fn system(&self) -> &RotorBearingSystem {
        self.form.system().system()
    }

    fn set_support(&mut self, omega: f64, phase: f64) {
        for sys in [self.form.system_mut(), self.map.system_mut()] {
            let drive = Drive {
                support_frequency_rad_s: omega,
                support_phase_rad: phase,
                ..*sys.drive()
            };
            sys.set_drive(drive);
        }
    }

    /// Steady response at `omega` (rad/s) from `start`. The support phase is chosen so that
    /// `sin(ωt + ψ)` continues `start`'s excitation without a jump.
    pub fn run(&mut self, omega: f64, start: &RunState) -> SteadyResult {
        self.run_pulsed(omega, start, &mut Quiet)
    }

    /// [`SteadyStateRunner::run`], with `pulse` called after every accepted step of every
    /// integration; when it stops, the run ends at once with [`Failure::Stopped`]. The pulse
    /// does not change the result of a run it lets finish.
    pub fn run_pulsed(
        &mut self,
        omega: f64,
        start: &RunState,
        pulse: &mut dyn Pulse,
    ) -> SteadyResult {
        let phase = if start.omega.is_finite() {
            start.support_phase + (start.omega - omega) * start.t
        } else {
            start.support_phase
        };
        self.set_support(omega, phase);
        self.last_h = start.step_hint_s;
        let sys = self.form.system();
        let spin = sys.spin();
        let unbalance = sys.unbalance_active();
        let support = sys.system().support_vibration_active();
        let tw = window_length(spin, omega, unbalance, &self.opts);
        let kind = Kind::of(omega, spin, unbalance, support, &self.opts);
        let q_start: Vec5 = std::array::from_fn(|i| start.y[i]);
        let sigma = slowest_decay_rate(sys, start.t, &q_start);
        let min_time = if sigma > 0.0 && sigma.is_finite() {
            self.opts.min_decay_times / sigma
        } else {
            f64::INFINITY
        };
        let evals0 = self.form.force_evaluations + self.map.evaluations();
        let mut note = None;
        let mut from = *start;
        if let (Kind::Periodic { period, lock }, true) = (kind, self.opts.shooting) {
            // Newton from the state the sweep brings; where it fails (a guess outside its
            // basin), march a time constant closer and try again.
            for attempt in 0..3 {
                let shot = self.shoot_family(
                    omega, phase, period, lock, &from, tw, sigma, min_time, pulse,
                );
                match shot {
                    Ok(mut r) => {
                        r.simulated_s += from.t - start.t;
                        r.rhs_evaluations =
                            self.form.force_evaluations + self.map.evaluations() - evals0;
                        if attempt > 0 {
                            r.diagnostics.note = Some(format!(
                                "shooting converged after {:.4} s of marching",
                                from.t - start.t
                            ));
                        }
                        return r;
                    }
                    Err(why) => note = Some(why.to_string()),
                }
                self.set_support(omega, phase);
                let advance = (min_time.min(1e3 * period) / period).ceil().max(1.0) * period;
                let (mut t, mut y) = (from.t, from.y);
                if self
                    .integrate_span(&mut t, &mut y, advance, |_| {}, pulse)
                    .is_err()
                {
                    from = *start;
                    break;
                }
                from = RunState {
                    t,
                    y,
                    step_hint_s: self.last_h,
                    ..from
                };
            }
        }
        let (section, tw) = match kind {
            Kind::Periodic { period, .. } => {
                (Some(period), (tw / period).round().max(1.0) * period)
            }
            Kind::Torus => (None, self.torus_window(spin, omega)),
        };
        // windows of at least an eighth of the minimum time: max_windows then spans several
        // time constants however light the damping
        let tw = match section {
            Some(p) if min_time.is_finite() => tw.max((min_time / 8.0 / p).ceil() * p),
            _ => tw,
        };
        let mut r = self.march(omega, phase, &from, tw, section, sigma, min_time, pulse);
        r.simulated_s += from.t - start.t;
        if let Kind::Torus = kind {
            r.diagnostics.method = Method::Torus;
            let n = (r.window_s * spin / (2.0 * PI)).round() as usize;
            r.diagnostics.phase_resolution_deg = Some(phase_gap_deg(omega, spin, n));
        }
        r.diagnostics.note = note;
        r.rhs_evaluations = self.form.force_evaluations + self.map.evaluations() - evals0;
        r
    }

    /// The torus window: whole near-common periods, at least `window_periods` periods of the
    /// slower excitation and enough revolutions that the support phases at the revolutions
    /// leave no gap above the phase resolution (lengthened until they do, within
    /// `max_window_periods` periods or twice the shortest such window; a rational ratio of
    /// order `q` cannot do better than `360°/q`).
    fn torus_window(&self, spin: f64, omega: f64) -> f64 {
        let o = &self.opts;
        let slow = (2.0 * PI / omega).max(2.0 * PI / spin);
        let revolution = 2.0 * PI / spin;
        let revolutions = (360.0 / o.phase_resolution_deg).ceil();
        let mut min_len = (o.window_periods * slow).max(revolutions * revolution);
        let max_len = (o.max_window_periods * slow).max(2.0 * min_len);
        let mut best: Option<(f64, f64)> = None;
        loop {
            let w = common_window(omega, spin, min_len, max_len);
            let gap = phase_gap_deg(omega, spin, (w / revolution).round() as usize);
            if gap <= o.phase_resolution_deg {
                return w;
            }
            if best.is_none_or(|(g, _)| gap < g - 1e-9) {
                best = Some((gap, w));
            }
            if min_len >= max_len {
                return best.map_or(w, |(_, w)| w);
            }
            min_len = (min_len * 1.25).min(max_len);
        }
    }

    /// Shooting at every relative phase of the family (one without a lock); `Err` with the
    /// reason to march instead.
    #[allow(clippy::too_many_arguments)]
    fn shoot_family(
        &mut self,
        omega: f64,
        phase: f64,
        period: f64,
        lock: Option<u64>,
        start: &RunState,
        tw: f64,
        sigma: f64,
        min_time: f64,
        pulse: &mut dyn Pulse,
    ) -> Result<SteadyResult, Failure> {
        let phases = lock.map_or(1, |q| {
            (360.0 / (q as f64 * self.opts.phase_resolution_deg))
                .ceil()
                .max(1.0) as usize
        });
        let w_ref = 2.0 * PI / period;
        self.map.set_step_hint(self.last_h);
        let first = self.shoot(start.t, period, &start.y, None, w_ref, pulse)?;
        let stability = OrbitStability {
            stable: first.orbit.max_multiplier() < 1.0,
            max_multiplier: first.orbit.max_multiplier(),
        };
        if !stability.stable {
            return Err(Failure::UnstableOrbit {
                max_multiplier: stability.max_multiplier,
            });
        }
        let end_y: [f64; 10] = first.orbit.y0.as_slice().try_into().expect("state of 10");
        let end_h = self.map.step_hint();
        let mut iterations = first.orbit.iterations;
        let mut ext = first.ext;
        let mut error = first.error;
        let mut p2p_min = first.ext.p2p();
        let mut p2p_max = p2p_min;
        let mut chord = first.orbit.monodromy.clone();
        let mut guess = first.orbit.y0.clone();
        let dpsi = lock.map_or(0.0, |q| 2.0 * PI / (q as f64 * phases as f64));
        for j in 1..phases {
            self.set_support(omega, phase + j as f64 * dpsi);
            let shot = self
                .shoot(start.t, period, &guess, Some(&chord), w_ref, pulse)
                .map_err(|e| Failure::RelativePhase {
                    phase: j,
                    phases,
                    source: Box::new(e),
                })?;
            iterations += shot.orbit.iterations;
            ext = ext.union(&shot.ext);
            let p = shot.ext.p2p();
            for i in 0..5 {
                error[i] = error[i].max(shot.error[i]);
                p2p_min[i] = p2p_min[i].min(p[i]);
                p2p_max[i] = p2p_max[i].max(p[i]);
            }
            if shot.orbit.tangent_iterations > 0 {
                chord = shot.orbit.monodromy.clone();
            }
            guess = shot.orbit.y0;
        }
        self.set_support(omega, phase);
        self.last_h = end_h;
        let p2p = ext.p2p();
        let spread: Vec5 = std::array::from_fn(|i| p2p_max[i] - p2p_min[i]);
        Ok(SteadyResult {
            omega_rad_s: omega,
            p2p_m: p2p,
            min_m: ext.min,
            max_m: ext.max,
            mean_m: first.ext.mean(),
            rms_m: first.ext.rms(),
            outcome: Outcome::Steady,
            windows: iterations,
            window_s: tw,
            simulated_s: iterations as f64 * period,
            rhs_evaluations: 0,
            end: RunState {
                t: start.t + period,
                y: end_y,
                support_phase: phase,
                omega,
                step_hint_s: end_h,
            },
            diagnostics: Diagnostics {
                method: Method::Shooting,
                error_estimate: relative_error(&error, &p2p, self.opts.error_floor),
                error_m: error,
                stability: Some(stability),
                phases,
                phase_spread: lock.map(|_| relative_error(&spread, &p2p, self.opts.error_floor)),
                phase_resolution_deg: lock.map(|_| dpsi.to_degrees()),
                decay_rate_1_s: sigma,
                min_time_s: min_time,
                note: None,
            },
        })
    }

    /// One periodic orbit by shooting, accepted when its estimated p2p error is a tenth of
    /// the tolerance (the estimate is first order, the iteration quadratic).
    fn shoot(
        &mut self,
        t0: f64,
        period: f64,
        guess: &[f64],
        chord: Option<&[f64]>,
        w_ref: f64,
        pulse: &mut dyn Pulse,
    ) -> Result<Shot, Failure> {
        let bound = self.opts.displacement_bound_m;
        let (tol, floor) = (self.opts.tolerance, self.opts.error_floor);
        let shooting = ShootingOptions {
            rtol: self.opts.rtol,
            atol: self.opts.atol,
            ..Default::default()
        };
        let ext = std::cell::RefCell::new(Extrema::new(&guess[..5]));
        let mut accepted: Option<(Extrema, Vec5)> = None;
        let mut stopped = false;
        let orbit = self.map.solve(
            t0,
            period,
            guess,
            chord,
            &shooting,
            |y| *ext.borrow_mut() = Extrema::new(&y[..5]),
            |step| {
                if step.y()[..5].iter().any(|q| q.abs() > bound) {
                    return Control::Stop;
                }
                if pulse.beat() == Flow::Stop {
                    stopped = true;
                    return Control::Stop;
                }
                ext.borrow_mut().add_step(step);
                Control::Continue
            },
            |_, delta| {
                let e = ext.borrow();
                let err: Vec5 = state_error(delta, w_ref).map(|d| 2.0 * d);
                let ok = relative_error(&err, &e.p2p(), floor) <= 0.1 * tol;
                if ok {
                    accepted = Some((*e, err));
                }
                ok
            },
        );
        let orbit = match orbit {
            Err(_) if stopped => return Err(Failure::Stopped),
            other => other?,
        };
        let (ext, error) = accepted.expect("an accepted orbit has its extremes");
        Ok(Shot { orbit, ext, error })
    }

    /// Time marching with the first-order steady-state test (see the module documentation);
    /// `section` is the excitation period for periodic points (stroboscopic differences).
    #[allow(clippy::too_many_arguments)]
    fn march(
        &mut self,
        omega: f64,
        phase: f64,
        start: &RunState,
        tw: f64,
        section: Option<f64>,
        sigma: f64,
        min_time: f64,
        pulse: &mut dyn Pulse,
    ) -> SteadyResult {
        let (tol, floor) = (self.opts.tolerance, self.opts.error_floor);
        let rho_model = (-sigma * tw).exp();
        let w_ref = section.map_or(omega, |p| 2.0 * PI / p);
        let mut t = start.t;
        let mut y = start.y;
        let mut previous: Option<(Extrema, [f64; 10])> = None;
        let mut last_change: Option<f64> = None;
        let mut last = Extrema::new(&y[..5]);
        let mut outcome = Outcome::NotSteady;
        let mut windows = 0;
        let mut error = [f64::INFINITY; 5];
        let mut good = (t, y);
        while windows < self.opts.max_windows {
            windows += 1;
            match self.window(&mut t, &mut y, tw, pulse) {
                Ok(ext) => {
                    good = (t, y);
                    last = ext;
                    if let Some((prev, y_prev)) = &previous {
                        let (d_max, d_min, d_sec) =
                            window_change(&ext, prev, &y, y_prev, section.is_some(), w_ref);
                        let change = (0..5)
                            .map(|i| d_max[i] + d_min[i] + d_sec[i])
                            .fold(0.0, f64::max);
                        let rho_obs = last_change.map(|c| if c > 0.0 { change / c } else { 0.0 });
                        last_change = Some(change);
                        let p2p = ext.p2p();
                        let (rho, strict) = match rho_obs {
                            Some(r) if r >= 1.0 => (rho_model, 0.1),
                            Some(r) => (rho_model.max(r), 1.0),
                            None => (rho_model, 1.0),
                        };
                        if rho < 1.0 {
                            error = remaining_error(&d_max, &d_min, &d_sec, rho);
                            if t - start.t >= min_time
                                && relative_error(&error, &p2p, floor) <= strict * tol
                            {
                                outcome = Outcome::Steady;
                                break;
                            }
                        } else {
                            error = [f64::INFINITY; 5];
                        }
                    }
                    previous = Some((ext, y));
                }
                Err(msg) => {
                    outcome = Outcome::Failed(msg);
                    self.last_h = None;
                    break;
                }
            }
        }
        let (t_end, y_end) = good;
        let p2p = last.p2p();
        SteadyResult {
            omega_rad_s: omega,
            p2p_m: p2p,
            min_m: last.min,
            max_m: last.max,
            mean_m: last.mean(),
            rms_m: last.rms(),
            outcome,
            windows,
            window_s: tw,
            simulated_s: t_end - start.t,
            rhs_evaluations: 0,
            end: RunState {
                t: t_end,
                y: y_end,
                support_phase: phase,
                omega,
                step_hint_s: self.last_h,
            },
            diagnostics: Diagnostics {
                method: Method::Transient,
                error_estimate: relative_error(&error, &p2p, floor),
                error_m: error,
                decay_rate_1_s: sigma,
                min_time_s: min_time,
                ..Default::default()
            },
        }
    }

    /// Takes the support frequency ω, phase ψ and step hint of `state` (the end of a point's
    /// run, [`SteadyResult::end`]): [`SteadyStateRunner::integrate_observed`] from it then
    /// continues the motion the point ended on.
    pub fn resume_at(&mut self, state: &RunState) {
        self.set_support(state.omega, state.support_phase);
        self.last_h = state.step_hint_s;
    }

    /// Integrates `duration` seconds from `(t, y)` (updated in place), calling `f` on every
    /// accepted step, then `pulse` (a stop ends the integration with [`Failure::Stopped`]);
    /// the run's settings and failure checks apply.
    pub fn integrate_observed(
        &mut self,
        t: &mut f64,
        y: &mut [f64; 10],
        duration: f64,
        mut f: impl FnMut(&DenseStep<'_>),
        pulse: &mut dyn Pulse,
    ) -> Result<(), Failure> {
        self.integrate_span(t, y, duration, |s| f(s), pulse)
            .map(|_| ())
    }

    fn window(
        &mut self,
        t: &mut f64,
        y: &mut [f64; 10],
        tw: f64,
        pulse: &mut dyn Pulse,
    ) -> Result<Extrema, Failure> {
        let mut ext = Extrema::new(&y[..5]);
        self.integrate_span(t, y, tw, |step| ext.add_step(step), pulse)?;
        Ok(ext)
    }

    /// Integrates `duration` s from `(t, y)`, `on_step` then `pulse` after every accepted
    /// step; a displacement beyond the bound or a stopping pulse ends it with its failure.
    fn integrate_span(
        &mut self,
        t: &mut f64,
        y: &mut [f64; 10],
        duration: f64,
        mut on_step: impl FnMut(&DenseStep<'_>),
        pulse: &mut dyn Pulse,
    ) -> Result<(), Failure> {
        let bound = self.opts.displacement_bound_m;
        let mut beyond: Option<(f64, usize, f64)> = None;
        let mut stopped = false;
        self.integrator.options_mut().h_initial = self.last_h;
        let t0 = *t;
        let result = self
            .integrator
            .integrate(&mut self.form, t0, y, t0 + duration, |step| {
                let q = &step.y()[..5];
                if let Some(i) = (0..5).find(|&i| q[i].abs() > bound) {
                    beyond = Some((step.t(), i, q[i]));
                    return Control::Stop;
                }
                on_step(step);
                if pulse.beat() == Flow::Stop {
                    stopped = true;
                    return Control::Stop;
                }
                Control::Continue
            });
        if stopped {
            return Err(Failure::Stopped);
        }
        match result {
            Ok(stats) => {
                if let Some((tb, i, v)) = beyond {
                    return Err(Failure::BeyondBound {
                        coordinate: i,
                        value_m: v,
                        bound_m: bound,
                        t_s: tb,
                    });
                }
                if stats.last_h > 0.0 {
                    self.last_h = Some(stats.last_h);
                }
                *t = t0 + duration;
                Ok(())
            }
            Err(e) => Err(Failure::Integration(e)),
        }
    }
}
