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

Tree reuse. The process keeps one :class:`sph.gravity.tree.GravitySolver`: the octree's
topology is rebuilt only when a particle has moved more than ``gravity.rebuild_displacement``
(fraction of its leaf's Morton cell) since the build, or after ``gravity.rebuild_interval``
evaluations (0 = no limit); in between the node moments are refitted to the current
positions. The topology and the counters are part of the checkpoint (``checkpoint_state``),
and follow the spatial re-sort of the particles (``permute``), so a resumed run makes the
same rebuild decisions and gets the same forces bit for bit.
"""
from __future__ import annotations

import time as _time

import numpy as np

from sph.gravity.tree import (DEFAULT_REBUILD_DISPLACEMENT, DEFAULT_REBUILD_INTERVAL,
                              DEFAULT_THETA, GRAVITATIONAL_CONSTANT, GravitySolver)


class SelfGravity:
    """The self-gravity process (hooks: setup, add_rates, potential_energy, permute,
    checkpoint, summary).

    ``rebuild_displacement`` / ``rebuild_interval``: the tree-reuse rule (see
    :class:`sph.gravity.tree.GravitySolver`; a scene's ``gravity.rebuild_*`` keys, passed by
    :func:`sph.run.build_processes`), the defaults of :mod:`sph.gravity.tree` when omitted.
    """

    def __init__(self, G: float = GRAVITATIONAL_CONSTANT, theta: float = DEFAULT_THETA,
                 rebuild_displacement: float = DEFAULT_REBUILD_DISPLACEMENT,
                 rebuild_interval: int = DEFAULT_REBUILD_INTERVAL):
        if not G > 0.0:
            raise ValueError(f"self-gravity: G must be > 0 m^3 kg^-1 s^-2, got {G!r}")
        if not (0.0 < theta <= 1.0):
            raise ValueError(f"self-gravity: scene key gravity.theta: value {theta!r} must be "
                             f"in (0, 1]")
        self.G = float(G)
        self.theta = float(theta)
        self.rebuild_displacement = rebuild_displacement
        self.rebuild_interval = rebuild_interval
        self.solver = None
        self.seconds = 0.0

    def _solver(self, sim) -> GravitySolver:
        if self.solver is None:
            try:
                self.solver = GravitySolver(self.G, self.theta,
                                            rebuild_displacement=self.rebuild_displacement,
                                            rebuild_interval=self.rebuild_interval)
            except ValueError as exc:
                from sph.errors import SceneError
                raise SceneError(f"scene keys gravity.rebuild_*: {exc}") from None
        return self.solver

    @property
    def evaluations(self) -> int:
        return self.solver.evaluations if self.solver is not None else 0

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

    def compute(self, sim, targets=None) -> None:
        """Fill the registered gravity arrays for the current positions (rows ``targets``
        only when given: individual time steps)."""
        p = sim.particles
        solver = self._solver(sim)
        start = _time.perf_counter()
        solver.evaluate(p.position, p.mass, p.smoothing_length,
                        sim.arrays["gravity_acceleration"], sim.arrays["gravity_potential"],
                        targets=targets)
        self.seconds += _time.perf_counter() - start

    def add_rates(self, sim) -> None:
        # individual time steps (sph.individual_steps) set sim.active to the particles whose
        # rates are being renewed: only their rows are evaluated (sources are all particles);
        # the others keep the field of their own last evaluation, as they keep their rates
        active = getattr(sim, "active", None)
        subset = active is not None and active.size < sim.particles.n
        self.compute(sim, targets=active if subset else None)
        sim.acceleration += sim.arrays["gravity_acceleration"]

    def potential_energy(self, sim) -> float:
        return 0.5 * float(np.dot(sim.particles.mass, sim.arrays["gravity_potential"]))

    def permute(self, sim, order) -> None:
        # the registered arrays are permuted by the simulation; the tree follows its particles
        if self.solver is not None:
            self.solver.permute(order)

    def checkpoint_state(self, sim) -> dict:
        # the arrays are registered with the simulation and saved with it; the reused tree
        # and the counters here, so that a resumed run rebuilds at the same steps
        state = {"seconds": np.array([self.seconds])}
        if self.solver is not None:
            state.update({f"solver_{k}": v for k, v in self.solver.state().items()})
        return state

    def restore_state(self, sim, state: dict) -> None:
        self.seconds = float(state.get("seconds", [0.0])[0])
        solver_state = {k[7:]: v for k, v in state.items() if k.startswith("solver_")}
        if solver_state:
            self._solver(sim).restore(solver_state)

    def summary(self, sim) -> dict:
        solver = self.solver
        evaluations = self.evaluations
        per_call = self.seconds / evaluations if evaluations else 0.0
        return {"self_gravity": {
            "G": self.G, "theta": self.theta, "solver": "Barnes-Hut octree (sph.gravity.tree)",
            "evaluations": evaluations, "seconds": self.seconds,
            "seconds_per_evaluation": per_call,
            "fraction_of_sph_seconds": self.seconds / max(sim.sph_seconds, 1e-300),
            "tree_builds": solver.builds if solver is not None else 0,
            "rebuild_displacement": self.rebuild_displacement,
            "rebuild_interval": self.rebuild_interval,
        }}


__all__ = ["SelfGravity"]
