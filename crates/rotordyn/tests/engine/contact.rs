//! Contact loss of the balls over steady motions ([`rotordyn::analysis::contact`]) against
//! references built here: the ball loads recomputed from the raw states by a separate loop with
//! the Hertz law written out (and Hamrock–Brewe's closed-form contact ellipse), the linearised
//! response at a small amplitude, the static bearing solution under the inertial load at a slow
//! support vibration, and the harmonic-balance, torus and time-domain routes against each other.
#![allow(clippy::needless_range_loop)]

use rotordyn::analysis::contact::{
    contact_metrics_of_harmonic_balance, contact_metrics_of_steady, contact_metrics_of_torus,
    unloading_scale, ContactAccumulator, ContactMetrics, ContactSampling, HarmonicSeries,
    ScaledExcitation, UnloadingOptions,
};
use rotordyn::analysis::frc::{FrcSweep, RotorHbm};
use rotordyn::analysis::steady::{
    Outcome, RunState, SteadyOptions, SteadyResult, SteadyStateRunner,
};
use rotordyn::analysis::torus::{RotorQp, TorusPoint};
use rotordyn::model::drive::{Drive, DrivenRotor};
use rotordyn::model::system::{RotorBearingSystem, Support, SystemSpec};
use rotordyn::numerics::hbm::HarmonicBalance;
use rotordyn::numerics::integrate::{Control, Dop853, Dop853Options, FirstOrderForm};
use rotordyn::numerics::linalg::Vec5;
use rotordyn::numerics::qphbm::{QuasiPeriodicBalance, Truncation};
use std::f64::consts::PI;

/// The paper's rotor driven by the support vibration alone, `A_Π = [0, a_y, 0, a_y, a_z]`.
fn support_case(a_y: f64, a_z: f64) -> RotorBearingSystem {
    let mut spec = SystemSpec::paper_default();
    spec.unbalance_eccentricity_m = 0.0;
    spec.support_acceleration_m_s2 = [0.0, a_y, 0.0, a_y, a_z];
    RotorBearingSystem::new(&spec).unwrap()
}

/// The steady point at each ω̄ of `path` in turn (a short sweep), the last one returned.
fn steady(system: &RotorBearingSystem, path: &[f64], opts: &SteadyOptions) -> SteadyResult {
    let mut runner = SteadyStateRunner::new(system, *opts);
    let mut state = RunState::rest(system);
    let mut last = None;
    for &wb in path {
        let r = runner.run(wb * system.omega1(), &state);
        assert_eq!(r.outcome, Outcome::Steady, "ω̄ = {wb}: {:?}", r.outcome);
        state = r.end;
        last = Some(r);
    }
    last.unwrap()
}

/// One period `2π/ω` from the point's end state, by our own DOP853 run at a tight tolerance,
/// sampled at `n + 1` uniform instants: `(t, q, q̇)`.
fn record(system: &RotorBearingSystem, r: &SteadyResult, n: usize) -> Vec<(f64, Vec5, Vec5)> {
    let drive = Drive {
        spin_rad_s: system.spin(),
        support_frequency_rad_s: r.omega_rad_s,
        support_phase_rad: r.end.support_phase,
    };
    let mut form = FirstOrderForm::new(DrivenRotor::new(system, drive));
    let mut solver = Dop853::new(
        10,
        Dop853Options {
            rtol: 1e-11,
            atol: 1e-16,
            ..Default::default()
        },
    );
    let (t0, period) = (r.end.t, 2.0 * PI / r.omega_rad_s);
    let mut y = r.end.y.to_vec();
    let mut out = Vec::with_capacity(n + 1);
    let mut buf = [0.0; 10];
    let split = |y: &[f64]| -> (Vec5, Vec5) {
        (
            std::array::from_fn(|i| y[i]),
            std::array::from_fn(|i| y[5 + i]),
        )
    };
    let (q, v) = split(&y);
    out.push((t0, q, v));
    solver
        .integrate(&mut form, t0, &mut y, t0 + period, |step| {
            while out.len() <= n {
                let t = t0 + period * out.len() as f64 / n as f64;
                if t > step.t() {
                    break;
                }
                step.eval(t, &mut buf);
                let (q, v) = split(&buf);
                out.push((t, q, v));
            }
            Control::Continue
        })
        .unwrap();
    if out.len() == n {
        let (q, v) = split(&y);
        out.push((t0 + period, q, v));
    }
    assert_eq!(out.len(), n + 1);
    out
}

