"""The Python bindings against the command-line tool on the same cases.

Each call is compared with the `rotordyn` binary run into a temporary folder: every column of
its CSV (numbers to the CSV's precision: exactly for the full-precision columns, to 7
significant digits for the time histories), and the JSON summary under "meta" (less the
timings and the file list). The binary is `target/release/rotordyn` of this workspace (built by
`cargo test --release` / `cargo build --release`), or $ROTORDYN_BIN.
"""

import csv
import json
import math
import os
import pickle
import signal
import subprocess
import sys
import threading
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

import rotordyn

REPO = Path(__file__).resolve().parents[3]
BIN = Path(os.environ.get("ROTORDYN_BIN", REPO / "target" / "release" / "rotordyn"))

# what differs between two runs of the same computation
VOLATILE = {"wall_s", "point_wall_s", "files"}


def run_cli(out, *args, check=True):
    if not BIN.exists():
        pytest.fail(f"{BIN} is missing: build it with `cargo build --release` (or set ROTORDYN_BIN)")
    p = subprocess.run(
        [str(BIN), "--quiet", "--out", str(out), *args],
        capture_output=True,
        text=True,
    )
    if check and p.returncode != 0:
        pytest.fail(f"rotordyn {' '.join(args)} failed ({p.returncode}): {p.stderr}")
    return p


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def same_number(cell, value, short=False):
    if cell == "":
        return isinstance(value, float) and math.isnan(value)
    x = float(cell)
    if math.isnan(x):
        return math.isnan(value)
    if short:
        # the CSV keeps 7 significant digits ({:.6e}); Python's rounding is the same
        return float(f"{value:.6e}") == x
    return float(value) == x


def assert_matches_csv(result, path, short_columns=()):
    """Every column of the CSV at `path` equals the array of the same name in `result`."""
    header, rows = read_csv(path)
    assert list(result) == header  # "meta" is not a column
    for j, name in enumerate(header):
        column = result[name]
        assert len(column) == len(rows), name
        for i, row in enumerate(rows):
            cell, value = row[j], column[i]
            kind = column.dtype.kind
            if kind == "f":
                ok = same_number(cell, float(value), short=name in short_columns)
            elif kind == "i":
                ok = int(cell) == int(value)
            elif kind == "b":
                ok = cell == ("true" if value else "false")
            else:  # object: text, or an optional flag
                if value is None:
                    ok = cell == ""
                elif isinstance(value, bool):
                    ok = cell == ("true" if value else "false")
                else:
                    ok = cell == value
            assert ok, f"{path.name} row {i} column {name}: CSV {cell!r}, Python {value!r}"


def strip(meta):
    return {k: v for k, v in meta.items() if k not in VOLATILE}


@pytest.fixture(scope="module")
def system():
    return rotordyn.System()


# --- check and modes ------------------------------------------------------------------------


def test_check_is_the_cli_json(system, tmp_path):
    cli = json.loads(run_cli(tmp_path, "--format", "json", "check").stdout)
    assert system.check() == cli


def test_modes_with_overrides_are_the_cli_json(tmp_path):
    s = rotordyn.System(overrides={"preload.force_n": 200, "damping.coefficient_n_s_m": 300.0})
    cli = json.loads(
        run_cli(
            tmp_path,
            "--set",
            "preload.force_n=200",
            "--set",
            "damping.coefficient_n_s_m=300.0",
            "--format",
            "json",
            "modes",
        ).stdout
    )
    py = s.modes()
    assert py == cli
    assert py["preload"]["force_n"] == pytest.approx(200.0)
    assert [m["omega_bar"] for m in py["modes"]] == sorted(m["omega_bar"] for m in py["modes"])


