"""The porosity process: P-alpha compaction (Jutzi, Benz & Michel 2008, Icarus 198, 242).

The constitutive kernels are :mod:`sph.porosity.p_alpha` (Herrmann 1969; Carroll & Holt 1972;
Jutzi et al. 2008, 2009); this module applies them per step through the process hooks of
:mod:`sph.simulation`, in the order of docs/solid_physics.md.

State
    The particle field ``distention`` (``alpha = rho_s / rho >= 1``) is evolved in time
    (rate: work array ``distention_rate``). It is added with the material's ``alpha_0``
    when the initial conditions do not set it (1 for materials without a porosity model);
    the starting value of each particle is kept as ``initial_distention``, the upper bound
    of alpha. The EOS (:func:`sph.eos.update_pressure`) already evaluates the matrix EOS at
    ``alpha rho`` and returns ``P = P_s / alpha`` whenever the field exists.

Rates (:meth:`add_rates`, after the force pass)
    With the matrix EOS and its partial derivatives at ``(alpha rho, u)``
    (:func:`sph.eos.pressure_derivatives`) and the bulk rates ``drho/dt`` (continuity
    form, computed by the density pass in either density mode) and ``du/dt`` of the force
    pass, ``dalpha/dt = sph.porosity.p_alpha.distention_rate(...)`` (Jutzi et al. 2008 eqs. 8-12).
    With strength on, the Hooke's-law deviatoric stress rate (``stress_rate`` of the solid
    scheme) is multiplied by ``f = 1 + (dalpha/drho) rho / alpha`` in [0, 1]
    (:func:`sph.porosity.p_alpha.deviatoric_stress_rate_factor`, Jutzi et al. 2008 sec. 2.3).

Limits (:meth:`constrain`) and time step (:meth:`time_step`)
    After every update the state is put back on the crush curve at fixed rho and u
    (:func:`sph.porosity.p_alpha.return_to_crush_curve`, EOS evaluated at the updated state) and
    clipped to ``[1, initial_distention]``. The step keeps the relative change of alpha
    below the scene's ``porosity.distention_factor`` (default 0.01).

Only materials whose ``porosity_model`` is not ``none`` evolve; other particles keep alpha.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from sph.eos import pressure_derivatives
from sph.materials import ALPHA_0, POROSITY_NONE
from sph.porosity.p_alpha import (
    clamp_distention,
    deviatoric_stress_rate_factor,
    distention_pressure_slope,
    distention_rate,
    distention_time_step,
    elastic_tension_distention,
    return_to_crush_curve,
)

__all__ = ["PorosityProcess", "distention_rates", "constrain_distention"]


@njit(cache=True, parallel=True)
def distention_rates(eos_codes, porosity_model, params, material_id, density,
                     specific_internal_energy, distention, density_rate, energy_rate,
                     scale_stress_rate, stress_rate, rate_out, factor_out, reversible):
    """``d alpha/dt`` (1/s) per particle; with ``scale_stress_rate`` also scales the
    deviatoric stress rate by the porous factor ``f`` (written to ``factor_out``)."""
    n = density.shape[0]
    for i in prange(n):
        m = material_id[i]
        model = porosity_model[m]
        if model == POROSITY_NONE:
            rate_out[i] = 0.0
            factor_out[i] = 1.0
            continue
        row = params[m]
        alpha = distention[i]
        rho = density[i]
        u = specific_internal_energy[i]
        p_s, dp_drho, dp_du = pressure_derivatives(eos_codes[m], row, alpha * rho, u)
        rate_out[i] = distention_rate(model, row, alpha, rho, u, density_rate[i],
                                      energy_rate[i], p_s, dp_drho, dp_du, reversible)
        f = 1.0
        if scale_stress_rate:
            loading = alpha * dp_drho * density_rate[i] + dp_du * energy_rate[i] > 0.0
            slope = distention_pressure_slope(model, row, alpha, p_s / alpha, loading,
                                              reversible)
            f = deviatoric_stress_rate_factor(slope, alpha, rho, p_s, dp_drho, dp_du)
            if f != 1.0:
                for a in range(3):
                    for b in range(3):
                        stress_rate[i, a, b] *= f
        factor_out[i] = f


@njit(cache=True, parallel=True)
def constrain_distention(eos_codes, porosity_model, params, material_id, density,
                         specific_internal_energy, initial_distention, distention, reversible):
    """Return to the crush curve at fixed rho, u; clip to ``[1, alpha_initial]`` (with
    ``reversible`` elastic unloading to ``[1, elastic_tension_distention(alpha_initial)]``)."""
    n = density.shape[0]
    for i in prange(n):
        m = material_id[i]
        model = porosity_model[m]
        if model == POROSITY_NONE:
            continue
        row = params[m]
        alpha = distention[i]
        rho = density[i]
        if alpha > 1.0:
            p_s, dp_drho, dp_du = pressure_derivatives(eos_codes[m], row, alpha * rho,
                                                       specific_internal_energy[i])
            alpha = return_to_crush_curve(model, row, alpha, rho, p_s, dp_drho)
        alpha_max = initial_distention[i]
        if reversible:
            alpha_max = elastic_tension_distention(row, alpha_max)
        distention[i] = clamp_distention(alpha, alpha_max)


@njit(cache=True)
def _min_distention_time_step(distention, rate, factor):
    best = np.inf
    which = -1
    for i in range(distention.shape[0]):
        dt = distention_time_step(distention[i], rate[i], factor)
        if dt < best:
            best = dt
            which = i
    return best, which


@njit(cache=True)
def distention_particle_time_steps(distention, rate, factor, active, code, particle_dt,
                                   particle_limiter):
    """Per particle of ``active``: ``particle_dt = min(particle_dt, distention step)``, the
    limiter code set where the distention step binds (individual time steps)."""
    for a in range(active.shape[0]):
        i = active[a]
        dt = distention_time_step(distention[i], rate[i], factor)
        if dt < particle_dt[i]:
            particle_dt[i] = dt
            particle_limiter[i] = code


class PorosityProcess:
    """P-alpha compaction for every material with a porosity model."""

    name = "porosity"
    limiter_name = "distention"

    def __init__(self, scene: dict):
        self.distention_factor = float(scene["porosity"].get("distention_factor", 0.01))
        self.reversible = scene["porosity"].get("elastic_unloading", "irreversible") == "reversible"

    def setup(self, sim):
        p = sim.particles
        mt = sim.materials
        porous = mt.porosity_model[p.material_id] != POROSITY_NONE
        if not p.has("distention"):
            p.add_field("distention")
            alpha0 = np.maximum(mt.params[:, ALPHA_0], 1.0)
            p.distention[:] = np.where(porous, alpha0[p.material_id], 1.0)
        if np.any(p.distention < 1.0):
            i = int(np.argmin(p.distention))
            raise ValueError(f"porosity: particle id {int(p.id[i])} starts with distention "
                             f"{p.distention[i]!r} < 1 (alpha = rho_s / rho >= 1)")
        n = p.n
        sim.register("initial_distention", p.distention.copy())
        sim.register("distention_rate", np.zeros(n))
        sim.register("stress_rate_porous_factor", np.ones(n))
        self._dummy_tensor = np.zeros((1, 3, 3))
        sim._refresh_aliases()

    def evolved(self, sim):
        return [("distention", "distention_rate")]

    def add_rates(self, sim):
        p = sim.particles
        mt = sim.materials
        scale = "stress_rate" in sim.arrays
        distention_rates(mt.eos, mt.porosity_model, mt.params, p.material_id, p.density,
                         p.specific_internal_energy, p.distention, sim.density_rate,
                         sim.energy_rate, scale,
                         sim.arrays["stress_rate"] if scale else self._dummy_tensor,
                         sim.arrays["distention_rate"], sim.arrays["stress_rate_porous_factor"],
                         self.reversible)

    def constrain(self, sim):
        p = sim.particles
        mt = sim.materials
        constrain_distention(mt.eos, mt.porosity_model, mt.params, p.material_id, p.density,
                             p.specific_internal_energy, sim.arrays["initial_distention"],
                             p.distention, self.reversible)

    def time_step(self, sim):
        if self.distention_factor <= 0.0:
            return np.inf, "distention", -1
        dt, i = _min_distention_time_step(sim.particles.distention,
                                          sim.arrays["distention_rate"],
                                          self.distention_factor)
        return dt, "distention", int(i)

    def particle_time_steps(self, sim, active, code, particle_dt, particle_limiter):
        """The distention limiter per particle (individual time steps,
        sph.individual_steps): each particle's own d alpha/dt limits its own step only."""
        if self.distention_factor > 0.0:
            distention_particle_time_steps(sim.particles.distention,
                                           sim.arrays["distention_rate"],
                                           self.distention_factor, active, code, particle_dt,
                                           particle_limiter)

    def summary(self, sim) -> dict:
        p = sim.particles
        mt = sim.materials
        porous = mt.porosity_model[p.material_id] != POROSITY_NONE
        if not np.any(porous):
            return {"porosity": {"porous_particles": 0}}
        alpha = p.distention[porous]
        alpha0 = sim.arrays["initial_distention"][porous]
        mass = p.mass[porous]
        return {"porosity": {
            "porous_particles": int(porous.sum()),
            "min_distention": float(alpha.min()),
            "mass_weighted_distention": float(np.sum(mass * alpha) / mass.sum()),
            "compacted_mass_fraction": float(np.sum(mass[alpha < alpha0 * (1.0 - 1e-3)]) / mass.sum()),
            "distention_factor": self.distention_factor,
        }}