/// The geometry of the paper's pair written out (seed paper's data, 15° under preload):
/// `(A0, α_f, Ri/l, z0, Kn, N_B, dB, dm, RK, E, ν)`.
struct Geometry {
    a0: f64,
    free_angle: f64,
    tilt: f64,
    z0: f64,
    kn: f64,
    balls: usize,
    db: f64,
    dm: f64,
    rk: f64,
    e: f64,
    nu: f64,
}

fn geometry(system: &RotorBearingSystem) -> Geometry {
    let Support::Ball(pair) = system.support() else {
        panic!("ball bearings expected")
    };
    let spec = pair.bearing().spec();
    let (r1, r2, rk, db) = (
        spec.inner_race_radius_m,
        spec.outer_race_radius_m,
        spec.groove_radius_m,
        spec.ball_diameter_m,
    );
    let a0 = 2.0 * rk - db;
    let pd = 2.0 * (r2 - r1 - db);
    Geometry {
        a0,
        free_angle: (1.0 - pd / (2.0 * a0)).acos(),
        tilt: (r1 + rk) / system.rotor().geometry().shaft_length_m,
        z0: pair.preload().axial_approach_m,
        // the load–deflection constant is the model's datum (its Hertz solve is tested apart)
        kn: pair.bearing().kn(),
        balls: spec.ball_count,
        db,
        dm: r1 + r2,
        rk,
        e: spec.youngs_modulus_pa,
        nu: spec.poisson_ratio,
    }
}

/// `(δ, α)` of every ball of both bearings, `δ = |A| − A0` taken straight from the vector
/// between the groove centres (not the engine's cancellation-safe form), the fixed cage at 0.
fn deflections(g: &Geometry, q: &Vec5) -> [Vec<(f64, f64)>; 2] {
    let mut out = [Vec::new(), Vec::new()];
    for j in 0..g.balls {
        let phi = 2.0 * PI * j as f64 / g.balls as f64;
        let (c, s) = (phi.cos(), phi.sin());
        let tilt = g.tilt * (c * (q[0] - q[2]) + s * (q[1] - q[3]));
        let a = [
            (c * q[0] + s * q[1], g.z0 + q[4] + tilt),
            (c * q[2] + s * q[3], g.z0 - q[4] - tilt),
        ];
        for (side, (dr, da)) in a.into_iter().enumerate() {
            let ar = g.a0 * g.free_angle.cos() + dr;
            let aa = g.a0 * g.free_angle.sin() + da;
            out[side].push(((ar * ar + aa * aa).sqrt() - g.a0, aa.atan2(ar)));
        }
    }
    out
}

/// Hamrock & Brewe's closed-form maximum pressure (a few per cent) of the inner and outer
/// contacts of a ball carrying `load` at contact angle `alpha`, the larger of the two.
fn hamrock_brewe_pressure(g: &Geometry, alpha: f64, load: f64) -> f64 {
    let gamma = g.db * alpha.cos() / g.dm;
    let transverse = (2.0 - g.db / g.rk) / g.db;
    let e_prime = g.e / (1.0 - g.nu * g.nu); // 2/((1−ν²)/E + (1−ν²)/E)
    [(2.0 / g.db) / (1.0 - gamma), (2.0 / g.db) / (1.0 + gamma)]
        .iter()
        .map(|&rolling| {
            let (small, large) = (rolling.min(transverse), rolling.max(transverse));
            let ratio = large / small;
            let k = 1.0339 * ratio.powf(0.636);
            let ee = 1.0003 + 0.5968 / ratio;
            let r = 1.0 / (small + large);
            let a = (6.0 * k * k * ee * load * r / (PI * e_prime)).cbrt();
            let b = (6.0 * ee * load * r / (PI * k * e_prime)).cbrt();
            3.0 * load / (2.0 * PI * a * b)
        })
        .fold(0.0, f64::max)
}

