"""Throughput of the SPH core: pair interactions and particle-steps per second.

A uniform 3D lattice of gas (or of basalt with strength on) with small random velocities,
N = 1e4 and 1e5, on 1 and 2 threads. Each configuration runs in a fresh process (so the
thread count is set before Numba starts); the kernels come from the on-disk cache and the
first steps are discarded (warm-up), then whole steps are timed. Each configuration runs
with the neighbour lists rebuilt every step (skin 0) and with the default Verlet skin 0.1;
"pairs" are the pairs inside the support (skin candidates are not counted). The lattice is
a free block, so its surface expands: a few surface particles leave their skin about every
other step, and their lists are repaired (a full rebuild only when more than
``sph.neighbours.MAX_REPAIRED_FRACTION`` of the particles do).
The best (and the median) of ``--repeats`` fresh processes is kept; the repeats go
round-robin over the configurations, so that the speed swings of the virtual machine
(identical steps vary by up to 1.7x here) fall on every configuration alike.

    python benchmarks/core/bench_throughput.py [--sizes 10000 100000] [--threads 1 2]
                                               [--skins 0 0.1] [--repeats 5]
                                               [--steps 40 15]

Writes benchmarks/core/throughput.json.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))

CHILD = r"""
import json, sys, time
import numpy as np
import numba
from sph.scene import load_scene
from sph.run import build_simulation
from sph.particles import Particles

n_side, physics, steps, skin = int(sys.argv[1]), sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
if physics == "hydro":
    scene = load_scene("sedov", [f"initial_conditions.parameters.n_per_side={n_side}",
                                 "initial_conditions.parameters.energy=1.0e-6",
                                 f"smoothing.neighbour_skin={skin}"])
else:
    scene = load_scene({
        "name": "solid_block", "dim": 3, "density": "continuity",
        "strength": {"enabled": True},
        "materials": {"rock": {"library": "basalt", "overrides": {"damage_model": "none"}}},
        "initial_conditions": {"generator": "sedov", "parameters": {
            "n_per_side": n_side, "density": 2700.0, "energy": 1.0e-6,
            "ambient_pressure": 1.0}},
        "stop": {"t_end": 1.0}}, [f"smoothing.neighbour_skin={skin}"])
sim = build_simulation(scene)
rng = np.random.default_rng(0)
sim.particles.velocity[:] = 1e-3 * rng.standard_normal(sim.particles.velocity.shape)
sim.initialise()
for _ in range(3):
    sim.step()
pairs0 = sim.pair_interactions
sph0 = sim.sph_seconds
builds0 = sim.neighbours.builds
repairs0 = sim.neighbours.repairs
t0 = time.perf_counter()
for _ in range(steps):
    sim.step()
wall = time.perf_counter() - t0
pairs = sim.pair_interactions - pairs0
print(json.dumps({"n": sim.particles.n, "physics": physics, "threads": numba.get_num_threads(),
                  "neighbour_skin": skin, "steps": steps,
                  "neighbour_builds": sim.neighbours.builds - builds0,
                  "neighbour_repairs": sim.neighbours.repairs - repairs0, "wall_s": wall,
                  "mean_neighbours": float(sim.pair_count.mean()),
                  "mean_list_length": float(sim.neighbours.neighbour_count.mean()),
                  "pair_interactions_per_s": pairs / wall,
                  "pair_interactions_per_s_sph_only": pairs / (sim.sph_seconds - sph0),
                  "particle_steps_per_s": sim.particles.n * steps / wall}))
"""


def machine():
    model = ""
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
        for line in out.splitlines():
            if line.startswith("Model name"):
                model = line.split(":", 1)[1].strip()
    except OSError:
        pass
    return {"cpu": model or platform.processor(), "nproc": os.cpu_count(),
            "python": platform.python_version()}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 100_000])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--physics", nargs="+", default=["hydro", "solid"])
    ap.add_argument("--skins", type=float, nargs="+", default=[0.0, 0.1])
    ap.add_argument("--repeats", type=int, default=5,
                    help="fresh processes per configuration; the best is kept (shared VM)")
    ap.add_argument("--steps", type=int, nargs=2, default=[40, 15], metavar=("SMALL", "LARGE"),
                    help="timed steps for N <= 20000 and above")
    args = ap.parse_args()
    configs = []
    for physics in args.physics:
        for n in args.sizes:
            n_side = round(n ** (1 / 3))
            steps = args.steps[0] if n <= 20_000 else args.steps[1]
            for skin in args.skins:
                for threads in args.threads:
                    configs.append((physics, n_side, steps, skin, threads))
    tries = {c: [] for c in configs}
    # Round-robin over the configurations, so that a slow spell of the (virtual) machine
    # hits every configuration alike instead of the one that happens to run then.
    for _ in range(args.repeats):
        for c in configs:
            physics, n_side, steps, skin, threads = c
            env = dict(os.environ, NUMBA_NUM_THREADS=str(threads))
            out = subprocess.run([sys.executable, "-c", CHILD, str(n_side), physics,
                                  str(steps), str(skin)],
                                 capture_output=True, text=True, env=env, check=True)
            tries[c].append(json.loads(out.stdout.strip().splitlines()[-1]))
    rows = []
    for c in configs:
        runs = tries[c]
        row = dict(max(runs, key=lambda r: r["pair_interactions_per_s"]))
        rates = sorted(r["pair_interactions_per_s"] for r in runs)
        row["repeats"] = len(runs)
        row["pair_interactions_per_s_all"] = rates
        row["pair_interactions_per_s_median"] = rates[len(rates) // 2]
        row["load_average_1min"] = os.getloadavg()[0]
        rows.append(row)
        print(json.dumps({k: v for k, v in row.items() if k != "pair_interactions_per_s_all"}))
    result = {"benchmark": "throughput", "machine": machine(),
              "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
              "method": "best (and median) of the fresh processes per configuration, "
                        "configurations interleaved round-robin", "rows": rows}
    with open(os.path.join(HERE, "throughput.json"), "w") as f:
        json.dump(result, f, indent=2)


if __name__ == "__main__":
    main()
