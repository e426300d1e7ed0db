//! Tests of the DOP853 integrator: tableau consistency, convergence order, dense output,
//! conservation, forced response, Hairer's published Fortran results, error paths.

// Reference values are kept exactly as printed in the published logs.
#![allow(clippy::excessive_precision)]

use super::*;
use std::f64::consts::PI;

/// Closure adapter used by the tests.
struct FnSys<F> {
    n: usize,
    f: F,
}

impl<F: FnMut(f64, &[f64], &mut [f64])> OdeSystem for FnSys<F> {
    fn dim(&self) -> usize {
        self.n
    }
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        (self.f)(t, y, dydt);
    }
}

fn sys<F: FnMut(f64, &[f64], &mut [f64])>(n: usize, f: F) -> FnSys<F> {
    FnSys { n, f }
}

fn continue_always(_: &DenseStep<'_>) -> Control {
    Control::Continue
}

fn tol(rtol: f64, atol: f64) -> Dop853Options {
    Dop853Options {
        rtol,
        atol,
        ..Default::default()
    }
}

fn fixed(h: f64) -> Dop853Options {
    Dop853Options {
        fixed_step: Some(h),
        ..Default::default()
    }
}

/// `y' = -y cos t`, exact solution `y = y0 exp(-sin t)` (non-autonomous: exercises `c`).
fn cos_decay() -> FnSys<impl FnMut(f64, &[f64], &mut [f64])> {
    sys(1, |t, y, d| d[0] = -y[0] * t.cos())
}

fn cos_decay_exact(t: f64) -> f64 {
    (-t.sin()).exp()
}

/// Harmonic oscillator `q'' + q = 0` as `[q, q']`.
fn oscillator() -> FnSys<impl FnMut(f64, &[f64], &mut [f64])> {
    sys(2, |_, y, d| {
        d[0] = y[1];
        d[1] = -y[0];
    })
}

