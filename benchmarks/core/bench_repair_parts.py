"""The parts of one neighbour-list repair, timed apart: the cell sort of the records, the
fill of the repaired lists, the incoming table and the appends to the halo (issue 24).

The scene of ``bench_repair.py`` (a 1e5-particle lattice ball, skin 0.1, a fraction f of
the particles moved by twice their skin allowance, compact or scattered); each part is
called as ``NeighbourList._repair`` calls it, and a full build of the same state is timed
beside it. Best of ``--repeats``. Run it with each source tree first on ``PYTHONPATH`` to
compare versions:

    PYTHONPATH=TREE NUMBA_NUM_THREADS=1 python benchmarks/core/bench_repair_parts.py
        [--n 100000] [--fractions 0.01 0.05] [-o parts.json]
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))   # benchmarks/: bench_machine
sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_machine import machine_record  # noqa: E402
from bench_repair import ball  # noqa: E402

from sph import neighbours as nb  # noqa: E402
from sph.kernels import SUPPORT  # noqa: E402


def parts(n: int, fraction: float, layout: str, repeats: int) -> dict:
    pos, h = ball(n)
    skin = nb.DEFAULT_NEIGHBOUR_SKIN
    allowance = skin * 0.5 * SUPPORT * h
    k = max(1, int(fraction * n))
    if layout == "compact":
        moved = np.argsort(pos[:, 2])[-k:]
    else:
        moved = np.random.default_rng(3).choice(n, size=k, replace=False)
    which = np.sort(moved)
    new = pos.copy()
    new[which, 0] += 2.0 * allowance[which]
    best: dict = {}
    for _ in range(repeats):
        nl = nb.NeighbourList(n, skin=skin)
        nl.update(pos, h, 3)
        nl._position_at_build[which] = new[which]
        nl._reach_at_build[which] = 0.5 * SUPPORT * (1.0 + skin) * h[which]
        records, reach = nl._position_at_build, nl._reach_at_build
        t = [time.perf_counter()]
        cells = nb.build_cells(records, reach, 3)
        t.append(time.perf_counter())
        is_repaired = np.zeros(n, dtype=np.bool_)
        is_repaired[which] = True
        nb._fill_neighbours(records, reach, 3, *cells, 1.0, nl.neighbours, nl.neighbour_start,
                            nl.neighbour_count, is_repaired)
        t.append(time.perf_counter())
        start, source = nb._incoming(which, is_repaired, nl.neighbours, nl.neighbour_start,
                                     nl.neighbour_count)
        t.append(time.perf_counter())
        nb._insert_incoming(start, source, nl.neighbours, nl.neighbour_start,
                            nl.neighbour_count)
        t.append(time.perf_counter())
        nl.build(new, h, 3)
        t.append(time.perf_counter())
        for name, a in zip(("cells_s", "fill_s", "incoming_s", "insert_s", "full_build_s"),
                           range(5)):
            best[name] = min(best.get(name, np.inf), t[a + 1] - t[a])
    return {"n": n, "fraction": fraction, "layout": layout, "moved": int(k), **best}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--fractions", type=float, nargs="+", default=[0.01, 0.05])
    ap.add_argument("--repeats", type=int, default=4)
    ap.add_argument("-o", "--output", default=None)
    args = ap.parse_args()
    small = ball(2000)
    nb.NeighbourList(2000, skin=0.1).update(*small, 3)          # compile / load the kernels
    rows = [parts(args.n, f, layout, args.repeats)
            for layout in ("compact", "scattered") for f in args.fractions]
    for r in rows:
        print(f"{r['layout']:9s} f={r['fraction']:.2f}  " + "  ".join(
            f"{key[:-2]} {r[key] * 1e3:.2f} ms" for key in
            ("cells_s", "fill_s", "incoming_s", "insert_s", "full_build_s")))
    result = {"benchmark": "the parts of a neighbour-list repair (sph.neighbours)",
              "units": "SI", "source_tree": os.path.dirname(nb.__file__),
              "machine": machine_record(), "rows": rows}
    if args.output:
        Path(args.output).write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()
