"""Late-phase neighbour repairs of a long collision (issue 24): per sub-step, how many
particles leave their skin, why (displacement, or growth of h alone), how many are
repaired, and how the lists' entries change.

    NUMBA_NUM_THREADS=1 python benchmarks/core/probe_repairs.py RUN/sph SECONDS OUT.json

RUN/sph is a run directory with a checkpoint (use a copy: the probe resumes it, and the
SIGINT after SECONDS of wall writes a new checkpoint there). ``NeighbourList.update`` and
``_repair`` are wrapped for the probe only. Used on the 1e6 Fig. 4 hydro collision at
t = 400 s (``benchmarks/impact/profile_s18_1e6_late.json``).
"""
from __future__ import annotations

import json
import os
import signal
import sys

import numpy as np

import sph.neighbours as nb
from sph.kernels import SUPPORT

ROWS: list = []
_update = nb.NeighbourList.update
_repair = nb.NeighbourList._repair


def update(self, position, smoothing_length, dim):
    """Record the skin violations the update is about to act on, then update."""
    n = position.shape[0]
    if self._valid and self.skin > 0 and self._position_at_build.shape[0] == n:
        moved = np.linalg.norm(position - self._position_at_build, axis=1)
        reach = 0.5 * SUPPORT * (1 + self.skin) * smoothing_length
        growth = np.maximum(reach - self._reach_at_build, 0.0)
        # the skin's share of the record's reach: what a particle may move or grow by
        margin = self._reach_at_build * self.skin / (1 + self.skin)
        ROWS.append({"moved": int((moved > margin).sum()),
                     "grown": int((growth > margin).sum()),
                     "either": int((moved + growth > margin).sum()),
                     "median_d_over_margin": float(np.median(moved / margin)),
                     "entries": int(self.neighbour_count.sum())})
    return _update(self, position, smoothing_length, dim)


def repair(self, which, position, smoothing_length):
    """Record how many lists a repair renews and how the entries change."""
    before = int(self.neighbour_count.sum())
    done = _repair(self, which, position, smoothing_length)
    ROWS[-1]["repaired"] = int(which.size)
    ROWS[-1]["appended"] = int(self.neighbour_count.sum()) - before
    return done


def main() -> None:
    run_dir, seconds, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    nb.NeighbourList.update = update
    nb.NeighbourList._repair = repair
    signal.signal(signal.SIGALRM, lambda *_: os.kill(os.getpid(), signal.SIGINT))
    signal.alarm(seconds)
    from sph.cli import main as sph_main
    try:
        sph_main(["run", "--resume", run_dir])
    finally:
        with open(out, "w") as f:
            json.dump(ROWS, f, indent=0)


if __name__ == "__main__":
    main()