fn sci(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.3e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Observed convergence orders `log2(e_k / e_{k+1})` for errors of successive halvings.
fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

// ---------------------------------------------------------------------------------
// 1. Tableau consistency
// ---------------------------------------------------------------------------------

/// Row-sum condition `c_i = Σ_j a_ij` for all 16 stages (method, FSAL, dense output)
/// and explicitness `j < i`.
fn check_row_sums(c: &[f64; 16], a: &[&[(usize, f64)]; 16]) -> Result<(), String> {
    if c[0] != 0.0 || !a[0].is_empty() {
        return Err("stage 1 must have c = 0 and no coefficients".into());
    }
    for (s, row) in a.iter().enumerate().skip(1) {
        if let Some(&(j, _)) = row.iter().find(|&&(j, _)| j >= s) {
            return Err(format!("stage {} uses k{} (not explicit)", s + 1, j + 1));
        }
        let sum: f64 = row.iter().map(|&(_, v)| v).sum();
        if (sum - c[s]).abs() > 1e-14 {
            return Err(format!(
                "stage {}: sum of a = {sum:.17}, c = {:.17}",
                s + 1,
                c[s]
            ));
        }
    }
    Ok(())
}

fn moment(row: &[(usize, f64)], q: i32) -> f64 {
    row.iter()
        .map(|&(j, w)| w * tableau::C[j].powi(q))
        .sum::<f64>()
}

#[test]
fn tableau_row_sums_equal_nodes() {
    check_row_sums(&tableau::C, &tableau::A).unwrap();
    assert_eq!(tableau::C[11], 1.0);
    assert_eq!(tableau::C[12], 1.0);
}

#[test]
fn tableau_check_detects_wrong_nodes() {
    // The class of error of ode_solvers 0.6 (c12 = c13 = 0 instead of 1).
    let mut c = tableau::C;
    c[11] = 0.0;
    c[12] = 0.0;
    let err = check_row_sums(&c, &tableau::A).unwrap_err();
    assert!(err.contains("stage 12"), "{err}");
    // A perturbed dense-output coefficient is caught as well.
    let mut c = tableau::C;
    c[14] = 0.2 + 1e-9;
    assert!(check_row_sums(&c, &tableau::A).is_err());
}

#[test]
fn tableau_weights_satisfy_quadrature_conditions() {
    let b = tableau::A[FSAL];
    // 8th-order solution: Σ b_i c_i^(q-1) = 1/q for q = 1..=8.
    for q in 1..=8 {
        let m = moment(b, q - 1);
        assert!((m - 1.0 / q as f64).abs() < 1e-14, "b, q = {q}: {m}");
    }
    // It is not of order 9 (sanity check of the test itself).
    assert!((moment(b, 8) - 1.0 / 9.0).abs() > 1e-6);

    // 5th-order embedded weights b - er: Σ er_i c_i^(q-1) = 0 for q = 1..=5.
    for q in 1..=5 {
        let m = moment(tableau::ER, q - 1);
        assert!(m.abs() < 1e-14, "er, q = {q}: {m}");
    }
    assert!(
        moment(tableau::ER, 5).abs() > 1e-6,
        "er should not have order 6"
    );

    // 3rd-order embedded weights on stages 1, 9, 12.
    let bhh = [(0, tableau::BHH1), (8, tableau::BHH2), (11, tableau::BHH3)];
    for q in 1..=3 {
        let m = moment(&bhh, q - 1);
        assert!((m - 1.0 / q as f64).abs() < 1e-15, "bhh, q = {q}: {m}");
    }

    // Dense output: the correction rows must vanish for a constant right-hand side,
    // i.e. Σ_j d_rj = 0 (the Hermite part alone reproduces y' = const exactly).
    for (r, row) in tableau::D.iter().enumerate() {
        let m = moment(row, 0);
        assert!(m.abs() < 1e-12, "d row {}: Σ d = {m}", r + 4);
    }
}

// ---------------------------------------------------------------------------------
// 2. Order of convergence with fixed steps
// ---------------------------------------------------------------------------------

/// Forced oscillator `q'' + q = cos 2t`, `q(0) = q'(0) = 0` (non-autonomous), with the
/// exact solution `q = (cos t - cos 2t) / 3`; error at `t = 20` after `n_steps` steps.
fn fixed_step_error_forced(n_steps: usize) -> f64 {
    let t_end: f64 = 20.0;
    let mut forced = sys(2, |t, y, d| {
        d[0] = y[1];
        d[1] = -y[0] + (2.0 * t).cos();
    });
    let mut solver = Dop853::new(2, fixed(t_end / n_steps as f64));
    let mut y = [0.0, 0.0];
    let stats = solver
        .integrate(&mut forced, 0.0, &mut y, t_end, continue_always)
        .unwrap();
    assert_eq!(stats.n_steps, n_steps);
    assert_eq!(stats.n_rejected, 0);
    let q = (t_end.cos() - (2.0 * t_end).cos()) / 3.0;
    let dq = (-t_end.sin() + 2.0 * (2.0 * t_end).sin()) / 3.0;
    (y[0] - q).hypot(y[1] - dq)
}

fn fixed_step_error_oscillator(n_steps: usize) -> f64 {
    let t_end = 20.0;
    let mut solver = Dop853::new(2, fixed(t_end / n_steps as f64));
    let mut y = [1.0, 0.0];
    solver
        .integrate(&mut oscillator(), 0.0, &mut y, t_end, continue_always)
        .unwrap();
    (y[0] - t_end.cos()).hypot(y[1] + t_end.sin())
}

#[test]
fn convergence_order_is_eight() {
    // Step counts chosen so that the errors span ~1e-5 .. 1e-13 (above round-off).
    for (name, f, steps) in [
        (
            "forced",
            fixed_step_error_forced as fn(usize) -> f64,
            [20, 40, 80, 160],
        ),
        ("oscillator", fixed_step_error_oscillator, [10, 20, 40, 80]),
    ] {
        let errors: Vec<f64> = steps.iter().map(|&n| f(n)).collect();
        let p = orders(&errors);
        println!(
            "{name}: steps {steps:?}, errors [{}], observed orders {p:.3?}",
            sci(&errors)
        );
        assert!(errors[3] > 1e-13, "{name}: finest error in round-off range");
        for &pk in &p {
            assert!((7.5..=8.7).contains(&pk), "{name}: observed order {pk}");
        }
    }
}

// ---------------------------------------------------------------------------------
// 3. Dense output
// ---------------------------------------------------------------------------------

#[test]
fn dense_output_matches_exact_solution_and_end_points() {
    let mut solver = Dop853::new(1, tol(1e-10, 1e-10));
    let mut y = [1.0];
    let mut max_dense_err: f64 = 0.0;
    let mut max_node_err: f64 = 0.0;
    let mut prev_end: Option<(f64, f64)> = None;
    let mut out = [0.0];
    let stats = solver
        .integrate(&mut cos_decay(), 0.0, &mut y, 20.0, |step| {
            // End points are reproduced exactly ...
            step.eval(step.t_old(), &mut out);
            assert_eq!(out[0], step.y_old()[0]);
            assert_eq!(step.eval_component(0, step.t()), step.y()[0]);
            // ... and continue the previous step exactly.
            if let Some((t_prev, y_prev)) = prev_end {
                assert_eq!(t_prev, step.t_old());
                assert_eq!(y_prev, step.y_old()[0]);
            }
            prev_end = Some((step.t(), step.y()[0]));
            max_node_err = max_node_err.max((step.y()[0] - cos_decay_exact(step.t())).abs());
            for j in 1..10 {
                let t = step.t_old() + 0.1 * j as f64 * (step.t() - step.t_old());
                step.eval(t, &mut out);
                assert_eq!(out[0], step.eval_component(0, t));
                max_dense_err = max_dense_err.max((out[0] - cos_decay_exact(t)).abs());
            }
            Control::Continue
        })
        .unwrap();
    println!(
        "dense: {} steps, max error at nodes {max_node_err:.2e}, at interior points {max_dense_err:.2e}",
        stats.n_accepted
    );
    assert_eq!(prev_end.unwrap().0, 20.0);
    // Between the nodes the interpolant is as accurate as the solution at the nodes
    // (global error ~ 30 tol after 20 time units).
    assert!(max_dense_err < 5e-9, "dense error {max_dense_err:e}");
    assert!(max_dense_err < 1.5 * max_node_err + 1e-10);
}

#[test]
fn dense_output_local_error_is_of_order_eight() {
    // One step of size h; the interpolation error at mid-step is O(h^8) (order 7).
    let t0 = 0.3;
    let errors: Vec<f64> = [0.8, 0.4, 0.2, 0.1]
        .iter()
        .map(|&h| {
            let mut solver = Dop853::new(1, fixed(h));
            let mut y = [cos_decay_exact(t0)];
            let mut err = 0.0;
            solver
                .integrate(&mut cos_decay(), t0, &mut y, t0 + h, |step| {
                    let tm = t0 + 0.5 * h;
                    err = (step.eval_component(0, tm) - cos_decay_exact(tm)).abs();
                    Control::Continue
                })
                .unwrap();
            err
        })
        .collect();
    let p = orders(&errors);
    println!("dense one-step errors [{}], orders {p:.3?}", sci(&errors));
    assert!(errors[3] > 1e-14);
    // Pre-asymptotic at h = 0.8; the order approaches 8 as h decreases.
    for &pk in &p {
        assert!((7.0..=8.8).contains(&pk), "observed dense order {pk}");
    }
    assert!((7.6..=8.4).contains(&p[2]), "observed dense order {}", p[2]);
}

#[test]
fn dense_output_is_exact_for_polynomial_solutions() {
    // y' = 7 (t - 0.2)^6: the continuous extension (order 7) reproduces
    // y = (t - 0.2)^7 exactly on a step; y' = 8 (t - 0.2)^7 is integrated exactly at the
    // step end (quadrature order 8). Non-autonomous, so the nodes of stages 14-16 count.
    let (t0, h) = (0.5, 0.75);
    let mut p7 = sys(1, |t, _, d| d[0] = 7.0 * (t - 0.2f64).powi(6));
    let mut solver = Dop853::new(1, fixed(h));
    let mut y = [(t0 - 0.2f64).powi(7)];
    solver
        .integrate(&mut p7, t0, &mut y, t0 + h, |step| {
            for j in 0..=8 {
                let t = t0 + h * j as f64 / 8.0;
                let exact = (t - 0.2f64).powi(7);
                let got = step.eval_component(0, t);
                assert!((got - exact).abs() < 1e-14, "t = {t}: {got} vs {exact}");
            }
            Control::Continue
        })
        .unwrap();

    let mut p8 = sys(1, |t, _, d| d[0] = 8.0 * (t - 0.2f64).powi(7));
    let mut y = [(t0 - 0.2f64).powi(8)];
    solver
        .integrate(&mut p8, t0, &mut y, t0 + h, continue_always)
        .unwrap();
    let exact = (t0 + h - 0.2f64).powi(8);
    assert!((y[0] - exact).abs() < 1e-14, "{} vs {exact}", y[0]);
}

#[test]
fn dense_stages_are_evaluated_only_on_demand() {
    let opts = Dop853Options {
        h_initial: Some(0.1),
        ..tol(1e-9, 1e-9)
    };
    let mut solver = Dop853::new(2, opts);
    let mut y = [1.0, 0.0];
    let plain = solver
        .integrate(&mut oscillator(), 0.0, &mut y, 10.0, continue_always)
        .unwrap();
    assert_eq!(
        plain.n_rhs,
        1 + 12 * plain.n_accepted + 11 * plain.n_rejected
    );

    let mut y = [1.0, 0.0];
    let dense = solver
        .integrate(&mut oscillator(), 0.0, &mut y, 10.0, |step| {
            let tm = 0.5 * (step.t_old() + step.t());
            let _ = step.eval_component(0, tm);
            let _ = step.eval_component(1, tm); // second call reuses the stages
            Control::Continue
        })
        .unwrap();
    assert_eq!(dense.n_accepted, plain.n_accepted);
    assert_eq!(dense.n_rhs, plain.n_rhs + 3 * plain.n_accepted);
}

// ---------------------------------------------------------------------------------
// 4. Energy conservation
// ---------------------------------------------------------------------------------

/// Integrates `q'' = -q - cubic q^3` over 100 periods of the linear oscillator and
/// returns the largest relative energy error at the step end points.
fn max_energy_error(cubic: f64) -> f64 {
    let energy = |y: &[f64]| 0.5 * y[1] * y[1] + 0.5 * y[0] * y[0] + 0.25 * cubic * y[0].powi(4);
    let mut duffing = sys(2, move |_, y, d| {
        d[0] = y[1];
        d[1] = -y[0] - cubic * y[0] * y[0] * y[0];
    });
    let mut solver = Dop853::new(2, tol(1e-10, 1e-10));
    let mut y = [1.0, 0.0];
    let e0 = energy(&y);
    let mut max_err: f64 = 0.0;
    solver
        .integrate(&mut duffing, 0.0, &mut y, 200.0 * PI, |step| {
            max_err = max_err.max((energy(step.y()) - e0).abs() / e0);
            Control::Continue
        })
        .unwrap();
    max_err
}

#[test]
fn energy_is_conserved_harmonic_oscillator() {
    let err = max_energy_error(0.0);
    println!("harmonic oscillator: max relative energy error {err:.2e}");
    assert!(err < 1e-7, "{err:e}");
}

#[test]
fn energy_is_conserved_duffing_oscillator() {
    let err = max_energy_error(1.0);
    println!("Duffing oscillator: max relative energy error {err:.2e}");
    assert!(err < 1e-7, "{err:e}");
}

// ---------------------------------------------------------------------------------
// 5. Forced damped linear oscillator: steady-state amplitude = |FRF|
// ---------------------------------------------------------------------------------

#[test]
fn forced_damped_oscillator_matches_frf() {
    let omega = 2.0 * PI; // natural frequency, rad/s
    let zeta = 0.1;
    for ratio in [0.5, 1.0, 1.5] {
        let big_omega = ratio * omega; // forcing frequency, rad/s
        let mut forced = sys(2, move |t, y, d| {
            d[0] = y[1];
            d[1] = (big_omega * t).cos() - 2.0 * zeta * omega * y[1] - omega * omega * y[0];
        });
        // |H(iΩ)| = 1 / |ω² − Ω² + 2iζωΩ|
        let re = omega * omega - big_omega * big_omega;
        let im = 2.0 * zeta * omega * big_omega;
        let amplitude = 1.0 / re.hypot(im);

        // The transient decays like exp(-ζωt); exp(-0.1·2π·45) ≈ 5e-13.
        let (t_settle, t_end) = (45.0, 50.0);
        let mut solver = Dop853::new(2, tol(1e-12, 1e-12));
        let mut y = [0.0, 0.0];
        let mut max_rel: f64 = 0.0;
        let mut samples = 0;
        let mut out = [0.0; 2];
        solver
            .integrate(&mut forced, 0.0, &mut y, t_end, |step| {
                if step.t() >= t_settle {
                    for j in 0..4 {
                        let t = step.t_old() + 0.25 * j as f64 * step.h();
                        step.eval(t, &mut out);
                        // For q = A cos(Ωt + φ): q² + (q'/Ω)² = A².
                        let a = out[0].hypot(out[1] / big_omega);
                        max_rel = max_rel.max((a - amplitude).abs() / amplitude);
                        samples += 1;
                    }
                }
                Control::Continue
            })
            .unwrap();
        println!(
            "Ω/ω = {ratio}: |H| = {amplitude:.12e}, max relative amplitude error {max_rel:.2e} ({samples} samples)"
        );
        assert!(samples > 20);
        assert!(max_rel < 1e-7, "Ω/ω = {ratio}: {max_rel:e}");
    }
}

// ---------------------------------------------------------------------------------
// 6. Hairer's test problems and published Fortran results
// ---------------------------------------------------------------------------------

const ARENSTORF_PERIOD: f64 = 17.0652165601579625588917206249;
const ARENSTORF_Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.00158510637908252240537862224];

