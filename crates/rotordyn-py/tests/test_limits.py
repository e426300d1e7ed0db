"""The length limit of the `omega_bars` lists, the same in the bindings as on the command line.

`System.sweep`, `System.resonances` and `System.frc(method="qp")` build the CLI's argument
structs and go through the CLI's own plan, so a list of more than 100,000 ω̄ (as many as
`--points` may ask for; `validate::MAX_LIST` in crates/rotordyn-cli) is refused there, with the
CLI's message under the keyword argument's name. The binary is `target/release/rotordyn` of this
workspace, or $ROTORDYN_BIN.
"""

import os
import subprocess
from pathlib import Path

import pytest

import rotordyn

REPO = Path(__file__).resolve().parents[3]
BIN = Path(os.environ.get("ROTORDYN_BIN", REPO / "target" / "release" / "rotordyn"))

LIMIT = 100_000
MESSAGE = f"omega_bars: {LIMIT + 1} values, more than the limit of {LIMIT}"


@pytest.fixture(scope="module")
def system():
    return rotordyn.System()


@pytest.mark.parametrize(
    "call",
    [
        lambda s, bars: s.sweep(omega_bars=bars),
        lambda s, bars: s.resonances(omega_bars=bars),
        lambda s, bars: s.frc(method="qp", omega_bars=bars),
    ],
    ids=["sweep", "resonances", "frc_qp"],
)
def test_omega_bars_beyond_the_limit_are_refused(system, call):
    with pytest.raises(rotordyn.ConfigError) as e:
        call(system, [2.0] * (LIMIT + 1))
    assert isinstance(e.value, ValueError)
    assert str(e.value) == MESSAGE


def test_the_limit_itself_is_a_list(system):
    # a list of exactly the limit passes the length check and meets the next one
    with pytest.raises(rotordyn.ConfigError) as e:
        system.frc(method="qp", omega_bars=[2.0] * LIMIT, omega_from=1.0)
    assert str(e.value).startswith("omega_bars: give either"), str(e.value)


def test_the_message_is_the_clis(tmp_path):
    if not BIN.exists():
        pytest.fail(f"{BIN} is missing: build it with `cargo build --release` (or set ROTORDYN_BIN)")
    # one argument holds at most 128 KiB: the list in two, as the CLI appends repeated flags
    half = ",".join(["2"] * (LIMIT // 2))
    rest = ",".join(["2"] * (LIMIT // 2 + 1))
    p = subprocess.run(
        [str(BIN), "--quiet", "--out", str(tmp_path), "sweep", "--omega-bars", half, "--omega-bars", rest],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 2, p.stderr
    cli = p.stderr.strip().removeprefix("error: ")
    assert cli == MESSAGE.replace("omega_bars", "--omega-bars", 1)
    assert not any(tmp_path.iterdir()), "the refused sweep wrote something"
