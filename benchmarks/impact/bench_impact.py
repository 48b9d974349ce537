"""Impact benchmark: the Jutzi (2015) Fig. 4 geometry at several resolutions.

R_t = 100 km, R_p = 27 km, 3 km/s, 45 deg, target type ``friction`` (type 2: fully damaged,
mu_d = 0.8, no crushing), self-gravity on, lithostatic start. Each resolution runs to the
same model time t_end = t_contact + T R_t / c (default T = 5, ~110 s; the paper shows
t = 800 s), with the settling rule on. Recorded: wall time, steps, dominant time-step
limiter, the cost split (SPH vs gravity), conservation errors, and the end state: the
energy-balance bound mass M_lr / M_tot of the handoff package (Benz & Asphaug 1999
iteration, taken on the SPH state at t_end, i.e. before reaccumulation), the mass-weighted
mean damage and the ejected mass fraction (speed above the two-body escape speed).

    NUMBA_NUM_THREADS=1 python benchmarks/impact/bench_impact.py --n 10000 30000
        [--crossing-times 5] [-o benchmarks/impact/results.json]
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))   # benchmarks/: bench_machine
from bench_machine import report  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))


def end_state(final_path: str, G: float) -> dict:
    from handoff.energy_balance import energy_balance
    from sph.io.snapshot import read_snapshot
    p, attrs = read_snapshot(final_path)
    m = p.mass
    s = np.cbrt(3.0 * m / (4.0 * math.pi * p.density))
    start = time.perf_counter()
    eb = energy_balance(p.position, p.velocity, m, s)
    eb_wall = time.perf_counter() - start
    m_tot = float(m.sum())
    com_v = (m[:, None] * p.velocity).sum(0) / m_tot
    com_x = (m[:, None] * p.position).sum(0) / m_tot
    r_bulk = np.cbrt(3.0 * m_tot / (4.0 * math.pi * np.average(p.density, weights=m)))
    v_esc = math.sqrt(2.0 * G * m_tot / r_bulk)
    speed = np.linalg.norm(p.velocity - com_v, axis=1)
    out = {"M_lr_over_M_tot_energy_balance": float(eb.largest.mass / m_tot),
           "energy_balance_converged": bool(eb.largest.converged),
           "energy_balance_wall_s": eb_wall,
           "escape_speed": v_esc,
           "mass_fraction_faster_than_escape": float(m[speed > v_esc].sum() / m_tot),
           "max_distance_from_com_over_R_t": float(np.linalg.norm(p.position - com_x, axis=1).max())}
    if p.has("damage"):
        out["mean_damage"] = float(np.average(p.damage, weights=m))
    return out


def run(n: int, crossing_times: float) -> dict:
    from sph.run import run_scene
    from sph.scene import load_scene
    sets = ["impact.target_radius=100000.0", "impact.projectile_radius=27000.0",
            "impact.speed=3000.0", "impact.angle_deg=45.0", "impact.target_type=friction",
            f"impact.n_target={n}", f"impact.t_end_crossing_times={crossing_times}",
            "output.snapshots=false", "output.checkpoint_interval_steps=1000000",
            "output.diagnostics_interval_steps=50"]
    scene = load_scene("impact", sets)
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        s = run_scene(scene, out)
        wall = time.perf_counter() - start
        state = end_state(os.path.join(out, "final.h5"), scene["gravity"]["G"])
    state["max_distance_from_com_over_R_t"] /= 1.0e5
    return {"n_target": n, "n_particles": s["n_particles"], "steps": s["steps"],
            "t_reached": s["t_end"], "t_end": scene["stop"]["t_end"],
            "termination": s["termination"], "wall_time_s": wall,
            "sph_seconds": s["sph_seconds"], "gravity_seconds": s["self_gravity"]["seconds"],
            "gravity_seconds_per_evaluation": s["self_gravity"]["seconds_per_evaluation"],
            "particle_steps_per_s": s["particle_steps_per_s"],
            "model_time_per_wall_s": s["model_time_per_wall_s"],
            "mean_neighbours": s["mean_neighbours"],
            "dominant_limiter": s["dominant_limiter"],
            "time_step_limiters": s["time_step_limiters"],
            "energy_error": s["energy_error"], "momentum_error": s["momentum_error"],
            "angular_momentum_error": s["angular_momentum_error"],
            "Q_R": s["Q_R"], "R_C1": s["R_C1"], "impact": s["impact"], **state}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[10000, 30000])
    ap.add_argument("--crossing-times", type=float, default=5.0)
    ap.add_argument("-o", "--output", default=str(Path(__file__).with_name("results.json")))
    args = ap.parse_args(argv)
    rows = []
    for n in args.n:
        row = run(n, args.crossing_times)
        rows.append(row)
        report(row, ("n_particles", "steps", "wall_time_s", "dominant_limiter", "energy_error",
                     "M_lr_over_M_tot_energy_balance"), args.output, rows,
               "shared 2-core machine, other jobs running")
    return 0


if __name__ == "__main__":
    sys.exit(main())
