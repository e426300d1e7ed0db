#!/usr/bin/env python3
"""Dumps what the Python bindings return for a fixed set of calls, as canonical JSON, so that
two builds can be compared byte for byte (`diff`): every result's columns and `.meta`, and the
message of every error case. Wall times are blanked.

    python scripts/compare_python.py OUT.json
"""
import json
import math
import sys

import numpy as np
import rotordyn


def plain(v):
    if isinstance(v, dict):
        return {str(k): plain(x) for k, x in sorted(v.items()) if "wall" not in str(k)}
    if isinstance(v, (list, tuple)):
        return [plain(x) for x in v]
    if isinstance(v, np.ndarray):
        return [plain(x) for x in v.tolist()]
    if isinstance(v, float):
        return repr(v) if not math.isfinite(v) else v.hex()
    if isinstance(v, (np.floating,)):
        return float(v).hex()
    return v


def result(r):
    out = {k: plain(r[k]) for k in r if k != "meta"} if hasattr(r, "keys") else plain(r)
    meta = getattr(r, "meta", None)
    return {"columns": out, "meta": plain(meta)}


def main(path):
    s = rotordyn.System()
    periodic = rotordyn.System(overrides={"excitation.unbalance_eccentricity_m": 0})
    calls = {
        "check": lambda: s.check(),
        "modes": lambda: s.modes(),
        "sweep": lambda: s.sweep(omega_from=0.5, omega_to=2.5, points=6, threads=2),
        "resonances": lambda: s.resonances(omega_from=0.4, omega_to=1.2, points=20, threads=2),
        "frc_hbm": lambda: periodic.frc(omega_from=1.5, omega_to=2.5, harmonics=5),
        "frc_qp": lambda: s.frc(method="qp", omega_from=0.4, omega_to=0.7),
        "orbit": lambda: s.orbit(0.5, samples=1024),
    }
    errors = {
        "points0": lambda: s.sweep(points=0),
        "bars_and_grid": lambda: s.sweep(omega_bars=[1.0], points=3),
        "harmonics0": lambda: periodic.frc(harmonics=0),
        "harmonics_neg": lambda: periodic.frc(harmonics=-1),
        "from_to": lambda: periodic.frc(omega_from=2.0, omega_to=1.0),
        "method": lambda: s.frc(method="x"),
        "joint_hbm": lambda: s.frc(omega_from=0.5, omega_to=0.6),
        "qp_lock": lambda: s.frc(method="qp", lock_ratio="2"),
        "orbit_samples": lambda: s.orbit(0.5, samples=10),
        "direction": lambda: s.sweep(points=2, direction="sideways"),
        "threads": lambda: s.sweep(points=2, threads=0),
    }
    out = {}
    for name, call in calls.items():
        r = call()
        out[name] = result(r) if hasattr(r, "meta") else plain(r)
    for name, call in errors.items():
        try:
            call()
            out["error:" + name] = "no error"
        except Exception as e:  # the type and the message are what is compared
            out["error:" + name] = f"{type(e).__name__}: {e}"
    with open(path, "w") as f:
        json.dump(out, f, indent=1, sort_keys=True)


if __name__ == "__main__":
    main(sys.argv[1])
