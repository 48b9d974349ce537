"""Individual against global time steps, in one process on one machine.

    NUMBA_NUM_THREADS=1 python benchmarks/individual_steps/run.py [--cases sod,sedov,impact]
                                                                  [--sedov-n 16] [--impact-n 3000]

Each case runs with global steps and with ``time.individual_steps: true`` (defaults
otherwise), one after the other in this process; run the script (or the tests) once before
timing, so that the kernels load from Numba's on-disk cache instead of compiling. Writes ``results.json`` here: wall times, steps / cycles / sub-steps, the
active fraction and the level distribution, the conservation errors, and per case its check:
the Sod L1 density error (exact Riemann solution), the Sedov shock radius over the analytic
one, and for the impact M_lr/M_tot from ``handoff FINAL.h5 -o DIR`` (energy balance).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path
import tempfile
import time
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))   # benchmarks/: bench_machine
from bench_machine import cpu_model  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests"))

CASES = {
    "sod": ("sod", ["output.snapshots=false", "initial_conditions.parameters.n_left=400"]),
    "sedov": ("sedov", ["output.snapshots=false"]),
    "impact": ("impact", ["impact.target_type=hydro", "output.snapshots=false"]),
}




def check(case: str, out: str) -> dict:
    final = os.path.join(out, "final.h5")
    if case == "sod":
        from sph.analysis.analytic import sod_l1_density_error
        return {"sod_l1_density_error": sod_l1_density_error(final)}
    if case == "sedov":
        from sph.analysis.analytic import sedov_shock_radius
        from sph.io.snapshot import read_snapshot
        from test_hydro_core import sedov_peak_radius
        particles, attrs = read_snapshot(final)
        r_peak, _ = sedov_peak_radius(particles)
        return {"shock_radius_over_analytic":
                r_peak / sedov_shock_radius(1.0, 1.0, float(attrs["time"]), 5.0 / 3.0)}
    handoff_dir = os.path.join(out, "handoff")
    handoff = os.path.join(os.path.dirname(sys.executable), "handoff")
    subprocess.run([handoff if os.path.exists(handoff) else "handoff", final, "-o",
                    handoff_dir, "-q"], check=True)
    with open(os.path.join(handoff_dir, "handoff.json")) as f:
        result = json.load(f)
    return {"M_lr_over_M_tot": result["energy_balance"]["M_lr_over_M_tot"]}


def run_one(case: str, sets: list[str], individual: bool, root: str) -> dict:
    from sph.run import run_scene
    from sph.scene import load_scene
    scene_name, base = CASES[case]
    sets = base + sets + (["time.individual_steps=true"] if individual else [])
    out = os.path.join(root, f"{case}_{'individual' if individual else 'global'}")
    start = time.perf_counter()
    summary = run_scene(load_scene(scene_name, sets), out)
    wall = time.perf_counter() - start
    row = {"overrides": sets, "wall_s": wall, "termination": summary["termination"],
           "t_end": summary["t_end"], "steps": summary["steps"],
           "sph_seconds": summary["sph_seconds"], "process_seconds": summary["process_seconds"],
           "pair_interactions": summary["pair_interactions"],
           "energy_error": summary["energy_error"], "momentum_error": summary["momentum_error"],
           "angular_momentum_error": summary["angular_momentum_error"],
           "dominant_limiter": summary["dominant_limiter"]}
    if individual:
        row["individual_steps"] = summary["individual_steps"]
    row.update(check(case, out))
    return row


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", default="sod,sedov,impact")
    ap.add_argument("--sedov-n", type=int, default=16)
    ap.add_argument("--impact-n", type=int, default=3000)
    ap.add_argument("--impact-radius", type=float, default=100000.0,
                    help="target radius, m (default 100 km: Jutzi 2015 Fig. 4 geometry)")
    ap.add_argument("--workdir", default=None, help="keep the runs here (default: a "
                    "temporary folder, removed at the end)")
    args = ap.parse_args()
    extra = {"sod": [], "sedov": [f"initial_conditions.parameters.n_per_side={args.sedov_n}"],
             "impact": [f"impact.n_target={args.impact_n}",
                        f"impact.target_radius={args.impact_radius}"]}
    results = {"machine": {"cpu": cpu_model(), "cores": os.cpu_count(),
                           "numba_threads": os.environ.get("NUMBA_NUM_THREADS"),
                           "note": "shared with other jobs while measured (loaded)"},
               "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "cases": {}}
    path = os.path.join(HERE, "results.json")
    if os.path.exists(path):
        with open(path) as f:
            results["cases"] = json.load(f).get("cases", {})
    with tempfile.TemporaryDirectory() as scratch:
        root = args.workdir or scratch
        for case in args.cases.split(","):
            key = f"{case}_{args.sedov_n}" if case == "sedov" else (
                f"{case}_{args.impact_n}_R{args.impact_radius / 1000:g}km" if case == "impact"
                else case)
            rows = {}
            for individual in (False, True):
                rows["individual" if individual else "global"] = run_one(
                    case, extra[case], individual, root)
                print(case, "individual" if individual else "global",
                      {k: v for k, v in rows[list(rows)[-1]].items()
                       if k not in ("individual_steps", "overrides")}, flush=True)
            rows["wall_ratio_global_over_individual"] = (rows["global"]["wall_s"]
                                                         / rows["individual"]["wall_s"])
            results["cases"][key] = rows
            with open(path, "w") as f:
                json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