/// The reference figures of uniformly sampled states over one period: loads and pressure at
/// the samples, the share by the rectangle rule on the samples, openings by sign changes and
/// the re-contact speed by the difference quotient across the crossing.
fn reference_metrics(g: &Geometry, samples: &[(f64, Vec5, Vec5)]) -> [ContactMetrics; 2] {
    let states: Vec<[Vec<(f64, f64)>; 2]> =
        samples.iter().map(|(_, q, _)| deflections(g, q)).collect();
    let h = samples[1].0 - samples[0].0;
    let n = samples.len() - 1;
    std::array::from_fn(|side| {
        let (mut lo, mut hi, mut p): (f64, f64, f64) = (f64::INFINITY, 0.0, 0.0);
        let (mut open, mut openings, mut rc) = (0usize, 0usize, 0.0_f64);
        for k in 0..=n {
            for j in 0..g.balls {
                let (d, alpha) = states[k][side][j];
                let load = if d > 0.0 { g.kn * d.powf(1.5) } else { 0.0 };
                lo = lo.min(load);
                hi = hi.max(load);
                if load > 0.0 {
                    p = p.max(hamrock_brewe_pressure(g, alpha, load));
                }
                if k == n {
                    continue;
                }
                let d1 = states[k + 1][side][j].0;
                open += usize::from(d <= 0.0);
                if d > 0.0 && d1 <= 0.0 {
                    openings += 1;
                }
                if d <= 0.0 && d1 > 0.0 {
                    rc = rc.max((d1 - d) / h);
                }
            }
        }
        ContactMetrics {
            min_ball_load_n: lo,
            min_deflection_m: f64::NAN, // not compared
            max_ball_load_n: hi,
            max_contact_pressure_pa: p,
            unloaded_share: open as f64 / (n * g.balls) as f64,
            openings_per_period: openings as f64,
            max_recontact_speed_m_s: rc,
        }
    })
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// The radial support vibration near the radial resonance (ω̄ = 2, A_y = 40 m/s²): bearing A
/// loses contact.
fn losing_contact() -> (RotorBearingSystem, SteadyResult, SteadyOptions) {
    let s = support_case(40.0, 0.0);
    let opts = SteadyOptions::default();
    let r = steady(&s, &[1.75, 2.0], &opts);
    (s, r, opts)
}

#[test]
fn metrics_of_a_time_history_match_a_separate_implementation_of_the_ball_loads() {
    let (s, r, opts) = losing_contact();
    let m = contact_metrics_of_steady(&s, s.spin(), &r, opts, ContactSampling::default())
        .unwrap()
        .unwrap();
    let g = geometry(&s);
    let reference = reference_metrics(&g, &record(&s, &r, 8192));
    for side in 0..2 {
        let (a, b) = (&m[side], &reference[side]);
        println!("bearing {side}: engine {a:?}\n           reference {b:?}");
        assert!(
            (a.min_ball_load_n - b.min_ball_load_n).abs() < 1e-4 * b.max_ball_load_n,
            "{side}"
        );
        assert!(rel(a.max_ball_load_n, b.max_ball_load_n) < 1e-4, "{side}");
        assert!(
            rel(a.max_contact_pressure_pa, b.max_contact_pressure_pa) < 0.03,
            "{side}"
        );
        assert!((a.unloaded_share - b.unloaded_share).abs() < 1e-3, "{side}");
        assert_eq!(a.openings_per_period, b.openings_per_period, "{side}");
        if b.max_recontact_speed_m_s > 0.0 {
            assert!(
                rel(a.max_recontact_speed_m_s, b.max_recontact_speed_m_s) < 2e-2,
                "{side}"
            );
        } else {
            assert_eq!(a.max_recontact_speed_m_s, 0.0);
        }
    }
    // the case is one of contact loss at A and none at B
    assert!(m[0].unloaded_share > 0.0 && m[1].unloaded_share == 0.0);
}

#[test]
fn a_case_that_loses_contact_and_the_sampling_convergence() {
    let (s, r, opts) = losing_contact();
    let coarse = ContactSampling::default();
    let a = contact_metrics_of_steady(&s, s.spin(), &r, opts, coarse)
        .unwrap()
        .unwrap();
    let b = contact_metrics_of_steady(&s, s.spin(), &r, opts, coarse.refined())
        .unwrap()
        .unwrap();
    let lost = &a[0];
    assert!(
        lost.unloaded_share > 0.0 && lost.unloaded_share < 1.0,
        "{lost:?}"
    );
    assert!(lost.openings_per_period >= 1.0, "{lost:?}");
    assert!(lost.max_recontact_speed_m_s > 0.0, "{lost:?}");
    assert_eq!(lost.min_ball_load_n, 0.0);
    // whole openings per period of a periodic orbit, as many as re-contacts
    assert_eq!(lost.openings_per_period.fract(), 0.0);
    for side in 0..2 {
        let (x, y) = (&a[side], &b[side]);
        assert!(
            (x.min_ball_load_n - y.min_ball_load_n).abs() < 1e-6 * y.max_ball_load_n,
            "{side}: {x:?} vs {y:?}"
        );
        assert!(rel(x.max_ball_load_n, y.max_ball_load_n) < 1e-6, "{side}");
        assert!(
            rel(x.max_contact_pressure_pa, y.max_contact_pressure_pa) < 1e-6,
            "{side}"
        );
        assert!((x.unloaded_share - y.unloaded_share).abs() < 1e-4 * y.unloaded_share.max(1e-3));
        assert_eq!(x.openings_per_period, y.openings_per_period);
        assert!(
            (x.max_recontact_speed_m_s - y.max_recontact_speed_m_s).abs()
                <= 1e-3 * y.max_recontact_speed_m_s
        );
    }
}

/// Solves `A x = b` for a small dense system by Gaussian elimination with partial pivoting.
fn solve_dense(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..n {
            let f = a[r][c] / a[c][c];
            for k in c..n {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    x
}

#[test]
fn small_amplitude_keeps_contact_everywhere_and_matches_the_linearised_minimum_load() {
    let (a_y, a_z, wb) = (3.0, 1.5, 0.5);
    let s = support_case(a_y, a_z);
    let opts = SteadyOptions::default();
    let r = steady(&s, &[wb], &opts);
    let m = contact_metrics_of_steady(&s, s.spin(), &r, opts, ContactSampling::default())
        .unwrap()
        .unwrap();
    // the linear response q = Im(Z e^{iωt}), (K − ω²M + iωD) Z = M A_Π, as a real 10 × 10 system
    let w = wb * s.omega1();
    let (k, mass) = (s.statics().stiffness_n_m, *s.mass_matrix());
    let d = s.velocity_matrix_at(s.spin());
    let acc = [0.0, a_y, 0.0, a_y, a_z];
    let mut big = vec![vec![0.0; 10]; 10];
    let mut rhs = vec![0.0; 10];
    for i in 0..5 {
        for j in 0..5 {
            let re = k[i][j] - w * w * mass[i][j];
            let im = w * d[i][j];
            big[i][j] = re;
            big[i][5 + j] = -im;
            big[5 + i][j] = im;
            big[5 + i][5 + j] = re;
            rhs[i] += mass[i][j] * acc[j];
        }
    }
    let z = solve_dense(big, rhs);
    let g = geometry(&s);
    let p = s.preload().unwrap();
    let (q0, alpha0) = (p.ball_load_n, p.contact_angle_rad);
    let kb = 1.5 * g.kn * p.deformation_m.sqrt();
    for side in 0..2 {
        // the amplitude of each ball's deflection: |g_j · Z|, g_j = ∂δ_j/∂q at q = 0
        let sign = if side == 0 { 1.0 } else { -1.0 };
        let mut amplitude: f64 = 0.0;
        for j in 0..g.balls {
            let phi = 2.0 * PI * j as f64 / g.balls as f64;
            let (c, sn) = (phi.cos(), phi.sin());
            let grad = |x: &[f64]| {
                let (xb, yb) = if side == 0 {
                    (x[0], x[1])
                } else {
                    (x[2], x[3])
                };
                let tilt = g.tilt * (c * (x[0] - x[2]) + sn * (x[1] - x[3]));
                alpha0.cos() * (c * xb + sn * yb) + alpha0.sin() * sign * (x[4] + tilt)
            };
            let (re, im) = (grad(&z[..5]), grad(&z[5..]));
            amplitude = amplitude.max((re * re + im * im).sqrt());
        }
        let estimate = q0 - kb * amplitude;
        let mm = &m[side];
        println!(
            "bearing {side}: min load {} N, linearised {estimate} N, Q0 {q0} N",
            mm.min_ball_load_n
        );
        assert!(
            estimate < 0.97 * q0 && estimate > 0.5 * q0,
            "a small but visible drop"
        );
        assert!(
            (mm.min_ball_load_n - estimate).abs() < 0.03 * (q0 - estimate),
            "bearing {side}: {} vs {estimate}",
            mm.min_ball_load_n
        );
        assert_eq!(mm.unloaded_share, 0.0);
        assert_eq!(mm.openings_per_period, 0.0);
        assert_eq!(mm.max_recontact_speed_m_s, 0.0);
    }
}

/// The smallest ball load over both bearings, by our own loop, at `q`.
fn min_loads(g: &Geometry, q: &Vec5) -> [f64; 2] {
    let d = deflections(g, q);
    std::array::from_fn(|side| {
        d[side]
            .iter()
            .map(|&(x, _)| if x > 0.0 { g.kn * x.powf(1.5) } else { 0.0 })
            .fold(f64::INFINITY, f64::min)
    })
}

#[test]
fn slow_support_vibration_gives_the_static_bearing_solution_under_the_inertial_load() {
    let (a_y, a_z, wb) = (20.0, 5.0, 0.02);
    let s = support_case(a_y, a_z);
    let opts = SteadyOptions::default();
    let r = steady(&s, &[wb], &opts);
    let m = contact_metrics_of_steady(&s, s.spin(), &r, opts, ContactSampling::default())
        .unwrap()
        .unwrap();
    // statics: K(q) = M A_Π sin ψ for ψ around the circle, Newton from the previous solution
    let g = geometry(&s);
    let mass = *s.mass_matrix();
    let acc = [0.0, a_y, 0.0, a_y, a_z];
    let mut q = [0.0; 5];
    let mut lowest = [f64::INFINITY; 2];
    for step in 0..=400 {
        let sn = (2.0 * PI * step as f64 / 400.0).sin();
        let load: Vec5 = std::array::from_fn(|i| (0..5).map(|j| mass[i][j] * acc[j] * sn).sum());
        for _ in 0..50 {
            let (f, k) = s.force_and_stiffness_at_cage(&q, 0.0);
            let res: Vec<f64> = (0..5).map(|i| f[i] - load[i]).collect();
            if res.iter().map(|v| v.abs()).fold(0.0, f64::max) < 1e-10 {
                break;
            }
            let dq = solve_dense(k.iter().map(|row| row.to_vec()).collect(), res);
            for i in 0..5 {
                q[i] -= dq[i];
            }
        }
        let l = min_loads(&g, &q);
        for side in 0..2 {
            lowest[side] = lowest[side].min(l[side]);
        }
    }
    let q0 = s.preload().unwrap().ball_load_n;
    for side in 0..2 {
        println!(
            "bearing {side}: dynamic {} N, static {} N",
            m[side].min_ball_load_n, lowest[side]
        );
        assert!(
            lowest[side] < 0.8 * q0 && lowest[side] > 0.0,
            "a visible drop, no loss"
        );
        assert!(
            rel(m[side].min_ball_load_n, lowest[side]) < 1e-3,
            "bearing {side}: {} vs {}",
            m[side].min_ball_load_n,
            lowest[side]
        );
    }
}

#[test]
fn harmonic_balance_and_time_domain_give_the_same_contact_figures() {
    let s = support_case(40.0, 0.0);
    let wb = 1.75;
    let w = wb * s.omega1();
    let h = 30;
    let mut hb = HarmonicBalance::new(RotorHbm::new(&s, FrcSweep::Frequency).unwrap(), h, 4);
    hb.set_residual_scale(300.0);
    // from the time-domain orbit's own harmonics is not needed: continue in the amplitude
    let mut x = hb.linearized_guess(w).unwrap();
    let steps = 20;
    for k in 1..=steps {
        hb.set_forcing_scale(k as f64 / steps as f64);
        hb.solve(&mut x, w, 1e-10, 60).unwrap();
    }
    let series = HarmonicSeries {
        coefficients: &x,
        harmonics: h,
        frequency_rad_s: w,
    };
    let sampling = ContactSampling::default();
    let by_hb = contact_metrics_of_harmonic_balance(&s, s.spin(), &series, sampling).unwrap();
    let opts = SteadyOptions {
        rtol: 1e-10,
        atol: 1e-15,
        ..Default::default()
    };
    let r = steady(&s, &[1.5, wb], &opts);
    let by_time = contact_metrics_of_steady(&s, s.spin(), &r, opts, sampling)
        .unwrap()
        .unwrap();
    for side in 0..2 {
        let (a, b) = (&by_hb[side], &by_time[side]);
        println!("bearing {side}: hb {a:?}\n         time {b:?}");
        assert!((a.min_ball_load_n - b.min_ball_load_n).abs() < 2e-3 * b.max_ball_load_n);
        assert!(rel(a.max_ball_load_n, b.max_ball_load_n) < 2e-3);
        assert!(rel(a.max_contact_pressure_pa, b.max_contact_pressure_pa) < 1e-3);
        assert!((a.unloaded_share - b.unloaded_share).abs() < 2e-3);
        assert_eq!(a.openings_per_period, b.openings_per_period);
        assert!(
            (a.max_recontact_speed_m_s - b.max_recontact_speed_m_s).abs()
                <= 2e-2 * b.max_recontact_speed_m_s
        );
    }
    assert!(
        by_time[0].unloaded_share > 0.0,
        "the case loses contact at A"
    );
}

#[test]
fn torus_contact_figures_match_a_long_time_integration() {
    // ω/Ω = √2 below the axial resonance, both excitations on (as the torus envelope test)
    let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
    let wb = 0.5 * std::f64::consts::SQRT_2;
    let w = wb * s.omega1();
    let truncation = Truncation::Box { h1: 3, h2: 10 };
    let mut qb = QuasiPeriodicBalance::new(RotorQp::new(&s).unwrap(), truncation, 3, s.spin());
    qb.set_residual_scale(300.0);
    let mut x = qb.linearized_guess(w).unwrap();
    qb.solve(&mut x, w, 1e-11, 40).unwrap();
    let point = TorusPoint {
        x,
        omega_rad_s: w,
        spin_rad_s: s.spin(),
        ..torus_point_template()
    };
    let by_torus =
        contact_metrics_of_torus(&s, truncation, &point, ContactSampling::default()).unwrap();
    // the reference: 1.5 s of transient from rest, then 1.5 s (≈ 235 revolutions) on one line
    let drive = Drive {
        support_frequency_rad_s: w,
        ..Drive::configured(&s)
    };
    let mut form = FirstOrderForm::new(DrivenRotor::new(&s, drive));
    let mut solver = Dop853::new(
        10,
        Dop853Options {
            rtol: 1e-9,
            atol: 1e-13,
            ..Default::default()
        },
    );
    let mut y = vec![0.0; 10];
    solver
        .integrate(&mut form, 0.0, &mut y, 1.5, |_| Control::Continue)
        .unwrap();
    let mut acc = ContactAccumulator::new(&s, s.spin()).unwrap();
    let dt = 2.0 * PI / s.spin() / 256.0;
    let mut next = 0usize;
    let mut buf = [0.0; 10];
    solver
        .integrate(&mut form, 1.5, &mut y, 3.0, |step| {
            loop {
                let t = 1.5 + next as f64 * dt;
                if t > step.t() {
                    break;
                }
                step.eval(t, &mut buf);
                acc.sample(
                    t,
                    &std::array::from_fn(|i| buf[i]),
                    &std::array::from_fn(|i| buf[5 + i]),
                );
                next += 1;
            }
            Control::Continue
        })
        .unwrap();
    let by_time = acc.finish(2.0 * PI / s.spin());
    for side in 0..2 {
        let (a, b) = (&by_torus[side], &by_time[side]);
        println!("bearing {side}: torus {a:?}\n         time {b:?}");
        assert!(rel(a.min_ball_load_n, b.min_ball_load_n) < 2e-3, "{side}");
        assert!(rel(a.max_ball_load_n, b.max_ball_load_n) < 2e-3, "{side}");
        assert!(rel(a.max_contact_pressure_pa, b.max_contact_pressure_pa) < 1e-3);
        assert_eq!(a.unloaded_share, b.unloaded_share);
    }
}

/// A torus point with nothing but what the contact figures read left to be filled in.
fn torus_point_template() -> TorusPoint {
    use rotordyn::analysis::torus::Quality;
    TorusPoint {
        index: 0,
        segment: 0,
        omega_rad_s: 0.0,
        spin_rad_s: 0.0,
        p2p_m: [0.0; 5],
        envelope_error_m: 0.0,
        stable: None,
        max_lyapunov: None,
        stability_source: None,
        time_check: None,
        event: None,
        residual: 0.0,
        fine_residual: 0.0,
        iterations: 0,
        harmonics: 0,
        harmonic_share: 0.0,
        min_divisor_bar: 0.0,
        pivot_ratio: 0.0,
        quality: Quality::Ok,
        x: Vec::new(),
    }
}

/// The smallest signed deflection over both bearings of the static solution under the inertial
/// load `sign · s · M A_Π`, by our own Newton and ball loop.
fn static_min_deflection(s: &RotorBearingSystem, acc: &Vec5, scale: f64) -> f64 {
    let g = geometry(s);
    let mass = *s.mass_matrix();
    let mut lowest = f64::INFINITY;
    for sign in [1.0, -1.0] {
        let load: Vec5 =
            std::array::from_fn(|i| (0..5).map(|j| sign * scale * mass[i][j] * acc[j]).sum());
        let mut q = [0.0; 5];
        for _ in 0..60 {
            let (f, k) = s.force_and_stiffness_at_cage(&q, 0.0);
            let res: Vec<f64> = (0..5).map(|i| f[i] - load[i]).collect();
            if res.iter().map(|v| v.abs()).fold(0.0, f64::max) < 1e-10 {
                break;
            }
            let dq = solve_dense(k.iter().map(|row| row.to_vec()).collect(), res);
            for i in 0..5 {
                q[i] -= dq[i];
            }
        }
        for side in deflections(&g, &q) {
            for (d, _) in side {
                lowest = lowest.min(d);
            }
        }
    }
    lowest
}

#[test]
fn the_unloading_scale_at_low_frequency_is_the_quasi_static_one() {
    let acc = [0.0, 10.0, 0.0, 10.0, 5.0];
    let s = support_case(acc[1], acc[4]);
    let wb = 0.05;
    let found = unloading_scale(
        &s,
        wb * s.omega1(),
        ScaledExcitation::SupportVibration,
        &UnloadingOptions::default(),
    )
    .unwrap()
    .expect("a ball unloads");
    // the quasi-static estimate: bisection in the scale on the static solutions
    let (mut lo, mut hi) = (0.0, 1e3);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if static_min_deflection(&s, &acc, mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    println!("unloading scale {found}, quasi-static {lo}");
    assert!(rel(found, lo) < 1e-2, "{found} vs {lo}");
}

#[test]
fn the_time_domain_loses_contact_just_above_the_unloading_scale_and_not_below() {
    let s = support_case(40.0, 0.0);
    let wb = 1.5;
    let found = unloading_scale(
        &s,
        wb * s.omega1(),
        ScaledExcitation::SupportVibration,
        &UnloadingOptions::default(),
    )
    .unwrap()
    .expect("a ball unloads");
    println!("unloading scale {found}");
    assert!(
        found > 1.0,
        "the configured amplitude keeps contact at ω̄ = {wb}"
    );
    let opts = SteadyOptions::default();
    for (factor, loses) in [(0.98, false), (1.02, true)] {
        let case = support_case(40.0 * found * factor, 0.0);
        let r = steady(&case, &[1.25, wb], &opts);
        let m = contact_metrics_of_steady(&case, case.spin(), &r, opts, ContactSampling::default())
            .unwrap()
            .unwrap();
        let share = m[0].unloaded_share.max(m[1].unloaded_share);
        println!(
            "{factor}: share {share}, min loads {} {}",
            m[0].min_ball_load_n, m[1].min_ball_load_n
        );
        assert_eq!(share > 0.0, loses, "{factor} × the scale");
        assert_eq!(m[0].min_ball_load_n.min(m[1].min_ball_load_n) == 0.0, loses);
    }
}
