#!/usr/bin/env python
"""Memory per particle of an impact (issue 13 item 5): peak resident set size of a fresh
process that builds the Figure-4 impact scene at N target particles, initialises it (one
rate evaluation: neighbour lists, density, forces, tree gravity) and takes one step.

    python benchmarks/memory/bench_memory.py [--n 100000 1000000] [--out results.json]

Bytes per particle = (peak RSS at N - peak RSS of the same process at N_ref) / (N - N_ref), so
the interpreter, NumPy, Numba and the compiled kernels (the baseline, measured at N_ref = 2000)
are left out. Each N runs in its own process (ru_maxrss is a high-water mark).
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time

CHILD = r"""
import json, resource, sys, time
from sph.run import build_simulation
from sph.scene import load_scene
n = int(sys.argv[1])
scene = load_scene("impact", [f"impact.n_target={n}", "impact.target_radius=100000",
                              "impact.projectile_radius=27000", "impact.target_type=hydro",
                              "output.snapshots=false"])
t0 = time.perf_counter()
sim = build_simulation(scene)
sim.initialise()
sim.step()
wall = time.perf_counter() - t0
print(json.dumps({"n_particles": sim.particles.n, "peak_rss_bytes":
                  resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
                  "build_initialise_step_s": wall,
                  "neighbour_capacity": int(sim.neighbours.capacity) if hasattr(sim.neighbours, "capacity") else None,
                  "mean_neighbours": float(sim.pair_count.mean())}))
"""


def measure(n: int) -> dict:
    out = subprocess.run([sys.executable, "-c", CHILD, str(n)], capture_output=True, text=True,
                         check=True, env=dict(os.environ, NUMBA_NUM_THREADS="1"))
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, nargs="+", default=[100000, 1000000])
    parser.add_argument("--reference", type=int, default=2000)
    parser.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "results.json"))
    args = parser.parse_args(argv)
    ref = measure(args.reference)
    rows = []
    for n in args.n:
        row = measure(n)
        row["bytes_per_particle"] = ((row["peak_rss_bytes"] - ref["peak_rss_bytes"])
                                     / (row["n_particles"] - ref["n_particles"]))
        rows.append(row)
        print(json.dumps(row))
    cpu = "unknown"
    try:
        cpu = next(line.split(":", 1)[1].strip() for line in
                   subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines()
                   if line.startswith("Model name"))
    except (StopIteration, OSError):
        pass
    doc = {"benchmark": "peak RSS per particle, Jutzi 2015 Fig. 4 impact (hydro target, self-gravity)",
           "units": "bytes", "machine": {"cpu": cpu, "platform": platform.platform(),
                                         "nproc": os.cpu_count(), "numba_threads": 1},
           "date_utc": time.strftime("%Y-%m-%dT%H:%MZ", time.gmtime()),
           "reference": ref, "rows": rows}
    with open(args.out, "w") as f:
        json.dump(doc, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
