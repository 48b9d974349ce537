"""Issue 14 item 4: the hydrodynamic target of Jutzi (2015) Fig. 4 at several impact angles,
against the oblique Leinhardt & Stewart (2012) law.

Same bodies and speed as Fig. 4 (R_t = 100 km, R_p = 27 km, 3 km/s, target type 1 `hydro`,
one-body EOS), so the same Q_R at every angle; only the geometry changes. Each angle runs the
three stage CLIs (``fig4.one``: sph to the settling criterion, handoff, reaccumulate). The
prediction is LS2012's universal law M_lr/M_tot = 1 - Q_R / (2 Q'*_RD) with the oblique
Q'*_RD of their eqs. 11-12, 23 and 28 (c* = 1.9, mu-bar = 0.36;
``reaccumulation.scaling_laws.qstar_rd_ls2012_oblique``; docs/references.md).

    NUMBA_NUM_THREADS=1 python benchmarks/paper/angles.py [--n 2000] [--angles 0 30 45]
        [--work /tmp/angles] [-o benchmarks/paper/angles.json]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from fig4 import one, report  # noqa: E402


def predicted(row: dict, angle: float) -> dict:
    from reaccumulation.scaling_laws import largest_remnant_fraction, qstar_rd_ls2012_oblique
    rho = 1300.0
    q_prime = float(qstar_rd_ls2012_oblique(100e3, 27e3, rho, rho, angle))
    return {"Q_prime_RD_ls2012_oblique": q_prime,
            "M_lr_over_M_tot_ls2012": float(largest_remnant_fraction(row["Q_R"], q_prime))}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--angles", type=float, nargs="+", default=[0.0, 30.0, 45.0])
    ap.add_argument("--work", default="/tmp/angles")
    ap.add_argument("-o", "--output", default="benchmarks/paper/angles.json")
    args = ap.parse_args(argv)
    rows = []
    for angle in args.angles:
        row = one("hydro", args.n, Path(args.work) / f"angle{angle:g}",
                  [f"impact.angle_deg={angle:g}"])
        row.update({"angle_deg": angle, **predicted(row, angle)})
        rows.append(row)
        report(row, ("angle_deg", "M_lr_over_M_tot_energy_balance", "M_lr_over_M_tot_nbody",
                     "M_lr_over_M_tot_ls2012", "sph_wall_time_s"), args.output,
               "Jutzi 2015 Fig. 4 hydro target against the oblique LS2012 law", rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
