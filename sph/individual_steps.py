"""Individual (hierarchical, power-of-two) time steps: scene key ``time.individual_steps``.

With global steps (the default) every particle takes the step of the most constrained one.
With individual steps each particle takes its own step, a power-of-two fraction of a
*cycle* (the block step of GADGET and SWIFT: Springel 2005 sec. 2.6; Schaller et al. 2024,
SWIFT sec. 5):

* A cycle of length ``Delta`` starts and ends with every particle synchronised. Its length
  is ``2^k`` times the shortest particle step at its start (so that the most constrained
  particles take exactly their own step), with ``2^k`` at most the ratio of the longest to
  the shortest step and ``k <= max_level`` (scene key ``time.max_level``, default 6), at
  most ``time.dt_max``, and clipped by the run loop to land on the output times. Time inside a cycle is an integer *tick* count, ``2^40`` ticks
  per cycle, so that sums of steps are exact.
* Particle i sits on level ``L_i``: its step is ``Delta / 2^L_i``, the longest such step not
  above its own limiters (:func:`sph.integrator.particle_time_steps`: Courant,
  displacement, acceleration, energy; processes' global limiters cap everybody). It may
  move to a coarser level only where the current tick is a multiple of the coarser step
  (its synchronisation point), to a finer one at any of its own step ends.
* Saitoh & Makino (2009, ApJ 697, L99) limiter: no particle's step exceeds
  ``2^max_level_difference`` times that of a neighbour (scene key
  ``time.max_level_difference``, default 2, a factor of 4). When an active particle gets a
  short step, a neighbour in the middle of a long one is *woken up*: its step is cut to end
  at the next synchronisation point of the level it needs, and its opening half kick, and
  the drift it made with it, are corrected to those of the shortened step, so it completes
  an exact kick-drift-kick step of the new length. Chains propagate at once (a woken
  particle's own neighbours are checked too).
* Every sub-step (the next tick where some particle's step ends): all particles are
  drifted, ``x += dt v_half``; every evolved field and the velocity of every particle is
  *predicted* at the current time from its opening values and rates,
  ``q(t) = q(t_begin) + (t - t_begin) qdot(t_begin)`` (the summation density too, with its
  d rho/dt), and the EOS gives the pressure of all; then only the *active* particles (whose
  steps end now) get new density sums, forces and rates -- the pair loops run over the
  active indices only, while inactive neighbours enter with their predicted values. The
  active particles close their step with the second half kick, choose their next level and
  open it with the first half kick. This is the kick-drift-kick of
  :mod:`sph.integrator` with each particle's kicks spanning its own step.

With a single level (``time.max_level: 0`` and no finer step needed) the scheme is the
global step, bit for bit (tests/test_individual_steps.py).

Conservation: forces are pair-antisymmetric but a pair's impulses are applied over the two
particles' own steps, so momentum is conserved to the time-integration error (not to
round-off as with global steps), and the energy drift is that of the integrator; both are
stated in ``benchmarks/individual_steps/README.md``. At the end of a cycle all particles are
synchronised with fresh rates, so checkpoints (written between cycles) resume bit for bit,
and the settling criterion and the diagnostics see a synchronised state.

Supported physics: the fluid and the solid scheme (stress tensor, yield), Grady-Kipp damage,
P-alpha porosity, self-gravity, external gravity and walls. The pair loops of both schemes run
over the active particles only. Inactive particles enter with their predicted state: the
deviatoric stress, ``D^(1/3)`` and the distention are evolved fields like u and are predicted
as above, and the constraints (yield surface, damage limits, crush curve) are applied to the
predicted values, as the global step applies them after its predictor; the per-particle
process rates (stress rate, damage and distention rates) are kept for the inactive rows.
The damage and distention step limiters act per particle (each particle's own rate limits
its own step; :meth:`particle_time_steps` of those processes) instead of capping every
particle's step as they do with global steps.

Self-gravity, two ways. By default it is a rate like the SPH forces: evaluated for the
active particles of each sub-step (the tree's target subset; sources are all particles), and
for all at the synchronising end of a cycle. With ``gravity.per_cycle: true`` the field is
evaluated only at the cycle's synchronised end, for all particles, and enters as the two
impulses of the cycle (impulse splitting, Tuckerman, Berne & Martyna 1992, as the gravity
cycles of global steps, :mod:`sph.gravity.process`)::

    v += (Delta / 2) a_grav(x_start)      before the cycle's opening half kicks
    the sub-steps, with the SPH accelerations only
    v += (Delta / 2) a_grav(x_end)        after the closing half kicks

The cycle is a fixed interval here (it ends synchronised by construction), so the impulses
are the trapezoid rule exactly. With ``gravity.substeps: k`` > 1 as well, one field serves
k cycles: the opening impulse is (k Delta_1 / 2) a_grav(x_start), Delta_1 the first
cycle's length, and the closing one (tau - k Delta_1 / 2) a_grav(x_end) after the k-th
cycle (tau the k cycles' total), exactly the gravity cycles of global steps with a cycle in
place of a step; an interval also closes on a cycle that lands on an output or t_end, and a
run that stops inside one closes it. The gravity acceleration limit
C_a sqrt(h / |a_grav|) / k caps the cycle.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from sph.diagnostics import NumericalInstability
from sph.errors import SceneError
from sph.integrator import DT_COLLAPSE_FRACTION, HYDRO_LIMITERS, drift, particle_time_steps

#: a cycle has 2^TICK_BITS ticks; level L steps 2^(TICK_BITS - L) ticks (L < TICK_BITS)
TICK_BITS = 40
CYCLE_TICKS = 1 << TICK_BITS
#: the finest level (a step of 2 ticks, so a half step is a whole tick)
FINEST_LEVEL = TICK_BITS - 1
DEFAULT_MAX_LEVEL = 6
DEFAULT_MAX_LEVEL_DIFFERENCE = 2
#: particle_limiter code of a particle whose step a process limiter or dt_max capped
CAPPED = -2
#: process classes whose rates are evaluated correctly for an active subset
SUPPORTED_PROCESSES = ("SelfGravity", "ExternalGravity", "RigidWalls", "DamageProcess",
                       "PorosityProcess", "ViscositySwitch")
SUPPORTED_SCHEMES = ("FluidScheme", "SolidScheme")
#: particle_limiter code of process k's per-particle limiter: PROCESS_LIMITER - k
PROCESS_LIMITER = -3


def refusal(scene: dict) -> str | None:
    """Why a scene cannot run with individual steps (None if it can)."""
    gravity = scene.get("gravity", {})
    if gravity.get("substeps", 1) > 1 and not gravity.get("per_cycle", False):
        return ("scene key gravity.substeps: with time.individual_steps: true, gravity "
                "shared by k > 1 steps means the tree every k cycles, which needs "
                "gravity.per_cycle: true (or set gravity.substeps: 1, each particle's "
                "gravity on its own level)")
    return None


@njit(cache=True)
def coarsest_aligned_level(tick):
    """The coarsest level whose steps start at ``tick`` (0 at a cycle boundary)."""
    if tick == 0 or tick == CYCLE_TICKS:
        return 0
    zeros = 0
    while (tick >> zeros) & 1 == 0:
        zeros += 1
    return max(0, TICK_BITS - zeros)


@njit(cache=True)
def assign_levels(active, particle_dt, cycle, tick, level):
    """level[i] = the coarsest level aligned at ``tick`` whose step is <= particle_dt[i]."""
    aligned = coarsest_aligned_level(tick)
    for a in range(active.shape[0]):
        i = active[a]
        lv = 0
        step = cycle
        while step > particle_dt[i] and lv < FINEST_LEVEL:
            step *= 0.5
            lv += 1
        level[i] = max(lv, aligned)


@njit(cache=True)
def _raise_level(p, new_level, tick, starts_now, level, tick_begin, new_length):
    """Put particle p on the finer level new_level; a particle in mid-step is woken: its
    step is cut to end at the next tick of that level. True if anything changed."""
    if new_level <= level[p]:
        return False
    level[p] = new_level
    if not starts_now[p]:
        step = CYCLE_TICKS >> new_level
        end = (tick // step + 1) * step
        if end - tick_begin[p] < new_length[p]:
            new_length[p] = end - tick_begin[p]
    return True


@njit(cache=True, parallel=True)
def _contrast_needs(active, max_difference, level, position, smoothing_length, neighbours,
                    neighbour_start, neighbour_count, support, wanted, coarse):
    """For each particle ``active[a]``, from the levels as they are: ``wanted[a]``, the level
    its finest neighbour inside the support requires (its own level if none is more than
    ``max_difference`` finer), and ``coarse[a]``, whether a neighbour inside the support is
    more than ``max_difference`` coarser. Each row is written by its own iteration, so
    the pass runs in parallel; only the neighbours that can break the limit pay for the
    distance test."""
    for a in prange(active.shape[0]):
        i = active[a]
        finest = level[i] + max_difference
        lowest_allowed = level[i] - max_difference
        has_coarse = False
        for k in range(neighbour_count[i]):
            j = neighbours[neighbour_start[i] + k]
            lj = level[j]
            if lj > finest:
                if _within_support(position, smoothing_length, i, j, support):
                    finest = lj
            elif lj < lowest_allowed and not has_coarse:
                if _within_support(position, smoothing_length, i, j, support):
                    has_coarse = True
        wanted[a] = finest - max_difference
        coarse[a] = has_coarse


@njit(cache=True)
def limit_level_contrast(active, starts_now, tick, max_difference, level, tick_begin,
                         new_length, position, smoothing_length, neighbours, neighbour_start,
                         neighbour_count, support):
    """Saitoh & Makino (2009): raise levels until no particle's level is more than
    ``max_difference`` below a neighbour's (pairs inside the support). Starts from the
    particles ``active`` (their new levels just set); woken particles are checked in turn.

    Raises only ever refine, and each is forced by a pair, so the result is the least set
    of levels above the starting ones that meets the limit on every pair reached from
    ``active``: it does not depend on the order the particles are visited in. That lets
    the scan of the active particles' own lists, which is most of the work and finds
    nothing to do for almost all of them, run in parallel (:func:`_contrast_needs`);
    the particles it flags (raised, or with a neighbour too coarse) and the chains they
    start are then worked off serially, because a raise writes another particle's level.
    Returns the number of level raises (which, unlike the levels and the shortened
    steps, depends on the visiting order)."""
    n = level.shape[0]
    n_active = active.shape[0]
    wanted = np.empty(n_active, dtype=np.int64)
    coarse = np.empty(n_active, dtype=np.bool_)
    _contrast_needs(active, max_difference, level, position, smoothing_length, neighbours,
                    neighbour_start, neighbour_count, support, wanted, coarse)
    queue = np.empty(n, dtype=np.int64)
    queued = np.zeros(n, dtype=np.bool_)
    head = 0
    size = 0
    raises = 0
    for a in range(n_active):
        i = active[a]
        if _raise_level(i, wanted[a], tick, starts_now, level, tick_begin, new_length):
            raises += 1
            coarse[a] = True        # its finer level may now be too fine for a neighbour
        if coarse[a] and not queued[i]:
            queue[size] = i
            queued[i] = True
            size += 1
    while size > 0:
        i = queue[head]
        head = (head + 1) % n
        size -= 1
        queued[i] = False
        finest = level[i]
        for k in range(neighbour_count[i]):
            j = neighbours[neighbour_start[i] + k]
            # the integer test first: the distance only matters for a finer neighbour
            if level[j] > finest and _within_support(position, smoothing_length, i, j,
                                                     support):
                finest = level[j]
        if _raise_level(i, finest - max_difference, tick, starts_now, level, tick_begin,
                        new_length):
            raises += 1
        need = level[i] - max_difference
        for k in range(neighbour_count[i]):
            j = neighbours[neighbour_start[i] + k]
            if level[j] >= need or not _within_support(position, smoothing_length, i, j,
                                                       support):
                continue
            _raise_level(j, need, tick, starts_now, level, tick_begin, new_length)
            raises += 1
            if not queued[j]:
                queue[(head + size) % n] = j
                queued[j] = True
                size += 1
    return raises


@njit(cache=True, inline="always")
def _within_support(position, smoothing_length, i, j, support):
    dx = position[i, 0] - position[j, 0]
    dy = position[i, 1] - position[j, 1]
    dz = position[i, 2] - position[j, 2]
    reach = 0.5 * support * (smoothing_length[i] + smoothing_length[j])
    return dx * dx + dy * dy + dz * dz < reach * reach


@njit(cache=True)
def predict(target, opening, rate, tick_begin, tick_length, tick, dt_tick):
    """target = opening + (t - t_mid) rate for every particle, t_mid the middle of its own
    step: with the opening half kick, q(t_begin) + (t - t_begin) qdot(t_begin). At the end
    of a step this is the prediction of the global kick-drift-kick, exactly."""
    n = target.shape[0]
    t = target.reshape(n, -1)
    s = opening.reshape(n, -1)
    r = rate.reshape(n, -1)
    for i in range(n):
        offset = ((tick - tick_begin[i]) - tick_length[i] // 2) * dt_tick
        for k in range(t.shape[1]):
            t[i, k] = s[i, k] + offset * r[i, k]


@njit(cache=True)
def predict_inactive(target, value_at_begin, rate, tick_begin, tick_length, tick, dt_tick):
    """target = q(t_begin) + (t - t_begin) qdot for the particles not active at ``tick``
    (the summation density of inactive neighbours)."""
    for i in range(target.shape[0]):
        if tick_begin[i] + tick_length[i] != tick:
            target[i] = value_at_begin[i] + ((tick - tick_begin[i]) * dt_tick) * rate[i]


@njit(cache=True)
def half_kick(target, source, rate, active, tick_length, dt_tick):
    """target = source + (own half step) rate, for the particles ``active``."""
    n = target.shape[0]
    t = target.reshape(n, -1)
    s = source.reshape(n, -1)
    r = rate.reshape(n, -1)
    for a in range(active.shape[0]):
        i = active[a]
        half = (tick_length[i] // 2) * dt_tick
        for k in range(t.shape[1]):
            t[i, k] = s[i, k] + half * r[i, k]


@njit(cache=True)
def shorten_steps(woken, old_length, new_length, dt_tick, opening, rate):
    """A woken particle's opening half kick becomes that of its shortened step."""
    n = opening.shape[0]
    o = opening.reshape(n, -1)
    r = rate.reshape(n, -1)
    for a in range(woken.shape[0]):
        i = woken[a]
        change = ((new_length[i] - old_length[i]) // 2) * dt_tick
        for k in range(o.shape[1]):
            o[i, k] += change * r[i, k]


@njit(cache=True)
def shorten_drift(woken, old_length, new_length, tick_begin, tick, dt_tick, position,
                  acceleration):
    """The drift a woken particle made so far used the old half-step velocity: correct it
    to the shortened one (x(t) = x_begin + (t - t_begin) v_half)."""
    for a in range(woken.shape[0]):
        i = woken[a]
        change = ((new_length[i] - old_length[i]) // 2) * dt_tick
        elapsed = (tick - tick_begin[i]) * dt_tick
        for d in range(3):
            position[i, d] += elapsed * change * acceleration[i, d]


class HierarchicalSteps:
    """The individual-time-step integrator of a :class:`~sph.simulation.Simulation`."""

    def __init__(self, sim, max_level: int = DEFAULT_MAX_LEVEL,
                 max_level_difference: int = DEFAULT_MAX_LEVEL_DIFFERENCE):
        if type(sim.scheme).__name__ not in SUPPORTED_SCHEMES:
            raise SceneError(f"scene key time.individual_steps: not supported with the "
                             f"scheme {sim.scheme.name!r}")
        for proc in sim.processes:
            if type(proc).__name__ not in SUPPORTED_PROCESSES:
                raise SceneError(f"scene key time.individual_steps: the process "
                                 f"{type(proc).__name__} does not support individual time "
                                 f"steps (supported: {', '.join(SUPPORTED_PROCESSES)})")
        if not 0 <= int(max_level) < TICK_BITS:
            raise SceneError(f"scene key time.max_level: value {max_level!r} must be in "
                             f"[0, {TICK_BITS - 1}]")
        if int(max_level_difference) < 1:
            raise SceneError(f"scene key time.max_level_difference: value "
                             f"{max_level_difference!r} must be >= 1")
        self.sim = sim
        self.max_level = int(max_level)
        self.max_level_difference = int(max_level_difference)
        n = sim.particles.n
        # registered: re-sorting permutes them and checkpoints keep them (the steps chosen
        # at the end of a cycle are those the next cycle starts from)
        sim.register("time_level", np.zeros(n, dtype=np.int64))
        sim.register("particle_time_step", np.full(n, np.inf))
        sim.register("particle_time_step_limiter", np.full(n, -1, dtype=np.int64))
        self.cap_name = "dt_max"
        # processes whose step limiter acts per particle (damage, distention) and those
        # whose limiter caps every particle's step
        self._per_particle = [proc for proc in sim.processes
                              if hasattr(proc, "particle_time_steps")]
        self._capping = [proc for proc in [sim.scheme] + sim.processes
                         if hasattr(proc, "time_step") and proc not in self._per_particle]
        # self-gravity once per cycle (gravity.per_cycle): opening and closing impulses
        self._cycle_gravity = [proc for proc in sim.processes
                               if getattr(proc, "per_cycle", False)]
        self.sub_steps = 0
        self.particle_updates = 0
        self.wake_ups = 0
        self.level_updates = np.zeros(TICK_BITS, dtype=np.int64)
        self.cycles = []     # per cycle: time, sub-steps, particle updates, levels used
        self.level_histograms = []

    @property
    def level(self) -> np.ndarray:
        return self.sim.arrays["time_level"]

    @property
    def particle_dt(self) -> np.ndarray:
        return self.sim.arrays["particle_time_step"]

    @property
    def particle_limiter(self) -> np.ndarray:
        return self.sim.arrays["particle_time_step_limiter"]

    # -- step choice ------------------------------------------------------------------
    def _particle_steps(self, active) -> None:
        sim = self.sim
        p = sim.particles
        particle_time_steps(active, p.smoothing_length, sim.signal_speed, p.sound_speed,
                            p.velocity, sim.acceleration, p.specific_internal_energy,
                            sim.energy_rate, sim.courant, sim.accel_factor, sim.energy_factor,
                            self.particle_dt, self.particle_limiter)
        for k, proc in enumerate(self._per_particle):
            proc.particle_time_steps(sim, active, PROCESS_LIMITER - k, self.particle_dt,
                                     self.particle_limiter)
        cap, self.cap_name = sim.dt_max, "dt_max"
        for proc in self._capping:
            pdt, pname, _ = proc.time_step(sim)
            if pdt < cap:
                cap, self.cap_name = pdt, pname
        if cap < np.inf:
            # a process's limiter (or dt_max) is a global cap: it applies to everybody
            capped = active[self.particle_dt[active] > cap]
            self.particle_dt[capped] = cap
            self.particle_limiter[capped] = CAPPED

    def choose_time_step(self) -> None:
        """At a synchronisation point: every particle's step, and the next cycle's length."""
        sim = self.sim
        self._particle_steps(sim._all_particles)
        finest = int(np.argmin(self.particle_dt))
        shortest = float(self.particle_dt[finest])
        longest = float(np.max(self.particle_dt))
        # the cycle is 2^k times the shortest step, so that the most constrained particles
        # (which set the cost) take their own step, not up to half of it
        k = 0
        while k < self.max_level and shortest * 2.0 ** (k + 1) <= longest:
            k += 1
        cycle = shortest * 2.0 ** k
        while cycle > sim.dt_max and k > 0:
            cycle *= 0.5
            k -= 1
        sim.limiter = self._limiter_name(finest)
        sim.dt = float(cycle)
        sim.limiter_particle = finest
        if sim.dt_min <= 0.0 and np.isfinite(shortest):
            sim.dt_min = DT_COLLAPSE_FRACTION * shortest

    def _levels_from(self, active, tick, cycle, starts_now, tick_begin, tick_length):
        """New levels of the particles starting a step at ``tick`` and the wake-ups they
        cause; returns the woken particles and their old step lengths."""
        sim = self.sim
        p = sim.particles
        assign_levels(active, self.particle_dt, cycle, tick, self.level)
        new_length = tick_length.copy()
        from sph.kernels import SUPPORT
        limit_level_contrast(active, starts_now, tick, self.max_level_difference, self.level,
                             tick_begin, new_length, p.position, p.smoothing_length,
                             sim.neighbours.neighbours, sim.neighbours.neighbour_start,
                             sim.neighbours.neighbour_count,
                             SUPPORT)
        finest = int(np.max(self.level[active])) if active.size else 0
        self._check_collapse(active, cycle, finest)
        woken = np.flatnonzero(new_length != tick_length)
        return woken, new_length

    def _check_collapse(self, active, cycle, finest) -> None:
        sim = self.sim
        step = cycle * 2.0 ** -finest
        worst = int(active[np.argmin(self.particle_dt[active])])
        if not (step > sim.dt_min) or self.particle_dt[worst] < cycle * 2.0 ** -FINEST_LEVEL:
            p = sim.particles
            raise NumericalInstability(
                "time step collapse", worst, int(p.id[worst]), p.position[worst],
                sim.materials.names[int(p.material_id[worst])], "dt",
                float(self.particle_dt[worst]), sim.step_count, sim.time,
                detail=f"below dt_min = {sim.dt_min:g} s (or 2^-{FINEST_LEVEL} of the cycle),"
                       f" set by the '{self._limiter_name(worst)}' "
                       f"limiter (individual time steps)")

    def _limiter_name(self, i) -> str:
        which = int(self.particle_limiter[i])
        if which <= PROCESS_LIMITER:
            return self._per_particle[PROCESS_LIMITER - which].limiter_name
        return self.cap_name if which == CAPPED else HYDRO_LIMITERS[which] if which >= 0 else ""

    # -- the cycle ----------------------------------------------------------------------
    def _fields(self):
        """(state, opening, rate) of the velocity and of every evolved field."""
        sim = self.sim
        out = [(sim.particles.velocity, sim._velocity_half, sim.acceleration)]
        for name, rate in sim._evolved:
            out.append((sim.state(name), sim._half[name], sim.arrays[rate]))
        return out

    def _rates(self, active) -> None:
        """compute_rates for the active particles; the other rows keep their rates."""
        sim = self.sim
        n = sim.particles.n
        if active.size == n:
            sim.active = sim._all_particles
            sim.compute_rates()
            return
        inactive = np.ones(n, dtype=np.bool_)
        inactive[active] = False
        names = ["acceleration"] + [rate for _, rate in sim._evolved]
        kept = {name: sim.arrays[name][inactive] for name in names}
        sim.active = active
        try:
            sim.compute_rates()
        finally:
            sim.active = sim._all_particles
        for name in names:
            sim.arrays[name][inactive] = kept[name]

    def step(self, cycle: float) -> None:
        """One cycle of length ``cycle``: from one synchronisation point to the next."""
        sim = self.sim
        p = sim.particles
        n = p.n
        everybody = sim._all_particles
        dt_tick = cycle / CYCLE_TICKS
        tick_begin = np.zeros(n, dtype=np.int64)
        tick_length = np.full(n, CYCLE_TICKS, dtype=np.int64)
        starts_now = np.ones(n, dtype=np.bool_)
        self._levels_from(everybody, 0, cycle, starts_now, tick_begin, tick_length)
        tick_length = CYCLE_TICKS >> self.level
        self.level_histograms.append(np.bincount(self.level, minlength=TICK_BITS))
        summation = sim.density_mode == 0
        density_begin = p.density.copy() if summation else None
        for proc in self._cycle_gravity:
            proc.open_individual_cycle(sim, cycle)
        for state, opening, rate in self._fields():
            half_kick(opening, state, rate, everybody, tick_length, dt_tick)
        t0 = sim.time
        tick = 0
        sub_steps = updates = 0
        while tick < CYCLE_TICKS:
            step_end = tick_begin + tick_length
            next_tick = int(step_end.min())
            drift(p.position, sim._velocity_half, (next_tick - tick) * dt_tick)
            tick = next_tick
            sim.time = t0 + tick * dt_tick if tick < CYCLE_TICKS else t0 + cycle
            for state, opening, rate in self._fields():
                predict(state, opening, rate, tick_begin, tick_length, tick, dt_tick)
            if summation:
                predict_inactive(p.density, density_begin, sim.density_rate, tick_begin,
                                 tick_length, tick, dt_tick)
            sim.constrain()
            active = np.flatnonzero(step_end == tick)
            if tick == CYCLE_TICKS:
                for proc in self._cycle_gravity:
                    proc.renew_at_cycle_end()
            self._rates(active)
            for state, opening, rate in self._fields():
                half_kick(state, opening, rate, active, tick_length, dt_tick)
            if tick == CYCLE_TICKS:
                for proc in self._cycle_gravity:
                    proc.close_individual_cycle(sim, cycle)
            sim.constrain()
            sub_steps += 1
            updates += active.size
            self.level_updates += np.bincount(self.level[active], minlength=TICK_BITS)
            if tick == CYCLE_TICKS:
                break
            self._open_steps(active, tick, cycle, dt_tick, tick_begin, tick_length,
                             density_begin)
        self.sub_steps += sub_steps
        self.particle_updates += updates
        self.cycles.append((t0, cycle, sub_steps, updates))
        sim.step_count += 1
        sim.limiter_counts[sim.limiter] += 1
        sim.choose_time_step()

    def _open_steps(self, active, tick, cycle, dt_tick, tick_begin, tick_length,
                    density_begin) -> None:
        """The active particles' next levels, the wake-ups they cause, their first kicks."""
        sim = self.sim
        p = sim.particles
        self._particle_steps(active)
        starts_now = np.zeros(p.n, dtype=np.bool_)
        starts_now[active] = True
        woken, new_length = self._levels_from(active, tick, cycle, starts_now, tick_begin,
                                              tick_length)
        if woken.size:
            self.wake_ups += woken.size
            for state, opening, rate in self._fields():
                shorten_steps(woken, tick_length, new_length, dt_tick, opening, rate)
            shorten_drift(woken, tick_length, new_length, tick_begin, tick, dt_tick,
                          p.position, sim.acceleration)
            tick_length[woken] = new_length[woken]
        tick_begin[active] = tick
        tick_length[active] = CYCLE_TICKS >> self.level[active]
        for state, opening, rate in self._fields():
            half_kick(opening, state, rate, active, tick_length, dt_tick)
        if density_begin is not None:
            density_begin[active] = p.density[active]

    # -- bookkeeping --------------------------------------------------------------------
    def checkpoint_state(self, sim) -> dict:
        state = {"counters": np.array([self.sub_steps, self.particle_updates, self.wake_ups],
                                      dtype=np.int64),
                 "level_updates": self.level_updates}
        if self.cycles:
            state["cycles"] = np.array(self.cycles, dtype=np.float64)
            state["level_histograms"] = np.array(self.level_histograms, dtype=np.int64)
        return state

    def restore_state(self, sim, state: dict) -> None:
        self.sub_steps, self.particle_updates, self.wake_ups = (
            int(v) for v in state["counters"])
        self.level_updates = state["level_updates"].copy()
        if "cycles" in state:
            self.cycles = [tuple(row) for row in state["cycles"].tolist()]
            self.level_histograms = list(state["level_histograms"])

    def summary(self, sim) -> dict:
        n = sim.particles.n
        used = np.flatnonzero(self.level_updates)
        top = int(used.max()) + 1 if used.size else 1
        history = [{"time": t, "cycle": dt, "sub_steps": int(s),
                    "active_fraction": u / max(s * n, 1),
                    "levels": [int(c) for c in h[:max(top, int(np.flatnonzero(h).max()) + 1)]]}
                   for (t, dt, s, u), h in zip(self.cycles, self.level_histograms)]
        return {"individual_steps": {
            "max_level": self.max_level, "max_level_difference": self.max_level_difference,
            "cycles": len(self.cycles), "sub_steps": self.sub_steps,
            "particle_updates": self.particle_updates,
            "active_fraction": self.particle_updates / max(self.sub_steps * n, 1),
            "wake_ups": self.wake_ups,
            "particle_updates_per_level": [int(c) for c in self.level_updates[:top]],
            "history": _thin(history, 200),
        }}


def _thin(rows: list, most: int) -> list:
    """At most ``most`` rows, evenly spaced, the last one kept."""
    if len(rows) <= most:
        return rows
    stride = -(-len(rows) // most)
    return rows[::stride] + ([rows[-1]] if (len(rows) - 1) % stride else [])


__all__ = ["HierarchicalSteps", "refusal"]
