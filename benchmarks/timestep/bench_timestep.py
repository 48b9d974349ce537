"""Time-step convergence study: one impact at several Courant numbers (issue 13, item 1).

The impact of the OpenSPH comparison: intact basalt target R_t = 10 km (Tillotson, von
Mises, Grady-Kipp), basalt projectile R_p = 2 km, 5 km/s, 45 deg, no self-gravity (as the
comparison), run to a fixed model time ``--t-end`` (default 20 s) with the settling rule off.
At R_p = 2 km (Q_R = 1e5 J/kg) the target is destroyed (M_lr = 0); ``--projectile-radius
1200`` (Q_R = 2.2e4 J/kg) is near the catastrophic threshold: M_lr / M_tot ~ 0.3, where
the bound mass measures something.
For every (n_target, seed, Courant number) it records

* steps, wall time, the dt statistics (median, minimum after contact) and the limiter counts;
* the energy error of the run (summary.json);
* the energy-balance largest remnant M_lr / M_tot of ``handoff FINAL.h5 -o DIR``
  (handoff.json; G applied to the end state: surface gravity 7.5e-3 m/s^2 changes speeds
  by 0.15 m/s in 20 s, against an escape speed of 8 m/s);
* the damage field at fixed times (snapshots every ``--snapshot-interval``): the
  mass-weighted mean damage of the target and the target mass fraction with D > 0.5.

The flaw seed (``seed``) draws another realisation of the Weibull flaws: two seeds at the same
Courant number give the statistical error bar, two resolutions the resolution error bar.

    NUMBA_NUM_THREADS=1 python benchmarks/timestep/bench_timestep.py \
        --n 4000 --courant 0.3 0.6 0.9 [--seeds 1 2] [-o benchmarks/timestep/results.json]

Each run is appended to the output JSON as soon as it finishes (a rerun with the same output
skips the configurations already there).
"""
from __future__ import annotations

import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))   # benchmarks/: bench_machine
from bench_machine import report  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

IMPACT_SETS = ["impact.target_radius=10000.0", "impact.speed=5000.0", "impact.angle_deg=45.0",
               "impact.target_type=basalt_intact", "gravity.self_gravity=false",
               "stop.settle.enabled=false", "output.xdmf=false",
               "output.checkpoint_interval_steps=1000000", "output.diagnostics_interval_steps=1"]


def damage_measures(snapshot_path: str, target_material: int = 0) -> dict:
    from sph.io.snapshot import read_snapshot
    p, attrs = read_snapshot(snapshot_path)
    target = p.material_id == target_material
    m = p.mass[target]
    d = p.damage[target]
    return {"time": float(attrs["time"]),
            "target_mean_damage": float(np.average(d, weights=m)),
            "target_mass_fraction_D_gt_0.5": float(m[d > 0.5].sum() / m.sum())}


def dt_statistics(diagnostics_path: str, t_contact: float) -> dict:
    import csv
    with open(diagnostics_path) as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["time"]) for r in rows])
    dt = np.array([float(r["dt"]) for r in rows])
    after = dt[t > t_contact]
    return {"dt_median": float(np.median(dt)),
            "dt_min_after_contact": float(after.min()) if after.size else None,
            "dt_max": float(dt.max())}


def run_one(n: int, courant: float, seed: int, t_end: float, snapshot_interval: float,
            projectile_radius: float, damage_factor: float | None = None) -> dict:
    from sph.run import run_scene
    from sph.scene import load_scene
    sets = IMPACT_SETS + [f"impact.projectile_radius={projectile_radius}",
                          f"impact.n_target={n}", f"time.courant={min(courant, 1.0)}",
                          f"seed={seed}", f"stop.t_end={t_end}",
                          f"output.snapshot_interval={snapshot_interval}"]
    if damage_factor is not None:
        sets.append(f"damage.damage_factor={damage_factor}")
    scene = load_scene("impact", sets)
    # the scene schema caps time.courant at 1; a stability probe beyond it sets the loaded scene
    scene["time"]["courant"] = courant
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        s = run_scene(scene, out)
        wall = time.perf_counter() - start
        subprocess.run([sys.executable, "-m", "handoff.cli", os.path.join(out, "final.h5"),
                        "-o", os.path.join(out, "handoff"), "-q"], check=True, cwd=ROOT)
        with open(os.path.join(out, "handoff", "handoff.json")) as f:
            handoff = json.load(f)
        damage = [damage_measures(path) for path in
                  sorted(glob.glob(os.path.join(out, "snapshot_*.h5")))]
        damage.append(damage_measures(os.path.join(out, "final.h5")))
        dts = dt_statistics(os.path.join(out, "diagnostics.csv"), s["impact"]["t_contact"])
    return {"n_target": n, "courant": courant, "seed": seed,
            "projectile_radius": projectile_radius,
            "damage_factor": scene["damage"]["damage_factor"], "n_particles": s["n_particles"],
            "steps": s["steps"], "t_reached": s["t_end"], "termination": s["termination"],
            "wall_time_s": wall, "model_time_per_wall_s": s["model_time_per_wall_s"],
            "time_step_limiters": s["time_step_limiters"],
            "dominant_limiter": s["dominant_limiter"], **dts,
            "energy_error": s["energy_error"], "momentum_error": s["momentum_error"],
            "angular_momentum_error": s["angular_momentum_error"],
            "M_lr_over_M_tot": handoff["energy_balance"]["M_lr_over_M_tot"],
            "M_second_over_M_tot": handoff["energy_balance"]["M_second_over_M_tot"],
            "mean_damage_all": s.get("damage", {}).get("mean_damage"),
            "damage_at": damage, "impact": s["impact"]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[4000])
    ap.add_argument("--courant", type=float, nargs="+", default=[0.3, 0.6, 0.9])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1])
    ap.add_argument("--projectile-radius", type=float, default=2000.0)
    ap.add_argument("--damage-factor", type=float, default=None,
                    help="damage.damage_factor (default: the scene default)")
    ap.add_argument("--t-end", type=float, default=20.0)
    ap.add_argument("--snapshot-interval", type=float, default=1.0)
    ap.add_argument("-o", "--output", default=str(Path(__file__).with_name("results.json")))
    args = ap.parse_args(argv)
    rows = []
    if os.path.exists(args.output):
        with open(args.output) as f:
            rows = json.load(f)["runs"]
    for n in args.n:
        for seed in args.seeds:
            for courant in args.courant:
                key = (n, seed, courant, args.projectile_radius, args.t_end,
                       args.damage_factor or 0.15)
                if any((r["n_target"], r["seed"], r["courant"], r.get("projectile_radius"),
                        r.get("t_end_requested"), r.get("damage_factor", 0.15)) == key
                       for r in rows):
                    continue
                try:
                    row = run_one(n, courant, seed, args.t_end, args.snapshot_interval,
                                  args.projectile_radius, args.damage_factor)
                except Exception as exc:   # an unstable step is a result, not a crash
                    row = {"n_target": n, "courant": courant, "seed": seed,
                           "projectile_radius": args.projectile_radius,
                           "damage_factor": args.damage_factor or 0.15,
                           "failed": f"{type(exc).__name__}: {exc}"}
                row["t_end_requested"] = args.t_end
                rows.append(row)
                report(row, ("n_target", "projectile_radius", "seed", "courant", "steps",
                             "wall_time_s", "energy_error", "M_lr_over_M_tot",
                             "dominant_limiter", "failed"), args.output, rows,
                       "shared 2-core machine, other jobs running")
    return 0




if __name__ == "__main__":
    sys.exit(main())
