#!/usr/bin/env python3
"""Speed at equal accuracy: rotordyn's steady point against scipy integrating 20 time constants.

The steady-state issue's benchmark. At each ω̄ of the support-vibration case below it runs

* scipy: `solve_ivp(method='DOP853')` on the independent model of `rotor_model.py`, from rest,
  for `--decay-times` (20) time constants of the slowest mode of the linearisation (the
  eigenvalues of the state matrix built from `rotordyn check`'s M, G1, C and stiffness), then
  the p2p over 8 periods of ω sampled densely on the dense output: the reference;
* rotordyn: `rotordyn sweep --start rest --omega-bars … --threads 1` (each point from rest,
  solved by shooting where the excitation is periodic), its per-point wall time from
  `sweep.json`;

and prints per point both p2p values of y_B, their largest relative difference over the five
coordinates (relative to max(p2p, 5 % of the largest), as rotordyn's steady test), rotordyn's
own error estimate, both wall times and their ratio, then the median ratio.

    python3 bench/python/long_run.py [--omega-bar 0.6 0.8 1.2 1.8 2.3 2.5] [--damping 200]

Needs numpy and scipy (pip install numpy scipy) and a release build (cargo build --release).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from rotor_model import RotorModel, load_params  # noqa: E402

COLS = ["p2p_xA", "p2p_yA", "p2p_xB", "p2p_yB", "p2p_zA"]


def case(damping: float) -> list[str]:
    """The steady-state issue's case: support vibration only, point bearings, given Kn."""
    return [
        "preload.force_n=200", "bearing.tilt=false", "bearing.kn_n_per_m1_5=12668488220.378922",
        f"damping.coefficient_n_s_m={damping}", "excitation.unbalance_eccentricity_m=0",
        "excitation.support_acceleration_m_s2=[0,20,0,20,10]", "excitation.spin_bar=0.4",
    ]


def slowest_decay(js: dict) -> float:
    m = np.array(js["mass_matrix_kg"])
    k = np.array(js["stiffness_n_per_m"])
    d = js["spin_rad_s"] * np.array(js["gyroscopic_matrix_kg"]) + js["damping_n_s_m"] * np.eye(5)
    mi = np.linalg.inv(m)
    a = np.block([[np.zeros((5, 5)), np.eye(5)], [-mi @ k, -mi @ d]])
    return float(min(-np.linalg.eigvals(a).real))


def reference(model: RotorModel, omega_bar: float, sigma: float, decay_times: float,
              rtol: float) -> tuple[np.ndarray, float]:
    p = model.p
    omega = omega_bar * p.omega1
    model.omega = omega
    t_settle = decay_times / sigma
    w0 = time.perf_counter()
    res = solve_ivp(model.rhs, (0.0, t_settle), np.zeros(10), method="DOP853", rtol=rtol,
                    atol=1e-16)
    wall = time.perf_counter() - w0
    if not res.success:
        raise RuntimeError(res.message)
    t_rec = 8 * 2 * math.pi / omega
    rec = solve_ivp(model.rhs, (t_settle, t_settle + t_rec), res.y[:, -1], method="DOP853",
                    rtol=rtol, atol=1e-16, dense_output=True)
    ts = np.linspace(t_settle, t_settle + t_rec, 16001)
    ys = rec.sol(ts)[:5]
    return (ys.max(axis=1) - ys.min(axis=1)) / p.z0, wall


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--omega-bar", type=float, nargs="+", default=[0.6, 0.8, 1.2, 1.8, 2.3, 2.5])
    ap.add_argument("--damping", type=float, default=200.0)
    ap.add_argument("--decay-times", type=float, default=20.0)
    ap.add_argument("--rtol", type=float, default=1e-8, help="scipy's tolerance (rotordyn's default)")
    ap.add_argument("--rotordyn", default=os.path.join(HERE, "..", "..", "target", "release", "rotordyn"))
    args = ap.parse_args()
    sets = case(args.damping)

    with tempfile.TemporaryDirectory() as out:
        cmd = [args.rotordyn, "sweep", "--omega-bars", ",".join(str(w) for w in args.omega_bar),
               "--start", "rest", "--direction", "up", "--threads", "1", "--quiet", "--out", out]
        for s in sets:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "sweep.csv")) as f:
            rust = {round(float(r["omega_bar"]), 10): r for r in csv.DictReader(f)}
        with open(os.path.join(out, "sweep.json")) as f:
            meta = json.load(f)
        rust_wall = {round(p["omega_bar"], 10): p["wall_s"] for p in meta["point_wall_s"]}

    params, js = load_params(sets, args.rotordyn)
    model = RotorModel(params)
    sigma = slowest_decay(js)
    print(f"slowest decay rate σ = {sigma:.3f} 1/s: scipy integrates {args.decay_times:g}/σ = "
          f"{args.decay_times / sigma:.3f} s from rest at rtol {args.rtol:g}")
    print(f"{'omega_bar':>9} {'method':>9} {'y_B rust':>10} {'y_B scipy':>10} {'max dev':>9} "
          f"{'estimate':>9} {'rust s':>8} {'scipy s':>8} {'ratio':>7}")
    ratios, devs = [], []
    for wb in sorted(args.omega_bar):
        key = min(rust, key=lambda k: abs(k - wb))
        r = rust[key]
        ref, wall = reference(model, wb, sigma, args.decay_times, args.rtol)
        got = np.array([float(r[c]) for c in COLS])
        floor = 0.05 * ref.max()
        dev = float(np.max(np.abs(got - ref) / np.maximum(ref, floor)))
        rw = rust_wall[key]
        ratios.append(wall / rw)
        devs.append(dev)
        print(f"{wb:9.4f} {r['method']:>9} {got[3]:10.6f} {ref[3]:10.6f} {dev:9.2e} "
              f"{float(r['error_estimate']):9.2e} {rw:8.4f} {wall:8.3f} {wall / rw:7.1f}")
    ratios.sort()
    n = len(ratios)
    med = ratios[n // 2] if n % 2 else 0.5 * (ratios[n // 2 - 1] + ratios[n // 2])
    print(f"median speed ratio (scipy / rotordyn, per point): {med:.1f}x; "
          f"largest deviation {max(devs):.2e}")


if __name__ == "__main__":
    main()
