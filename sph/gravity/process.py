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

Gravity cycles (``gravity.substeps`` k > 1). The gravitational acceleration changes on the
time a particle needs to cross a distance over which the field varies (the body's size, or
the distance to a clump), far longer than the SPH step, which is set by sound crossing one
smoothing length. So the field is evaluated once per *cycle* of k SPH steps and applied as
two impulses, the impulse (multiple-time-step, r-RESPA) splitting of Tuckerman, Berne &
Martyna (1992, J. Chem. Phys. 97, 1990), used for N-body codes by Quinn et al. (1997,
astro-ph/9710043)::

    v += (Delta_open / 2) a_grav(x_start)          opening kick, Delta_open = k dt
    k SPH kick-drift-kick steps (tau in all)       with the SPH accelerations only
    v += (tau - Delta_open / 2) a_grav(x_end)      closing kick, the field at the new positions

The SPH steps keep their own adaptive sizes, so tau differs from Delta_open by the change of
dt within the cycle; the impulses still sum to tau times the mean field, and differ from the
symmetric trapezoid (tau/2)(a_start + a_end) by (Delta_open - tau)(a_start - a_end)/2, a
product of two small changes. A cycle also closes on the step that lands on the run loop's
next output or t_end (``sim.landing_time``), so every snapshot and the end of a run are at a
cycle's end. Momentum is conserved to the tree force error; the energy error and the
results against k are measured in benchmarks/impact/README.md. Between the kicks
``sim.acceleration`` holds the SPH accelerations only; the step limiter adds gravity's own
acceleration limiter, dt <= C_a sqrt(h / |a_grav|) / k, so the cycle obeys the acceleration
limit. The potential energy is that of the last evaluation, so a diagnostics row written
inside a cycle is off by the work of the pending kick (O(Delta a v)); at the cycle ends it
is exact to the integrator. A run that stops inside a cycle (settled, max_steps, wall time)
closes it first (the field at the current positions and the closing kick); an interrupted
run does not: its checkpoint holds the open cycle and resumes bit for bit.
"""
from __future__ import annotations

import time as _time

import numpy as np

from sph.gravity.tree import (DEFAULT_REBUILD_DISPLACEMENT, DEFAULT_REBUILD_INTERVAL,
                              DEFAULT_THETA, GRAVITATIONAL_CONSTANT, GravitySolver)


#: SPH steps per gravity evaluation (scene key gravity.substeps); 1 = every step, no cycles
DEFAULT_GRAVITY_SUBSTEPS = 1


class SelfGravity:
    """The self-gravity process (hooks: setup, add_rates, potential_energy, permute,
    checkpoint, summary; with ``substeps`` > 1 also begin_step, end_step, close_cycle and
    time_step, the gravity cycles above).

    ``rebuild_displacement`` / ``rebuild_interval``: the tree-reuse rule (see
    :class:`sph.gravity.tree.GravitySolver`; a scene's ``gravity.rebuild_*`` keys, passed by
    :func:`sph.run.build_processes`), the defaults of :mod:`sph.gravity.tree` when omitted.
    """

    def __init__(self, G: float = GRAVITATIONAL_CONSTANT, theta: float = DEFAULT_THETA,
                 rebuild_displacement: float = DEFAULT_REBUILD_DISPLACEMENT,
                 rebuild_interval: int = DEFAULT_REBUILD_INTERVAL,
                 substeps: int = DEFAULT_GRAVITY_SUBSTEPS, per_cycle: bool = False):
        if not G > 0.0:
            raise ValueError(f"self-gravity: G must be > 0 m^3 kg^-1 s^-2, got {G!r}")
        if not (0.0 < theta <= 1.0):
            raise ValueError(f"self-gravity: scene key gravity.theta: value {theta!r} must be "
                             f"in (0, 1]")
        self.G = float(G)
        self.theta = float(theta)
        self.rebuild_displacement = rebuild_displacement
        self.rebuild_interval = rebuild_interval
        if int(substeps) != substeps or substeps < 1:
            raise ValueError(f"self-gravity: scene key gravity.substeps: value {substeps!r} "
                             f"must be an integer >= 1")
        self.substeps = int(substeps)
        # individual time steps (sph.individual_steps) with gravity.per_cycle: the field is
        # evaluated at the synchronised ends of a cycle and applied as its two impulses
        self.per_cycle = bool(per_cycle)
        self.solver = None
        self.seconds = 0.0
        # the open gravity cycle (substeps > 1): its length Delta, the model time left in it,
        # and whether the step under way ends it (its rate evaluation then renews the field)
        self.cycle_length = 0.0      # Delta_open, the cycle length its opening kick used
        self.cycle_elapsed = 0.0     # model time of the cycle's steps so far
        self.steps_left = 0          # SPH steps until the cycle closes (0: no open cycle)
        self.due = True
        self.cycles = 0
        self._closing = True         # individual steps: the cycle under way ends an interval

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
        if self.substeps > 1 or self.per_cycle:
            # gravity cycles: the field is renewed by the step that ends a cycle (and at
            # t = 0) and enters the velocities as impulses (end_step), not as a rate
            if self.due:
                self.compute(sim)
            return
        # individual time steps (sph.individual_steps) set sim.active to the particles whose
        # rates are being renewed: only their rows are evaluated (sources are all particles);
        # the others keep the field of their own last evaluation, as they keep their rates
        active = getattr(sim, "active", None)
        subset = active is not None and active.size < sim.particles.n
        self.compute(sim, targets=active if subset else None)
        sim.acceleration += sim.arrays["gravity_acceleration"]

    # -- gravity cycles (substeps > 1) -----------------------------------------------------
    def _kick(self, sim, impulse_time: float) -> None:
        # in place: `particles.velocity += ...` would rebind an attribute that shadows the
        # particle field and miss the next spatial re-sort
        velocity = sim.particles.velocity
        velocity += impulse_time * sim.arrays["gravity_acceleration"]

    def begin_step(self, sim, dt: float) -> None:
        """Before a step of size ``dt``: open a cycle if none is open (the opening half-kick,
        Delta_open / 2 with Delta_open = k dt, no longer than to the landing time) and mark
        whether this step ends it (its k-th step, or the one that lands)."""
        if self.substeps == 1:
            return
        self.due = self._open_unless_open(sim, dt)

    def _open_unless_open(self, sim, dt: float) -> bool:
        """Open a cycle of k steps of size ``dt`` (its opening half-kick) if none is open;
        True if the step under way ends it (the k-th, or the one that lands)."""
        landing = getattr(sim, "landing_time", np.inf)
        if self.steps_left == 0:
            self.cycle_length = min(self.substeps * dt, max(landing - sim.time, dt))
            self.cycle_elapsed = 0.0
            self.steps_left = self.substeps
            self._kick(sim, 0.5 * self.cycle_length)
        return self.steps_left == 1 or sim.time + dt >= landing * (1.0 - 1e-12)

    def end_step(self, sim, dt: float) -> None:
        """After the step's rate evaluation: count the step; if it ended the cycle, the
        closing kick with the field at the new positions."""
        if self.substeps == 1:
            return
        self.cycle_elapsed += dt
        self.steps_left -= 1
        if self.due:
            self._close(sim)

    def _close(self, sim) -> None:
        # (tau - Delta_open / 2) a_grav(x_now): the impulses sum to tau times the mean field
        # (the trapezoid rule when tau = Delta_open, the usual case)
        self._kick(sim, self.cycle_elapsed - 0.5 * self.cycle_length)
        self.steps_left = 0
        self.cycles += 1

    def close_cycle(self, sim) -> None:
        """End an open cycle early (a run that stops inside it): the field at the current
        positions and the closing impulse, so the final state carries ~tau a_grav."""
        if self.substeps == 1 or self.steps_left == 0:
            return
        self.compute(sim)
        self._close(sim)
        self.due = True

    # -- gravity once per k cycles of individual time steps (per_cycle) ----------------
    def open_individual_cycle(self, sim, cycle: float) -> None:
        """Start of a cycle of individual steps, every particle synchronised. With k =
        ``substeps`` cycles per gravity interval this opens an interval when none is open:
        the opening impulse (Delta_open / 2) a_grav(x_start), Delta_open = k cycle (no
        longer than to the run loop's landing time), the field of the last interval's end.
        A cycle of individual steps is, seen from outside, one synchronised step, so this
        is the gravity cycle of global steps (begin_step) with cycles in place of steps."""
        self._closing = self._open_unless_open(sim, cycle)
        self.due = False

    def renew_at_cycle_end(self) -> None:
        """The next rate evaluation is the cycle's last (all particles active): renew the
        field there, at the cycle's end positions, if this cycle closes the interval."""
        self.due = self._closing

    def close_individual_cycle(self, sim, cycle: float) -> None:
        """End of a cycle: count it; at the interval's last, the closing impulse
        (tau - Delta_open / 2) a_grav(x_end) (cycle / 2 when k = 1)."""
        self.cycle_elapsed += cycle
        self.steps_left -= 1
        if self._closing:
            self._close(sim)

    def time_step(self, sim):
        """Gravity's acceleration limit on the cycle, dt <= C_a sqrt(h / |a_grav|) / k
        (with k = 1 the acceleration limiter already sees gravity: no limit here; once per
        cycle of individual steps the limit caps the cycle, k = 1)."""
        if (self.substeps == 1 and not self.per_cycle) or sim.accel_factor <= 0.0:
            return np.inf, "gravity", -1
        a = np.sqrt(np.einsum("ij,ij->i", sim.arrays["gravity_acceleration"],
                              sim.arrays["gravity_acceleration"]))
        with np.errstate(divide="ignore"):
            dt = sim.accel_factor * np.sqrt(sim.particles.smoothing_length / a) / self.substeps
        i = int(np.argmin(dt))
        return float(dt[i]), "gravity", i

    def potential_energy(self, sim) -> float:
        return 0.5 * float(np.sum(sim.particles.mass * sim.arrays["gravity_potential"]))

    def permute(self, sim, order) -> None:
        # the registered arrays are permuted by the simulation; the tree follows its particles
        if self.solver is not None:
            self.solver.permute(order)

    def checkpoint_state(self, sim) -> dict:
        # the arrays are registered with the simulation and saved with it; the reused tree
        # and the counters here, so that a resumed run rebuilds at the same steps
        state = {"seconds": np.array([self.seconds]),
                 "cycle": np.array([self.cycle_length, self.cycle_elapsed, float(self.due),
                                    float(self.cycles), float(self.steps_left)])}
        if self.solver is not None:
            state.update({f"solver_{k}": v for k, v in self.solver.state().items()})
        return state

    def restore_state(self, sim, state: dict) -> None:
        self.seconds = float(state.get("seconds", [0.0])[0])
        if "cycle" in state:
            length, elapsed, due, cycles, steps_left = (float(x) for x in state["cycle"])
            self.cycle_length, self.cycle_elapsed = length, elapsed
            self.due, self.cycles, self.steps_left = bool(due), int(cycles), int(steps_left)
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
            "substeps": self.substeps,
            "per_cycle": self.per_cycle,
            "cycles": self.cycles,
        }}


__all__ = ["SelfGravity"]
