"""Run one cliff-collapse case and measure its run-out.

    python benchmarks/cliff/run_cliff.py A N [override ...]   -> one JSON line on stdout

A = aspect ratio H_0/L_0, N = particles across H_0; overrides as for ``sph run --set``.
Set CLIFF_KEEP=DIR to keep the final snapshot. bench_cliff.py calls :func:`run_case`.
"""
from __future__ import annotations

import glob
import json
import os
import shutil
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", ".."))


def run_case(a: float, n: int, extra=(), keep: str | None = None, snapshot_interval=0.1) -> dict:
    from sph.analysis.granular import front_position, runout, thickness_front
    from sph.run import run_scene
    from sph.scene import load_scene
    from sph.io.snapshot import read_snapshot
    ov = [f"initial_conditions.parameters.aspect_ratio={a}",
          f"initial_conditions.parameters.n_height={n}",
          f"output.snapshot_interval={snapshot_interval}"] + list(extra)
    scene = load_scene("cliff_collapse", ov)
    out = tempfile.mkdtemp(prefix="cliff_")
    t0 = time.perf_counter()
    s = run_scene(scene, out)
    wall = time.perf_counter() - t0
    H = scene["initial_conditions"]["parameters"].get("height", 0.1)
    L0 = H / a
    dx = H / n
    history = []
    for f in sorted(glob.glob(os.path.join(out, "snapshot_*.h5"))) + [os.path.join(out, "final.h5")]:
        p, attrs = read_snapshot(f)
        history.append((round(float(attrs["time"]), 3), round((front_position(p, dx) - L0) / L0, 4)))
    p, attrs = read_snapshot(os.path.join(out, "final.h5"))
    law = 1.8 * a if a < 3 else 2.3 * a ** (2 / 3)
    r = runout(p, attrs)
    row = {"aspect_ratio": a, "n_height": n, "overrides": list(extra),
           "n_particles": s["n_particles"], "steps": s["steps"], "wall_time_s": round(wall, 1),
           "termination": s["termination"], "t_end_s": round(float(attrs["time"]), 3),
           "runout": round(r, 4), "runout_law": law, "relative_error": round(r / law - 1, 4),
           # deposit at least 2 % / 5 % of H_0 thick (thickness-threshold front)
           "runout_h2pct": round((thickness_front(p, dx, 0.02 * H) - L0) / L0, 4),
           "runout_h5pct": round((thickness_front(p, dx, 0.05 * H) - L0) / L0, 4),
           "max_height": round(float((p.position[:, 1].max() + dx / 2) / H), 4),
           "front_history": history}
    if keep:
        os.makedirs(keep, exist_ok=True)
        tag = "_".join([f"a{a}", f"n{n}"] + [o.split("=")[-1] for o in extra])
        shutil.copy(os.path.join(out, "final.h5"), os.path.join(keep, tag + ".h5"))
    shutil.rmtree(out, ignore_errors=True)
    return row


if __name__ == "__main__":
    row = run_case(float(sys.argv[1]), int(sys.argv[2]), sys.argv[3:], os.environ.get("CLIFF_KEEP"))
    print(json.dumps(row), flush=True)
