"""Sensitivity of the Fig. 4 outcome to the EOS of Q* targets 1-2 (docs/materials.md,
"The four Q* targets: one body"): hydro and friction targets at the Jutzi (2015) Fig. 4
geometry (R_t = 100 km, R_p = 27 km, 3 km/s, 45 deg), the library default (A = B = 9.33 GPa,
the bulk modulus of targets 3-4 at 1300 kg/m^3) against the stiff variant (basalt A at
1300 kg/m^3, ``qstar_target_{1,2}_stiff``). Each case twice: SPH to the settling criterion
(as the workflow runs it) and, with settling off, to t = 800 s (the paper's Fig. 4 time) with
a snapshot every 100 s; ``handoff`` on the end state and on every snapshot. Reported: the
energy-balance M_lr/M_tot of the handoff.

    NUMBA_NUM_THREADS=1 python benchmarks/paper/eos_sensitivity.py [--n 2000]
        [--work benchmarks/paper/run/eos_sensitivity] [-o benchmarks/paper/eos_sensitivity.json]
        [--collect]     # only read an existing work directory
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import time
from pathlib import Path
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))   # benchmarks/: bench_machine
from bench_machine import cpu_model as _cpu_model  # noqa: E402

CASES = {("hydro", "default"): "qstar_target_1", ("hydro", "stiff"): "qstar_target_1_stiff",
         ("friction", "default"): "qstar_target_2", ("friction", "stiff"): "qstar_target_2_stiff"}
GEOMETRY = {"impact.target_radius": "100000", "impact.projectile_radius": "27000",
            "impact.speed": "3000", "impact.angle_deg": "45"}
PAPER = {"hydro": 0.10, "friction": 0.67}   # Jutzi 2015 sec. 3.2, Fig. 4 at 800 s


FIXED_TIME = {"stop.settle.enabled": "false", "stop.t_end": "800",
              "output.snapshot_interval": "100"}


def _handoff(snapshot, out, log):
    with open(log, "w") as f:
        subprocess.run(["handoff", str(snapshot), "-o", str(out), "-q"], stdout=f,
                       stderr=subprocess.STDOUT, check=True)


def run_case(target_type, variant, n, work, fixed_time):
    d = Path(work) / ("fixed_800s" if fixed_time else "settled") / f"{target_type}_{variant}"
    shutil.rmtree(d, ignore_errors=True)
    d.mkdir(parents=True)
    cmd = ["sph", "run", "impact", "-o", str(d / "sph")]
    sets = {**GEOMETRY, "impact.target_type": target_type, "impact.n_target": str(n),
            **(FIXED_TIME if fixed_time else {})}
    if variant == "stiff":
        sets["materials.target.library"] = CASES[(target_type, variant)]
    for k, v in sets.items():
        cmd += ["--set", f"{k}={v}"]
    with open(d / "sph.log", "w") as log:
        subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, check=True)
    _handoff(d / "sph" / "final.h5", d / "handoff", d / "handoff.log")
    if fixed_time:
        for snap in sorted((d / "sph").glob("snapshot_*.h5")):
            _handoff(snap, d / f"handoff_{snap.stem}", d / f"handoff_{snap.stem}.log")


def _snapshot_time(path):
    import h5py
    with h5py.File(path, "r") as f:
        return float(f.attrs["time"])


def collect(target_type, variant, work):
    d = Path(work) / "settled" / f"{target_type}_{variant}"
    s = json.load(open(d / "sph" / "summary.json"))
    h = json.load(open(d / "handoff" / "handoff.json"))
    fixed = Path(work) / "fixed_800s" / f"{target_type}_{variant}"
    series = []
    for snap in sorted((fixed / "sph").glob("snapshot_*.h5")) + [fixed / "sph" / "final.h5"]:
        out = fixed / ("handoff" if snap.stem == "final" else f"handoff_{snap.stem}")
        if out.exists():
            mlr = json.load(open(out / "handoff.json"))["energy_balance"]["M_lr_over_M_tot"]
            series.append([round(_snapshot_time(snap), 3), mlr])
    return {"target_type": target_type, "variant": variant,
            "library": CASES[(target_type, variant)],
            "n_target": s["impact"]["n_target"], "n_particles": s["n_particles"],
            "target_sound_speed_m_s": s["impact"]["sound_speed"],
            "crossing_time_s": s["crossing_time"], "Q_R": s["Q_R"],
            "sph_t_end_s": s["t_end"], "termination": s["termination"],
            "sph_steps": s["steps"], "sph_wall_time_s": s["wall_time_s"],
            "energy_error": s["energy_error"],
            "M_lr_over_M_tot_energy_balance": h["energy_balance"]["M_lr_over_M_tot"],
            "fixed_time_M_lr_over_M_tot_energy_balance": sorted(series),
            "fixed_time_note": "settling off, t_end = 800 s: [t (s), M_lr/M_tot] of the handoff "
                               "energy balance on each snapshot and the end state",
            "paper_M_lr_over_M_tot_800s": PAPER[target_type]}




def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--work", default="benchmarks/paper/run/eos_sensitivity")
    ap.add_argument("-o", "--output", default="benchmarks/paper/eos_sensitivity.json")
    ap.add_argument("--collect", action="store_true", help="only read an existing --work")
    args = ap.parse_args(argv)
    rows = []
    for target_type, variant in CASES:
        if not args.collect:
            for fixed_time in (False, True):
                run_case(target_type, variant, args.n, args.work, fixed_time)
        rows.append(collect(target_type, variant, args.work))
        print(json.dumps({k: rows[-1][k] for k in ("target_type", "variant", "sph_t_end_s",
                                                   "M_lr_over_M_tot_energy_balance")}), flush=True)
    json.dump({"benchmark": "EOS of Q* targets 1-2 at the Jutzi 2015 Fig. 4 geometry "
                            "(R_t = 100 km, R_p = 27 km, 3 km/s, 45 deg)",
               "units": "SI",
               "machine": {"cpu": _cpu_model(),
                           "platform": platform.platform(), "nproc": os.cpu_count(),
                           "numba_threads": os.environ.get("NUMBA_NUM_THREADS"),
                           "note": "shared with other agents' jobs; wall times vary"},
               "date_utc": time.strftime("%Y-%m-%dT%H:%MZ", time.gmtime()),
               "rows": rows}, open(args.output, "w"), indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
