"""The SPH simulation: a particle state, the processes a scene switched on, and the step.

A step is a readable list of processes (PySPH's idea of a scheme): the neighbour search,
the density pass, the EOS, the force pass, then whatever the scene added -- strength,
damage, porosity, self-gravity, external gravity, walls. A process that is off is simply
not in the list and costs nothing.

A process is an object with any of these hooks (all optional):

* ``setup(sim)``            allocate its arrays (register them with ``sim.register``);
* ``evolved(sim)``          list of (state array, rate array) pairs it integrates in time;
* ``before_forces(sim)``    per-particle work between the EOS and the force pass;
* ``add_rates(sim)``        add to accelerations / compute its own rates after the forces;
* ``constrain(sim)``        enforce bounds after each update (yield surface, D <= 1, ...);
* ``time_step(sim)``        (dt, name) of its own step limiter;
* ``potential_energy(sim)`` its contribution to the total energy (e.g. gravity).

A scheme object provides ``density_pass(sim)`` and ``force_pass(sim)``: the fluid scheme in
this module, the solid scheme (stress tensor) in :mod:`sph.scheme.solid`.
"""
from __future__ import annotations

import time as _time
from collections import Counter

import numpy as np

from sph.scheme import fluid
from sph.diagnostics import (ConservationLog, NumericalInstability, check_state,
                             conserved_quantities, energy_tolerances)
from sph.eos import update_pressure
from sph.materials import DENSITY_FLOOR_FRACTION, RHO0
from sph.integrator import (DEFAULT_ACCELERATION_FACTOR, DEFAULT_COURANT, DEFAULT_ENERGY_FACTOR,
                            DT_COLLAPSE_FRACTION, HYDRO_LIMITERS, drift, hydro_time_step, kick)
from sph.neighbours import (DEFAULT_MAX_NEIGHBOURS, DEFAULT_NEIGHBOUR_SKIN, NeighbourList,
                            NeighbourOverflow)


class FluidScheme:
    """Pressure-only SPH (gas dynamics, strengthless bodies)."""

    name = "fluid"

    def setup(self, sim):
        pass

    def before_forces_pressure(self, sim):
        """Damaged fluid carries no tension: P -> (1 - D) P for P < 0 where a damage field
        exists (Benz & Asphaug 1994; the hydrodynamic Q* target of Jutzi 2015 is fully
        damaged, so it has no cohesion)."""
        p = sim.particles
        if p.has("damage"):
            fluid.remove_damaged_tension(p.pressure, p.damage)

    def density_pass(self, sim):
        p = sim.particles
        nb = sim.neighbours
        previous = (sim.density_rate.copy() if sim.density_grad_h else sim.density_rate)
        fluid.fluid_density_pass(sim.kernel, sim.density_grad_h, sim.dim, sim.density_mode,
                                 p.position, p.velocity, p.mass, p.smoothing_length, p.density,
                                 nb.neighbours, nb.neighbour_start, nb.neighbour_count, previous,
                                 sim.density_rate, sim.divergence, sim.curl, sim.pair_count, sim.active)

    def force_pass(self, sim):
        p = sim.particles
        nb = sim.neighbours
        self.before_forces_pressure(sim)
        fluid.fluid_force_pass(sim.kernel, sim.conductivity > 0.0, sim.dim, p.position,
                               p.velocity, p.mass, p.smoothing_length, p.density, p.pressure,
                               p.sound_speed, sim.divergence, sim.curl, nb.neighbours,
                               nb.neighbour_start, nb.neighbour_count, sim.av_alpha, sim.av_beta,
                               sim.balsara,
                               sim.use_switch, sim.viscosity_alpha,
                               p.specific_internal_energy, sim.conductivity, sim.acceleration,
                               sim.energy_rate, sim.signal_speed, sim.active)


