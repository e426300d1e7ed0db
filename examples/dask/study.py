#!/usr/bin/env python3
"""A rotordyn parameter study on Dask, over the Python bindings (`import rotordyn`).

The study file is the one `rotordyn study` reads (``[study] analysis``, ``[study.options]``,
``[study.vary]``), and the grid is in the same canonical order: the Cartesian product of the
varied keys in the order the file writes them, the last key fastest, ``study_index`` from 0.
Points go to the workers in chunks of consecutive points (one Dask task per chunk: a task costs
milliseconds, a point as much as its analysis), and the result is one table with
``study_index``, the varied values and the analysis's own columns, as ``study.csv``.

    python3 examples/dask/study.py study.toml --out study.csv [--workers 2] [--chunk 4]
        [--config case.toml] [--set key=value ...]

Needs the bindings (``pip install ./crates/rotordyn-py``) and ``pip install dask distributed``.
"""
from __future__ import annotations

import argparse
import csv
import itertools
import math
import sys

try:  # Python ≥ 3.11
    import tomllib
except ImportError:  # pragma: no cover
    import tomli as tomllib  # type: ignore

ANALYSES = ("sweep", "frc", "orbit", "modes")
# the command line's option names that the bindings spell differently
RENAME = {"from": "omega_from", "to": "omega_to"}


def expand(spec):
    """Values of one ``[study.vary]`` entry: a list, or ``{from, to, points}`` (as the CLI)."""
    if isinstance(spec, dict):
        a, b, n = float(spec["from"]), float(spec["to"]), int(spec["points"])
        if n < 1:
            raise ValueError("points must be at least 1")
        return [a if n == 1 else a + (b - a) * i / (n - 1) for i in range(n)]
    if not isinstance(spec, list) or not spec:
        raise ValueError("give a non-empty list or {from, to, points}")
    for v in spec:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError(f"not a number: {v!r}")
    return list(spec)


def load_study(path):
    """(analysis, options, [(key, values)]) of a study file, keys in file order."""
    with open(path, "rb") as f:
        doc = tomllib.load(f)
    study = doc["study"]
    analysis = study["analysis"]
    if analysis not in ANALYSES:
        raise ValueError(f"study.analysis: unknown analysis {analysis!r}")
    vary = [(k, expand(v)) for k, v in study.get("vary", {}).items()]
    for k, _ in vary:
        if "[" in k:
            raise ValueError(f'study.vary."{k}": array elements are varied by `rotordyn study` only')
    return analysis, dict(study.get("options", {})), vary


def grid(vary):
    """The study points in canonical order: dicts key → value (last key fastest)."""
    keys = [k for k, _ in vary]
    return [dict(zip(keys, combo)) for combo in itertools.product(*(v for _, v in vary))]


def chunks(n_points, chunk):
    """Consecutive index ranges of at most ``chunk`` points."""
    return [range(i, min(i + chunk, n_points)) for i in range(0, n_points, chunk)]


def table(result):
    """Column names and rows of a binding's result (a dict of arrays keyed by CSV column, or,
    for ``modes``, a summary with a list of ``modes``)."""
    if "modes" in result and isinstance(result["modes"], list):
        rows = result["modes"]
        cols = [c for c in rows[0] if not isinstance(rows[0][c], (list, dict))] if rows else []
        return cols, [[r[c] for c in cols] for r in rows]
    cols = [c for c in result if c != "meta"]
    n = len(result[cols[0]]) if cols else 0
    return cols, [[_plain(result[c][i]) for c in cols] for i in range(n)]


def _plain(v):
    """A NumPy scalar as a Python value; NaN (an empty CSV cell) as None."""
    v = v.item() if hasattr(v, "item") else v
    return None if isinstance(v, float) and math.isnan(v) else v


def run_point(analysis, options, config, overrides, point, threads=1):
    """One study point through the bindings: (columns, rows)."""
    import rotordyn

    system = rotordyn.System(config=config, overrides={**overrides, **point})
    opts = {RENAME.get(k, k): v for k, v in options.items()}
    if analysis == "sweep":
        result = system.sweep(threads=threads, **opts)
    elif analysis == "frc":
        result = system.frc(**opts)
    elif analysis == "orbit":
        result = system.orbit(opts.pop("omega_bar"), **opts)
    else:
        result = system.modes()
    return table(result)


def run_chunk(analysis, options, config, overrides, points, indices):
    """A Dask task: consecutive study points, each as (index, columns, rows)."""
    return [(i,) + run_point(analysis, options, config, overrides, points[i]) for i in indices]


def run_study(path, client=None, chunk=None, config=None, overrides=None):
    """Runs the study on ``client`` (a ``dask.distributed.Client``; ``None``: in this process).
    Returns (header, rows) of the ``study.csv`` table, in canonical order."""
    analysis, options, vary = load_study(path)
    points = grid(vary)
    overrides = dict(overrides or {})
    if chunk is None:
        workers = len(client.scheduler_info()["workers"]) if client else 1
        chunk = max(1, math.ceil(len(points) / (4 * workers)))
    parts = chunks(len(points), chunk)
    if client is None:
        done = [run_chunk(analysis, options, config, overrides, points, r) for r in parts]
    else:
        futures = [
            client.submit(run_chunk, analysis, options, config, overrides, points, r, pure=False)
            for r in parts
        ]
        done = client.gather(futures)
    keys = [k for k, _ in vary]
    header, rows = None, []
    for index, cols, body in itertools.chain.from_iterable(done):
        if header is None:
            header = ["study_index"] + keys + list(cols)
        for r in body:
            rows.append([index] + [points[index][k] for k in keys] + list(r))
    return header or ["study_index"] + keys, rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("study")
    ap.add_argument("--out", default="study.csv")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--chunk", type=int, default=None, help="study points per Dask task")
    ap.add_argument("--config", default=None)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    a = ap.parse_args(argv)
    overrides = {}
    for s in a.set:
        k, _, v = s.partition("=")
        try:  # TOML value syntax, as --set; a bare word is a string
            overrides[k.strip()] = tomllib.loads(f"v = {v}")["v"]
        except tomllib.TOMLDecodeError:
            overrides[k.strip()] = v.strip()
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=a.workers, threads_per_worker=1) as cluster, Client(cluster) as client:
        header, rows = run_study(a.study, client, a.chunk, a.config, overrides)
    with open(a.out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    print(f"{len(rows)} rows of {len({r[0] for r in rows})} study points written to {a.out}")


if __name__ == "__main__":
    sys.exit(main())