/// Restricted three-body problem (Hairer I, §II.0, driver of DOPRI5), as in `FAREN`.
fn arenstorf() -> FnSys<impl FnMut(f64, &[f64], &mut [f64])> {
    let amu = 0.012277471;
    let amup = 1.0 - amu;
    sys(4, move |_, y, f| {
        f[0] = y[2];
        f[1] = y[3];
        let r1 = (y[0] + amu).powi(2) + y[1] * y[1];
        let r1 = r1 * r1.sqrt();
        let r2 = (y[0] - amup).powi(2) + y[1] * y[1];
        let r2 = r2 * r2.sqrt();
        f[2] = y[0] + 2.0 * y[3] - amup * (y[0] + amu) / r1 - amu * (y[0] - amup) / r2;
        f[3] = y[1] - 2.0 * y[2] - amup * y[1] / r1 - amu * y[1] / r2;
    })
}

fn arenstorf_return_error(tolerance: f64) -> (f64, Stats) {
    let mut solver = Dop853::new(4, tol(tolerance, tolerance));
    let mut y = ARENSTORF_Y0;
    let stats = solver
        .integrate(
            &mut arenstorf(),
            0.0,
            &mut y,
            ARENSTORF_PERIOD,
            continue_always,
        )
        .unwrap();
    let err = y
        .iter()
        .zip(&ARENSTORF_Y0)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    (err, stats)
}

