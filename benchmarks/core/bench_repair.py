"""Neighbour-list repair against a full rebuild: the cost of each against the fraction of
particles that left their skin, which sets ``sph.neighbours.MAX_REPAIRED_FRACTION``.

A body of N particles (a lattice ball with 1 % jitter, h = 1.3 spacings) gets lists with
the default skin 0.1; then a fraction f of the particles is moved by twice its skin
allowance, either a compact cap of the ball (an impactor, a shocked region: the particles
nearest one pole) or scattered at random (the worst case: every repaired particle has a
halo of its own), and ``NeighbourList.update`` repairs (the threshold lifted for the
measurement); the same state is then rebuilt from scratch. Each timing is the best of ``--repeats``; kernels are warmed first.

    NUMBA_NUM_THREADS=2 python benchmarks/core/bench_repair.py [--n 100000]
        [--fractions 0.01 0.05 0.1 0.25 0.5] [-o benchmarks/core/repair.json]
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))   # benchmarks/: bench_machine
from bench_machine import machine_record  # noqa: E402

from sph import neighbours  # noqa: E402
from sph.kernels import SUPPORT  # noqa: E402
from sph.neighbours import DEFAULT_NEIGHBOUR_SKIN, NeighbourList  # noqa: E402


def ball(n: int, seed: int = 1):
    side = int(np.ceil((6 * n / np.pi) ** (1 / 3))) + 2
    g = (np.arange(side) - (side - 1) / 2.0)
    x = np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)
    x = x[np.argsort(np.linalg.norm(x, axis=1))[:n]]
    rng = np.random.default_rng(seed)
    x = x + 0.01 * rng.standard_normal(x.shape)
    return np.ascontiguousarray(x), np.full(n, 1.3)


def measure(n: int, fraction: float, layout: str, repeats: int) -> dict:
    pos, h = ball(n)
    skin = DEFAULT_NEIGHBOUR_SKIN
    allowance = skin * 0.5 * SUPPORT * h
    k = max(1, int(fraction * n))
    rng = np.random.default_rng(3)
    if layout == "compact":
        moved = np.argsort(pos[:, 2])[-k:]
    else:
        moved = rng.choice(n, size=k, replace=False)
    new = pos.copy()
    new[moved, 0] += 2.0 * allowance[moved]

    def update_time(full_build: bool):
        nl = NeighbourList(n, skin=skin)
        nl.update(pos, h, 3)
        start = time.perf_counter()
        if full_build:
            nl.build(new, h, 3)
        else:
            nl.update(new, h, 3)
        return time.perf_counter() - start, "repair" if nl.builds == 1 else "build"

    repairs = [update_time(False) for _ in range(repeats)]
    best_repair, kind = min(repairs)[0], repairs[0][1]
    best_build = min(update_time(True)[0] for _ in range(repeats))
    return {"n": n, "fraction": fraction, "layout": layout, "moved": int(k),
            "update_kind": kind, "update_s": best_repair, "full_build_s": best_build,
            "update_over_build": best_repair / best_build}


def main(argv=None) -> int:
    import numba
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100000)
    ap.add_argument("--fractions", type=float, nargs="+", default=[0.01, 0.05, 0.1, 0.25])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("-o", "--output", default="benchmarks/core/repair.json")
    args = ap.parse_args(argv)
    # measure the repair beyond the threshold too: that is what the threshold is chosen by
    neighbours.MAX_REPAIRED_FRACTION = 1.0
    measure(2000, 0.1, "compact", 1)                 # warm the kernels
    rows = []
    for layout in ("compact", "scattered"):
        for f in args.fractions:
            rows.append(measure(args.n, f, layout, args.repeats))
            print(json.dumps(rows[-1]), flush=True)
    Path(args.output).write_text(json.dumps({
        "benchmark": "neighbour-list repair vs full build (sph.neighbours)", "units": "SI",
        "note": "MAX_REPAIRED_FRACTION set to 1 for the measurement, so every row repairs",
        "machine": machine_record(), "numba_threads": numba.get_num_threads(),
        "date_utc": time.strftime("%Y-%m-%dT%H:%MZ", time.gmtime()), "rows": rows}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
