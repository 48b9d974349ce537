"""Issue 14: why the friction target of Jutzi (2015) Fig. 4 keeps 0.83 of M_tot (paper 0.67).

The Fig. 4 collision on target type 2 (`friction`) at n_target = 2000, to the settling stop,
once at the defaults and once per changed setting (friction coefficient, shear modulus,
artificial viscosity, Balsara switch, set-up and numerical choices, material values the paper
does not give, the yield convention, the projectile; ``VARIANTS``); each through the three
stage CLIs (``fig4.one``).
The friction target converged in N between 1e4 and 3e4 (README section 1), so the
sensitivities at 2000 indicate which setting could move it by the missing 0.15.

    NUMBA_NUM_THREADS=1 python benchmarks/paper/friction_sensitivity.py [--n 2000]
        [--work /tmp/friction_sens] [-o benchmarks/paper/friction_sensitivity.json]
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from fig4 import one, report  # noqa: E402

#: name -> extra scene keys; shear modulus of qstar_target_2 is 7.93 GPa (docs/materials.md)
VARIANTS = {
    "default": [],
    "mu_d 0.6": ["materials.target.damaged_friction_mu_d=0.6",
                 "materials.target.internal_friction_mu_i=0.6"],
    "mu_d 0.4": ["materials.target.damaged_friction_mu_d=0.4",
                 "materials.target.internal_friction_mu_i=0.4"],
    "shear modulus / 3": ["materials.target.shear_modulus=2.64e9"],
    "shear modulus x 3": ["materials.target.shear_modulus=2.38e10"],
    "AV alpha 0.5, beta 1": ["artificial_viscosity.alpha=0.5", "artificial_viscosity.beta=1.0"],
    "Balsara off": ["artificial_viscosity.balsara=false"],
    # numerical and set-up choices (session 6)
    "no lithostatic start": ["impact.lithostatic=false"],
    "corrected gradients": ["strength.corrected_gradients=true"],
    # "density=summation" was tried: the run stops at step 1 (u < 0 at the free surface,
    # where the summation underestimates the density), the reason the impact uses continuity
    "Courant 0.3": ["time.courant=0.3"],
    "melt softening off": ["materials.target.melt_energy_u_melt=0"],
    # material values the paper does not give for target 2 (session 7): melt softening
    # (eq. 4) from a tenth of basalt's u_melt, and a tenth of the limiting strength Y_M
    "u_melt / 10": ["materials.target.melt_energy_u_melt=3.4e5"],
    "Y_M / 10": ["materials.target.limiting_strength_Y_M=3.5e8"],
    # the von Mises convention sqrt(3 J2) <= Y instead of the paper's sqrt(J2) <= Y, emulated
    # by dividing the whole yield curve (mu_d, mu_i, Y_M) by sqrt(3)
    "yield on sqrt(3 J2)": ["materials.target.damaged_friction_mu_d=0.4619",
                            "materials.target.internal_friction_mu_i=0.4619",
                            "materials.target.limiting_strength_Y_M=2.021e9"],
    # a strengthless projectile (the hydro target's body) on the friction target: does the
    # projectile's own friction keep it from coupling? (the paper does not say)
    "fluid projectile": ["impact.projectile_material=qstar_target_1"],
}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS))
    ap.add_argument("--work", default="/tmp/friction_sens")
    ap.add_argument("-o", "--output", default="benchmarks/paper/friction_sensitivity.json")
    args = ap.parse_args(argv)
    out = Path(args.output)
    # rows of variants not run now are kept (one file for every variant measured)
    rows = [r for r in (json.load(open(out))["rows"] if out.exists() else [])
            if r.get("variant") not in args.variants]
    for name in args.variants:
        row = one("friction", args.n, Path(args.work) / name.replace(" ", "_").replace("/", ""),
                  VARIANTS[name])
        row["variant"] = name
        rows.append(row)
        report(row, ("variant", "M_lr_over_M_tot_energy_balance", "M_lr_over_M_tot_nbody",
                     "sph_wall_time_s"), args.output,
               "Jutzi 2015 Fig. 4 friction target: sensitivity at low resolution", rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
