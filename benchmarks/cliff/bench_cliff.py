"""Cliff-collapse run-out against Lajeunesse et al. (2005), (L_inf - L_0)/L_0 = 1.8 a.

Error against wall time at a = 0.5 and a = 2, four or five resolutions each, on the
default no-slip (rough) floor with constant mu_d = tan 20.9 deg; mu(I) (Jop et al. 2006,
grain size 1.15 mm, grain density 2500 kg/m^3) at the same resolutions; the Coulomb floor
(mu_b = mu_s) that was tried and rejected (its run-out grows past the law with
resolution, see README.md); and a = 2 without artificial viscosity.

    python benchmarks/cliff/bench_cliff.py [--only default mu_of_I coulomb no_viscosity]

One simulation at a time, one thread (NUMBA_NUM_THREADS=1). Writes cliff.json here and
prints the README table.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "core"))

from bench_throughput import machine  # noqa: E402
from run_cliff import run_case  # noqa: E402

MU_OF_I = ["materials.beads.library=glass_beads_mu_of_I"]
NO_AV = ["artificial_viscosity.alpha=0.0", "artificial_viscosity.beta=0.0"]
COULOMB = ["walls.0.friction=coulomb", "walls.0.friction_coefficient=0.3819"]
SERIES = {
    "default": [(0.5, n, []) for n in (10, 20, 30, 40, 50)] + [(2.0, n, []) for n in (20, 30, 40, 60, 80)],
    "mu_of_I": [(0.5, n, MU_OF_I) for n in (10, 20, 30, 40)] + [(2.0, n, MU_OF_I) for n in (20, 30, 40, 60, 80)],
    "coulomb": [(0.5, n, COULOMB) for n in (10, 20, 30)] + [(2.0, n, COULOMB) for n in (20, 30, 40)],
    "no_viscosity": [(2.0, n, NO_AV) for n in (20, 30, 40)],
}


def table(rows):
    lines = ["| series | a | N across H_0 | particles | steps | wall s | run-out | 1.8 a | error |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['series']} | {r['aspect_ratio']} | {r['n_height']} | {r['n_particles']} | "
                     f"{r['steps']} | {r['wall_time_s']} | {r['runout']:.3f} | {r['runout_law']:.1f} | "
                     f"{100 * r['relative_error']:+.1f} % |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", nargs="+", default=list(SERIES))
    args = ap.parse_args()
    path = os.path.join(HERE, "cliff.json")
    result = json.load(open(path)) if os.path.exists(path) else {"rows": []}
    result.update({"benchmark": "cliff_collapse_runout", "machine": machine(),
                   "date": time.strftime("%Y-%m-%d"),
                   "how": "benchmarks/cliff/bench_cliff.py; run-out by sph.analysis.granular.runout on "
                          "final.h5 (tip of the largest connected deposit + dx/2); the run "
                          "stops when the kinetic energy is below 1e-4 of its maximum"})
    for series in args.only:
        result["rows"] = [r for r in result["rows"] if r["series"] != series]
        for a, n, extra in SERIES[series]:
            row = {"series": series, **run_case(a, n, extra)}
            print(json.dumps(row), flush=True)
            result["rows"].append(row)
            with open(path, "w") as f:
                json.dump(result, f, indent=1)
    print(table(result["rows"]))


if __name__ == "__main__":
    main()
