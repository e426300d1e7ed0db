"""Independent numpy model of the 5-DOF rotor on a preloaded pair of ball bearings.

Benchmark / cross-check only: an independent re-implementation, written from the model
equations, to compare against the Rust tool `rotordyn`. It is not part of the Rust tests.

Coordinates q = [x1, y1, x2, y2, z] (m).  Equation of motion

    M q'' + (Omega G1 + C I) q' + K(q) = Q(t)

All parameters are read from `rotordyn check --format json` (see `load_params`).

Two implementations of K(q) are provided:

* `restoring_force_reference` -- written literally from the equations: per-bearing local
  displacement u = T q + u0, per-ball force Q_j (Ar/A e_r + Aa/A e_a), mapped back with T^T.
* `RotorModel.restoring_force` -- the fast form used in the right-hand side.  Because
  e_r . du = d(dr) and e_a . du = d(da), T^T e_r and T^T e_a are the constant rows of two
  matrices Wr, Wa (one row per ball of both bearings), so
      dr = Wr q,   da = z0 + Wa q,   K(q) = Wr^T (Q Ar/A) + Wa^T (Q Aa/A) - K(0),
  i.e. two small mat-vecs and a handful of element-wise numpy operations over all balls.

Run `python3 rotor_model.py` for a self-check (K against central differences of the
potential U = sum 2/5 Kn delta^2.5, fast vs. reference K, and the linearised stiffness
at q = 0 against the one `rotordyn check` prints).
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from dataclasses import dataclass

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_BINARY = os.path.normpath(os.path.join(HERE, "..", "..", "target", "release", "rotordyn"))


# --------------------------------------------------------------------------------------------
# Parameters
# --------------------------------------------------------------------------------------------

def run_check(sets=(), binary=None) -> dict:
    """Run `rotordyn check --format json [--set k=v ...]` and return the parsed JSON."""
    binary = binary or os.environ.get("ROTORDYN_BIN", DEFAULT_BINARY)
    cmd = [binary, "check", "--format", "json", "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


@dataclass
class Params:
    M: np.ndarray          # 5x5 mass matrix (kg)
    G1: np.ndarray         # 5x5 gyroscopic matrix per unit spin (kg)
    C: float               # viscous damping coefficient (N s/m), D = Omega G1 + C I
    Omega: float           # spin (rad/s)
    omega1: float          # reference frequency (rad/s)
    z0: float              # axial approach under preload (m)
    Kn: float              # ball load-deflection constant (N/m^1.5)
    A0: float              # groove-centre distance (m)
    alpha_f: float         # free contact angle (rad)
    NB: int                # balls per bearing
    l: float               # shaft length = bearing span (m)
    zeta_D: float          # disk position (m)
    m0: float              # disk mass (kg)
    Ri: float              # inner groove-centre radius R1 + RK (m)
    a: float               # unbalance eccentricity (m)
    A_sup: np.ndarray      # support acceleration amplitudes (m/s^2), 5 numbers
    phi0: float            # cage phase of ball 0 (rad), fixed cage
    tilt: bool = True      # rings tilt with the shaft


def params_from_json(js: dict) -> Params:
    inp = js["inputs"]
    geo = js["geometry"]
    brg = inp["bearing"]
    cage = str(brg.get("cage", geo.get("cage", "fixed"))).lower()
    if cage != "fixed":
        raise ValueError(f"only the fixed cage is modelled here (config has cage = {cage!r})")
    if inp.get("gravity", {}).get("enabled", False):
        print("warning: gravity is enabled in the config but is not part of this model",
              file=sys.stderr)
    return Params(
        M=np.array(js["mass_matrix_kg"], dtype=float),
        G1=np.array(js["gyroscopic_matrix_kg"], dtype=float),
        C=float(js["damping_n_s_m"]),
        Omega=float(js["spin_rad_s"]),
        omega1=float(js["omega1_rad_s"]),
        z0=float(js["preload"]["axial_approach_m"]),
        Kn=float(geo["kn_n_per_m1_5"]),
        A0=float(geo["groove_centre_distance_a0_m"]),
        alpha_f=math.radians(float(geo["free_contact_angle_deg"])),
        NB=int(geo["ball_count"]),
        l=float(inp["rotor"]["shaft_length_m"]),
        zeta_D=float(inp["rotor"]["disk_position_m"]),
        m0=float(inp["rotor"]["disk_mass_kg"]),
        Ri=float(brg["inner_race_radius_m"]) + float(brg["groove_radius_m"]),
        a=float(inp["excitation"]["unbalance_eccentricity_m"]),
        A_sup=np.array(inp["excitation"]["support_acceleration_m_s2"], dtype=float),
        phi0=math.radians(float(brg.get("cage_phase_deg", 0.0))),
        tilt=bool(brg.get("tilt", True)),
    )


def load_params(sets=(), binary=None) -> tuple[Params, dict]:
    js = run_check(sets, binary)
    return params_from_json(js), js


# --------------------------------------------------------------------------------------------
# Kinematic maps q -> local bearing displacements
# --------------------------------------------------------------------------------------------

def bearing_maps(p: Params):
    """Jacobians T_A, T_B (5x5, du/dq) and offsets u0_A, u0_B with u = T q + u0."""
    il = 1.0 / p.l
    tf = 1.0 if p.tilt else 0.0
    # theta_x = (y1 - y2)/l, theta_y = (x2 - x1)/l
    thx = np.array([0.0, il, 0.0, -il, 0.0]) * tf
    thy = np.array([-il, 0.0, il, 0.0, 0.0]) * tf
    e = np.eye(5)
    TA = np.vstack([e[0], e[1], e[4], thx, thy])          # (x1, y1, z0 + z, thx, thy)
    TB = np.vstack([e[2], e[3], -e[4], -thx, -thy])       # (x2, y2, z0 - z, -thx, -thy)
    u0 = np.array([0.0, 0.0, p.z0, 0.0, 0.0])
    return TA, TB, u0, u0.copy()


def ball_angles(p: Params) -> np.ndarray:
    return p.phi0 + 2.0 * np.pi * np.arange(p.NB) / p.NB


def _approach(p: Params, dr, da, Ar, Aa, A):
    """A - A0 in the cancellation-free form."""
    ca, sa = math.cos(p.alpha_f), math.sin(p.alpha_f)
    return (2.0 * p.A0 * ca * dr + dr * dr + 2.0 * p.A0 * sa * da + da * da) / (A + p.A0)


def bearing_force_local(p: Params, u: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """Generalised restoring force of one bearing in its local coordinates (literal form)."""
    x, y, zl, tx, ty = u
    c, s = np.cos(phi), np.sin(phi)
    dr = x * c + y * s
    da = zl + p.Ri * (tx * s - ty * c)
    Ar = p.A0 * math.cos(p.alpha_f) + dr
    Aa = p.A0 * math.sin(p.alpha_f) + da
    A = np.hypot(Ar, Aa)
    delta = np.maximum(0.0, _approach(p, dr, da, Ar, Aa, A))
    Q = p.Kn * delta ** 1.5
    er = np.stack([c, s, 0 * c, 0 * c, 0 * c])                 # 5 x NB
    ea = np.stack([0 * c, 0 * c, 1 + 0 * c, p.Ri * s, -p.Ri * c])
    return er @ (Q * Ar / A) + ea @ (Q * Aa / A)


def restoring_force_reference(p: Params, q: np.ndarray, subtract_k0=True) -> np.ndarray:
    """K(q) = T_A^T F_uA + T_B^T F_uB - K(0), written literally from the equations."""
    TA, TB, uA0, uB0 = bearing_maps(p)
    phi = ball_angles(p)

    def raw(qq):
        return TA.T @ bearing_force_local(p, TA @ qq + uA0, phi) + \
            TB.T @ bearing_force_local(p, TB @ qq + uB0, phi)

    f = raw(np.asarray(q, dtype=float))
    if subtract_k0:
        f = f - raw(np.zeros(5))
    return f


def potential(p: Params, q: np.ndarray) -> float:
    """U(q) = sum over both bearings and all balls of 2/5 Kn delta^2.5."""
    TA, TB, uA0, uB0 = bearing_maps(p)
    phi = ball_angles(p)
    c, s = np.cos(phi), np.sin(phi)
    U = 0.0
    for T, u0 in ((TA, uA0), (TB, uB0)):
        x, y, zl, tx, ty = T @ q + u0
        dr = x * c + y * s
        da = zl + p.Ri * (tx * s - ty * c)
        Ar = p.A0 * math.cos(p.alpha_f) + dr
        Aa = p.A0 * math.sin(p.alpha_f) + da
        A = np.hypot(Ar, Aa)
        delta = np.maximum(0.0, _approach(p, dr, da, Ar, Aa, A))
        U += float(np.sum(0.4 * p.Kn * delta ** 2.5))
    return U


# --------------------------------------------------------------------------------------------
# Fast model used in the time integration
# --------------------------------------------------------------------------------------------

class RotorModel:
    """Right-hand side of the first-order system y = [q, q'] (vectorised over the balls)."""

    def __init__(self, p: Params):
        self.p = p
        TA, TB, _, _ = bearing_maps(p)
        phi = ball_angles(p)
        c, s = np.cos(phi), np.sin(phi)
        # rows of T^T e_r and T^T e_a for every ball of A then B  (2 NB x 5)
        Wr, Wa = [], []
        for T in (TA, TB):
            er = np.stack([c, s, 0 * c, 0 * c, 0 * c], axis=1)               # NB x 5 (local)
            ea = np.stack([0 * c, 0 * c, 1 + 0 * c, p.Ri * s, -p.Ri * c], axis=1)
            Wr.append(er @ T)
            Wa.append(ea @ T)
        self.Wr = np.vstack(Wr)
        self.Wa = np.vstack(Wa)
        self.W = np.vstack([self.Wr, self.Wa])       # (4 NB) x 5: d = W q -> [dr; da - z0]
        self.nb2 = 2 * p.NB
        self.Arc = p.A0 * math.cos(p.alpha_f)
        self.Aac = p.A0 * math.sin(p.alpha_f)
        self.c2 = 2.0 * self.Arc
        self.s2 = 2.0 * self.Aac
        self.k0 = np.zeros(5)
        self.k0 = self.restoring_force(np.zeros(5))  # K(0) (~0): subtract it from now on

        self.Minv = np.linalg.inv(p.M)
        self.D = p.Omega * p.G1 + p.C * np.eye(5)
        self.MinvD = self.Minv @ self.D
        self.MinvWT = self.Minv @ self.W.T           # 5 x (4 NB)
        self.Minvk0 = self.Minv @ self.k0
        sfrac = p.zeta_D / p.l
        F = p.m0 * p.a * p.Omega ** 2
        self.unb_c = self.Minv @ (F * np.array([1 - sfrac, 0.0, sfrac, 0.0, 0.0]))
        self.unb_s = self.Minv @ (F * np.array([0.0, 1 - sfrac, 0.0, sfrac, 0.0]))
        self.sup = p.A_sup.copy()                    # M^-1 (M A) = A
        self.omega = 0.0                             # support frequency, set per point
        self.nfev = 0

    # ---- K(q) ------------------------------------------------------------------------------
    def _ball_terms(self, q):
        """Per-ball coefficients g = [Q Ar/A; Q Aa/A] so that K_raw = W^T g."""
        d = self.W @ q
        dr = d[: self.nb2]
        da = d[self.nb2:] + self.p.z0
        Ar = self.Arc + dr
        Aa = self.Aac + da
        A = np.sqrt(Ar * Ar + Aa * Aa)
        delta = (self.c2 * dr + dr * dr + self.s2 * da + da * da) / (A + self.p.A0)
        np.maximum(delta, 0.0, out=delta)
        Qa = self.p.Kn * delta * np.sqrt(delta) / A     # Q / A
        return np.concatenate([Qa * Ar, Qa * Aa])

    def restoring_force(self, q) -> np.ndarray:
        return self.W.T @ self._ball_terms(np.asarray(q, dtype=float)) - self.k0

    # ---- excitation ----------------------------------------------------------------------------
    def force(self, t) -> np.ndarray:
        """Q(t)."""
        p = self.p
        return p.M @ (self.unb_c * math.cos(p.Omega * t) + self.unb_s * math.sin(p.Omega * t)
                      + self.sup * math.sin(self.omega * t))

    # ---- first-order rhs -----------------------------------------------------------------------
    def rhs(self, t, y):
        self.nfev += 1
        q = y[:5]
        v = y[5:]
        wt = self.p.Omega * t
        acc = (self.unb_c * math.cos(wt) + self.unb_s * math.sin(wt)
               + self.sup * math.sin(self.omega * t)
               - self.MinvD @ v
               - (self.MinvWT @ self._ball_terms(q) - self.Minvk0))
        return np.concatenate([v, acc])


# --------------------------------------------------------------------------------------------
# Self-check
# --------------------------------------------------------------------------------------------

def _grad_fd(f, q, h):
    g = np.zeros(5)
    for i in range(5):
        e = np.zeros(5)
        e[i] = h[i]
        # 4th-order central difference
        g[i] = (-f(q + 2 * e) + 8 * f(q + e) - 8 * f(q - e) + f(q - 2 * e)) / (12 * h[i])
    return g


def self_check(sets=()):
    p, js = load_params(sets)
    model = RotorModel(p)
    rng = np.random.default_rng(1)
    z0 = p.z0
    l = p.l
    cases = [
        np.array([0.3, -0.2, 0.1, 0.25, 0.15]) * z0,
        np.array([1.0, 0.5, -0.7, 0.2, -0.4]) * z0,
        np.array([-2.0, 1.5, 0.8, -1.2, 0.9]) * z0,          # some balls unloaded
        np.array([0.0, 0.0, 0.0, 0.0, 0.5]) * z0,
    ] + [rng.normal(scale=0.8, size=5) * z0 for _ in range(4)]

    print(f"parameters: z0 = {z0:.6e} m, Kn = {p.Kn:.6e} N/m^1.5, A0 = {p.A0:.6e} m, "
          f"alpha_f = {math.degrees(p.alpha_f):.6f} deg, NB = {p.NB}, Ri = {p.Ri:.6e} m, "
          f"l = {l} m")
    print(f"|K(0)| (raw, before subtraction) = {np.max(np.abs(model.k0)):.3e} N")

    max_rel_pot = 0.0
    max_rel_ref = 0.0
    print("\nK(q) vs central differences of U (4th-order, h = 1e-3 z0):")
    print(f"{'case':>4} {'max|K| (N)':>12} {'max|K - dU/dq|/max|K|':>24}")
    for k, q in enumerate(cases):
        K = model.restoring_force(q) + model.k0          # raw gradient (K(0) added back)
        Kref = restoring_force_reference(p, q, subtract_k0=False)
        g = _grad_fd(lambda qq: potential(p, qq), q, np.full(5, 1e-3 * z0))
        scale = np.max(np.abs(K))
        rel = np.max(np.abs(K - g)) / scale
        relref = np.max(np.abs(K - Kref)) / scale
        max_rel_pot = max(max_rel_pot, rel)
        max_rel_ref = max(max_rel_ref, relref)
        print(f"{k:>4} {scale:12.5e} {rel:24.3e}")
    print(f"\nmax relative error  K vs  dU/dq (finite differences): {max_rel_pot:.3e}")
    print(f"max relative error  fast K vs literal reference K    : {max_rel_ref:.3e}")

    # Linearised stiffness at q = 0 vs the Rust tool's printed stiffness_n_per_m
    h = 1e-4 * z0
    Kl = np.zeros((5, 5))
    for j in range(5):
        e = np.zeros(5)
        e[j] = h
        Kl[:, j] = (model.restoring_force(e) - model.restoring_force(-e)) / (2 * h)
    Krust = np.array(js["stiffness_n_per_m"])
    relK = np.max(np.abs(Kl - Krust)) / np.max(np.abs(Krust))
    print(f"linearised stiffness at q=0 vs rotordyn 'stiffness_n_per_m': "
          f"max|dK|/max|K| = {relK:.3e}")
    print(f"  diag (python): {np.array2string(np.diag(Kl), precision=6)}")
    print(f"  diag (rust)  : {np.array2string(np.diag(Krust), precision=6)}")

    # rhs sanity: q = 0, v = 0, no excitation -> zero acceleration
    model.omega = 1.0
    y0 = np.zeros(10)
    print(f"rhs(0, 0) = {np.array2string(model.rhs(0.0, y0), precision=3)} "
          f"(only the excitation at t=0; unbalance cos term)")
    ok = max_rel_pot < 1e-6 and max_rel_ref < 1e-12 and relK < 1e-5
    print("SELF-CHECK", "PASSED" if ok else "FAILED")
    return ok


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="passed to `rotordyn check --set`")
    args = ap.parse_args()
    sys.exit(0 if self_check(args.set) else 1)
