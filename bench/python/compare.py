#!/usr/bin/env python3
"""Side-by-side benchmark: rotordyn (Rust) against the scipy implementation of the same model.

Runs the same per-point procedure (start at rest, near-common-period windows, mean/RMS steady
test, DOP853 at the same tolerances) in both, and prints per point the peak-to-peak values, their
largest relative difference where both are steady, and the wall time of each with their ratio.

    python3 bench/python/compare.py [--omega-bar 0.5 1.5 2.26 3.0 5.0] [--rotordyn PATH]

Needs numpy and scipy (pip install numpy scipy) and a release build of rotordyn
(cargo build --release).
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from rotor_model import RotorModel, load_params  # noqa: E402
from sweep_points import run_point  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--omega-bar", type=float, nargs="+", default=[0.3, 0.5, 1.5, 2.26, 3.0, 5.0])
    ap.add_argument("--rotordyn", default=os.path.join(HERE, "..", "..", "target", "release", "rotordyn"))
    ap.add_argument("--rtol", type=float, default=1e-8)
    ap.add_argument("--atol", type=float, default=1e-12)
    ap.add_argument("--tol", type=float, default=1e-3)
    args = ap.parse_args()

    with tempfile.TemporaryDirectory() as out:
        cmd = [args.rotordyn, "sweep", "--omega-bars", ",".join(str(w) for w in args.omega_bar),
               "--start", "rest", "--direction", "up", "--threads", "1", "--quiet", "--out", out,
               "--set", f"sweep.rtol={args.rtol}", "--set", f"sweep.atol={args.atol}",
               "--set", f"sweep.steady_tolerance={args.tol}"]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "sweep.csv")) as f:
            rust = {round(float(r["omega_bar"]), 10): r for r in csv.DictReader(f)}
        with open(os.path.join(out, "sweep.json")) as f:
            meta = json.load(f)
        rust_wall = {round(p["omega_bar"], 10): p["wall_s"] for p in meta["point_wall_s"]}

    params, _ = load_params([], args.rotordyn)
    model = RotorModel(params)
    cols = ["p2p_xA", "p2p_yA", "p2p_xB", "p2p_yB", "p2p_zA"]
    print(f"{'omega_bar':>9} {'steady rs/py':>12} {'max rel diff':>12} {'rust s':>8} {'python s':>9} {'ratio':>7}  p2p y_B rust / python (z0)")
    ratios, diffs = [], []
    for wb in sorted(args.omega_bar):
        key = min(rust, key=lambda k: abs(k - wb))
        r = rust[key]
        py = run_point(model, wb, args.rtol, args.atol, args.tol)
        rs = [float(r[c]) for c in cols]
        pv = py["p2p_over_z0"]
        both = r["steady"] == "true" and py["steady"]
        diff = max(abs(a - b) / max(abs(b), 1e-300) for a, b in zip(rs, pv))
        rw = rust_wall[key]
        ratio = py["wall_total_s"] / rw
        ratios.append(ratio)
        if both:
            diffs.append(diff)
        print(f"{wb:9.4f} {r['steady'][:1]}/{str(py['steady'])[:1]:>10} {diff:12.2e} {rw:8.4f} {py['wall_total_s']:9.3f} {ratio:7.1f}  {rs[3]:.5f} / {pv[3]:.5f}")
    ratios.sort()
    med = ratios[len(ratios) // 2] if len(ratios) % 2 else 0.5 * (ratios[len(ratios) // 2 - 1] + ratios[len(ratios) // 2])
    print(f"median speed ratio (python / rust, per point): {med:.1f}x")
    if diffs:
        print(f"largest relative p2p difference where both are steady: {max(diffs):.2e}")


if __name__ == "__main__":
    main()
