"""``reaccumulate DIR -o DIR2``: follow the handoff bodies under gravity with collisions."""
from __future__ import annotations

import argparse
import logging
import sys

from .collisions import POLICIES


def build_parser():
    p = argparse.ArgumentParser(
        prog="reaccumulate",
        description="Run REBOUND (leapfrog, tree gravity, tree collisions) on a handoff "
                    "directory; writes DIR2/remnant.json, DIR2/remnant_bodies.h5 and a "
                    "simulation archive DIR2/archive.bin. All values SI. Exit status: 0 "
                    "done, 2 invalid input (nothing computed, nothing left behind), 3 "
                    "numerical trouble (a fresh run's files are removed).")
    p.add_argument("handoff_dir", help="directory written by `handoff`")
    p.add_argument("-o", "--output", required=True, help="output directory")
    p.add_argument("--t-end", type=float, default=None,
                   help="fixed model time in s (default: until M_lr stops growing)")
    p.add_argument("--t-max-factor", type=float, default=100.0,
                   help="hard maximum, in dynamical times 1/sqrt(G rho_max) (default 100)")
    p.add_argument("--t-min-factor", type=float, default=5.0)
    p.add_argument("--plateau-factor", type=float, default=5.0,
                   help="M_lr must not grow over this many t_dyn to stop (default 5)")
    p.add_argument("--plateau-tol", type=float, default=1e-3,
                   help="relative growth counted as 'not growing' (default 1e-3)")
    p.add_argument("--opening-angle", type=float, default=0.5,
                   help="Barnes-Hut opening angle theta (default 0.5)")
    p.add_argument("--dt", type=float, default=None, help="time step in s")
    p.add_argument("--dt-factor", type=float, default=0.01,
                   help="dt = factor / sqrt(G rho_max) when --dt is not given (default 0.01)")
    p.add_argument("--escape-radius", type=float, default=None,
                   help="m; default escape-factor * R_ref")
    p.add_argument("--escape-factor", type=float, default=20.0,
                   help="escape radius in units of R_ref = (3 M / (4 pi rho_bulk))^(1/3)")
    p.add_argument("--policy", choices=POLICIES, default="bound",
                   help="collision outcome: merge if bound else bounce (default), the same "
                        "with a spin limit, or perfect merging")
    p.add_argument("--restitution", type=float, default=0.5,
                   help="normal coefficient of restitution for bounces (default 0.5)")
    p.add_argument("--archive-interval", type=float, default=None,
                   help="s of model time between archive snapshots (default 2.5 t_dyn)")
    p.add_argument("--resume", action="store_true",
                   help="continue from the last snapshot in DIR2/archive.bin")
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("-q", "--quiet", action="store_true")
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.WARNING if args.quiet else logging.INFO,
                        format="%(asctime)s %(name)s: %(message)s", stream=sys.stderr)
    from .errors import InputError, NumericalError
    from .run import RunConfig, reaccumulate
    cfg = RunConfig(opening_angle=args.opening_angle, dt=args.dt, dt_factor=args.dt_factor,
                    t_end=args.t_end, t_min_factor=args.t_min_factor,
                    t_max_factor=args.t_max_factor, plateau_factor=args.plateau_factor,
                    plateau_tol=args.plateau_tol, archive_interval=args.archive_interval,
                    escape_radius=args.escape_radius, escape_factor=args.escape_factor,
                    policy=args.policy, restitution=args.restitution,
                    progress=False if args.no_progress else None)
    try:
        rep = reaccumulate(args.handoff_dir, args.output, cfg, resume=args.resume)
    except NumericalError as err:
        print(f"reaccumulate: numerical trouble: {err}", file=sys.stderr)
        return 3
    except (InputError, ValueError) as err:
        print(f"reaccumulate: error: {err}", file=sys.stderr)
        return 2
    except OSError as err:      # e.g. the output directory cannot be written
        where = f"{err.filename}: " if err.filename else ""
        print(f"reaccumulate: error: {where}{err.strerror or err}", file=sys.stderr)
        return 2
    rd = rep["relative_difference"]
    print(f"t_end = {rep['t_end']:.6g} s ({rep['stop_reason']}): M_lr/M_tot = "
          f"{rep['M_lr_over_M_tot']:.4f}, energy balance {rep['energy_balance_M_lr_over_M_tot']:.4f}"
          f", relative difference {'n/a' if rd is None else f'{rd:+.3f}'}; "
          f"{rep['n_bodies']} bodies; wall {rep['wall_time_s']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