def test_config_file_and_list_and_string_overrides(tmp_path):
    cfg = tmp_path / "case.toml"
    cfg.write_text('[bearing]\nmodel = "linear"\nradial_stiffness_n_m = 3e7\naxial_stiffness_n_m = 6e7\n')
    s = rotordyn.System(
        config=str(cfg),
        overrides={"excitation.support_acceleration_m_s2": [0, 5, 0, 5, 1], "bearing.tilt": False},
    )
    cli = json.loads(
        run_cli(
            tmp_path / "out",
            "--config",
            str(cfg),
            "--set",
            "excitation.support_acceleration_m_s2=[0, 5, 0, 5, 1]",
            "--set",
            "bearing.tilt=false",
            "--format",
            "json",
            "check",
        ).stdout
    )
    assert s.check() == cli
    assert s.reference_length_m == pytest.approx(1e-6)  # linear bearings: µm
    # NumPy values stand for the Python values they hold
    t = rotordyn.System(
        config=cfg,
        overrides={
            "excitation.support_acceleration_m_s2": np.array([0, 5, 0, 5, 1]),
            "bearing.tilt": np.bool_(False),
        },
    )
    assert t.check() == cli
    u = rotordyn.System(overrides={"bearing.ball_count": np.int64(9), "preload.force_n": np.float32(150)})
    assert u.check()["inputs"]["bearing"]["ball_count"] == 9
    assert u.check()["preload"]["force_n"] == pytest.approx(150.0)


# --- results as dicts of arrays ---------------------------------------------------------------


def test_sweep_is_the_cli_csv_and_json(system, tmp_path):
    run_cli(tmp_path, "sweep", "--omega-bars", "0.4,0.8,1.2", "--direction", "both")
    r = system.sweep(omega_bars=[0.4, 0.8, 1.2])
    assert_matches_csv(r, tmp_path / "sweep.csv")
    cli = json.loads((tmp_path / "sweep.json").read_text())
    assert strip(r["meta"]) == strip(cli)
    assert r["p2p_yB"].dtype == np.float64 and r["steady"].dtype == np.bool_
    assert r["index"].dtype == np.int64
    assert list(r["direction"]) == ["up"] * 3 + ["down"] * 3


def test_sweep_grid_from_rest(system, tmp_path):
    run_cli(
        tmp_path, "sweep", "--from", "0.3", "--to", "0.6", "--points", "3", "--direction", "up", "--start", "rest"
    )
    r = system.sweep(omega_from=0.3, omega_to=0.6, points=3, direction="up", start="rest", threads=1)
    assert_matches_csv(r, tmp_path / "sweep.csv")
    assert strip(r["meta"]) == strip(json.loads((tmp_path / "sweep.json").read_text())) | {"threads": 1}
    assert r["omega_bar"] == pytest.approx([0.3, 0.45, 0.6])


def test_frc_hbm_is_the_cli_csv_and_json(tmp_path):
    sets = {"excitation.unbalance_eccentricity_m": 0}
    s = rotordyn.System(overrides=sets)
    run_cli(
        tmp_path,
        "--set",
        "excitation.unbalance_eccentricity_m=0",
        "frc",
        "--from",
        "0.2",
        "--to",
        "1.5",
        "--harmonics",
        "5",
    )
    r = s.frc(omega_from=0.2, omega_to=1.5, harmonics=5)
    assert_matches_csv(r, tmp_path / "frc.csv")
    assert strip(r["meta"]) == strip(json.loads((tmp_path / "frc.json").read_text()))
    assert r["meta"]["coverage"]["complete"]
    assert set(r["stable"]) <= {True, False}


def test_frc_spin_sweep_with_hill_stability(tmp_path):
    sets = ["excitation.support_acceleration_m_s2=[0,0,0,0,0]"]
    s = rotordyn.System(overrides={"excitation.support_acceleration_m_s2": [0, 0, 0, 0, 0]})
    run_cli(
        tmp_path,
        "--set",
        sets[0],
        "frc",
        "--sweep",
        "spin",
        "--from",
        "0.2",
        "--to",
        "1.0",
        "--harmonics",
        "5",
        "--stability-method",
        "hill",
    )
    r = s.frc(sweep="spin", omega_from=0.2, omega_to=1.0, harmonics=5, stability_method="hill")
    assert_matches_csv(r, tmp_path / "frc.csv")
    assert strip(r["meta"]) == strip(json.loads((tmp_path / "frc.json").read_text()))
    assert r["meta"]["stability_method"] == "hill"


