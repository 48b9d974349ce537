"""Collect the paper-comparison results into benchmarks/paper/results.json and print the tables.

Reads the workflow outputs of benchmarks/paper/run_workflows.sh
(benchmarks/paper/run/{fig5,basalt}/results/qstar.json) and, if present,
benchmarks/paper/fig4.json. Ratios of Q*_RD between types carry the quadrature sum of the two
half-widths (dex). Basalt is compared with Benz & Asphaug (1999), basalt at 3 km/s
(reaccumulation.scaling_laws.BENZ_ASPHAUG_1999["basalt_3kms"]: Q_0 = 3.5e7 erg/g, a = -0.38,
B = 0.3 erg cm^3 g^-2, b = 1.36, rho = 2.7 g/cm^3), evaluated at R = R_t.

    python benchmarks/paper/summarize.py [-o benchmarks/paper/results.json]
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1]))
from reaccumulation import scaling_laws  # noqa: E402

TYPES = ["hydro", "friction", "friction_crushing", "friction_crushing_cohesion"]
RUN_KEYS = ["Q_R", "Q", "M_lr_over_M_tot", "M_lr_over_M_tot_energy_balance", "n_particles",
            "sph_steps", "sph_t_end", "sph_wall_time_s", "termination", "energy_error",
            "reacc_wall_time_s", "n_bodies"]


def load(path):
    path = Path(path)
    return json.load(open(path)) if path.exists() else None


def entry_summary(e):
    eb = e.get("energy_balance") or {}
    runs = sorted(e.get("runs", []), key=lambda r: r["Q_R"])
    out = {"R_t": e["R_t"], "R_C1": e.get("R_C1"), "Q_RD_star": e.get("Q_RD_star"),
           "Q_RD_star_err_dex": e.get("Q_RD_star_err_dex"),
           "Q_RD_star_interval": e.get("Q_RD_star_interval"), "bracketed": e.get("bracketed"),
           "flag": e.get("flag"), "limit": e.get("limit"), "limit_value": e.get("limit_value"),
           "Q_RD_star_energy_balance": eb.get("Q_RD_star"),
           "Q_RD_star_energy_balance_err_dex": eb.get("Q_RD_star_err_dex"),
           "n_runs": len(runs),
           "sph_wall_time_s_total": sum(r.get("sph_wall_time_s") or 0.0 for r in runs),
           "reacc_wall_time_s_total": sum(r.get("reacc_wall_time_s") or 0.0 for r in runs),
           "runs": [{k: r.get(k) for k in RUN_KEYS} for r in runs]}
    # Q*_D in the Q = m_p v^2 / (2 M_t) convention (Benz & Asphaug 1999): interpolate log Q
    # against log Q_R over the runs at the Q*_RD found
    q = out["Q_RD_star"]
    pts = [(math.log10(r["Q_R"]), math.log10(r["Q"])) for r in runs if r.get("Q")]
    if q and len(pts) >= 2:
        x = math.log10(q)
        pts.sort()
        for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
            if x0 <= x <= x1 or (x < pts[0][0] and (x0, y0) == pts[0]) or (x > pts[-1][0] and (x1, y1) == pts[-1]):
                out["Q_D_star_Q_convention"] = 10 ** (y0 + (y1 - y0) * (x - x0) / (x1 - x0))
                break
    return out


def ratio(a, b):
    if not a or not b or a["Q_RD_star"] is None or b["Q_RD_star"] is None:
        return None
    ea, eb = a["Q_RD_star_err_dex"] or 0.0, b["Q_RD_star_err_dex"] or 0.0
    r = a["Q_RD_star"] / b["Q_RD_star"]
    s = math.hypot(ea, eb)
    out = {"ratio": r, "err_dex": s, "interval": [r * 10 ** -s, r * 10 ** s]}
    qa, qb = a.get("Q_RD_star_energy_balance"), b.get("Q_RD_star_energy_balance")
    if qa and qb:
        out["ratio_energy_balance"] = qa / qb
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--output", default=str(HERE / "results.json"))
    args = ap.parse_args(argv)
    res = {"units": "SI (J/kg, m, s)",
           "machine": "shared 2-core Intel Xeon development machine, 1 Numba thread, "
                      "snakemake --cores 1, other agents' jobs running at the same time",
           "commands": ["bash benchmarks/paper/run_workflows.sh",
                        "bash benchmarks/paper/run_n2000.sh",
                        "python benchmarks/paper/fig4.py --n 10000",
                        "python benchmarks/paper/summarize.py"],
           "paper": {"friction_over_hydro": [5.0, 10.0], "crushing_over_friction": [2.0, 3.0],
                     "fig4_M_lr_over_M_tot_800s": {"hydro": 0.10, "friction": 0.67,
                                                   "friction_crushing": 0.82,
                                                   "friction_crushing_cohesion": 0.82}}}
    fig5 = load(HERE / "run/fig5/results/qstar.json")
    if fig5:
        res["fig5"] = {"config": "workflows/config/paper_lowres.yaml",
                       "analysis": fig5.get("analysis"),
                       "types": {t: [entry_summary(e) for e in fig5.get(t, [])] for t in TYPES}}
        ratios = []
        by = {t: {e["R_t"]: e for e in res["fig5"]["types"][t]} for t in TYPES}
        for R in sorted(by["hydro"]):
            ratios.append({"R_t": R,
                           "friction_over_hydro": ratio(by["friction"].get(R), by["hydro"].get(R)),
                           "crushing_over_friction": ratio(by["friction_crushing"].get(R), by["friction"].get(R)),
                           "cohesion_over_crushing": ratio(by["friction_crushing_cohesion"].get(R),
                                                           by["friction_crushing"].get(R))})
        res["fig5"]["ratios"] = ratios
        res["fig5"]["fit"] = fig5.get("fit")
    hi = load(HERE / "run/fig5_n2000/results/qstar.json")
    if hi:
        types = [t for t in TYPES if t in hi]
        sec = {"config": "workflows/config/paper_lowres_n2000.yaml", "analysis": hi.get("analysis"),
               "types": {t: [entry_summary(e) for e in hi.get(t, [])] for t in types}}
        by = {t: {e["R_t"]: e for e in sec["types"][t]} for t in types}
        sec["ratios"] = [{"R_t": R,
                          "friction_over_hydro": ratio(by.get("friction", {}).get(R), by["hydro"].get(R)),
                          "crushing_over_friction": ratio(by.get("friction_crushing", {}).get(R),
                                                          by.get("friction", {}).get(R))}
                         for R in sorted(by.get("hydro", {}))]
        comp = []
        if fig5:
            lo = {t: {e["R_t"]: e for e in res["fig5"]["types"][t]} for t in TYPES}
            for t in types:
                for R, e in by[t].items():
                    l = lo.get(t, {}).get(R)
                    if l and l["Q_RD_star"] and e["Q_RD_star"]:
                        comp.append({"target_type": t, "R_t": R, "Q_RD_star_n1000": l["Q_RD_star"],
                                     "Q_RD_star_n2000": e["Q_RD_star"],
                                     "log10_n2000_over_n1000": math.log10(e["Q_RD_star"] / l["Q_RD_star"])})
        sec["resolution_change"] = comp
        res["fig5_n2000"] = sec
    bas = load(HERE / "run/basalt/results/qstar.json")
    if bas:
        p = scaling_laws.BENZ_ASPHAUG_1999["basalt_3kms"]
        rows = []
        for e in bas.get("basalt_intact", []):
            s = entry_summary(e)
            ba = float(scaling_laws.qstar_d_benz_asphaug_table(s["R_t"], "basalt_3kms"))
            s["BA99_Q_D_star"] = ba
            if s["Q_RD_star"]:
                s["ratio_to_BA99"] = s["Q_RD_star"] / ba
                s["log10_ratio_to_BA99"] = math.log10(s["Q_RD_star"] / ba)
            if s.get("Q_D_star_Q_convention"):
                s["ratio_to_BA99_Q_convention"] = s["Q_D_star_Q_convention"] / ba
            if s.get("Q_RD_star_energy_balance"):
                s["ratio_to_BA99_energy_balance"] = s["Q_RD_star_energy_balance"] / ba
            rows.append(s)
        res["basalt"] = {"config": "workflows/config/paper_basalt_lowres.yaml",
                         "BA99_basalt_3kms": dict(p, units="cgs: Q_0 erg/g, B erg cm^3 g^-2, R in cm; rho kg/m^3"),
                         "radii": rows, "fit": bas.get("fit")}
    fig4 = load(HERE / "fig4.json")
    if fig4:
        res["fig4"] = fig4
    json.dump(res, open(args.output, "w"), indent=1)

    def g(x, f="{:.3g}"):
        return "-" if x is None else f.format(x)
    if fig5:
        print("| type | R_t (m) | Q*_RD N-body (J/kg) | interval | err (dex) | flag | Q*_RD energy balance | runs | SPH wall sum (s) |")
        print("|---|---|---|---|---|---|---|---|---|")
        for t in TYPES:
            for s in res["fig5"]["types"][t]:
                iv = s["Q_RD_star_interval"]
                print(f"| {t} | {s['R_t']:.0f} | {g(s['Q_RD_star'])} | {('%.3g-%.3g' % tuple(iv)) if iv else '-'} | "
                      f"{g(s['Q_RD_star_err_dex'], '{:.2f}')} | {s['flag']} | {g(s['Q_RD_star_energy_balance'])} | "
                      f"{s['n_runs']} | {s['sph_wall_time_s_total']:.0f} |")
        print()
        for r in res["fig5"]["ratios"]:
            for k in ("friction_over_hydro", "crushing_over_friction", "cohesion_over_crushing"):
                v = r[k]
                if v:
                    print(f"R_t={r['R_t']:.0f} {k}: {v['ratio']:.2f} (x/÷ 10^{v['err_dex']:.2f} = "
                          f"{v['interval'][0]:.2f}-{v['interval'][1]:.2f}); energy balance {g(v.get('ratio_energy_balance'), '{:.2f}')}")
        print()
    if hi:
        print("n_target = 2000:")
        for t, v in res["fig5_n2000"]["types"].items():
            for e in v:
                iv = e["Q_RD_star_interval"]
                print(f"| {t} | {e['R_t']:.0f} | {g(e['Q_RD_star'])} | {('%.3g-%.3g' % tuple(iv)) if iv else '-'} | "
                      f"{g(e['Q_RD_star_err_dex'], '{:.2f}')} | {e['flag']} | {g(e['Q_RD_star_energy_balance'])} | "
                      f"{e['n_runs']} | {e['sph_wall_time_s_total']:.0f} |")
        for r in res["fig5_n2000"]["ratios"]:
            for k in ("friction_over_hydro", "crushing_over_friction"):
                v = r[k]
                if v:
                    print(f"n2000 R_t={r['R_t']:.0f} {k}: {v['ratio']:.2f} ({v['interval'][0]:.2f}-{v['interval'][1]:.2f}); "
                          f"energy balance {g(v.get('ratio_energy_balance'), '{:.2f}')}")
        for c in res["fig5_n2000"]["resolution_change"]:
            print(f"{c['target_type']} {c['R_t']:.0f}: {c['Q_RD_star_n1000']:.3g} -> {c['Q_RD_star_n2000']:.3g} "
                  f"({c['log10_n2000_over_n1000']:+.2f} dex)")
        print()
    if bas:
        print("| R_t (m) | Q*_RD N-body | interval | err (dex) | Q*_D (Q conv.) | energy balance | B&A99 | ratio | flag |")
        print("|---|---|---|---|---|---|---|---|---|")
        for s in res["basalt"]["radii"]:
            iv = s["Q_RD_star_interval"]
            print(f"| {s['R_t']:.0f} | {g(s['Q_RD_star'])} | {('%.3g-%.3g' % tuple(iv)) if iv else '-'} | "
                  f"{g(s['Q_RD_star_err_dex'], '{:.2f}')} | {g(s.get('Q_D_star_Q_convention'))} | "
                  f"{g(s['Q_RD_star_energy_balance'])} | {s['BA99_Q_D_star']:.3g} | {g(s.get('ratio_to_BA99'), '{:.2f}')} | {s['flag']} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
