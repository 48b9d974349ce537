"""Time of the SPH pair loops on a mid-impact state, for several commits in one run.

The issue-24 impact (intact basalt R_t = 10 km, basalt projectile R_p = 2 km, 5 km/s,
45 deg, 10,080 particles, no self-gravity) is run for ``--steps`` steps (t ~ 2.3 s at 100:
the projectile is inside the target, damage is growing), then the scheme's density pass
and force pass are timed on that state, best of 15 calls, three rounds. Each commit runs
in its own fresh process from a git worktree (``PYTHONPATH`` = the worktree), the commits
alternate over ``--repeats`` rounds, so the ratios are measured in one run on one machine.

    python benchmarks/core/bench_pair_loops.py [--commits 25a15e4 HEAD] [--threads 1 2]
                                               [--repeats 2] [--steps 100]

Writes benchmarks/core/pair_loops.json.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))      # benchmarks/: bench_machine
from bench_machine import cpu_model  # noqa: E402
ROOT = os.path.dirname(os.path.dirname(HERE))

CHILD = r"""
import json, sys, time
import numpy as np
from sph.scene import load_scene
from sph.run import build_simulation
steps = int(sys.argv[1])
scene = load_scene("impact", [
    "impact.target_type=basalt_intact", "impact.target_radius=10000",
    "impact.projectile_radius=2000", "impact.speed=5000", "impact.angle_deg=45",
    "impact.n_target=10000", "output.snapshots=false", "output.xdmf=false",
    "stop.settle.enabled=false", "gravity.self_gravity=false"])
sim = build_simulation(scene)
sim.initialise()
for _ in range(steps):
    sim.step()
sim.compute_rates()
def best(f, calls=15):
    b = np.inf
    for _ in range(calls):
        s = time.perf_counter(); f(); b = min(b, time.perf_counter() - s)
    return b
d = min(best(lambda: sim.scheme.density_pass(sim)) for _ in range(3))
f = min(best(lambda: sim.scheme.force_pass(sim)) for _ in range(3))
print(json.dumps({"n": int(sim.particles.n), "t": float(sim.time),
                  "candidates": int(sim.neighbours.neighbour_count.sum()),
                  "pairs": int(sim.pair_count.sum()), "density_s": d, "force_s": f}))
"""


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--commits", nargs="+", default=["HEAD"])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--out", default=os.path.join(HERE, "pair_loops.json"))
    args = ap.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory() as work:
        trees = {}
        for rev in args.commits:
            sha = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", rev],
                                 capture_output=True, text=True, check=True).stdout.strip()
            path = os.path.join(work, sha)
            subprocess.run(["git", "-C", ROOT, "worktree", "add", "--detach", path, sha],
                           capture_output=True, check=True)
            trees[sha] = path
        try:
            for rnd in range(-1, args.repeats):          # round -1 compiles (discarded)
                for th in args.threads:
                    for sha, path in trees.items():
                        env = dict(os.environ, PYTHONPATH=path, NUMBA_NUM_THREADS=str(th))
                        out = subprocess.run([sys.executable, "-c", CHILD, str(args.steps)],
                                             env=env, capture_output=True, text=True,
                                             cwd=path)
                        if out.returncode != 0:
                            raise RuntimeError(out.stderr[-2000:])
                        if rnd < 0:
                            continue
                        r = json.loads(out.stdout.strip().splitlines()[-1])
                        r.update(commit=sha, threads=th, round=rnd)
                        rows.append(r)
                        print(f"round {rnd} {sha} {th} thr density {r['density_s']*1e3:.2f} ms"
                              f"  force {r['force_s']*1e3:.2f} ms", flush=True)
        finally:
            for path in trees.values():
                subprocess.run(["git", "-C", ROOT, "worktree", "remove", "--force", path],
                               capture_output=True)
    table = []
    for th in args.threads:
        for sha in trees:
            sel = [r for r in rows if r["commit"] == sha and r["threads"] == th]
            d = min(r["density_s"] for r in sel)
            f = min(r["force_s"] for r in sel)
            c = sel[0]["candidates"]
            table.append({"commit": sha, "threads": th, "density_ms": d * 1e3,
                          "force_ms": f * 1e3, "density_ns_per_candidate": d / c * 1e9,
                          "force_ns_per_candidate": f / c * 1e9,
                          "candidates_per_particle": c / sel[0]["n"],
                          "pairs_per_particle": sel[0]["pairs"] / sel[0]["n"]})
    result = {"benchmark": "pair loops on a mid-impact state",
              "machine": {"cpu": cpu_model(), "nproc": os.cpu_count(),
                          "python": platform.python_version()},
              "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
              "method": "fresh process per commit and thread count, commits alternating, "
                        "best of 15 calls x 3 per process, best over the rounds",
              "table": table, "rows": rows}
    with open(args.out, "w") as fh:
        json.dump(result, fh, indent=1)
    print("| commit | threads | density pass (ms) | force pass (ms) | ns per candidate (d / f) |")
    print("|---|---|---|---|---|")
    for t in table:
        print(f"| {t['commit']} | {t['threads']} | {t['density_ms']:.2f} | {t['force_ms']:.2f} "
              f"| {t['density_ns_per_candidate']:.1f} / {t['force_ns_per_candidate']:.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