def test_frc_qp_is_the_cli_csv_and_json(system, tmp_path):
    run_cli(tmp_path, "frc", "--method", "qp", "--omega-bars", "0.3,0.5")
    r = system.frc(method="qp", omega_bars=[0.3, 0.5])
    assert_matches_csv(r, tmp_path / "frc.csv")
    assert strip(r["meta"]) == strip(json.loads((tmp_path / "frc.json").read_text()))
    n1, n2 = r["meta"]["grid"]
    assert set(r["grid"]) == {f"{n1}x{n2}"}


def test_orbit_is_the_cli_csv_and_json(system, tmp_path):
    info = json.loads(run_cli(tmp_path, "--format", "json", "orbit", "--omega-bar", "0.5", "--samples", "1024").stdout)
    r = system.orbit(0.5, samples=1024)
    assert_matches_csv(r, tmp_path / "orbit_0.5000.csv", short_columns={"xA", "yA", "xB", "yB", "zA"})
    assert strip(r["meta"]) == strip(info)
    # the p2p of the summary is the record's own range (in z0)
    assert r["meta"]["p2p"]["yB"] == pytest.approx(np.ptp(r["yB"]), rel=1e-2)


def test_poincare_is_the_cli_csv_and_json(system, tmp_path):
    """`poincare()` is `rotordyn poincare` (the points, the shape, the contact figures), and its
    keyword arguments name themselves in errors."""
    info = json.loads(run_cli(tmp_path, "--format", "json", "poincare", "--omega-bar", "1.0", "--points", "100", "--discard", "10").stdout)
    r = system.poincare(1.0, points=100, discard=10)
    assert_matches_csv(r, tmp_path / "poincare_1.0000.csv")
    assert strip(r["meta"]) == strip(info)
    assert r["meta"]["shape"]["kind"] in ("cloud", "curve", "unresolved")
    assert r["meta"]["contact"]["B"]["unloaded_share"] > 0.0
    with pytest.raises(rotordyn.ConfigError, match="^points: must be between 16"):
        system.poincare(1.0, points=3)
    with pytest.raises(rotordyn.ConfigError, match="^strobe: `x`"):
        system.poincare(1.0, strobe="x")


LINEAR = {
    "bearing.model": "linear",
    "bearing.radial_stiffness_n_m": 1.2e8,
    "bearing.axial_stiffness_n_m": 4e7,
    "damping.coefficient_n_s_m": 3000.0,
}


def test_resonances_are_the_cli_json(tmp_path):
    """`resonances()` is the object of `rotordyn resonances --format json` on the same case and
    grid (a coarse one on linear bearings: the main resonances ω̄1 and ω̄2)."""
    sets = [f"{k}={json.dumps(v)}" for k, v in LINEAR.items()]
    args = [a for kv in sets for a in ("--set", kv)]
    grid = ["--from", "0.3", "--to", "2.6", "--points", "24"]
    cli = json.loads(run_cli(tmp_path, *args, "--format", "json", "resonances", *grid).stdout)
    py = rotordyn.System(overrides=LINEAR).resonances(omega_from=0.3, omega_to=2.6, points=24)
    assert set(py) == {"resonances", "unexplained", "candidates"}
    assert py == cli
    assert py["candidates"] >= len(py["resonances"]) >= 2
    assert [r["kind"] for r in py["resonances"]][:1] == ["main"]


def test_results_are_tables(tmp_path):
    """The keys are the CSV's columns, one value per row each, the summary is `.meta` (also
    `["meta"]`): `pandas.DataFrame(result)` reads like the CSV."""
    r = rotordyn.System().sweep(omega_bars=[0.5, 0.6], direction="up")
    assert isinstance(r, rotordyn.Result) and isinstance(r, dict)
    assert "meta" not in r and r["meta"] is r.meta and r.meta["rows"] == 2
    assert {len(v) for v in r.values()} == {2}
    assert pickle.loads(pickle.dumps(r)).meta == r.meta
    pd = pytest.importorskip("pandas")
    run_cli(tmp_path, "sweep", "--omega-bars", "0.5,0.6", "--direction", "up")
    df = pd.DataFrame(r)
    csv = pd.read_csv(tmp_path / "sweep.csv", keep_default_na=False, na_values=[""])
    assert list(df.columns) == list(csv.columns)
    for name in ["omega_bar", "p2p_yB", "p2p_zA", "error_estimate", "windows"]:
        assert (df[name] == csv[name]).all(), name
    assert list(df["method"]) == list(csv["method"])


