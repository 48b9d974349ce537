"""Tree gravity before and after issue 13 (item 3), interleaved in one process.

Usage (from the repository root):

    NUMBA_NUM_THREADS=2 .venv/bin/python benchmarks/gravity/bench_before_after.py \
        [--baseline 4ffe3a5] [--debris final.h5] [--repeats 5] [-o before_after.json]

The baseline ``sph/gravity/tree.py`` is taken from git (``git show REV:sph/gravity/tree.py``)
into a temporary directory and imported under another name next to the current one; both
compute the same field (checked: the forces agree bit for bit), and every repeat times
baseline and current, 1 and 2 threads, one after the other, so that the load of a shared
machine hits all four alike. Reported: best and median wall time and median CPU time
(process_time, all threads) of one full evaluation (build + moments + walk).
"""
from __future__ import annotations

import argparse
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, ROOT)
sys.path.insert(0, HERE)

import numba  # noqa: E402

from bench_gravity import G, clumpy_field, debris_state, machine, uniform_sphere  # noqa: E402
from sph.gravity import tree as current  # noqa: E402


def load_baseline(revision, directory):
    source = subprocess.run(["git", "-C", ROOT, "show", f"{revision}:sph/gravity/tree.py"],
                            capture_output=True, text=True, check=True).stdout
    path = os.path.join(directory, "tree_baseline.py")
    with open(path, "w") as fh:
        fh.write(source)
    spec = importlib.util.spec_from_file_location("tree_baseline", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def compare(name, position, mass, h, baseline, repeats):
    n = position.shape[0]
    versions = {"baseline": baseline, "current": current}
    out = {(v, t): np.empty((n, 3)) for v in versions for t in (1, 2)}
    pot = np.empty(n)
    wall = {key: [] for key in out}
    cpu = {key: [] for key in out}
    for key in out:    # warm-up (compile or cache load)
        versions[key[0]].compute_gravity(position, mass, h, G, 0.5, out[key], pot)
    for _ in range(repeats):
        for key in out:
            numba.set_num_threads(key[1])
            c0 = time.process_time()
            t0 = time.perf_counter()
            versions[key[0]].compute_gravity(position, mass, h, G, 0.5, out[key], pot)
            wall[key].append(time.perf_counter() - t0)
            cpu[key].append(time.process_time() - c0)
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    same = all(np.array_equal(out[("baseline", 1)], a) for a in out.values())
    rows = []
    for (version, threads) in out:
        row = {"distribution": name, "n": int(n), "version": version, "threads": threads,
               "repeats": repeats, "wall_best_s": float(np.min(wall[(version, threads)])),
               "wall_median_s": float(np.median(wall[(version, threads)])),
               "cpu_median_s": float(np.median(cpu[(version, threads)])),
               "forces_bitwise_equal_across_versions_and_threads": bool(same),
               "load_average_1min": os.getloadavg()[0]}
        rows.append(row)
        print(json.dumps(row), flush=True)
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--baseline", default="4ffe3a5")
    parser.add_argument("--debris")
    parser.add_argument("--n", type=float, default=1e5)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("-o", "--output", default=os.path.join(HERE, "before_after.json"))
    args = parser.parse_args()
    n = int(args.n)
    fields = {"uniform_sphere": uniform_sphere(n), "clumpy_debris": clumpy_field(n)}
    if args.debris:
        fields["impact_debris"] = debris_state(args.debris)[:3]
    report = {"machine": machine(), "baseline_revision": args.baseline, "theta": 0.5,
              "results": []}
    with tempfile.TemporaryDirectory() as directory:
        baseline = load_baseline(args.baseline, directory)
        for name, (position, mass, h) in fields.items():
            report["results"] += compare(name, position, mass, h, baseline, args.repeats)
    with open(args.output, "w") as fh:
        json.dump(report, fh, indent=1)
    print("wrote", args.output)


if __name__ == "__main__":
    main()
