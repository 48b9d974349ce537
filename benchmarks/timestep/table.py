"""Markdown tables of benchmarks/timestep/results.json (per configuration: mean and spread
over the flaw seeds).

    python benchmarks/timestep/table.py [benchmarks/timestep/results.json]
"""
from __future__ import annotations

import json
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

DAMAGE_TIMES = (2.0, 3.0)


def damage_at(run: dict, t: float) -> dict:
    for d in run["damage_at"]:
        if abs(d["time"] - t) < 1e-9:
            return d
    raise KeyError(f"no snapshot at t = {t} s")


def _mean_spread(values) -> str:
    v = np.asarray(values, float)
    if v.size == 1:
        return f"{v[0]:.3f}"
    return f"{v.mean():.3f} ± {v.std(ddof=1):.3f}"


def rows(runs: list[dict]) -> list[str]:
    groups = defaultdict(list)
    for r in runs:
        if "failed" in r:
            continue
        groups[(r["projectile_radius"], r["n_target"], r["courant"],
                r.get("damage_factor", 0.15))].append(r)
    head = ("| R_p (m) | n_target | Courant | damage_factor | seeds | steps | wall (s) | "
            "dt median / min (s) | "
            "limiters (courant/damage) | energy error | M_lr/M_tot | "
            + " | ".join(f"mean D, f(D>0.5) at {t:g} s" for t in DAMAGE_TIMES) + " |")
    out = [head, "|" + "---|" * (11 + len(DAMAGE_TIMES))]
    for (rp, n, c, df), g in sorted(groups.items()):
        lim = defaultdict(int)
        for r in g:
            for k, v in r["time_step_limiters"].items():
                lim[k] += v
        damage = []
        for t in DAMAGE_TIMES:
            d = [damage_at(r, t) for r in g]
            damage.append(_mean_spread([x["target_mean_damage"] for x in d]) + ", "
                          + _mean_spread([x["target_mass_fraction_D_gt_0.5"] for x in d]))
        out.append(
            f"| {rp:g} | {n} | {c:g} | {df:g} | {len(g)} | "
            f"{np.mean([r['steps'] for r in g]):.0f} | "
            f"{np.mean([r['wall_time_s'] for r in g]):.1f} | "
            f"{np.median([r['dt_median'] for r in g]):.4f} / "
            f"{min(r['dt_min_after_contact'] for r in g):.4f} | "
            f"{lim.get('courant', 0) / len(g):.0f}/{lim.get('damage', 0) / len(g):.0f} | "
            f"{np.mean([abs(r['energy_error']) for r in g]):.1e} "
            f"(max {max(abs(r['energy_error']) for r in g):.1e}) | "
            f"{_mean_spread([r['M_lr_over_M_tot'] for r in g])} | " + " | ".join(damage) + " |")
    return out


def paired_rows(runs: list[dict]) -> list[str]:
    """Each run against the run of the smallest Courant number (at the smallest damage
    factor) with the same flaws (seed), resolution and projectile: the time-step error with
    the flaw realisation held fixed."""
    ok = [r for r in runs if "failed" not in r]
    ref = {}
    for r in sorted(ok, key=lambda r: (r.get("damage_factor", 0.15), r["courant"])):
        ref.setdefault((r["projectile_radius"], r["n_target"], r["seed"]), r)
    head = ("| R_p (m) | n_target | seed | Courant, damage_factor | d(M_lr/M_tot) | "
            + " | ".join(f"d mean D at {t:g} s" for t in DAMAGE_TIMES) + " | steps ratio |")
    out = [head, "|" + "---|" * (6 + len(DAMAGE_TIMES))]
    for r in sorted(ok, key=lambda r: (r["projectile_radius"], r["n_target"], r["seed"],
                                        r.get("damage_factor", 0.15), r["courant"])):
        base = ref[(r["projectile_radius"], r["n_target"], r["seed"])]
        if base is r:
            continue
        dd = [damage_at(r, t)["target_mean_damage"] - damage_at(base, t)["target_mean_damage"]
              for t in DAMAGE_TIMES]
        out.append(f"| {r['projectile_radius']:g} | {r['n_target']} | {r['seed']} | "
                   f"{r['courant']:g}, {r.get('damage_factor', 0.15):g} vs "
                   f"{base['courant']:g}, {base.get('damage_factor', 0.15):g} | "
                   f"{r['M_lr_over_M_tot'] - base['M_lr_over_M_tot']:+.3f} | "
                   + " | ".join(f"{x:+.4f}" for x in dd)
                   + f" | {base['steps'] / r['steps']:.2f} |")
    return out


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    path = argv[0] if argv else str(Path(__file__).with_name("results.json"))
    with open(path) as f:
        data = json.load(f)
    print("\n".join(rows(data["runs"])))
    print()
    print("\n".join(paired_rows(data["runs"])))
    return 0


if __name__ == "__main__":
    sys.exit(main())
