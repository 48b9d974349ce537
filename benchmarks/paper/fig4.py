"""Jutzi (2015) Fig. 4 at ~1e4 target particles: the four target types of sec. 3.2.

R_t = 100 km, R_p = 27 km, 3 km/s, 45 deg (Q_R ~ 8.5e4 J/kg, R_C1 ~ 110 km). Each type runs the
three stage CLIs exactly as the Q*_RD workflow does (workflows/rules/simulate.smk):

    sph run impact -o DIR/sph --set impact.target_radius=100000 --set impact.projectile_radius=27000
        --set impact.speed=3000 --set impact.angle_deg=45 --set impact.target_type=TYPE
        --set impact.n_target=N
    handoff DIR/sph/final.h5 -o DIR/handoff
    reaccumulate DIR/handoff -o DIR/reacc --no-progress

The SPH stage runs until the scene's settling criterion ends it (or the hard t_end =
t_contact + 40 R_t / c). Reported: the energy-balance M_lr/M_tot of the handoff (on the SPH end
state) and the N-body M_lr/M_tot of reaccumulate, next to the paper's values at 800 s.

    NUMBA_NUM_THREADS=1 python benchmarks/paper/fig4.py [--n 10000] [--types ...]
        [--set gravity.substeps=4 ...] [--work benchmarks/paper/run/fig4]
        [-o benchmarks/paper/fig4.json]

Rows are keyed by (type, n_target, the extra --set values): a run with other settings adds a
row instead of replacing one.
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

PAPER = {"hydro": 0.10, "friction": 0.67, "friction_crushing": 0.82,
         "friction_crushing_cohesion": 0.82}
LOWRES_3000 = {"hydro": 0.64, "friction": 0.82, "friction_crushing": 0.91,
               "friction_crushing_cohesion": 0.91}   # benchmarks/impact/fig4_lowres.json




def report(row, keys, output, title, rows):
    """Print ``keys`` of ``row`` as one JSON line and (re)write ``output`` with every row so far."""
    print(json.dumps({k: row[k] for k in keys}), flush=True)
    json.dump({"benchmark": title, "units": "SI", "machine": {"lscpu_model_name": _cpu_model()},
               "date_utc": time.strftime("%Y-%m-%dT%H:%MZ", time.gmtime()), "rows": rows},
              open(output, "w"), indent=1)


def sh(cmd, log):
    start = time.perf_counter()
    with open(log, "w") as f:
        subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, check=True)
    return time.perf_counter() - start


def sph_command(target_type, n, d, extra=()):
    sets = {"impact.target_radius": "100000", "impact.projectile_radius": "27000",
            "impact.speed": "3000", "impact.angle_deg": "45",
            "impact.target_type": target_type, "impact.n_target": str(n)}
    cmd = ["sph", "run", "impact", "-o", str(Path(d) / "sph")]
    for k, v in sets.items():
        cmd += ["--set", f"{k}={v}"]
    for assignment in extra:
        cmd += ["--set", assignment]
    return cmd


def one(target_type, n, work, extra=()):
    d = Path(work) / target_type
    shutil.rmtree(d, ignore_errors=True)
    d.mkdir(parents=True)
    cmd = sph_command(target_type, n, d, extra)
    wall_sph = sh(cmd, d / "sph.log")
    wall_ho = sh(["handoff", str(d / "sph" / "final.h5"), "-o", str(d / "handoff")], d / "handoff.log")
    wall_re = sh(["reaccumulate", str(d / "handoff"), "-o", str(d / "reacc"), "--no-progress"],
                 d / "reacc.log")
    return collect(target_type, n, d, extra, {"sph": wall_sph, "handoff": wall_ho,
                                              "reaccumulate": wall_re})


def collect(target_type, n, d, extra=(), walls=None, note=None):
    """The row of a finished run directory ``d`` (sph/, handoff/, reacc/ inside)."""
    d = Path(d)
    walls = walls or {}
    s = json.load(open(d / "sph" / "summary.json"))
    h = json.load(open(d / "handoff" / "handoff.json"))
    r = json.load(open(d / "reacc" / "remnant.json"))
    grav = s.get("self_gravity", {})
    from sph.yaml_loader import load_yaml
    scene = load_yaml(open(d / "sph" / "scene.yaml").read())
    row = {"target_type": target_type, "n_target": n, "extra_sets": list(extra),
           "courant": scene["time"]["courant"], "gravity_substeps": grav.get("substeps", 1),
           "gravity_seconds": grav.get("seconds"), "n_particles": s["n_particles"],
           "n_projectile": s["impact"].get("n_projectile"),
           "commands": {"sph": " ".join(sph_command(target_type, n, d, extra))},
           "Q_R": s["Q_R"], "R_C1": s["R_C1"], "sph_steps": s["steps"], "sph_t_end_s": s["t_end"],
           "termination": s["termination"], "sph_wall_time_s": s["wall_time_s"],
           "sph_segments": s.get("segments", 1),
           "sph_process_wall_s": walls.get("sph"), "handoff_wall_s": walls.get("handoff"),
           "reaccumulate_wall_s": walls.get("reaccumulate"),
           "energy_error": s["energy_error"], "momentum_error": s["momentum_error"],
           "dominant_limiter": s["dominant_limiter"],
           "projectile_kinetic_energy_fraction":
               s.get("outcome", {}).get("projectile_kinetic_energy_fraction"),
           "target_mass_fraction_above_escape":
               s.get("outcome", {}).get("target_mass_fraction_above_escape"),
           "M_lr_over_M_tot_energy_balance": h["energy_balance"]["M_lr_over_M_tot"],
           "M_lr_over_M_tot_nbody": r["M_lr_over_M_tot"],
           "nbody_t_end_s": r.get("t_end"), "nbody_wall_time_s": r.get("wall_time_s"),
           "n_bodies": h.get("n_bodies"), "n_bodies_final": r.get("n_bodies"),
           "paper_M_lr_over_M_tot_800s": PAPER[target_type],
           "row_date_utc": time.strftime("%Y-%m-%dT%H:%MZ", time.gmtime()),
           "row_cpu": _cpu_model(),
           "n3000_energy_balance": LOWRES_3000[target_type]}
    if note:
        row["note"] = note
    return row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10000)
    ap.add_argument("--types", nargs="+", default=list(PAPER))
    ap.add_argument("--set", action="append", default=[], dest="sets", metavar="KEY=VALUE",
                    help="extra scene override for the sph stage (repeatable)")
    ap.add_argument("--work", default="benchmarks/paper/run/fig4")
    ap.add_argument("--collect", action="store_true",
                    help="do not run: build the rows from the finished runs under --work "
                         "(e.g. a run resumed by hand with more threads)")
    ap.add_argument("--note", default=None, help="a note stored with the rows (--collect)")
    ap.add_argument("-o", "--output", default="benchmarks/paper/fig4.json")
    args = ap.parse_args(argv)
    out = Path(args.output)
    rows = json.load(open(out))["rows"] if out.exists() else []
    for t in args.types:
        row = (collect(t, args.n, Path(args.work) / t, args.sets, note=args.note) if args.collect
               else one(t, args.n, args.work, args.sets))
        rows = [x for x in rows if not (x["target_type"] == t and x["n_target"] == args.n
                                        and x.get("extra_sets", []) == args.sets)] + [row]
        print(json.dumps({k: row[k] for k in ("target_type", "n_particles", "sph_t_end_s",
                                              "sph_wall_time_s", "M_lr_over_M_tot_energy_balance",
                                              "M_lr_over_M_tot_nbody")}), flush=True)
        json.dump({"benchmark": "Jutzi 2015 Fig. 4 geometry (R_t = 100 km, R_p = 27 km, 3 km/s, 45 deg)",
                   "units": "SI",
                   "machine": {"cpu": _cpu_model() + " (shared 2-core development machine)",
                               "platform": platform.platform(), "nproc": os.cpu_count(),
                               "numba_threads": os.environ.get("NUMBA_NUM_THREADS"),
                               "note": "shared with other agents' jobs; wall times vary"},
                   "date_utc": time.strftime("%Y-%m-%dT%H:%MZ", time.gmtime()),
                   "rows": rows}, open(out, "w"), indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
