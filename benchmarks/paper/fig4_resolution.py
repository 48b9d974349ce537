"""Jutzi (2015) Fig. 4: M_lr/M_tot against resolution and its extrapolation to N -> infinity.

Reads the rows of ``fig4.json`` and ``fig4_cycles.json`` (written by ``fig4.py``) at the
default Courant number 0.6, groups them by target type and n_target (rows at the same N with
and without gravity cycles are averaged; their difference, <= 0.006, is reported), and fits

    M(N) = M_inf + a N^(-p)

by least squares for p = 1/3 (an error proportional to the particle spacing h ~ N^(-1/3),
the order of SPH at shocks and contact surfaces) and p = 2/3. The extrapolated value is the
p = 1/3 fit; its error bar is the larger of (i) the p = 1/3 vs p = 2/3 difference (the
unknown order) and (ii) with three or more resolutions, the fit's residual scatter.
Writes ``fig4_resolution.json`` and ``fig4_resolution.png``.

    python benchmarks/paper/fig4_resolution.py
"""
from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
MEASURES = ("M_lr_over_M_tot_energy_balance", "M_lr_over_M_tot_nbody")


def load_rows() -> list[dict]:
    rows = []
    for name in ("fig4.json", "fig4_cycles.json"):
        path = HERE / name
        if path.exists():
            rows += json.load(open(path))["rows"]
    return [r for r in rows if r.get("courant") == 0.6]


def fit(n, m, p):
    x = np.asarray(n, dtype=float) ** (-p)
    A = np.vstack([np.ones_like(x), x]).T
    coef, *_ = np.linalg.lstsq(A, np.asarray(m, dtype=float), rcond=None)
    resid = np.asarray(m) - A @ coef
    return float(coef[0]), float(coef[1]), float(np.sqrt(np.mean(resid ** 2))) if len(n) > 2 else None


def main() -> int:
    rows = load_rows()
    by_type = defaultdict(lambda: defaultdict(list))
    for r in rows:
        by_type[r["target_type"]][r["n_target"]].append(r)
    out = {"benchmark": "Jutzi 2015 Fig. 4: M_lr/M_tot against N, extrapolated",
           "model": "M(N) = M_inf + a N^(-p), least squares; p = 1/3 quoted, p = 2/3 for the error",
           "types": {}}
    for t, per_n in by_type.items():
        entry = {"paper_800s": per_n[next(iter(per_n))][0]["paper_M_lr_over_M_tot_800s"],
                 "points": []}
        ns = sorted(per_n)
        for n in ns:
            group = per_n[n]
            point = {"n_target": n, "rows": len(group),
                     "gravity_substeps": sorted({g.get("gravity_substeps", 1) for g in group})}
            for key in MEASURES:
                vals = [g[key] for g in group]
                point[key] = float(np.mean(vals))
                point[key + "_spread"] = float(max(vals) - min(vals))
            entry["points"].append(point)
        if len(ns) >= 2:
            for key in MEASURES:
                vals = [pt[key] for pt in entry["points"]]
                m3, a3, r3 = fit(ns, vals, 1.0 / 3.0)
                m6, a6, r6 = fit(ns, vals, 2.0 / 3.0)
                err = abs(m3 - m6)
                if r3 is not None:
                    err = max(err, r3)
                entry[key] = {"extrapolated": m3, "error": err, "slope_p1/3": a3,
                              "residual_rms_p1/3": r3, "extrapolated_p2/3": m6,
                              "residual_rms_p2/3": r6}
        out["types"][t] = entry
    (HERE / "fig4_resolution.json").write_text(json.dumps(out, indent=1))
    _plot(out)
    for t, e in out["types"].items():
        line = [f"{t}: paper {e['paper_800s']}"]
        for pt in e["points"]:
            line.append(f"N={pt['n_target']}: EB {pt[MEASURES[0]]:.3f} NB {pt[MEASURES[1]]:.3f}")
        for key in MEASURES:
            if key in e:
                line.append(f"{key.split('_')[-1]} -> {e[key]['extrapolated']:.3f} +- {e[key]['error']:.3f}")
        print("; ".join(line))
    return 0


def _plot(out):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(7.0, 4.8), dpi=110)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    colours = {"hydro": "C0", "friction": "C1", "friction_crushing": "C2",
               "friction_crushing_cohesion": "C3"}
    for t, e in out["types"].items():
        c = colours.get(t, "k")
        ns = np.array([pt["n_target"] for pt in e["points"]], dtype=float)
        for key, marker, label in ((MEASURES[0], "o", "energy balance"), (MEASURES[1], "s", "N-body")):
            vals = [pt[key] for pt in e["points"]]
            ax.plot(ns ** (-1 / 3), vals, marker, color=c, mfc="none" if marker == "s" else c,
                    label=f"{t}, {label}")
            if key in e:
                xs = np.linspace(0.0, ns.min() ** (-1 / 3), 20)
                ax.plot(xs, e[key]["extrapolated"] + e[key]["slope_p1/3"] * xs, "-" if marker == "o" else ":",
                        color=c, lw=0.8)
        ax.axhline(e["paper_800s"], color=c, lw=0.6, ls="--")
    ax.set_xlim(left=0.0)
    ax.set_xlabel("N_target^(-1/3)  (resolution: 0 = converged)")
    ax.set_ylabel("M_lr / M_tot")
    ax.set_title("Jutzi (2015) Fig. 4 collision: largest remnant against resolution\n"
                 "(dashed: the paper at 800 s; lines: fits M_inf + a N^(-1/3))", fontsize=9)
    ax.legend(fontsize=6, loc="lower right", ncol=2)
    fig.tight_layout()
    fig.savefig(HERE / "fig4_resolution.png")


if __name__ == "__main__":
    raise SystemExit(main())
