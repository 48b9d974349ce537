"""``handoff FINAL.h5 -o DIR``: SPH snapshot -> REBOUND simulation file + handoff.json."""
from __future__ import annotations

import argparse
import logging
import sys


def build_parser():
    p = argparse.ArgumentParser(
        prog="handoff",
        description="Hand an SPH end state (snapshot schema, SI) to REBOUND: writes "
                    "DIR/handoff.bin, DIR/bodies.h5 and DIR/handoff.json (with the "
                    "energy-balance largest remnant). Exit status: 0 done (a warning on "
                    "stderr if the snapshot is not its run's final state), 2 invalid input "
                    "(nothing written), 3 numerical trouble.")
    p.add_argument("snapshot", help="snapshot file (HDF5, dim = 3)")
    p.add_argument("-o", "--output", required=True, help="output directory")
    p.add_argument("--radius-rule", choices=("particle_density", "material_density"),
                   default="particle_density",
                   help="sphere radius (3 m / (4 pi rho))^(1/3) with the particle's density "
                        "(default) or the material's rho0")
    p.add_argument("--keep-vapour", action="store_true",
                   help="do not drop particles above their material's vaporisation_energy")
    p.add_argument("--fragments", action="store_true",
                   help="hand intact fragments over as one body each")
    p.add_argument("--damage-threshold", type=float, default=0.5,
                   help="a particle is intact if damage < this (default 0.5)")
    p.add_argument("--link-factor", type=float, default=1.0,
                   help="fragment linking length, in units of (h_i + h_j) / 2 (default 1)")
    p.add_argument("--min-fragment-particles", type=int, default=2)
    p.add_argument("--seed", choices=("potential", "fragment"), default="potential",
                   help="energy-balance seed: lowest potential (default) or largest fragment")
    p.add_argument("--max-iterations", type=int, default=200)
    p.add_argument("--potential", choices=("auto", "direct", "tree"), default="auto",
                   help="energy balance potentials: exact O(N^2) sums, the Barnes-Hut tree "
                        "of sph.gravity, or auto (the tree above 2e5 particles)")
    p.add_argument("-q", "--quiet", action="store_true")
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.WARNING if args.quiet else logging.INFO,
                        format="%(asctime)s %(name)s: %(message)s", stream=sys.stderr)
    from .core import run_handoff
    from .errors import NumericalError
    try:
        res = run_handoff(args.snapshot, args.output, radius_rule=args.radius_rule,
                          drop_vapour=not args.keep_vapour, fragments=args.fragments,
                          damage_threshold=args.damage_threshold,
                          link_factor=args.link_factor,
                          min_fragment_particles=args.min_fragment_particles,
                          energy_balance_seed=args.seed, max_iterations=args.max_iterations,
                          potential=args.potential)
    except NumericalError as err:
        print(f"handoff: numerical trouble: {err}", file=sys.stderr)
        return 3
    except ValueError as err:       # InputError, SnapshotError: the message names the file
        print(f"handoff: error: {err}", file=sys.stderr)
        return 2
    except OSError as err:          # e.g. the output folder cannot be created
        where = f"{err.filename}: " if err.filename else ""
        print(f"handoff: error: {where}{err.strerror or err}", file=sys.stderr)
        return 2
    eb = res["energy_balance"]
    print(f"{res['n_bodies']} bodies, {res['n_dropped']} dropped; energy balance: "
          f"M_lr/M_tot = {eb['M_lr_over_M_tot']:.4f} ({eb['iterations']} iterations), "
          f"M_second/M_tot = {eb['M_second_over_M_tot']:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
