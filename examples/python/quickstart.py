"""rotordyn from Python: the seed paper's rotor, its modes, a small frequency sweep by time
integration, a harmonic-balance curve and one orbit, each as the command-line tool would write
it (dicts of NumPy arrays keyed by the CSV column names, the JSON summary as `.meta`).

    pip install ./crates/rotordyn-py      # once, from the repository root
    python examples/python/quickstart.py  # a few seconds

pandas is optional: with it, the sweep is also shown as a DataFrame.
"""

import numpy as np

import rotordyn

# The embedded default (the paper's case) with one key changed, as `--set preload.force_n=200`.
system = rotordyn.System(overrides={"preload.force_n": 200})
print(system)

modes = system.modes()
for m in modes["modes"]:
    print(f"mode {m['index']}: ω̄ = {m['omega_bar']:.4f} ({m['freq_hz']:.1f} Hz), {m['shape']}, {m['whirl']}")

# A sweep of four support frequencies ω̄ = ω/ω₁, up only, each point from the previous state.
sweep = system.sweep(omega_bars=[0.4, 0.6, 0.8, 1.2], direction="up")
for w, p, outcome in zip(sweep["omega_bar"], sweep["p2p_yB"], sweep["outcome"]):
    print(f"ω̄ = {w:.2f}: p2p y_B = {p:.4f} z0 ({outcome})")
print("steady points:", sweep.meta["steady"], "of", len(sweep["omega_bar"]))

try:
    import pandas as pd

    df = pd.DataFrame(sweep)  # the columns of sweep.csv
    print(df[["direction", "omega_bar", "p2p_yB", "p2p_zA", "method", "stable"]])
except ImportError:
    pass

# Harmonic balance needs a periodic excitation: the support vibration alone.
periodic = rotordyn.System(overrides={"excitation.unbalance_eccentricity_m": 0})
frc = periodic.frc(omega_from=0.2, omega_to=1.5, harmonics=5)
peak = int(np.argmax(frc["p2p_zA"]))
print(
    f"frc: {len(frc['omega_bar'])} points on {len(frc['meta']['coverage']['branches'])} branch(es); "
    f"largest p2p z_A = {frc['p2p_zA'][peak]:.3f} z0 at ω̄ = {frc['omega_bar'][peak]:.4f}"
)

# One steady time history: the journal orbit at ω̄ = 0.5, its loops and spectral lines.
orbit = system.orbit(0.5, samples=4096)
print(
    f"orbit at ω̄ = 0.5: {len(orbit['t_s'])} samples over {orbit['t_s'][-1] - orbit['t_s'][0]:.4f} s, "
    f"loops A/B = {orbit['meta']['loops']['A']}/{orbit['meta']['loops']['B']}, "
    f"p2p y_B = {np.ptp(orbit['yB']):.4f} z0"
)

try:
    rotordyn.System(overrides={"bearing.ball_count": 2})
except rotordyn.ConfigError as e:
    print("ConfigError:", e)
