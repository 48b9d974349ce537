"""Figure 4 with the constant artificial viscosity and with the Morris & Monaghan switch
(issue 23 item 5): the energy-balance M_lr/M_tot at t = 800 s of each (type, resolution,
dissipation) run, collected from run directories into ``fig4_viscosity.json``.

Each run is the Fig. 4 collision of ``fig4.py`` stopped at exactly 800 s (settling off), its
SPH stage re-run from the scene.yaml of a constant-alpha run with one override::

    sph run RUN/sph/scene.yaml -o SWITCH/sph --set artificial_viscosity.switch=morris_monaghan
    handoff SWITCH/sph/final.h5 -o SWITCH/handoff

    python benchmarks/paper/fig4_viscosity.py -o benchmarks/paper/fig4_viscosity.json \
        hydro:10000:constant:RUN_DIR hydro:10000:switch:SWITCH_DIR ...
    python benchmarks/paper/fig4_viscosity.py -o benchmarks/paper/fig4_viscosity.json \
        --merge hydro:300000:switch:SWITCH_DIR      # add one run to the committed rows

Each argument is TYPE:N_TARGET:DISSIPATION:DIR with DIR holding sph/ and handoff/.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))   # benchmarks/: bench_machine
from bench_machine import cpu_model  # noqa: E402


def row(spec: str) -> dict:
    target_type, n_target, dissipation, d = spec.split(":", 3)
    with open(os.path.join(d, "sph", "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(d, "handoff", "handoff.json")) as f:
        handoff = json.load(f)
    from sph.yaml_loader import load_yaml
    with open(os.path.join(d, "sph", "scene.yaml")) as f:
        av = load_yaml(f.read())["artificial_viscosity"]
    return {"target_type": target_type, "n_target": int(n_target), "dissipation": dissipation,
            "artificial_viscosity": av, "n_particles": summary["n_particles"],
            "t_end_s": summary["t_end"], "steps": summary["steps"],
            "wall_time_s": summary["wall_time_s"], "threads": summary.get("threads"),
            "energy_error": summary["energy_error"],
            "momentum_error": summary["momentum_error"],
            "energy_balance_M_lr_over_M_tot": handoff["energy_balance"]["M_lr_over_M_tot"],
            "run_dir": d}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="TYPE:N_TARGET:DISSIPATION:DIR")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--merge", action="store_true",
                    help="keep the rows already in --output (earlier sessions' runs, whose "
                         "folders may be gone) except those the new runs replace (same type, "
                         "N and dissipation)")
    args = ap.parse_args(argv)
    new = [row(s) for s in args.runs]
    kept = []
    if args.merge and os.path.exists(args.output):
        with open(args.output) as f:
            replaced = {(r["target_type"], r["n_target"], r["dissipation"]) for r in new}
            kept = [r for r in json.load(f)["rows"]
                    if (r["target_type"], r["n_target"], r["dissipation"]) not in replaced]
    doc = {"benchmark": "Fig. 4 at 800 s: constant alpha against the Morris & Monaghan switch",
           "units": "SI", "machine": {"lscpu_model_name": cpu_model()},
           "date_utc": time.strftime("%Y-%m-%dT%H:%MZ", time.gmtime()),
           "note": "wall times on a 2-core machine shared with other jobs: upper bounds",
           "rows": kept + new}
    with open(args.output, "w") as f:
        json.dump(doc, f, indent=1)
    for r in doc["rows"]:
        print(f"{r['target_type']:28s} {r['n_target']:7d} {r['dissipation']:9s} "
              f"M_lr/M_tot {r['energy_balance_M_lr_over_M_tot']:.3f}  steps {r['steps']}  "
              f"wall {r['wall_time_s']:.0f} s  energy error {r['energy_error']:.1e}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
