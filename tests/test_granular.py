"""Run-out measurement of granular deposits (sph.analysis.granular), without a simulation."""
import numpy as np

from sph.analysis.granular import front_position, thickness_front
from sph.particles import Particles


def _column(nx, ny, dx, extra=()):
    xs = dx * (np.arange(nx) + 0.5)
    ys = dx * (np.arange(ny) + 0.5)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    pos = np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)], axis=1)
    if len(extra):
        pos = np.vstack([pos, np.asarray(extra, dtype=float)])
    p = Particles(pos.shape[0])
    p.set("position", pos)
    return p


def test_unmoved_column_measures_its_length():
    """The generator's lattice (last centre at L_0 - dx/2) measures L_0 exactly."""
    dx = 0.01
    p = _column(20, 10, dx)
    assert abs(front_position(p, dx) - 0.2) < 1e-12
    assert abs(thickness_front(p, dx, 0.05) - 0.2) < 1e-12


def test_grains_thrown_ahead_do_not_count():
    """A single grain or a pair of grains ahead of the deposit is not its front (the pair
    counted with the former rule 'at least one neighbour within 1.5 dx')."""
    dx = 0.01
    ahead = [(0.30, 0.005, 0.0), (0.31, 0.005, 0.0), (0.40, 0.005, 0.0)]
    p = _column(20, 10, dx, ahead)
    assert abs(front_position(p, dx) - 0.2) < 1e-12
    # a sheet one particle thick that stays connected is part of the deposit
    sheet = [(0.2 + dx * (k + 0.5), 0.005, 0.0) for k in range(5)]
    p = _column(20, 10, dx, sheet)
    assert abs(front_position(p, dx) - 0.25) < 1e-12
    # ... one particle (dx) thick: a thickness threshold above dx leaves it out
    assert abs(thickness_front(p, dx, 1.5 * dx) - 0.2) < 1e-12
    assert thickness_front(p, dx, 0.5 * dx) > 0.25
