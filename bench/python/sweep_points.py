#!/usr/bin/env python3
"""Steady-state peak-to-peak response at given support frequencies (Python/scipy benchmark).

Benchmark / cross-check only (not part of the Rust tests). For each omega_bar the rotor starts
at rest at t = 0 and is integrated window after window with scipy's DOP853 until two
consecutive windows give the same mean and RMS of every coordinate (relative tolerance --tol,
as rotordyn's steady-state test), or --max-windows windows have been run; the peak-to-peak
values are taken over the last two windows. Windows are whole near-common periods of the two
excitations (rotordyn's rule).

Example:
    python3 sweep_points.py --omega-bar 0.5 0.9858 2.26 3.0 --json out.json
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import sys
import time

import numpy as np
import scipy
from scipy.integrate import solve_ivp

from rotor_model import RotorModel, load_params

NAMES = ["x1", "y1", "x2", "y2", "z"]


# --------------------------------------------------------------------------------------------
# Window length
# --------------------------------------------------------------------------------------------

def common_window(omega: float, Omega: float, min_len: float, max_len: float) -> float:
    """Whole near-common periods L = p*2pi/omega ~ q*2pi/Omega from the continued-fraction
    convergents p/q of r = omega/Omega, repeated to at least min_len; the first convergent
    whose window slips by at most 0.02 rad per unit of the Omega multiplicity is used, else the
    one with the least slip within max_len (same rule as rotordyn's steady::common_window)."""
    r = omega / Omega
    h0, h1, k0, k1 = 0.0, 1.0, 1.0, 0.0
    x = r
    best = None
    for _ in range(40):
        a = math.floor(x)
        h, k = a * h1 + h0, a * k1 + k0
        h0, h1, k0, k1 = h1, h, k1, k
        if h >= 1.0:
            length = h * 2 * math.pi / omega
            if length > max_len:
                break
            window = length * max(math.ceil(min_len / length), 1.0)
            if window <= max_len:
                slip = (window / length) * 2 * math.pi * abs(k * r - h) / r
                if slip <= 0.02:
                    return window
                if best is None or slip < best[0]:
                    best = (slip, window)
        frac = x - a
        if frac < 1e-12:
            break
        x = 1.0 / frac
    return max_len if best is None else best[1]


def window_length(omega: float, Omega: float, a: float) -> float:
    tw = 2 * math.pi / omega
    if not (a > 0 and Omega > 0):
        return 4 * tw
    slow = max(tw, 2 * math.pi / Omega)
    return common_window(omega, Omega, 4 * slow, 64 * slow)


# --------------------------------------------------------------------------------------------
# Peak-to-peak of a window from the dense output
# --------------------------------------------------------------------------------------------

def _sample_dense(res, n_sub: int):
    """Positions q(t) at n_sub equally spaced points in every step plus the window end.

    Evaluates the DOP853 dense-output polynomials of all steps at once (numpy broadcasting).
    Falls back to OdeSolution.__call__ if scipy's interpolant layout is not the expected one.
    """
    ts = res.t
    frac = np.arange(n_sub) / n_sub
    interps = res.sol.interpolants
    try:
        F = np.stack([ip.F[:, :5] for ip in interps])          # nseg x 7 x 5
        y_old = np.stack([ip.y_old[:5] for ip in interps])     # nseg x 5
        t_old = np.array([ip.t_old for ip in interps])
        h = np.array([ip.h for ip in interps])
        x = frac[None, :, None]                                # 1 x n_sub x 1
        y = np.zeros((len(interps), n_sub, 5))
        for i in range(F.shape[1] - 1, -1, -1):                # same recurrence as scipy
            y += F[:, None, i, :]
            if (F.shape[1] - 1 - i) % 2 == 0:
                y *= x
            else:
                y *= 1 - x
        y += y_old[:, None, :]
        T = (t_old[:, None] + h[:, None] * frac[None, :]).ravel()
        Y = y.reshape(-1, 5)
    except AttributeError:
        T = (ts[:-1, None] + np.diff(ts)[:, None] * frac[None, :]).ravel()
        Y = res.sol(T)[:5].T
    T = np.append(T, ts[-1])
    Y = np.vstack([Y, res.y[:5, -1]])
    return T, Y


def _extreme(T, f, sign):
    """max(sign*f) over the window, refined by a parabola through each sampled local max."""
    g = sign * f
    best = g.max()                              # includes the two window ends
    gm, g0, gp = g[:-2], g[1:-1], g[2:]
    loc = np.nonzero((g0 >= gm) & (g0 >= gp))[0]
    if loc.size:
        tm, t0, tp = T[loc], T[loc + 1], T[loc + 2]
        fm, f0, fp = gm[loc], g0[loc], gp[loc]
        d1 = (f0 - fm) / (t0 - tm)
        d2 = (fp - f0) / (tp - t0)
        a = (d2 - d1) / (tp - tm)
        ok = a < 0
        if np.any(ok):
            tm, t0, tp, fm, d1, a = tm[ok], t0[ok], tp[ok], fm[ok], d1[ok], a[ok]
            ts = np.clip(0.5 * (tm + t0) - d1 / (2 * a), tm, tp)
            fv = fm + d1 * (ts - tm) + a * (ts - tm) * (ts - t0)
            best = max(best, fv.max())
    return sign * best


def window_stats(res, n_sub: int):
    """(max, min, mean, rms about the mean) of every coordinate over the window."""
    T, Y = _sample_dense(res, n_sub)
    hi = np.array([_extreme(T, Y[:, i], +1) for i in range(5)])
    lo = np.array([_extreme(T, Y[:, i], -1) for i in range(5)])
    dur = T[-1] - T[0]
    mean = np.trapezoid(Y, T, axis=0) / dur
    ms = np.trapezoid(Y * Y, T, axis=0) / dur
    rms = np.sqrt(np.maximum(ms - mean * mean, 0.0))
    return hi, lo, mean, rms


# --------------------------------------------------------------------------------------------
# One point
# --------------------------------------------------------------------------------------------

def run_point(model: RotorModel, omega_bar: float, rtol: float, atol: float, tol: float,
              max_windows: int = 60, n_sub: int = 8) -> dict:
    p = model.p
    omega = omega_bar * p.omega1
    model.omega = omega
    Tw = window_length(omega, p.Omega, p.a)
    y = np.zeros(10)
    prev = None
    steady = False
    nfev = 0
    nsteps = 0
    wall_int = 0.0
    w0 = time.perf_counter()
    k = 0
    changes = []                     # max_i |p2p_k,i - p2p_k-1,i| / max_i p2p_k,i per window
    for k in range(1, max_windows + 1):
        t0, t1 = (k - 1) * Tw, k * Tw
        c0 = time.perf_counter()
        res = solve_ivp(model.rhs, (t0, t1), y, method="DOP853", rtol=rtol, atol=atol,
                        dense_output=True)
        wall_int += time.perf_counter() - c0
        if not res.success:
            raise RuntimeError(f"solve_ivp failed at omega_bar={omega_bar}: {res.message}")
        nfev += res.nfev
        nsteps += len(res.t) - 1
        hi, lo, mean, rms = window_stats(res, n_sub)
        y = res.y[:, -1].copy()
        if prev is not None:
            # p2p over the last two windows together; steady when mean and RMS agree
            p2p = np.maximum(hi, prev[0]) - np.minimum(lo, prev[1])
            change = np.max(np.maximum(np.abs(rms - prev[3]), np.abs(mean - prev[2])))
            changes.append(float(change / np.max(rms)))
            if change <= tol * np.max(rms):
                prev = (hi, lo, mean, rms)
                steady = True
                break
        else:
            p2p = hi - lo
        prev = (hi, lo, mean, rms)
    wall_total = time.perf_counter() - w0
    return {
        "omega_bar": omega_bar,
        "omega_rad_s": omega,
        "window_s": Tw,
        "p2p_m": p2p.tolist(),
        "p2p_over_z0": (p2p / p.z0).tolist(),
        "steady": steady,
        "windows": k,
        "simulated_time_s": k * Tw,
        "wall_integration_s": wall_int,
        "wall_total_s": wall_total,
        "rhs_evaluations": int(nfev),
        "steps": int(nsteps),
        "relative_change_per_window": changes,
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--omega-bar", type=float, nargs="+", required=True,
                    help="support frequencies in units of omega1")
    ap.add_argument("--rtol", type=float, default=1e-8)
    ap.add_argument("--atol", type=float, default=1e-12)
    ap.add_argument("--tol", type=float, default=1e-3, help="steady-state tolerance")
    ap.add_argument("--max-windows", type=int, default=60)
    ap.add_argument("--n-sub", type=int, default=8,
                    help="dense-output samples per step for the peak search (default 8)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="passed to `rotordyn check --set` (repeatable)")
    ap.add_argument("--json", metavar="FILE", help="also write the results as JSON")
    args = ap.parse_args(argv)

    p, js = load_params(args.set)
    model = RotorModel(p)
    print(f"# rotor: Omega = {p.Omega:.6f} rad/s, omega1 = {p.omega1:.6f} rad/s, "
          f"z0 = {p.z0:.6e} m, a = {p.a:g} m, A = {p.A_sup.tolist()} m/s^2")
    print(f"# DOP853 rtol = {args.rtol:g}, atol = {args.atol:g}, steady tol = {args.tol:g}; "
          f"python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}")
    hdr = (f"{'omega_bar':>9} " + " ".join(f"{n + '/z0':>11}" for n in NAMES) +
           f" {'steady':>6} {'windows':>7} {'t_sim (s)':>10} {'wall (s)':>9} "
           f"{'wall_tot(s)':>11} {'rhs evals':>10}")
    print(hdr)
    results = []
    for wb in args.omega_bar:
        r = run_point(model, wb, args.rtol, args.atol, args.tol, args.max_windows, args.n_sub)
        results.append(r)
        print(f"{wb:9.4f} " + " ".join(f"{v:11.5e}" for v in r["p2p_over_z0"]) +
              f" {str(r['steady']):>6} {r['windows']:7d} {r['simulated_time_s']:10.5f} "
              f"{r['wall_integration_s']:9.3f} {r['wall_total_s']:11.3f} "
              f"{r['rhs_evaluations']:10d}", flush=True)

    if args.json:
        out = {
            "tool": "bench/python/sweep_points.py",
            "versions": {"python": platform.python_version(), "numpy": np.__version__,
                         "scipy": scipy.__version__},
            "settings": {"rtol": args.rtol, "atol": args.atol, "tol": args.tol,
                         "max_windows": args.max_windows, "n_sub": args.n_sub,
                         "set": args.set},
            "parameters": {"Omega_rad_s": p.Omega, "omega1_rad_s": p.omega1,
                           "z0_m": p.z0, "Kn": p.Kn, "A0_m": p.A0,
                           "alpha_f_deg": math.degrees(p.alpha_f), "NB": p.NB,
                           "l_m": p.l, "zeta_D_m": p.zeta_D, "m0_kg": p.m0, "Ri_m": p.Ri,
                           "a_m": p.a, "A_m_s2": p.A_sup.tolist(),
                           "phi0_deg": math.degrees(p.phi0), "tilt": p.tilt},
            "columns_p2p": NAMES,
            "points": results,
        }
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
