"""The issue-13 impact on 1 and 2 threads, with and without self-gravity, beside the lattice.

The OpenSPH comparison problem of issue 13: intact basalt target R_t = 10 km, basalt projectile
R_p = 2 km, 5 km/s, 45 deg, n_target = 1e4 (10,080 particles), 400 steps at the default Courant
number, no output; ``sph run impact --set ...`` as a user runs it. In the same invocation the
solid-scheme lattice of ``benchmarks/core/bench_throughput.py`` (1e4 basalt particles, skin 0.1)
gives the pair rate the impact is compared with. Every configuration runs in a fresh process
(the thread count is fixed before Numba starts; kernels come from the on-disk cache, so the
first configuration of a fresh checkout pays compilation -- run it twice).

OpenSPH's numbers are those of issue 13 (commit f3033faf, -O3 -march=native, same problem,
400 steps reach t = 21.0 s with 10,755 particles); they were measured on the issue filer's
idle 2-core machine, not in this run, so the model-time ratios are indicative only.

    python benchmarks/impact/bench_threads.py [--threads 1 2] [--substeps 1 4]
                                              [--individual 4]
                                              [-o benchmarks/impact/threads.json]

``--substeps``: the self-gravity runs once per value of gravity.substeps (gravity cycles,
sph.gravity.process); 1 is gravity every step. ``--individual K ...``: self-gravity runs
with individual time steps as well (``time.individual_steps: true``, the tree every K
cycles: ``gravity.per_cycle: true``, ``gravity.substeps: K``), run to the model time the
400 global steps reach (``stop.t_end``, INDIVIDUAL_T_END), so that every row covers the
same part of the collision.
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
from pathlib import Path
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))   # benchmarks/: bench_machine
from bench_machine import cpu_model as _cpu_model  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
SETS = ["impact.target_type=basalt_intact", "impact.projectile_radius=2000",
        "impact.speed=5000", "impact.angle_deg=45", "impact.n_target=10000",
        "stop.max_steps=400", "output.snapshots=false", "output.xdmf=false",
        "stop.settle.enabled=false"]
#: model time of the individual-step rows: what 400 global steps reach at Courant 0.6
INDIVIDUAL_T_END = 17.25
# issue 13, OpenSPH f3033faf: particle-steps/s; 400 steps of 10,755 particles reach 21.0 s
OPENSPH = {"n": 10755, "steps": 400, "t_reached": 21.0,
           (1, False): 1.54e5, (1, True): 3.39e4, (2, False): 2.84e5, (2, True): 6.11e4}




def impact(threads: int, gravity: bool, work: Path, substeps: int = 1,
           individual: bool = False) -> dict:
    out = work / f"impact_t{threads}_g{int(gravity)}_k{substeps}_i{int(individual)}"
    cmd = [sys.executable, "-m", "sph.cli", "run", "impact", "-o", str(out), "--overwrite"]
    sets = SETS + [f"gravity.self_gravity={'true' if gravity else 'false'}",
                   f"gravity.substeps={substeps}"]
    if individual:
        sets = [x for x in sets if not x.startswith("stop.max_steps")]
        sets += ["time.individual_steps=true", "gravity.per_cycle=true",
                 f"stop.t_end={INDIVIDUAL_T_END}"]
    for s in sets:
        cmd += ["--set", s]
    env = dict(os.environ, NUMBA_NUM_THREADS=str(threads))
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, env=env, cwd=ROOT)
    s = json.load(open(out / "summary.json"))
    wall = s["wall_time_s"]
    osph_rate = OPENSPH[(threads, gravity)]
    osph_wall = OPENSPH["n"] * OPENSPH["steps"] / osph_rate
    row = {"threads": threads, "self_gravity": gravity, "gravity_substeps": substeps,
           "individual_steps": individual,
           "n_particles": s["n_particles"],
           "steps": s["steps"], "t_reached": s["t_end"], "wall_time_s": wall,
           "sph_seconds": s.get("sph_seconds"), "process_seconds": s.get("process_seconds"),
           "particle_steps_per_s": s["particle_steps_per_s"],
           "pair_interactions_per_s": s["pair_interactions_per_s"],
           "mean_neighbours": s["mean_neighbours"],
           "model_time_per_wall_s": s["t_end"] / wall,
           "openSPH_model_time_per_wall_s": OPENSPH["t_reached"] / osph_wall,
           "energy_error": s["energy_error"], "momentum_error": s["momentum_error"],
           "time_step_limiters": s["time_step_limiters"]}
    row["model_time_ratio_vs_openSPH"] = row["model_time_per_wall_s"] / row["openSPH_model_time_per_wall_s"]
    return row


def lattice(threads: list[int], repeats: int = 2) -> list[dict]:
    """The solid-scheme lattice child of bench_throughput.py (21^3 basalt, skin 0.1, 40 steps)."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("bench_throughput",
                                                  ROOT / "benchmarks/core/bench_throughput.py")
    bt = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bt)
    rows = []
    for t in threads:
        env = dict(os.environ, NUMBA_NUM_THREADS=str(t))
        tries = [json.loads(subprocess.run([sys.executable, "-c", bt.CHILD, "22", "solid", "40", "0.1"],
                                           capture_output=True, text=True, env=env, check=True,
                                           cwd=ROOT).stdout.strip().splitlines()[-1])
                 for _ in range(repeats)]
        row = dict(max(tries, key=lambda r: r["pair_interactions_per_s"]))
        row["threads"] = t
        rows.append(row)
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--substeps", type=int, nargs="+", default=[1, 4])
    ap.add_argument("--individual", type=int, nargs="*", default=[],
                    help="gravity.substeps values of individual-step runs (cycles per tree)")
    ap.add_argument("-o", "--output", default=str(ROOT / "benchmarks/impact/threads.json"))
    args = ap.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory() as d:
        configs = ([(False, 1, False)] + [(True, k, False) for k in args.substeps]
                   + [(True, k, True) for k in args.individual])
        for gravity, k, individual in configs:
            for t in args.threads:
                rows.append(impact(t, gravity, Path(d), k, individual))
                print(json.dumps({k: rows[-1][k] for k in (
                    "threads", "self_gravity", "gravity_substeps", "individual_steps",
                    "wall_time_s", "t_reached", "particle_steps_per_s",
                    "model_time_ratio_vs_openSPH")}), flush=True)
    speedup = {}
    for gravity, k, individual in configs:
        by_t = {r["threads"]: r for r in rows
                if (r["self_gravity"], r["gravity_substeps"], r["individual_steps"])
                == (gravity, k, individual)}
        if 1 in by_t and 2 in by_t:
            name = f"self_gravity_substeps_{k}" if gravity else "no_gravity"
            name += "_individual_steps" if individual else ""
            speedup[name] = by_t[1]["wall_time_s"] / by_t[2]["wall_time_s"]
    result = {"benchmark": "issue-13 impact, 400 steps, 1 and 2 threads, beside the solid lattice",
              "units": "SI", "machine": {"lscpu_model_name": _cpu_model(), "nproc": os.cpu_count(),
                                         "platform": platform.platform()},
              "date_utc": time.strftime("%Y-%m-%dT%H:%MZ", time.gmtime()),
              "uptime_load_at_end": os.getloadavg(),
              "impact": rows, "two_thread_speedup_wall": speedup,
              "lattice": lattice(args.threads)}
    Path(args.output).write_text(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
