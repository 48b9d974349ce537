"""Individual against global time steps, in one process on one machine.

    NUMBA_NUM_THREADS=1 python benchmarks/individual_steps/run.py [--cases sod,sedov,impact]
                                                                  [--sedov-n 16] [--impact-n 3000]
    NUMBA_NUM_THREADS=1 python benchmarks/individual_steps/run.py --cases friction,crushing \
                                                                  --impact-n 10000 --per-cycle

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
    # the solid targets of Jutzi (2015) sec. 3.2: strength (type 2), + porosity (type 3),
    # + damage and cohesion (type 4); global steps with the impact's default gravity cycles
    "friction": ("impact", ["impact.target_type=friction", "output.snapshots=false"]),
    "crushing": ("impact", ["impact.target_type=friction_crushing", "output.snapshots=false"]),
    "cohesion": ("impact", ["impact.target_type=friction_crushing_cohesion",
                            "output.snapshots=false"]),
}
IMPACTS = ("impact", "friction", "crushing", "cohesion")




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


#: the step schemes compared: global steps (the scene's gravity cadence: the impact's cycles
#: of 4 SPH steps), individual steps with gravity a rate of the active particles, and
#: individual steps with the tree once per cycle (gravity.per_cycle)
MODES = {"global": [], "individual": ["time.individual_steps=true", "gravity.per_cycle=false"],
         "individual_per_cycle": ["time.individual_steps=true", "gravity.per_cycle=true"]}


def run_one(case: str, sets: list[str], mode: str, root: str) -> dict:
    from sph.run import run_scene
    from sph.scene import load_scene
    scene_name, base = CASES[case]
    sets = base + sets + MODES[mode]
    individual = mode != "global"
    out = os.path.join(root, f"{case}_{mode}")
    start = time.perf_counter()
    summary = run_scene(load_scene(scene_name, sets), out)
    wall = time.perf_counter() - start
    row = {"overrides": sets, "wall_s": wall, "termination": summary["termination"],
           "t_end": summary["t_end"], "steps": summary["steps"],
           "sph_seconds": summary["sph_seconds"], "process_seconds": summary["process_seconds"],
           "pair_interactions": summary["pair_interactions"],
           "gravity_seconds": summary.get("self_gravity", {}).get("seconds"),
           "gravity_substeps": summary.get("self_gravity", {}).get("substeps"),
           "energy_error": summary["energy_error"], "momentum_error": summary["momentum_error"],
           "angular_momentum_error": summary["angular_momentum_error"],
           "dominant_limiter": summary["dominant_limiter"]}
    if individual:
        row["individual_steps"] = summary["individual_steps"]
    row.update(check(case, out))
    return row


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", default="sod,sedov,impact",
                    help="comma-separated: sod, sedov, impact (hydro), friction, crushing, "
                         "cohesion (the solid targets of Jutzi 2015 sec. 3.2)")
    ap.add_argument("--sedov-n", type=int, default=16)
    ap.add_argument("--impact-n", type=int, default=3000)
    ap.add_argument("--impact-radius", type=float, default=100000.0,
                    help="target radius, m (default 100 km: Jutzi 2015 Fig. 4 geometry)")
    ap.add_argument("--per-cycle", action="store_true",
                    help="also run individual steps with gravity.per_cycle (self-gravity "
                         "cases)")
    ap.add_argument("--workdir", default=None, help="keep the runs here (default: a "
                    "temporary folder, removed at the end)")
    args = ap.parse_args()
    extra = {"sod": [], "sedov": [f"initial_conditions.parameters.n_per_side={args.sedov_n}"]}
    for case in IMPACTS:
        extra[case] = [f"impact.n_target={args.impact_n}",
                       f"impact.target_radius={args.impact_radius}"]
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
                f"{case}_{args.impact_n}_R{args.impact_radius / 1000:g}km" if case in IMPACTS
                else case)
            rows = {}
            modes = ["global", "individual"] + (["individual_per_cycle"] if args.per_cycle
                                                else [])
            for mode in modes:
                rows[mode] = run_one(case, extra[case], mode, root)
                print(case, mode, {k: v for k, v in rows[mode].items()
                                   if k not in ("individual_steps", "overrides")}, flush=True)
            for mode in modes[1:]:
                suffix = "" if mode == "individual" else "_per_cycle"
                rows[f"wall_ratio_global_over_individual{suffix}"] = (
                    rows["global"]["wall_s"] / rows[mode]["wall_s"])
            results["cases"][key] = rows
            with open(path, "w") as f:
                json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