def test_the_api_documents_itself():
    assert "ConfigError" in rotordyn.__doc__ and "GIL" in rotordyn._rotordyn.__doc__
    assert "TOML" in rotordyn.System.__doc__
    for name, words in {
        "sweep": ["omega_bars", "sweep.csv", "z0"],
        "frc": ["hbm", "qp", "frc.csv", "harmonic_tolerance"],
        "orbit": ["t_s", "orbit_X.csv", "z0"],
        "check": ["stiffness_n_per_m"],
        "modes": ["omega_bar", "whirl"],
        "resonances": ["unexplained", "candidates", "--format json"],
    }.items():
        doc = getattr(rotordyn.System, name).__doc__
        assert all(w in doc for w in words), (name, doc)
    assert "omega_from=None" in rotordyn.System.sweep.__text_signature__
    assert issubclass(rotordyn.ConfigError, ValueError)
    assert issubclass(rotordyn.RotordynError, RuntimeError)


# --- errors -----------------------------------------------------------------------------------


def cli_error(tmp_path, *args):
    p = run_cli(tmp_path, *args, check=False)
    assert p.returncode == 2, p.stderr
    return p.stderr.strip().removeprefix("error: ")


def test_unknown_key_names_it_like_the_cli(tmp_path):
    with pytest.raises(rotordyn.ConfigError) as e:
        rotordyn.System(overrides={"rotor.shaft_lenght_m": 1.0})
    assert isinstance(e.value, ValueError)
    assert "shaft_lenght_m" in str(e.value)
    assert str(e.value) == cli_error(tmp_path, "--set", "rotor.shaft_lenght_m=1.0", "check")


def test_bad_values_name_the_key(tmp_path):
    with pytest.raises(rotordyn.ConfigError, match=r"^bearing\.ball_count") as e:
        rotordyn.System(overrides={"bearing.ball_count": 2})
    assert str(e.value) == cli_error(tmp_path, "--set", "bearing.ball_count=2", "check")
    with pytest.raises(rotordyn.ConfigError, match=r"^bearing\.ball_count"):
        rotordyn.System(overrides={"bearing.ball_count": "seven"})
    with pytest.raises(rotordyn.ConfigError, match=r"^excitation\.support_acceleration_m_s2"):
        rotordyn.System(overrides={"excitation.support_acceleration_m_s2": [1, 2]})
    with pytest.raises(rotordyn.ConfigError, match="cannot read"):
        rotordyn.System(config="/nonexistent/rotordyn.toml")
    with pytest.raises(rotordyn.ConfigError, match="overrides"):
        rotordyn.System(overrides=[("preload.force_n", 200)])


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda s: s.sweep(omega_from=-1.0), "omega_from"),
        (lambda s: s.sweep(points=0), "points"),
        (lambda s: s.sweep(direction="sideways"), "direction"),
        (lambda s: s.sweep(start="cold"), "start"),
        (lambda s: s.sweep(omega_bars=[0.5], points=3), "omega_bars"),
        (lambda s: s.sweep(omega_from=0.8, omega_to=0.5, points=3), "omega_to"),
        (lambda s: s.sweep(omega_bars=[0.5], threads=0), "threads"),
        (lambda s: s.frc(method="fem"), "method"),
        (lambda s: s.frc(sweep="amplitude"), "sweep"),
        (lambda s: s.frc(harmonics=0), "harmonics"),
        (lambda s: s.frc(omega_from=2.0, omega_to=1.0), "omega_to"),
        (lambda s: s.frc(lock_ratio="x"), "lock_ratio"),
        (lambda s: s.frc(stability_method="guess"), "stability_method"),
        (lambda s: s.frc(harmonic_tolerance=0.01, harmonics=15, max_harmonics=7), "max_harmonics"),
        (lambda s: s.frc(method="qp", truncation="circle"), "truncation"),
        (lambda s: s.frc(method="qp", oversampling=2), "oversampling"),
        (lambda s: s.orbit(0.0), "omega_bar"),
        (lambda s: s.orbit(0.5, samples=10), "samples"),
        (lambda s: s.orbit(0.5, approach_from=-2.0), "approach_from"),
        (lambda s: s.resonances(points=0), "points"),
        (lambda s: s.resonances(direction="sideways"), "direction"),
    ],
)
def test_bad_keyword_arguments_name_the_argument(system, call, name):
    with pytest.raises(rotordyn.ConfigError) as e:
        call(system)
    assert str(e.value).startswith(name), str(e.value)
    assert "--" not in str(e.value).split(":")[0]


