"""Self-gravity as a simulation process: Barnes-Hut tree accelerations added to the SPH ones.

Every evaluation of the rates calls the octree solver of :mod:`sph.gravity.tree` (Barnes & Hut
1986, Nature 324, 446; monopole + quadrupole, M4-kernel softening with each particle's own
smoothing length h, so the field inside a particle's kernel is that of its smoothed mass)::

    a_i   = -G sum_j m_j f(r_ij, h) r_ij / r_ij          added to dv_i/dt
    Phi_i = -G sum_j m_j g(r_ij, h)                      J/kg

and the process contributes the gravitational potential energy

    E_grav = 1/2 sum_i m_i Phi_i                                                (J)

to the total energy of the conservation diagnostics. The potential is the one of the last
rate evaluation, i.e. of the current positions (the step ends with a rate evaluation).

The time step needs no limiter of its own: the gravitational acceleration is part of
``sim.acceleration`` when the step is chosen, so the ``acceleration`` limiter
dt = C_a sqrt(h / |a|) covers it.

Tree forces are not exactly pair-antisymmetric: total momentum is conserved to the force
error set by the opening angle ``theta`` (``docs/gravity.md``: median relative force error
~6e-4 at theta = 0.5), not to round-off.

Self-gravity is 3D only (a 2D "gravity" of line masses is another physics); a scene with
``gravity.self_gravity: true`` and ``dim != 3`` is refused with an error naming the keys.
The cost of the gravity evaluations is recorded in the run summary (``self_gravity``).
"""
from __future__ import annotations

import time as _time

import numpy as np

from sph.gravity.tree import DEFAULT_THETA, GRAVITATIONAL_CONSTANT, compute_gravity


class SelfGravity:
    """The self-gravity process (hooks: setup, add_rates, potential_energy, checkpoint, summary)."""

    def __init__(self, G: float = GRAVITATIONAL_CONSTANT, theta: float = DEFAULT_THETA):
        if not G > 0.0:
            raise ValueError(f"self-gravity: G must be > 0 m^3 kg^-1 s^-2, got {G!r}")
        if not (0.0 < theta <= 1.0):
            raise ValueError(f"self-gravity: scene key gravity.theta: value {theta!r} must be "
                             f"in (0, 1]")
        self.G = float(G)
        self.theta = float(theta)
        self.evaluations = 0
        self.seconds = 0.0

    def setup(self, sim) -> None:
        if sim.dim != 3:
            from sph.errors import SceneError
            raise SceneError(f"scene key gravity.self_gravity: self-gravity is 3D only, but "
                             f"scene key dim is {sim.dim}; set gravity.self_gravity: false "
                             f"(or gravity.external for a uniform field)")
        n = sim.particles.n
        sim.register("gravity_acceleration", np.zeros((n, 3)))
        sim.register("gravity_potential", np.zeros(n))
        sim._refresh_aliases()

    def compute(self, sim) -> None:
        """Fill the registered gravity arrays for the current positions."""
        p = sim.particles
        start = _time.perf_counter()
        compute_gravity(p.position, p.mass, p.smoothing_length, self.G, self.theta,
                        sim.arrays["gravity_acceleration"], sim.arrays["gravity_potential"])
        self.seconds += _time.perf_counter() - start
        self.evaluations += 1

    def add_rates(self, sim) -> None:
        self.compute(sim)
        sim.acceleration += sim.arrays["gravity_acceleration"]

    def potential_energy(self, sim) -> float:
        return 0.5 * float(np.dot(sim.particles.mass, sim.arrays["gravity_potential"]))

    def checkpoint_state(self, sim) -> dict:
        # the arrays are registered with the simulation and saved with it; the counters here
        return {"counters": np.array([float(self.evaluations), self.seconds])}

    def restore_state(self, sim, state: dict) -> None:
        self.evaluations = int(state["counters"][0])
        self.seconds = float(state["counters"][1])

    def summary(self, sim) -> dict:
        per_call = self.seconds / self.evaluations if self.evaluations else 0.0
        return {"self_gravity": {
            "G": self.G, "theta": self.theta, "solver": "Barnes-Hut octree (sph.gravity.tree)",
            "evaluations": self.evaluations, "seconds": self.seconds,
            "seconds_per_evaluation": per_call,
            "fraction_of_sph_seconds": self.seconds / max(sim.sph_seconds, 1e-300),
        }}


__all__ = ["SelfGravity"]