class Simulation:
    def __init__(self, particles, materials, dim: int, *, kernel: int, eta: float,
                 h_min: float = 0.0, h_max: float = np.inf, density_mode: int = 0,
                 density_grad_h: bool = False,
                 av_alpha: float = 1.0, av_beta: float = 2.0, balsara: bool = True,
                 conductivity: float = 0.0, courant: float = DEFAULT_COURANT,
                 accel_factor: float = DEFAULT_ACCELERATION_FACTOR,
                 energy_factor: float = DEFAULT_ENERGY_FACTOR,
                 dt_min: float = 0.0, dt_max: float = np.inf, max_neighbours: int = DEFAULT_MAX_NEIGHBOURS,
                 neighbour_skin: float = DEFAULT_NEIGHBOUR_SKIN, resort_interval: int = 25, scheme=None,
                 processes=(), individual_steps: bool = False, max_level: int | None = None,
                 max_level_difference: int | None = None):
        self.particles = particles
        self.materials = materials
        self.dim = int(dim)
        self.kernel = int(kernel)
        self.eta = float(eta)
        self.h_min = float(h_min)
        self.h_max = float(h_max)
        self.density_mode = int(density_mode)
        # continuity density with the dh/dt term of a variable h (sph.scheme.fluid)
        self.density_grad_h = bool(density_grad_h)
        self.av_alpha = float(av_alpha)
        self.av_beta = float(av_beta)
        self.balsara = bool(balsara)
        # the artificial conductivity's alpha_u (0: off; sph.scheme.artificial_conductivity)
        self.conductivity = float(conductivity)
        self.courant = float(courant)
        self.accel_factor = float(accel_factor)
        self.energy_factor = float(energy_factor)
        self.dt_min = float(dt_min)
        self.dt_max = float(dt_max)
        self.resort_interval = int(resort_interval)
        self.time = 0.0
        self.step_count = 0
        self.dt = np.nan
        self.limiter = ""
        self.limiter_particle = -1
        self.limiter_counts: Counter = Counter()
        self.pair_interactions = 0
        self.sph_seconds = 0.0
        self.process_seconds: Counter = Counter()
        self.scheme = scheme if scheme is not None else FluidScheme()
        self.processes = list(processes)
        # the processes with step hooks (gravity cycles), found once rather than every step
        self._cycled = [proc for proc in self.processes if hasattr(proc, "begin_step")]
        n = particles.n
        self.arrays: dict[str, np.ndarray] = {}
        self.acceleration = self.register("acceleration", np.zeros((n, 3)))
        self.energy_rate = self.register("energy_rate", np.zeros(n))
        self.density_rate = self.register("density_rate", np.zeros(n))
        self.divergence = self.register("divergence", np.zeros(n))
        self.curl = self.register("curl", np.zeros(n))
        self.signal_speed = self.register("signal_speed", np.zeros(n))
        # pairs inside the support, per particle (the lists may hold skin candidates too)
        self.pair_count = self.register("pair_count", np.zeros(n, dtype=np.int64))
        self._distention_dummy = np.ones(1)
        self._alpha_dummy = np.ones(1)
        # each particle has its own viscosity alpha: set by sph.scheme.viscosity_switch
        self.use_switch = False
        # the particles whose rates the SPH passes compute: all of them, except in the
        # sub-steps of individual time steps (sph.individual_steps)
        self._all_particles = np.arange(n, dtype=np.int64)
        self.active = self._all_particles
        self.neighbours = NeighbourList(n, max_neighbours=max_neighbours, skin=neighbour_skin)
        self.scheme.setup(self)
        for proc in self.processes:
            if hasattr(proc, "setup"):
                proc.setup(self)
        if not self.use_switch and particles.has("viscosity_alpha"):
            # a snapshot of a run with the switch, continued without it: the constant alpha
            # rules, and a stale per-particle alpha must not reach the outputs
            del particles.fields["viscosity_alpha"]
        self._evolved = [("specific_internal_energy", "energy_rate")]
        if self.density_mode == fluid.DENSITY_CONTINUITY:
            self._evolved.append(("density", "density_rate"))
        for proc in [self.scheme] + self.processes:
            if hasattr(proc, "evolved"):
                self._evolved.extend(proc.evolved(self))
        floor = materials.params[:, DENSITY_FLOOR_FRACTION] * materials.params[:, RHO0]
        # continuity density only: a floor of density_floor_fraction * rho0 per material
        self._density_floor = (floor if (self.density_mode == fluid.DENSITY_CONTINUITY
                                         and np.any(floor > 0)) else None)
        self._half = {name: np.empty_like(self.state(name)) for name, _ in self._evolved}
        self._velocity_half = np.empty_like(particles.velocity)
        self.stepper = None
        if individual_steps:
            from sph.individual_steps import (DEFAULT_MAX_LEVEL, DEFAULT_MAX_LEVEL_DIFFERENCE,
                                              HierarchicalSteps)
            self.stepper = HierarchicalSteps(
                self, DEFAULT_MAX_LEVEL if max_level is None else max_level,
                DEFAULT_MAX_LEVEL_DIFFERENCE if max_level_difference is None
                else max_level_difference)

    # -- bookkeeping ------------------------------------------------------------------
    def register(self, name: str, array: np.ndarray) -> np.ndarray:
        """Register a per-particle work array so that spatial re-sorting keeps it aligned."""
        self.arrays[name] = array
        return array

    def _refresh_aliases(self):
        for name, array in self.arrays.items():
            setattr(self, name, array)

    def permute(self, order: np.ndarray) -> None:
        self.particles.permute(order)
        # the lists hold particle indices: a reused list would now point at other particles
        self.neighbours.invalidate()
        for name in list(self.arrays):
            self.arrays[name] = np.ascontiguousarray(self.arrays[name][order])
        self._refresh_aliases()
        for proc in self.processes:
            if hasattr(proc, "permute"):
                proc.permute(self, order)

    def state(self, name: str) -> np.ndarray:
        return self.particles.fields[name] if name in self.particles.fields else self.arrays[name]

    @property
    def viscosity_alpha(self):
        return self.particles.viscosity_alpha if self.use_switch else self._alpha_dummy

    @property
    def use_porosity(self) -> bool:
        return self.particles.has("distention")

    @property
    def distention(self):
        return self.particles.distention if self.use_porosity else self._distention_dummy

    # -- physics ----------------------------------------------------------------------
    def update_smoothing_length(self) -> None:
        """h = eta (m / rho)^(1/dim), clipped to [h_min, h_max] (documented neighbour target)."""
        p = self.particles
        h = self.eta * (p.mass / p.density) ** (1.0 / self.dim)
        np.clip(h, self.h_min if self.h_min > 0 else 0.0, self.h_max, out=h)
        p.fields["smoothing_length"] = h

    def update_eos(self) -> None:
        p = self.particles
        mt = self.materials
        update_pressure(mt.eos, mt.params, p.material_id, p.density, p.specific_internal_energy,
                        self.distention, self.use_porosity, p.pressure, p.sound_speed)

    def compute_rates(self) -> None:
        t0 = _time.perf_counter()
        p = self.particles
        self.update_smoothing_length()
        self.neighbours.update(p.position, p.smoothing_length, self.dim)
        self.scheme.density_pass(self)
        if self.neighbours.skin > 0.0 and p.n:
            # the list's own limit allows for the skin; the hard limit is on the pairs
            # inside the support, counted by the density pass
            most = int(self.pair_count.max())
            if most > self.neighbours.max_neighbours:
                raise NeighbourOverflow(int(np.argmax(self.pair_count)), most,
                                        self.neighbours.max_neighbours)
        self.update_eos()
        for proc in self.processes:
            if hasattr(proc, "before_forces"):
                proc.before_forces(self)
        self.scheme.force_pass(self)
        t1 = _time.perf_counter()
        self.sph_seconds += t1 - t0
        self.pair_interactions += int(self.pair_count.sum() if self.stepper is None
                                      else self.pair_count[self.active].sum())
        for proc in self.processes:
            if hasattr(proc, "add_rates"):
                s = _time.perf_counter()
                proc.add_rates(self)
                self.process_seconds[type(proc).__name__] += _time.perf_counter() - s

    def constrain(self) -> None:
        if self._density_floor is not None:
            fluid.apply_density_floor(self.particles.density, self.particles.material_id,
                                      self._density_floor)
        for proc in [self.scheme] + self.processes:
            if hasattr(proc, "constrain"):
                proc.constrain(self)

    def choose_time_step(self) -> None:
        if self.stepper is not None:
            self.stepper.choose_time_step()
            return
        p = self.particles
        dt, which, particle = hydro_time_step(p.smoothing_length, self.signal_speed,
                                              p.sound_speed, p.velocity, self.acceleration,
                                              p.specific_internal_energy,
                                              self.energy_rate, self.courant,
                                              self.accel_factor, self.energy_factor)
        name = HYDRO_LIMITERS[which]
        for proc in [self.scheme] + self.processes:
            if hasattr(proc, "time_step"):
                pdt, pname, ppart = proc.time_step(self)
                if pdt < dt:
                    dt, name, particle = pdt, pname, ppart
        if dt > self.dt_max:
            dt, name, particle = self.dt_max, "dt_max", -1
        self.dt = float(dt)
        self.limiter = name
        self.limiter_particle = int(particle)
        if self.dt_min <= 0.0 and np.isfinite(self.dt):
            self.dt_min = DT_COLLAPSE_FRACTION * self.dt

    def potential_energy(self) -> float:
        total = 0.0
        for proc in self.processes:
            if hasattr(proc, "potential_energy"):
                total += proc.potential_energy(self)
        return total

    def initialise(self) -> None:
        """Rates and time step at t = 0 (and after a restart)."""
        self.compute_rates()
        self.constrain()
        self.choose_time_step()

    def step(self, dt: float | None = None) -> None:
        """Advance by one kick-drift-kick step (of size ``dt`` if given, else self.dt)."""
        if self.resort_interval > 0 and self.step_count % self.resort_interval == 0:
            self.permute(self.neighbours.order)
        if not (self.dt > self.dt_min):
            i = max(self.limiter_particle, 0)
            p = self.particles
            raise NumericalInstability(
                "time step collapse", i, int(p.id[i]), p.position[i],
                self.materials.names[int(p.material_id[i])], "dt", self.dt, self.step_count,
                self.time, detail=f"below dt_min = {self.dt_min:g} s, set by the "
                                  f"'{self.limiter}' limiter")
        # a shorter step (to land on an output time) is fine; the check is on the chosen one
        dt = self.dt if dt is None else float(dt)
        if self.stepper is not None:
            self.stepper.step(dt)     # one cycle of individual steps
            return
        # gravity cycles (sph.gravity.process, gravity.substeps > 1): the opening half-kick
        # of a cycle, and whether this step closes it
        for proc in self._cycled:
            proc.begin_step(self, dt)
        half = 0.5 * dt
        p = self.particles
        kick(self._velocity_half, p.velocity, self.acceleration, half)
        for name, rate in self._evolved:
            kick(self._half[name], self.state(name), self.arrays[rate], half)
        drift(p.position, self._velocity_half, dt)
        kick(p.velocity, self._velocity_half, self.acceleration, half)
        for name, rate in self._evolved:
            kick(self.state(name), self._half[name], self.arrays[rate], half)
        self.constrain()
        self.time += dt
        self.compute_rates()
        kick(p.velocity, self._velocity_half, self.acceleration, half)
        for name, rate in self._evolved:
            kick(self.state(name), self._half[name], self.arrays[rate], half)
        for proc in self._cycled:
            proc.end_step(self, dt)
        self.constrain()
        self.step_count += 1
        self.limiter_counts[self.limiter] += 1
        self.choose_time_step()

    def close_cycles(self) -> None:
        """Close any open gravity cycle (a run that stops inside one; see
        sph.gravity.process), so that the final state carries its gravity impulse."""
        for proc in self.processes:
            if hasattr(proc, "close_cycle"):
                proc.close_cycle(self)

    def check(self) -> None:
        # h is clipped to [h_min, h_max]: a value outside (beyond round-off) means trouble
        check_state(self.particles, self.materials.names, self.step_count, self.time,
                    max(self.h_min, 0.0) * (1 - 1e-12), self.h_max * (1 + 1e-12),
                    {"acceleration": self.acceleration},
                    energy_tolerance=energy_tolerances(self.materials.eos))

    def conserved(self) -> dict:
        return conserved_quantities(self.particles, self.potential_energy())


__all__ = ["Simulation", "FluidScheme", "ConservationLog", "NumericalInstability",
           "NeighbourOverflow"]
