"""Fragments, antipodal velocity and mass distribution of a gypsum_impact run (SI).

Fragments are connected intact target material: particles with damage below
``DAMAGE_THRESHOLD`` linked friends-of-friends style when closer than
``LINK_FACTOR * (h_i + h_j) / 2`` (``handoff.bodies.find_fragments``, reused as is).
Fully damaged particles count as individual (unresolved) fragments of one particle each.

    python benchmarks/gypsum/analyse.py RUN_DIR [RUN_DIR ...]
"""
from __future__ import annotations

import json
import os
import sys

import h5py
import numpy as np

from handoff.bodies import find_fragments
from sph.setup.generators.gypsum_impact import antipodal_velocity

DAMAGE_THRESHOLD = 0.5
LINK_FACTOR = 1.5   # (h_i + h_j)/2 * 1.5 ~ 1.8 particle spacings: nearest neighbours linked


def analyse(run_dir: str, damage_threshold=DAMAGE_THRESHOLD, link_factor=LINK_FACTOR) -> dict:
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    with h5py.File(os.path.join(run_dir, "final.h5")) as f:
        g = f["particles"]
        x = g["position"][:]
        v = g["velocity"][:]
        m = g["mass"][:]
        h = g["smoothing_length"][:]
        d = g["damage"][:]
        mat = g["material_id"][:]
        time = float(f.attrs["time"])
    geo = summary["gypsum_impact"]
    target = mat == 0
    m_t = float(m[target].sum())
    labels = find_fragments(x[target], h[target], d[target], damage_threshold=damage_threshold,
                            link_factor=link_factor, min_particles=1)
    mt = m[target]
    masses = np.bincount(labels[labels >= 0], weights=mt[labels >= 0]) if np.any(labels >= 0) \
        else np.zeros(0)
    masses = np.concatenate([masses, mt[labels < 0]])   # damaged particles: one each
    masses = np.sort(masses)[::-1]
    cumulative = [[float(mm / m_t), int(k + 1)] for k, mm in enumerate(masses[:50])]
    va = antipodal_velocity(x, v, m, mat, 0, geo["target_radius"])
    return {
        "run_dir": run_dir, "time": time, "n_particles": summary["n_particles"],
        "n_target": int(target.sum()), "steps": summary["steps"],
        "wall_time_s": summary["wall_time_s"], "termination": summary["termination"],
        "energy_error": summary["energy_error"], "momentum_error": summary["momentum_error"],
        "particle_steps_per_s": summary["particle_steps_per_s"],
        "largest_fragment": float(masses[0] / m_t) if masses.size else 0.0,
        "second_fragment": float(masses[1] / m_t) if masses.size > 1 else 0.0,
        "n_fragments_2plus": int(np.count_nonzero(np.bincount(labels[labels >= 0]) >= 2))
        if np.any(labels >= 0) else 0,
        "antipodal_velocity": va,
        "mean_damage": float(np.sum(mt * d[target]) / m_t),
        "fully_damaged_fraction": float(np.sum(mt[d[target] >= 0.99]) / m_t),
        "cumulative_mass_distribution": cumulative,
        "time_step_limiters": summary["time_step_limiters"],
        "specific_energy": geo["specific_energy"],
        "damage_threshold": damage_threshold, "link_factor": link_factor,
    }


if __name__ == "__main__":
    for path in sys.argv[1:]:
        r = analyse(path)
        r.pop("cumulative_mass_distribution")
        print(json.dumps(r, indent=1))
