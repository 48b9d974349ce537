#!/usr/bin/env python
"""Memory per particle of an impact (issue 13 item 5): peak resident set size of a fresh
process that builds the Figure-4 impact scene at N target particles, initialises it (one
rate evaluation: neighbour lists, density, forces, tree gravity) and takes one step.

    python benchmarks/memory/bench_memory.py [--n 100000 1000000] [--out results.json]
    python benchmarks/memory/bench_memory.py --n 100000 --set impact.target_type=friction \
        --out results_friction.json        # the other physics (issue 25 item 1)

With ``--full-run`` the child runs ``sph run impact`` itself for 4 steps with a checkpoint
every 2 and snapshots on (the run loop's copy of the last good state, the checkpoint and
snapshot writes included): the peak a real run reaches, which is what ``sph.resources``
estimates before a run (issue 25 item 1).

Bytes per particle = (peak RSS at N - peak RSS of the same process at N_ref) / (N - N_ref), so
the interpreter, NumPy, Numba and the compiled kernels (the baseline, measured at N_ref = 2000)
are left out. Each N runs in its own process (ru_maxrss is a high-water mark), after a
warm-up run at N_ref that fills the Numba cache (compiling peaks higher than loading).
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
                              "output.snapshots=false"] + sys.argv[2:])
t0 = time.perf_counter()
sim = build_simulation(scene)
sim.initialise()
sim.step()
wall = time.perf_counter() - t0
print(json.dumps({"n_particles": sim.particles.n, "peak_rss_bytes":
                  resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
                  "build_initialise_step_s": wall,
                  "neighbour_slots_per_particle": sim.neighbours.slots / sim.particles.n,
                  "mean_neighbours": float(sim.pair_count.mean())}))
"""

CHILD_RUN = r"""
import json, os, resource, sys, tempfile, time
from sph.cli import main
n = int(sys.argv[1])
out = os.path.join(tempfile.mkdtemp(), "run")
t0 = time.perf_counter()
status = main(["run", "impact", "-o", out] + [w for s in [
    f"impact.n_target={n}", "impact.target_radius=100000", "impact.projectile_radius=27000",
    "impact.target_type=hydro", "stop.max_steps=4", "output.checkpoint_interval_steps=2",
    "output.snapshot_interval=1e-9"] + sys.argv[2:] for w in ("--set", s)])
wall = time.perf_counter() - t0
summary = json.load(open(os.path.join(out, "summary.json")))
print(json.dumps({"n_particles": summary["n_particles"], "status": status,
                  "peak_rss_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
                  "build_initialise_step_s": wall,
                  "mean_neighbours": summary["mean_neighbours"]}))
"""


def measure(n: int, sets=(), full_run=False, cache_dir=None) -> dict:
    env = dict(os.environ, NUMBA_NUM_THREADS="1", SPH_MEMORY_LIMIT="none")
    if cache_dir:
        env["NUMBA_CACHE_DIR"] = cache_dir
    out = subprocess.run([sys.executable, "-c", CHILD_RUN if full_run else CHILD, str(n), *sets],
                         capture_output=True, text=True, check=True, env=env)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, nargs="+", default=[100000, 1000000])
    parser.add_argument("--reference", type=int, default=2000)
    parser.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "results.json"))
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="scene override after the Fig.-4 ones (e.g. impact.target_type=friction)")
    parser.add_argument("--cold", action="store_true",
                        help="also measure the reference with an empty Numba cache (a first "
                             "run compiles every kernel: its peak is the baseline to plan for)")
    parser.add_argument("--full-run", action="store_true",
                        help="measure `sph run impact` for 4 steps (checkpoint, snapshots)")
    args = parser.parse_args(argv)
    # a first run fills the Numba cache for this configuration: a process that compiles
    # kernels peaks higher (LLVM) than one that loads them, which would inflate the baseline
    measure(args.reference, args.set, args.full_run)
    ref = measure(args.reference, args.set, args.full_run)
    cold = None
    if args.cold:
        import tempfile
        with tempfile.TemporaryDirectory() as cache:
            cold = measure(args.reference, args.set, args.full_run, cache_dir=cache)
    rows = []
    for n in args.n:
        row = measure(n, args.set, args.full_run)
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
    doc = {"benchmark": "peak RSS per particle, Jutzi 2015 Fig. 4 impact (hydro target, self-gravity)"
                        + (f", with {' '.join(args.set)}" if args.set else ""),
           "overrides": args.set, "full_run": args.full_run,
           "units": "bytes", "machine": {"cpu": cpu, "platform": platform.platform(),
                                         "nproc": os.cpu_count(), "numba_threads": 1},
           "date_utc": time.strftime("%Y-%m-%dT%H:%MZ", time.gmtime()),
           "reference": ref, "cold_reference": cold, "rows": rows}
    with open(args.out, "w") as f:
        json.dump(doc, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
