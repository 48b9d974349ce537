"""The issue-13 comparison: 400 steps of the OpenSPH impact at ~1e4 particles, per Courant number.

Intact basalt target R_t = 10 km, basalt projectile R_p = 2 km, 5 km/s, 45 deg, n_target = 1e4
(10080 particles), no self-gravity, no output; ``sph run impact --set ...`` exactly as a user
would run it. Records the model time reached in 400 steps, the dt statistics (diagnostics.csv,
every step) and the wall time of summary.json.

    NUMBA_NUM_THREADS=1 python benchmarks/timestep/steps400.py --courant 0.3 0.6 \
        [--work DIR] [-o benchmarks/timestep/steps400.json]

A run directory under ``--work`` that already holds a summary.json is read, not rerun.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

SETS = ["impact.target_type=basalt_intact", "impact.projectile_radius=2000",
        "impact.speed=5000", "impact.angle_deg=45", "impact.n_target=10000",
        "stop.max_steps=400", "gravity.self_gravity=false", "output.snapshots=false",
        "output.xdmf=false", "stop.settle.enabled=false", "output.diagnostics_interval_steps=1"]


def run(courant: float, outdir: str) -> dict:
    if not os.path.exists(os.path.join(outdir, "summary.json")):
        cmd = [sys.executable, "-m", "sph.cli", "run", "impact", "-o", outdir]
        for s in SETS + [f"time.courant={courant}"]:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(outdir, "summary.json")) as f:
        s = json.load(f)
    with open(os.path.join(outdir, "diagnostics.csv")) as f:
        dt = np.array([float(r["dt"]) for r in csv.DictReader(f)])
    return {"courant": courant, "n_particles": s["n_particles"], "steps": s["steps"],
            "t_reached": s["t_end"], "wall_time_s": s["wall_time_s"],
            "model_time_per_wall_s": s["model_time_per_wall_s"],
            "dt_mean": s["t_end"] / s["steps"], "dt_median": float(np.median(dt)),
            "dt_min": float(dt.min()), "dt_max": float(dt.max()),
            "time_step_limiters": s["time_step_limiters"], "energy_error": s["energy_error"]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--courant", type=float, nargs="+", default=[0.3, 0.6])
    ap.add_argument("--work", default="runs/timestep_steps400")
    ap.add_argument("-o", "--output", default=str(Path(__file__).with_name("steps400.json")))
    args = ap.parse_args(argv)
    rows = [run(c, os.path.join(args.work, f"courant_{c:g}")) for c in args.courant]
    for r in rows:
        print(json.dumps(r))
    with open(args.output, "w") as f:
        json.dump({"machine": "lscpu 'AMD EPYC', 2 cores shared with other jobs (load 4-10), "
                              "NUMBA_NUM_THREADS=1",
                   "openSPH_reference": "issue 13: OpenSPH f3033faf reaches t = 21.0 s in 400 "
                                        "steps, median dt 0.062 s, minimum 0.018 s after contact",
                   "units": "SI", "runs": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
