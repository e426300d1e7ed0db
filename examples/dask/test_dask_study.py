"""The Dask recipe (study.py) on a LocalCluster of 2 workers, against the same study point by
point in this process and against `rotordyn study` (the CLI) on the same study file.

Skipped when the Python bindings (`import rotordyn`) or dask.distributed are not installed.
"""
import csv
import os
import pathlib
import subprocess
import sys

import pytest

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import study  # noqa: E402

STUDY = """
[study]
analysis = "sweep"
[study.options]
omega_bars = [2.0, 2.9]
direction = "up"
[study.vary]
"excitation.spin_bar" = [0.3, 0.5]
"preload.force_n" = { from = 200.0, to = 300.0, points = 2 }
"""


def test_grid_is_the_clis_canonical_order(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(STUDY)
    analysis, options, vary = study.load_study(f)
    assert analysis == "sweep" and options["direction"] == "up"
    pts = study.grid(vary)
    assert [(p["excitation.spin_bar"], p["preload.force_n"]) for p in pts] == [
        (0.3, 200.0), (0.3, 300.0), (0.5, 200.0), (0.5, 300.0)]
    assert [list(r) for r in study.chunks(5, 2)] == [[0, 1], [2, 3], [4]]


def _cli():
    exe = os.environ.get("ROTORDYN_BIN") or HERE.parents[1] / "target" / "release" / "rotordyn"
    return pathlib.Path(exe) if pathlib.Path(exe).is_file() else None


def test_dask_study_equals_sequential_and_the_cli(tmp_path):
    pytest.importorskip("rotordyn", reason="the Python bindings are not installed")
    distributed = pytest.importorskip("dask.distributed")
    f = tmp_path / "s.toml"
    f.write_text(STUDY)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        header, rows = study.run_study(f, client, chunk=1)
        header2, rows2 = study.run_study(f, client, chunk=3)
    seq_header, seq_rows = study.run_study(f, None)
    assert header == seq_header == header2
    assert rows == seq_rows == rows2, "the result depends on the chunking or the workers"
    assert header[:3] == ["study_index", "excitation.spin_bar", "preload.force_n"]
    assert [r[0] for r in rows] == [0, 0, 1, 1, 2, 2, 3, 3]

    exe = _cli()
    if exe is None:
        pytest.skip("no rotordyn binary to compare with (set ROTORDYN_BIN)")
    subprocess.run([str(exe), "study", str(f), "--out", str(tmp_path / "cli"), "--quiet"],
                   check=True, capture_output=True)
    with open(tmp_path / "cli" / "study.csv", newline="") as fh:
        cli = list(csv.reader(fh))
    assert cli[0] == [str(c) for c in header]
    for mine, theirs in zip(rows, cli[1:], strict=True):
        for col, a, b in zip(header, mine, theirs, strict=True):
            if isinstance(a, (bool, str)) or a is None or b == "":
                continue
            assert float(b) == pytest.approx(a, rel=1e-12), col
