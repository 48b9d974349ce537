"""Error against run time: what accuracy costs.

* Sod shock tube: L1 density error against the exact Riemann solution, |x| < 0.5, t = 0.2.
* Sedov-Taylor 3D: relative error of the shock radius (density-peak estimator of
  tests/test_hydro_core.py) against R = 1.152 (E t^2 / rho)^(1/5).
* Rubber rings: total energy drift and whether the rings separate intact.
(The cliff collapse's run-out is in benchmarks/cliff/bench_cliff.py.)

Each row: resolution, particles, steps, wall time, error. Every run uses the on-disk
kernel cache (compile time excluded; see bench_compile.py).

    python benchmarks/core/bench_accuracy.py [--only sod sedov rings]

Writes benchmarks/core/accuracy.json.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time


HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests"))

from bench_throughput import machine  # noqa: E402


def run(scene_name, overrides):
    from sph.run import run_scene
    from sph.scene import load_scene
    scene = load_scene(scene_name, overrides)
    out = tempfile.mkdtemp(prefix=f"bench_{scene_name}_")
    summary = run_scene(scene, out)
    return summary, out


def sod():
    from sph.analysis.analytic import sod_l1_density_error
    rows = []
    for n in (100, 200, 400, 800, 1600):
        s, out = run("sod", ["output.snapshots=false", f"initial_conditions.parameters.n_left={n}"])
        rows.append({"n_left": n, "n_particles": s["n_particles"], "steps": s["steps"],
                     "wall_time_s": s["wall_time_s"],
                     "l1_density_error": sod_l1_density_error(os.path.join(out, "final.h5")),
                     "energy_error": s["energy_error"]})
        print(rows[-1])
    return rows


def sedov():
    from sph.analysis.analytic import sedov_shock_radius
    from sph.io.snapshot import read_snapshot
    from test_hydro_core import sedov_peak_radius
    rows = []
    for n in (16, 24, 32):
        s, out = run("sedov", ["output.snapshots=false", f"initial_conditions.parameters.n_per_side={n}"])
        p, attrs = read_snapshot(os.path.join(out, "final.h5"))
        r, _ = sedov_peak_radius(p)
        exact = sedov_shock_radius(1.0, 1.0, float(attrs["time"]), 5.0 / 3.0)
        rows.append({"n_per_side": n, "n_particles": s["n_particles"], "steps": s["steps"],
                     "wall_time_s": s["wall_time_s"], "shock_radius": r,
                     "radius_error": (r - exact) / exact, "energy_error": s["energy_error"]})
        print(rows[-1])
    return rows


def rings():
    from sph.io.snapshot import read_snapshot
    from test_solid_scenes import _components
    rows = []
    for spacing in (0.4, 0.25, 0.2):
        s, out = run("rubber_rings", [f"initial_conditions.parameters.spacing={spacing}",
                                      "stop.t_end=160", "output.snapshots=false"])
        p, _ = read_snapshot(os.path.join(out, "final.h5"))
        n_comp, _ = _components(p, 1.5 * spacing)
        rows.append({"spacing": spacing, "n_particles": s["n_particles"], "steps": s["steps"],
                     "wall_time_s": s["wall_time_s"], "energy_error": s["energy_error"],
                     "components_at_end": int(n_comp)})
        print(rows[-1])
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", nargs="+", default=["sod", "sedov", "rings"])
    args = ap.parse_args()
    path = os.path.join(HERE, "accuracy.json")
    result = json.load(open(path)) if os.path.exists(path) else {}
    result.update({"benchmark": "accuracy", "machine": machine(), "date": time.strftime("%Y-%m-%d")})
    for name in args.only:
        result[name] = globals()[name]()
        with open(path, "w") as f:
            json.dump(result, f, indent=2)


if __name__ == "__main__":
    main()
