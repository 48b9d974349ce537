"""Tables of the Jutzi (2015) Fig. 5 study from the workflow's results/qstar.json.

Per target type and radius: Q*_RD at each resolution (N-body measure, linear interpolation
of the 0.5 crossing in log Q_R), the combined value with its error budget (bracketing
half-width and the resolution term, ``error_budget``), the energy-balance value, and the
LS2012 oblique prediction for the hydro target (c* = 1.9, mu-bar = 0.36; eqs. 11-12, 23,
28; docs/references.md). Then the paper's ratios: friction/hydro (paper 5-10),
crushing/friction (2-3), cohesion/crushing (~1 for R_t >= 1 km), each with the two errors
added in quadrature (dex). Writes fig5_onebody/summary.json and prints markdown tables.

    python benchmarks/paper/fig5_summary.py [benchmarks/paper/fig5_onebody/qstar.json]
"""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
TYPES = ("hydro", "friction", "friction_crushing", "friction_crushing_cohesion")
RATIOS = (("friction", "hydro", "5 - 10"), ("friction_crushing", "friction", "2 - 3"),
          ("friction_crushing_cohesion", "friction_crushing", "~1"))


def ls2012_hydro(R_t: float) -> float:
    from reaccumulation.scaling_laws import ls2012_qstar_for_target
    return float(ls2012_qstar_for_target(R_t, 1300.0, 1300.0, 3000.0, 45.0))


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    path = Path(argv[0]) if argv else HERE / "fig5_onebody" / "qstar.json"
    q = json.load(open(path))
    entries = {(t, e["R_t"]): e for t in TYPES for e in q.get(t, [])}
    radii = sorted({r for _, r in entries})
    print("| type | R_t (km) | " + " | ".join(f"n = {n}" for n in q["analysis"]["resolutions"])
          + " | Q*_RD (J/kg) | error (dex): bracket, resolution, total | energy balance | LS2012 oblique |")
    print("|---" * (6 + len(q["analysis"]["resolutions"])) + "|")
    out = {"source": str(path), "rows": [], "ratios": []}
    for t in TYPES:
        for r in radii:
            e = entries.get((t, r))
            if e is None:
                continue
            per = {b["resolution"]: b for b in e["by_resolution"]}
            cells = []
            for n in q["analysis"]["resolutions"]:
                b = per.get(n)
                cells.append("-" if b is None or b["Q_RD_star"] is None else
                             f"{b['Q_RD_star']:.3g}" + ("" if b["bracketed"] else " (not bracketed)"))
            eb = e.get("energy_balance", {}).get("Q_RD_star")
            budget = e.get("error_budget", {})
            ls = ls2012_hydro(r) if t == "hydro" else None
            print(f"| {t} | {r / 1e3:g} | " + " | ".join(cells)
                  + f" | **{e['Q_RD_star']:.3g}** | {budget.get('estimator_dex', float('nan')):.2f}, "
                    f"{budget.get('resolution_dex', float('nan')):.2f}, {e['Q_RD_star_err_dex']:.2f} | "
                  + (f"{eb:.3g}" if eb else "-") + " | " + (f"{ls:.3g}" if ls else "-") + " |")
            out["rows"].append({"target_type": t, "R_t": r, "Q_RD_star": e["Q_RD_star"],
                                "err_dex": e["Q_RD_star_err_dex"], "error_budget": budget,
                                "by_resolution": {n: per[n]["Q_RD_star"] for n in per},
                                "energy_balance": eb, "ls2012_oblique": ls,
                                "bracketed": e["bracketed"], "flag": e["flag"]})
    print()
    print("| ratio | " + " | ".join(f"R_t = {r / 1e3:g} km" for r in radii) + " | paper |")
    print("|---" * (2 + len(radii)) + "|")
    for a, b, paper in RATIOS:
        cells = []
        for r in radii:
            ea, eb_ = entries.get((a, r)), entries.get((b, r))
            if not ea or not eb_ or not ea["Q_RD_star"] or not eb_["Q_RD_star"]:
                cells.append("-")
                continue
            ratio = ea["Q_RD_star"] / eb_["Q_RD_star"]
            dex = math.hypot(ea["Q_RD_star_err_dex"], eb_["Q_RD_star_err_dex"])
            per_n = []
            for n in q["analysis"]["resolutions"]:
                pa = {x["resolution"]: x for x in ea["by_resolution"]}.get(n)
                pb = {x["resolution"]: x for x in eb_["by_resolution"]}.get(n)
                if pa and pb and pa["Q_RD_star"] and pb["Q_RD_star"]:
                    per_n.append(f"{pa['Q_RD_star'] / pb['Q_RD_star']:.2g} at n = {n}")
            cells.append(f"**{ratio:.2g}** ({ratio / 10 ** dex:.2g} - {ratio * 10 ** dex:.2g}); "
                         + ", ".join(per_n))
            out["ratios"].append({"ratio": f"{a}/{b}", "R_t": r, "value": ratio, "err_dex": dex,
                                  "paper": paper})
        print(f"| {a} / {b} | " + " | ".join(cells) + f" | {paper} |")
    (path.parent / "summary.json").write_text(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
