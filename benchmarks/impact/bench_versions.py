"""Whole collisions with two versions of the code, alternating, in one run (issue 24).

A change to the engine is measured on what a user waits for, a whole collision, against
the code before it: each version is a source tree (a checkout, e.g. ``git worktree add
--detach ../before HEAD~1``) whose ``sph`` package runs in a fresh process with that tree
first on ``PYTHONPATH``; the versions alternate for ``--repeats`` rounds, so the machine's
speed swings fall on both alike, and the best round of each is kept. One throw-away step
first loads (or compiles) the kernels; the timed loop is ``sim.step()`` to ``t_end``.

    python benchmarks/impact/bench_versions.py BEFORE_TREE AFTER_TREE [--scenes issue24 ...]
        [--threads 1 2] [--repeats 2] [-o benchmarks/impact/versions.json]

Scenes: ``issue24`` (the side-by-side impact with OpenSPH: intact basalt R_t = 10 km,
R_p = 2 km, 5 km/s, 45 deg, 1e4 target particles, no self-gravity, to 17.25 s),
``fig4_hydro`` (Jutzi 2015 Fig. 4, hydro target, 1e4, to 800 s, global steps) and
``fig4_hydro_individual`` (the same with individual time steps and the tree every 4 cycles).
The JSON has every round, with the neighbour-list builds and repairs, and a checksum of the
end state (sum of densities, the time reached) that shows whether the versions agree.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))      # benchmarks/: bench_machine
from bench_machine import cpu_model  # noqa: E402

FIG4 = ["impact.target_radius=100000", "impact.projectile_radius=27000", "impact.speed=3000",
        "impact.angle_deg=45", "impact.target_type=hydro", "impact.n_target=10000"]
SCENES = {  # name: (overrides, t_end)
    "issue24": (["impact.target_type=basalt_intact", "impact.target_radius=10000",
                 "impact.projectile_radius=2000", "impact.speed=5000", "impact.angle_deg=45",
                 "impact.n_target=10000", "gravity.self_gravity=false"], 17.25),
    "fig4_hydro": (FIG4, 800.0),
    "fig4_hydro_individual": (FIG4 + ["time.individual_steps=true", "gravity.substeps=4"],
                              800.0),
}
QUIET = ["output.snapshots=false", "output.xdmf=false", "stop.settle.enabled=false"]

CHILD = r"""
import json, sys, time
from sph.run import build_simulation
from sph.scene import load_scene
overrides, t_end = json.loads(sys.argv[1]), float(sys.argv[2])
scene = load_scene("impact", overrides)
warm = build_simulation(scene)
warm.initialise()
warm.step()
sim = build_simulation(scene)
sim.initialise()
start = time.perf_counter()
while sim.time < t_end:
    sim.step()
wall = time.perf_counter() - start
print(json.dumps({"loop_wall_s": wall, "steps": sim.step_count, "t_reached": sim.time,
                  "n_particles": int(sim.particles.n),
                  "neighbour_builds": int(sim.neighbours.builds),
                  "neighbour_repairs": int(sim.neighbours.repairs),
                  "density_sum": float(sim.particles.density.sum())}))
"""


def run_one(tree, overrides, t_end, threads):
    env = dict(os.environ, PYTHONPATH=os.path.abspath(tree), NUMBA_NUM_THREADS=str(threads))
    out = subprocess.run([sys.executable, "-c", CHILD, json.dumps(overrides), str(t_end)],
                         env=env, capture_output=True, text=True, check=True, cwd=tree)
    return json.loads(out.stdout.strip().splitlines()[-1])


def git_commit(tree):
    try:
        return subprocess.run(["git", "-C", tree, "rev-parse", "--short", "HEAD"],
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before", help="source tree of the code before the change")
    ap.add_argument("after", help="source tree of the code after it")
    ap.add_argument("--scenes", nargs="+", default=list(SCENES), choices=list(SCENES))
    ap.add_argument("--threads", type=int, nargs="+", default=[1])
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("-o", "--output", default=os.path.join(HERE, "versions.json"))
    args = ap.parse_args(argv)
    trees = {"before": args.before, "after": args.after}
    rows = []
    for rnd in range(args.repeats):
        for scene in args.scenes:
            overrides, t_end = SCENES[scene]
            for threads in args.threads:
                for version, tree in trees.items():
                    r = run_one(tree, overrides + QUIET, t_end, threads)
                    r.update(scene=scene, threads=threads, version=version, round=rnd)
                    rows.append(r)
                    print(json.dumps(r), flush=True)
    table = []
    for scene in args.scenes:
        for threads in args.threads:
            best = {v: min(r["loop_wall_s"] for r in rows if r["scene"] == scene
                           and r["threads"] == threads and r["version"] == v) for v in trees}
            table.append({"scene": scene, "threads": threads, "before_s": best["before"],
                          "after_s": best["after"], "speedup": best["before"] / best["after"]})
            print(f"{scene:24s} {threads} thr  before {best['before']:7.2f} s  after "
                  f"{best['after']:7.2f} s  x{best['before'] / best['after']:.2f}")
    json.dump({"benchmark": "whole collisions, two code versions alternating (issue 24)",
               "machine": {"cpu": cpu_model(), "nproc": os.cpu_count()},
               "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
               "versions": {v: {"tree": t, "commit": git_commit(t)} for v, t in trees.items()},
               "method": "fresh process per run, versions alternating, best of the rounds",
               "table": table, "rows": rows}, open(args.output, "w"), indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
