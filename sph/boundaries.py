"""Laboratory-scale boundaries: uniform external gravity and rigid planar walls.

ExternalGravity adds a constant acceleration g to every particle; its potential energy
``-sum m g . x`` enters the energy diagnostics, so a column that slumps under gravity
shows a conserved total (minus what the viscosity, friction and the walls dissipate).

RigidWalls are planes ``x_axis = position`` that particles may not cross. After every
update a particle found beyond a wall is put back on it and its velocity component into the
wall is removed; the tangential velocity is kept (``free_slip``), removed (``no_slip``) or
reduced by at most ``friction_coefficient`` times the removed normal velocity (``coulomb``:
the wall's reaction, which includes the weight of the column above, times mu). This is a kinematic
constraint (a perfectly inelastic contact), so a wall can only remove kinetic energy, never
inject it, and no particle leaks through. The SPH kernel is truncated at the wall (no ghost
particles): with continuity density the wall particles keep their density, and the wall
takes up the unbalanced pressure force of the bottom layer.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange


@njit(cache=True)
def _add_uniform(acceleration, g0, g1, g2):
    for i in prange(acceleration.shape[0]):
        acceleration[i, 0] += g0
        acceleration[i, 1] += g1
        acceleration[i, 2] += g2


class ExternalGravity:
    def __init__(self, g):
        g = list(g) + [0.0] * (3 - len(g))
        self.g = np.array(g, dtype=float)

    def add_rates(self, sim):
        _add_uniform(sim.acceleration, self.g[0], self.g[1], self.g[2])

    def potential_energy(self, sim):
        p = sim.particles
        return float(-np.sum(p.mass * (p.position * self.g).sum(axis=1)))

    def time_step(self, sim):
        return np.inf, "external_gravity", -1


FREE_SLIP = 0
NO_SLIP = 1
COULOMB = 2
WALL_FRICTION = {"free_slip": FREE_SLIP, "no_slip": NO_SLIP, "coulomb": COULOMB}


@njit(cache=True)
def _apply_wall(position, velocity, axis, plane, lower, friction, mu):
    n = position.shape[0]
    for i in range(n):
        x = position[i, axis]
        inside = x > plane if lower else x < plane
        if inside:
            continue
        # beyond or exactly on the wall: back onto it, no velocity into it
        position[i, axis] = plane
        vn = velocity[i, axis]
        dvn = 0.0
        if (lower and vn < 0.0) or ((not lower) and vn > 0.0):
            velocity[i, axis] = 0.0
            dvn = abs(vn)
        if friction == NO_SLIP:
            for d in range(3):
                if d != axis:
                    velocity[i, d] = 0.0
        elif friction == COULOMB:
            # tangential impulse at most mu times the normal impulse (Coulomb)
            vt2 = 0.0
            for d in range(3):
                if d != axis:
                    vt2 += velocity[i, d] * velocity[i, d]
            vt = np.sqrt(vt2)
            if vt > 0.0:
                scale = max(vt - mu * dvn, 0.0) / vt
                for d in range(3):
                    if d != axis:
                        velocity[i, d] *= scale


class RigidWalls:
    """Walls from the scene: [{axis, position, side: lower|upper, friction}]."""

    def __init__(self, walls):
        self.walls = [(int(w["axis"]), float(w["position"]), w["side"] == "lower",
                       WALL_FRICTION[w.get("friction", "free_slip")],
                       float(w.get("friction_coefficient", 0.0))) for w in walls]

    def constrain(self, sim):
        p = sim.particles
        for axis, plane, lower, friction, mu in self.walls:
            _apply_wall(p.position, p.velocity, axis, plane, lower, friction, mu)
            # the half-step velocity is the one that drifts positions: constrain it too
            _apply_wall(p.position, sim._velocity_half, axis, plane, lower, friction, mu)