def test_regime_warnings_are_user_warnings(tmp_path):
    sets = {"excitation.support_acceleration_m_s2": [0, 2000, 0, 2000, 0]}
    with pytest.warns(UserWarning) as w:
        rotordyn.System(overrides=sets)
    cli = subprocess.run(
        [str(BIN), "--set", "excitation.support_acceleration_m_s2=[0, 2000, 0, 2000, 0]", "--out", str(tmp_path), "check"],
        capture_output=True,
        text=True,
    ).stderr
    assert [f"warning: {x.message}" for x in w] == [l for l in cli.splitlines() if l.startswith("warning:")]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rotordyn.System()  # the default case is inside the regime


def test_other_failures_are_rotordyn_errors():
    # the default case has both excitations: not periodic, a case harmonic balance cannot take
    with pytest.raises(rotordyn.ConfigError, match="lock-ratio|locked"):
        rotordyn.System().frc(harmonics=3)
    # a continuation stopped after two points leaves the range uncovered: an error unless allowed
    s = rotordyn.System(overrides={"excitation.unbalance_eccentricity_m": 0})
    with pytest.raises(rotordyn.RotordynError, match="allow_partial") as e:
        s.frc(omega_from=0.2, omega_to=1.5, harmonics=3, max_points=2)
    assert isinstance(e.value, RuntimeError) and not isinstance(e.value, ValueError)
    r = s.frc(omega_from=0.2, omega_to=1.5, harmonics=3, max_points=2, allow_partial=True)
    assert len(r["omega_bar"]) == 2 and not r["meta"]["coverage"]["complete"]


# --- the GIL ----------------------------------------------------------------------------------


def test_the_gil_is_released_while_computing(system):
    """A Python thread makes progress in the middle of a sweep: it could not if the call held
    the GIL (no Python code runs between entering and leaving the Rust function)."""
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    try:
        time.sleep(0.02)
        start = time.perf_counter()
        system.sweep(omega_bars=[0.3, 0.4, 0.5, 0.6, 0.7, 0.8], direction="up", threads=1)
        end = time.perf_counter()
    finally:
        stop.set()
        t.join()
    span = end - start
    assert span > 0.05, "the sweep is too short to tell"
    inside = [x for x in ticks if start + 0.25 * span < x < start + 0.75 * span]
    assert inside, f"no progress of the other thread during the {span:.2f} s sweep"


