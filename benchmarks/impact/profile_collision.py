"""Where a whole collision spends its time: the compiled kernels' share of the run (issue 24).

Runs one collision step by step under cProfile (the kernels are compiled calls, so each
shows as one entry with its own time) and writes the kernels that take more than 0.5 % of
the run, with their call counts, and the neighbour-list statistics. Two scenes:

* ``issue24``: the issue-24 impact (intact basalt R_t = 10 km, basalt R_p = 2 km, 5 km/s,
  45 deg, ~1e4 target particles, no self-gravity) to t = 17.25 s, the run of the
  side-by-side table with OpenSPH;
* ``fig4``: the Jutzi (2015) Fig. 4 collision (R_t = 100 km, R_p = 27 km, 3 km/s, 45 deg,
  self-gravity) of one target type at ``--n`` target particles to 800 s.

    NUMBA_NUM_THREADS=1 python benchmarks/impact/profile_collision.py issue24
    NUMBA_NUM_THREADS=1 python benchmarks/impact/profile_collision.py fig4 --type friction
    NUMBA_NUM_THREADS=1 python benchmarks/impact/profile_collision.py fig4 --type hydro \
        --set time.individual_steps=true --set gravity.substeps=4    # individual steps

Appends its row to ``benchmarks/impact/profile.json`` (compile time is excluded: a
throw-away copy of the same scene steps first until it has repaired its lists once).
"""
from __future__ import annotations

import argparse
import cProfile
import json
import os
import platform
import pstats
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))      # benchmarks/: bench_machine
from bench_machine import cpu_model  # noqa: E402

ISSUE24 = ["impact.target_type=basalt_intact", "impact.target_radius=10000",
           "impact.projectile_radius=2000", "impact.speed=5000", "impact.angle_deg=45",
           "impact.n_target=10000", "gravity.self_gravity=false"]
#: the most throw-away steps taken to reach a first neighbour-list repair before profiling
WARM_STEPS_MAX = 200
QUIET = ["output.snapshots=false", "output.xdmf=false", "stop.settle.enabled=false"]


def fig4(target_type, n):
    return ["impact.target_radius=100000", "impact.projectile_radius=27000",
            "impact.speed=3000", "impact.angle_deg=45", f"impact.target_type={target_type}",
            f"impact.n_target={n}"]


def simulation(overrides):
    from sph.scene import load_scene
    from sph.run import build_simulation
    sim = build_simulation(load_scene("impact", overrides + QUIET))
    sim.initialise()
    return sim


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene", choices=["issue24", "fig4"])
    ap.add_argument("--type", default="friction", help="fig4: the target type")
    ap.add_argument("--n", type=int, default=10000, help="fig4: target particles")
    ap.add_argument("--set", action="append", default=[], dest="sets", metavar="KEY=VALUE",
                    help="extra scene override (repeatable), e.g. time.individual_steps=true")
    ap.add_argument("--t-end", type=float, default=None,
                    help="model time to profile to (default: the scene's, 17.25 s or 800 s)")
    ap.add_argument("-o", "--output", default=os.path.join(HERE, "profile.json"))
    args = ap.parse_args(argv)
    overrides, t_end = ((ISSUE24, 17.25) if args.scene == "issue24"
                        else (fig4(args.type, args.n), 800.0))
    overrides = overrides + args.sets
    t_end = args.t_end if args.t_end is not None else t_end
    # compile (or load) every kernel of the scene outside the profile: step a throw-away
    # copy until it has repaired its neighbour lists once, so the repair kernels (which the
    # first step does not call) and the state check are compiled too; otherwise the first run after a source
    # edit compiled them inside the timed loop
    warm = simulation(overrides)
    warm.step()
    warm.check()
    while warm.neighbours.repairs == 0 and warm.step_count < WARM_STEPS_MAX:
        warm.step()
    sim = simulation(overrides)
    profile = cProfile.Profile()
    start = time.perf_counter()
    profile.enable()
    while sim.time < t_end:
        sim.step()
        sim.check()
    profile.disable()
    wall = time.perf_counter() - start
    stats = pstats.Stats(profile).stats
    rows = []
    for (path, line, name), (_, calls, own, _, _) in stats.items():
        if own > 0.005 * wall:
            rows.append({"function": name, "module": os.path.relpath(path, os.getcwd())
                         if path.startswith(os.getcwd()) else os.path.basename(path),
                         "calls": int(calls), "seconds": own, "share": own / wall})
    rows.sort(key=lambda r: -r["seconds"])
    nb = sim.neighbours
    row = {"scene": args.scene, "target_type": args.type if args.scene == "fig4" else None,
           "extra_sets": list(args.sets),
           "n_particles": int(sim.particles.n), "t_end_s": float(sim.time),
           "steps": int(sim.step_count), "wall_s": wall,
           "threads": int(os.environ.get("NUMBA_NUM_THREADS", os.cpu_count())),
           "neighbour_builds": int(nb.builds), "neighbour_repairs": int(nb.repairs),
           "candidates_per_particle": float(nb.neighbour_count.mean()),
           "kernels": rows,
           "date_utc": time.strftime("%Y-%m-%d %H:%M", time.gmtime())}
    for r in rows:
        print(f"{r['share']:6.1%} {r['seconds']:8.2f} s {r['calls']:6d} x  {r['function']}")
    print(f"{row['steps']} steps, {wall:.1f} s")
    doc = (json.load(open(args.output)) if os.path.exists(args.output)
           else {"benchmark": "kernel shares of a whole collision (cProfile)",
                 "rows": []})
    doc["machine"] = {"cpu": cpu_model(), "nproc": os.cpu_count(),
                      "python": platform.python_version()}
    doc["rows"] = [r for r in doc["rows"]
                   if (r["scene"], r["target_type"], r["n_particles"], r["threads"],
                       r.get("extra_sets", []), round(r["t_end_s"]))
                   != (row["scene"], row["target_type"], row["n_particles"],
                       row["threads"], row["extra_sets"], round(row["t_end_s"]))] + [row]
    json.dump(doc, open(args.output, "w"), indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