#[test]
fn arenstorf_orbit_closes_after_one_period() {
    let (err7, s7) = arenstorf_return_error(1e-7);
    let (err12, s12) = arenstorf_return_error(1e-12);
    println!("Arenstorf tol 1e-7: return error {err7:.3e}, {s7:?}");
    println!("Arenstorf tol 1e-12: return error {err12:.3e}, {s12:?}");
    assert!(err7 < 1e-3, "{err7:e}");
    assert!(err12 < 1e-8, "{err12:e}");
    assert!(err12 < 1e-3 * err7);
    assert_eq!(s7.n_rhs, 2 + 12 * s7.n_accepted + 11 * s7.n_rejected);
}

/// Van der Pol oscillator as in Hairer's `DR_DOP853` (`FVPOL`).
fn van_der_pol(eps: f64) -> FnSys<impl FnMut(f64, &[f64], &mut [f64])> {
    sys(2, move |_, y, f| {
        f[0] = y[1];
        f[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / eps;
    })
}

/// Hairer's Fortran DOP853 on Van der Pol (ε = 1e-3, y0 = (2, 0), x ∈ [0, 2],
/// RTOL = ATOL = 1e-9, initial step 1e-6, dense output every 0.1), logged by the
/// russell project (cpmech/russell, russell_ode/data/logs/fortran_dop853_van_der_pol.txt
/// and russell_ode/data/fortran_dop853_van_der_pol_debug.txt). Entries: accepted step
/// number whose interval contains x, x, y1(x), y2(x).
const VDP_FORTRAN_DENSE: [(usize, f64, f64, f64); 19] = [
    (75, 0.1, 1.931611417501184E+00, -7.070951240604973E-01),
    (128, 0.2, 1.858493744364602E+00, -7.571048730691862E-01),
    (177, 0.3, 1.779738552663070E+00, -8.207783428730331E-01),
    (243, 0.4, 1.693630125574239E+00, -9.059325720860119E-01),
    (316, 0.5, 1.597323684590663E+00, -1.028599021502069E+00),
    (389, 0.6, 1.485399833444327E+00, -1.229027713191856E+00),
    (462, 0.7, 1.344513388516560E+00, -1.655964097245392E+00),
    (525, 0.8, 1.102733648413240E+00, -4.482889108091831E+00),
    (631, 0.9, -1.959570969570627E+00, 6.898639929483857E-01),
    (687, 1.0, -1.888370653007531E+00, 7.357375003150176E-01),
    (738, 1.1, -1.812037940682048E+00, 7.932568811217787E-01),
    (795, 1.2, -1.729133704161278E+00, 8.685148673473582E-01),
    (867, 1.3, -1.637364675331517E+00, 9.733118754352394E-01),
    (940, 1.4, -1.532633806061223E+00, 1.134615914816403E+00),
    (1014, 1.5, -1.406045188743373E+00, 1.434684142405845E+00),
    (1085, 1.6, -1.227570508060995E+00, 2.379082947865465E+00),
    (1186, 1.7, 1.986867061114394E+00, -6.739232474182355E-01),
    (1246, 1.8, 1.917429871210668E+00, -7.162099941399320E-01),
    (1298, 1.9, 1.843292936171062E+00, -7.685214701753735E-01),
];

/// `h_new` printed by the Fortran code after its first accepted steps (debug log).
const VDP_FORTRAN_H_NEW: [f64; 12] = [
    6.000000000000000E-06,
    3.600000000000000E-05,
    1.554078651667184E-04,
    1.580484935344099E-04,
    1.695112415520074E-04,
    1.808742148078212E-04,
    1.932733343647355E-04,
    2.070068510276801E-04,
    2.224667781797944E-04,
    2.401011185133543E-04,
    2.604616922299318E-04,
    2.842557518182512E-04,
];

fn vdp_options() -> Dop853Options {
    Dop853Options {
        h_initial: Some(1e-6),
        ..tol(1e-9, 1e-9)
    }
}

fn rel_close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

#[test]
fn van_der_pol_reproduces_hairer_fortran_run_with_dense_output() {
    let mut solver = Dop853::new(2, vdp_options());
    let mut y = [2.0, 0.0];
    let mut accepted = 0;
    let mut next = 0;
    let mut out = [0.0; 2];
    let mut h_steps = Vec::new();
    let stats = solver
        .integrate(&mut van_der_pol(1e-3), 0.0, &mut y, 2.0, |step| {
            accepted += 1;
            // Like IOUT = 2 in the Fortran driver: dense output prepared on every step.
            let _ = step.eval_component(0, step.t_old() + 0.5 * step.h());
            if h_steps.len() <= VDP_FORTRAN_H_NEW.len() {
                h_steps.push(step.h());
            }
            while next < VDP_FORTRAN_DENSE.len() && VDP_FORTRAN_DENSE[next].1 <= step.t() {
                let (n_ref, x, y1, y2) = VDP_FORTRAN_DENSE[next];
                step.eval(x, &mut out);
                assert_eq!(accepted, n_ref, "step containing x = {x}");
                assert!(rel_close(out[0], y1, 1e-13), "y1({x}) = {} vs {y1}", out[0]);
                assert!(rel_close(out[1], y2, 1e-13), "y2({x}) = {} vs {y2}", out[1]);
                next += 1;
            }
            Control::Continue
        })
        .unwrap();
    println!("Van der Pol with dense output: {stats:?}, y = {y:?}");
    assert_eq!(next, VDP_FORTRAN_DENSE.len());
    // Fortran: NFCN = 21553 (counts 2 at the start although HINIT is skipped),
    // NSTEP = 1469, NACCPT = 1348, NREJCT = 121.
    assert_eq!(stats.n_rhs, 21553 - 1);
    assert_eq!(stats.n_steps, 1469);
    assert_eq!(stats.n_accepted, 1348);
    assert_eq!(stats.n_rejected, 121);
    assert!(rel_close(y[0], 1.763234540172087E+00, 1e-13), "{}", y[0]);
    assert!(rel_close(y[1], -8.356886819301910E-01, 1e-13), "{}", y[1]);
    // Step sizes of the first accepted steps: h_1 = 1e-6, then the Fortran h_new.
    assert_eq!(h_steps[0], 1e-6);
    for (k, (&h, &h_ref)) in h_steps[1..].iter().zip(&VDP_FORTRAN_H_NEW).enumerate() {
        assert!(
            rel_close(h, h_ref, 1e-13),
            "step {}: h = {h:e} vs {h_ref:e}",
            k + 2
        );
    }
    // Tolerances leave room for platform differences in `pow`; on x86-64/glibc the
    // end state and step sizes agree with all 16 printed digits.
    // The last step was shortened to hit x = 2; the Fortran debug log shows the
    // unshortened proposal 1.524884222252383E-03 before it (and 8.656983588595286E-04
    // after the short step), so last_h is the former.
    assert!(
        rel_close(stats.last_h, 1.524884222252383E-03, 1e-13),
        "{}",
        stats.last_h
    );
}

#[test]
fn van_der_pol_reproduces_hairer_fortran_run_without_dense_output() {
    // Fortran debug run without dense output: NFCN = 17509, same steps and result.
    let mut solver = Dop853::new(2, vdp_options());
    let mut y = [2.0, 0.0];
    let stats = solver
        .integrate(&mut van_der_pol(1e-3), 0.0, &mut y, 2.0, continue_always)
        .unwrap();
    assert_eq!(stats.n_rhs, 17509 - 1);
    assert_eq!(stats.n_steps, 1469);
    assert_eq!(stats.n_accepted, 1348);
    assert_eq!(stats.n_rejected, 121);
    assert!(rel_close(y[0], 1.763234540172087E+00, 1e-13));
}

#[test]
fn van_der_pol_loose_tolerance_reproduces_hairer_fortran_run() {
    // Second Fortran run from the same source (russell_ode/tests/test_dopri8_van_der_pol_debug.rs
    // and russell_ode/data/logs/fortran_dop853_van_der_pol_debug.txt): ε = 3e-3,
    // RTOL = ATOL = 1e-3, initial step 1e-4, x ∈ [0, 2], no dense output.
    // NFCN = 2802, NSTEP = 235, NACCPT = 215, NREJCT = 20.
    let opts = Dop853Options {
        h_initial: Some(1e-4),
        ..tol(1e-3, 1e-3)
    };
    let mut solver = Dop853::new(2, opts);
    let mut y = [2.0, 0.0];
    let stats = solver
        .integrate(&mut van_der_pol(3e-3), 0.0, &mut y, 2.0, continue_always)
        .unwrap();
    println!("Van der Pol, loose tolerance: {stats:?}, y = {y:?}");
    assert_eq!(stats.n_rhs, 2802 - 1);
    assert_eq!(stats.n_steps, 235);
    assert_eq!(stats.n_accepted, 215);
    assert_eq!(stats.n_rejected, 20);
    assert!(rel_close(y[0], 1.819907445729370E+00, 1e-12), "{}", y[0]);
    assert!(rel_close(y[1], -7.866363461162956E-01, 1e-12), "{}", y[1]);
    // Proposal before the shortened last step (step 234 of the log); the Fortran code
    // returns 6.908420682852039E-03, the proposal after the short step.
    assert!(
        rel_close(stats.last_h, 8.292214821660902E-03, 1e-12),
        "{}",
        stats.last_h
    );
}

#[test]
fn initial_step_heuristic_follows_hinit() {
    // y' = -y, y0 = 1, rtol = atol = 1e-6: sk = 2e-6, first guess h0 = 0.01, Euler step
    // gives ‖y''‖ = ‖f‖ = 1/sk, hence h = min(100 h0, (0.01 sk)^(1/8)).
    let mut decay = sys(1, |_, y, d| d[0] = -y[0]);
    let mut solver = Dop853::new(1, tol(1e-6, 1e-6));
    let mut y = [1.0];
    let mut first_h = None;
    let stats = solver
        .integrate(&mut decay, 0.0, &mut y, 5.0, |step| {
            first_h.get_or_insert(step.h());
            Control::Continue
        })
        .unwrap();
    let expected = (0.01f64 * 2e-6).powf(1.0 / 8.0);
    assert_eq!(
        stats.n_rhs,
        2 + 12 * stats.n_accepted + 11 * stats.n_rejected
    );
    assert_eq!(stats.n_rejected, 0);
    assert!(
        rel_close(first_h.unwrap(), expected, 1e-14),
        "{first_h:?} vs {expected}"
    );
    assert!((y[0] - (-5.0f64).exp()).abs() < 1e-6);
}

// ---------------------------------------------------------------------------------
// 7. Error paths and option handling
// ---------------------------------------------------------------------------------

#[test]
fn nan_in_rhs_is_reported() {
    let mut bad = sys(1, |t, y, d| d[0] = if t > 0.5 { f64::NAN } else { -y[0] });
    let mut solver = Dop853::new(1, Dop853Options::default());
    let mut y = [1.0];
    match solver.integrate(&mut bad, 0.0, &mut y, 2.0, continue_always) {
        Err(IntegrateError::NonFinite { t }) => {
            assert!(t <= 0.5 && t > 0.0, "t = {t}");
            // y holds the last accepted state.
            assert!((y[0] - (-t).exp()).abs() < 1e-7);
        }
        other => panic!("expected NonFinite, got {other:?}"),
    }

    let mut nan_at_start = sys(1, |_, _, d| d[0] = f64::NAN);
    let mut y = [1.0];
    let err = solver
        .integrate(&mut nan_at_start, 0.0, &mut y, 1.0, continue_always)
        .unwrap_err();
    assert_eq!(err, IntegrateError::NonFinite { t: 0.0 });

    let mut y = [f64::INFINITY];
    let err = solver
        .integrate(&mut cos_decay(), 1.0, &mut y, 2.0, continue_always)
        .unwrap_err();
    assert_eq!(err, IntegrateError::NonFinite { t: 1.0 });
}

#[test]
fn blow_up_is_reported_not_looped() {
    // y' = y², y(0) = 1 has the solution 1/(1 - t), singular at t = 1.
    let mut calls = 0usize;
    let mut blow_up = sys(1, |_, y, d| {
        calls += 1;
        d[0] = y[0] * y[0];
    });
    let mut solver = Dop853::new(1, Dop853Options::default());
    let mut y = [1.0];
    let result = solver.integrate(&mut blow_up, 0.0, &mut y, 2.0, continue_always);
    println!("blow-up: {result:?}, y = {y:?}, rhs calls = {calls}");
    match result {
        Err(IntegrateError::StepSizeUnderflow { t, .. }) | Err(IntegrateError::NonFinite { t }) => {
            // The numerical singularity may lie slightly beyond t = 1.
            assert!(t > 0.99 && t < 1.0 + 1e-6, "t = {t}");
        }
        other => panic!("expected StepSizeUnderflow or NonFinite, got {other:?}"),
    }
    assert!(calls < 100_000, "{calls} rhs calls");
}

#[test]
fn too_many_steps_is_reported() {
    let opts = Dop853Options {
        max_steps: 10,
        ..tol(1e-10, 1e-10)
    };
    let mut solver = Dop853::new(2, opts);
    let mut y = [1.0, 0.0];
    let err = solver
        .integrate(&mut oscillator(), 0.0, &mut y, 1000.0, continue_always)
        .unwrap_err();
    match err {
        IntegrateError::TooManySteps { t, steps } => {
            assert_eq!(steps, 10);
            assert!(t > 0.0 && t < 1000.0);
            let msg = err.to_string();
            assert!(msg.contains("(10)"), "{msg}");
        }
        other => panic!("expected TooManySteps, got {other:?}"),
    }
}

#[test]
fn invalid_options_and_arguments_are_rejected() {
    let cases = [
        Dop853Options {
            rtol: -1e-6,
            ..Default::default()
        },
        Dop853Options {
            atol: 0.0,
            ..Default::default()
        },
        Dop853Options {
            safety: 1.0,
            ..Default::default()
        },
        Dop853Options {
            fac_min: 1.5,
            ..Default::default()
        },
        Dop853Options {
            fac_max: 0.5,
            ..Default::default()
        },
        Dop853Options {
            beta: 0.3,
            ..Default::default()
        },
        Dop853Options {
            max_steps: 0,
            ..Default::default()
        },
        Dop853Options {
            h_initial: Some(0.0),
            ..Default::default()
        },
        Dop853Options {
            h_max: Some(f64::NAN),
            ..Default::default()
        },
        Dop853Options {
            fixed_step: Some(f64::INFINITY),
            ..Default::default()
        },
    ];
    for opts in cases {
        let mut solver = Dop853::new(1, opts);
        let mut y = [1.0];
        let err = solver
            .integrate(&mut cos_decay(), 0.0, &mut y, 1.0, continue_always)
            .unwrap_err();
        assert!(
            matches!(err, IntegrateError::InvalidOptions { .. }),
            "{opts:?}: {err:?}"
        );
        assert_eq!(y, [1.0], "state must be untouched");
    }
    let msg = Dop853Options {
        rtol: -1e-6,
        ..Default::default()
    }
    .validate()
    .unwrap_err()
    .to_string();
    assert!(msg.contains("-0.000001"), "{msg}");

    // Dimension mismatches and non-finite times.
    let mut solver = Dop853::new(2, Dop853Options::default());
    let mut y1 = [1.0];
    let mut y2 = [1.0, 0.0];
    let e = solver.integrate(&mut cos_decay(), 0.0, &mut y2, 1.0, continue_always);
    assert!(matches!(e, Err(IntegrateError::InvalidOptions { .. })));
    let e = solver.integrate(&mut oscillator(), 0.0, &mut y1, 1.0, continue_always);
    assert!(matches!(e, Err(IntegrateError::InvalidOptions { .. })));
    let e = solver.integrate(&mut oscillator(), 0.0, &mut y2, f64::NAN, continue_always);
    assert!(matches!(e, Err(IntegrateError::InvalidOptions { .. })));

    // Empty interval: nothing happens.
    let stats = solver
        .integrate(&mut oscillator(), 1.0, &mut y2, 1.0, continue_always)
        .unwrap();
    assert_eq!(stats, Stats::default());
    assert_eq!(y2, [1.0, 0.0]);
}

#[test]
fn error_messages_contain_numbers() {
    let e = IntegrateError::StepSizeUnderflow { t: 0.5, h: 1e-17 };
    assert_eq!(
        e.to_string(),
        "step size underflow at t = 5e-1: h = 1e-17 is negligible relative to t"
    );
    let e = IntegrateError::NonFinite { t: 2.5 };
    assert!(e.to_string().contains("t = 2.5e0"));
}

// ---------------------------------------------------------------------------------
// 8. Observer stop, backward integration, restart
// ---------------------------------------------------------------------------------

#[test]
fn observer_stop_ends_integration() {
    let mut solver = Dop853::new(2, tol(1e-10, 1e-10));
    let mut y = [1.0, 0.0];
    let mut calls = 0;
    let mut stop_state = None;
    let stats = solver
        .integrate(&mut oscillator(), 0.0, &mut y, 10.0, |step| {
            calls += 1;
            if step.t() >= 1.0 {
                stop_state = Some((step.t(), [step.y()[0], step.y()[1]]));
                Control::Stop
            } else {
                Control::Continue
            }
        })
        .unwrap();
    let (t_stop, y_stop) = stop_state.unwrap();
    assert_eq!(stats.stopped_at, Some(t_stop));
    assert!((1.0..10.0).contains(&t_stop));
    assert_eq!(stats.n_accepted, calls);
    assert_eq!(y, y_stop);
    assert!((y[0] - t_stop.cos()).abs() < 1e-9);
    assert!(stats.last_h > 0.0);
    assert_eq!(solver.last_step_size(), stats.last_h);
}

#[test]
fn backward_integration() {
    let mut solver = Dop853::new(2, tol(1e-11, 1e-11));
    let mut y = [1.0, 0.0];
    let mut prev_t = 0.0;
    let stats = solver
        .integrate(&mut oscillator(), 0.0, &mut y, -10.0, |step| {
            assert!(step.t() < step.t_old() && step.h() < 0.0);
            assert_eq!(step.t_old(), prev_t);
            prev_t = step.t();
            let tm = step.t_old() + 0.5 * step.h();
            assert!((step.eval_component(0, tm) - tm.cos()).abs() < 1e-9);
            Control::Continue
        })
        .unwrap();
    assert_eq!(prev_t, -10.0);
    assert!(stats.stopped_at.is_none());
    assert!((y[0] - (-10.0f64).cos()).abs() < 1e-9, "{}", y[0]);
    assert!((y[1] + (-10.0f64).sin()).abs() < 1e-9, "{}", y[1]);

    // And forward again to the start.
    solver
        .integrate(&mut oscillator(), -10.0, &mut y, 0.0, continue_always)
        .unwrap();
    assert!((y[0] - 1.0).abs() < 1e-9 && y[1].abs() < 1e-9, "{y:?}");
}

#[test]
fn restart_with_last_step_size() {
    // Integrate 0..20 in 20 segments, once with the HINIT heuristic per segment and once
    // reusing the proposed step size; both must agree with one long run.
    let mut long = Dop853::new(2, tol(1e-10, 1e-10));
    let mut y_long = [1.0, 0.0];
    long.integrate(&mut oscillator(), 0.0, &mut y_long, 20.0, continue_always)
        .unwrap();

    let mut totals = [0usize; 2];
    for (mode, total) in totals.iter_mut().enumerate() {
        let mut solver = Dop853::new(2, tol(1e-10, 1e-10));
        let mut y = [1.0, 0.0];
        for seg in 0..20 {
            let stats = solver
                .integrate(
                    &mut oscillator(),
                    seg as f64,
                    &mut y,
                    seg as f64 + 1.0,
                    continue_always,
                )
                .unwrap();
            *total += stats.n_rhs;
            if mode == 1 {
                assert!(stats.last_h > 0.0);
                solver.options_mut().h_initial = Some(stats.last_h);
            }
        }
        assert!((y[0] - y_long[0]).abs() < 1e-8 && (y[1] - y_long[1]).abs() < 1e-8);
    }
    println!(
        "restart: rhs calls with HINIT per segment {}, reusing last_h {}",
        totals[0], totals[1]
    );
    assert!(totals[1] < totals[0], "{totals:?}");
}

#[test]
fn boxed_and_borrowed_systems() {
    let mut boxed: Box<dyn OdeSystem> = Box::new(oscillator());
    let mut solver = Dop853::new(2, tol(1e-10, 1e-10));
    let mut y = [1.0, 0.0];
    solver
        .integrate(&mut boxed, 0.0, &mut y, 1.0, continue_always)
        .unwrap();
    let mut osc = oscillator();
    let mut y2 = [1.0, 0.0];
    solver
        .integrate(&mut &mut osc, 0.0, &mut y2, 1.0, continue_always)
        .unwrap();
    assert_eq!(y, y2);
}