def test_the_quickstart_example_runs():
    example = REPO / "examples" / "python" / "quickstart.py"
    p = subprocess.run([sys.executable, str(example)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert "steady points: 4 of 4" in p.stdout and "ConfigError: bearing.ball_count" in p.stdout


# --- Ctrl-C -----------------------------------------------------------------------------------


def test_ctrl_c_interrupts_a_long_sweep_promptly(system):
    """SIGINT (Ctrl-C) in the middle of a long sweep raises KeyboardInterrupt within seconds,
    not when the sweep would have ended (the whole default grid, up and down: tens of
    seconds), and leaves the system usable."""
    delay = 1.5
    timer = threading.Timer(delay, os.kill, args=(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            system.sweep(omega_from=0.2, omega_to=7.0, points=2000, direction="both")
    finally:
        timer.cancel()
    elapsed = time.monotonic() - start
    assert delay <= elapsed < delay + 5.0, f"KeyboardInterrupt after {elapsed:.1f} s"
    r = system.sweep(omega_bars=[0.5], direction="up")
    assert r["steady"].tolist() == [True]


def test_ctrl_c_interrupts_a_single_long_sweep_point_within_a_second():
    """A lightly damped case (C = 2 N·s/m): one sweep point from rest takes seconds. SIGINT in
    its middle raises KeyboardInterrupt within a second, with one direction (the point runs on
    the calling thread, which checks the signals between integration steps) and with both (the
    points run on worker threads; the calling thread checks every 20 ms while it waits)."""
    slow = rotordyn.System(overrides={"damping.coefficient_n_s_m": 2})
    for direction in ("up", "both"):
        latency = interrupt_after(
            1.0, lambda: slow.sweep(omega_bars=[0.5], direction=direction)
        )
        print(f"sweep point ({direction}): KeyboardInterrupt {latency:.3f} s after SIGINT")
        assert 0.0 <= latency < 1.0, f"{direction}: KeyboardInterrupt {latency:.2f} s after SIGINT"


# --- hostile overrides ------------------------------------------------------------------------


def test_a_self_referential_override_is_a_config_error():
    """A list that contains itself is bounded by the nesting depth: a ConfigError naming the
    key, not a stack overflow of the interpreter."""
    loop = [1.0]
    loop.append(loop)
    with pytest.raises(rotordyn.ConfigError, match=r"^excitation\.support_acceleration_m_s2: .*nested more than 32 deep"):
        rotordyn.System(overrides={"excitation.support_acceleration_m_s2": loop})
    d = {}
    d["a"] = d
    with pytest.raises(rotordyn.ConfigError, match=r"^gravity: .*nested more than 32 deep"):
        rotordyn.System(overrides={"gravity": d})


@pytest.mark.parametrize("kind", ["list", "dict"])
def test_a_20000_deep_override_is_a_config_error(kind):
    deep = 0.0
    for _ in range(20_000):
        deep = [deep] if kind == "list" else {"a": deep}
    with pytest.raises(rotordyn.ConfigError, match=r"^preload\.force_n: .*nested more than 32 deep"):
        rotordyn.System(overrides={"preload.force_n": deep})


def test_nesting_at_the_bound_reaches_the_key_checks():
    # 32 levels convert (the configuration then refuses the value by its type, naming the key)
    deep = 1.0
    for _ in range(32):
        deep = [deep]
    with pytest.raises(rotordyn.ConfigError, match=r"^excitation\.support_acceleration_m_s2") as e:
        rotordyn.System(overrides={"excitation.support_acceleration_m_s2": deep})
    assert "nested" not in str(e.value)
    with pytest.raises(rotordyn.ConfigError, match="nested more than 32 deep"):
        rotordyn.System(overrides={"excitation.support_acceleration_m_s2": [deep]})


def test_a_long_override_list_is_a_config_error():
    key = "excitation.support_acceleration_m_s2"
    for long in ([0.0] * 100_001, tuple([0.0] * 100_001), np.zeros(100_001), {str(i): 0 for i in range(100_001)}):
        with pytest.raises(rotordyn.ConfigError, match=rf"^{key}: .*100001 elements; at most 100000"):
            rotordyn.System(overrides={key: long})
    # 100,000 elements convert; the key's own check then wants 5
    with pytest.raises(rotordyn.ConfigError, match=rf"^{key}") as e:
        rotordyn.System(overrides={key: [0.0] * 100_000})
    assert "at most 100000" not in str(e.value)


@pytest.mark.parametrize(
    "key, value, why",
    [
        ("rotor.shaft_diameter_m", 0.04, "does not fit in the inner rings"),
        ("rotor.shaft_diameter_m", 0.1, "does not fit in the inner rings"),
        ("rotor.disk_polar_inertia_kg_m2", 0.3, "perpendicular-axis theorem"),
        ("rotor.shaft_density_kg_m3", 1e5, "densities of solids"),
    ],
)
def test_physically_impossible_rotors_are_config_errors(tmp_path, key, value, why):
    with pytest.raises(rotordyn.ConfigError, match=rf"^{key}: .*{why}") as e:
        rotordyn.System(overrides={key: value})
    assert str(e.value) == cli_error(tmp_path, "--set", f"{key}={value}", "check")


def test_a_negative_lock_ratio_names_the_argument(system):
    with pytest.raises(rotordyn.ConfigError, match=r"^lock_ratio: expected a positive ratio"):
        system.frc(lock_ratio="-1")


# --- Ctrl-C in the long calls -----------------------------------------------------------------

# a fresh interpreter: its first computation (NumPy's API is looked up on the first array), a
# long orbit, interrupted by SIGINT from a timer; prints how it ended and the latency (s)
FIRST_CALL = """
import os, signal, sys, threading, time
import rotordyn
# a torus point marched through 200 windows (a tolerance it never meets): about 10 s
s = rotordyn.System(overrides={"sweep.steady_tolerance": 1e-12, "sweep.max_windows": 200})
delay = float(sys.argv[1])
timer = threading.Timer(delay, os.kill, args=(os.getpid(), signal.SIGINT))
start = time.monotonic()
timer.start()
try:
    s.orbit(0.6180339887, samples=4096)
    print("finished", time.monotonic() - start - delay)
except KeyboardInterrupt:
    print("interrupted", time.monotonic() - start - delay)
"""


def test_ctrl_c_interrupts_the_first_orbit_of_a_process_promptly():
    """SIGINT during the first orbit() of a process raises KeyboardInterrupt (not a
    PanicException) within a second, in the middle of its steady state: the orbit would take
    about ten seconds."""
    delay = 1.0
    p = subprocess.run([sys.executable, "-c", FIRST_CALL, str(delay)], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    how, latency = p.stdout.split()
    assert how == "interrupted", f"the orbit ended before the signal ({p.stdout})"
    print(f"orbit: KeyboardInterrupt {float(latency):.3f} s after SIGINT")
    assert 0.0 <= float(latency) < 1.0, f"KeyboardInterrupt {latency} s after SIGINT"
    assert "PanicException" not in p.stderr


def interrupt_after(delay, call):
    """Runs `call` with SIGINT sent after `delay` s; the latency (s) of its KeyboardInterrupt."""
    timer = threading.Timer(delay, os.kill, args=(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            call()
    finally:
        timer.cancel()
    return time.monotonic() - start - delay


def test_ctrl_c_interrupts_the_torus_continuation_promptly(system):
    """SIGINT during frc(method="qp") over the default range (minutes) raises
    KeyboardInterrupt within a second: the continuation reports every point."""
    latency = interrupt_after(1.5, lambda: system.frc(method="qp"))
    print(f"torus continuation: KeyboardInterrupt {latency:.3f} s after SIGINT")
    assert 0.0 <= latency < 1.0, f"KeyboardInterrupt {latency:.2f} s after SIGINT"


def test_ctrl_c_interrupts_the_torus_stability_promptly(system):
    """SIGINT during the stability pass of a list of torus points (the points are solved in
    well under the delay, their Lyapunov exponents take many seconds) raises
    KeyboardInterrupt within a second: the pass reports every evaluation."""
    # 200 points: enough stability work to interrupt since the exponents got cheaper (about
    # as long as solving the points now); the signal goes 20 % after the points' solve time
    bars = [0.3 + 0.003 * i for i in range(200)]
    start = time.monotonic()
    system.frc(method="qp", omega_bars=bars, stability=False)
    solve = time.monotonic() - start
    start = time.monotonic()
    system.frc(method="qp", omega_bars=bars[:40])
    stability = 5 * (time.monotonic() - start) - solve  # about, for the 200 points
    delay = 1.2 * solve + 0.3
    assert delay + 1.0 < solve + stability, f"points {solve:.1f} s, stability {stability:.1f} s: too short to tell"
    latency = interrupt_after(delay, lambda: system.frc(method="qp", omega_bars=bars))
    print(f"torus stability: KeyboardInterrupt {latency:.3f} s after SIGINT at {delay:.2f} s (points solved in {solve:.2f} s)")
    assert 0.0 <= latency < 1.5, f"KeyboardInterrupt {latency:.2f} s after SIGINT"
