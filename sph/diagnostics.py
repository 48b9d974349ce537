"""Conservation diagnostics and numerical-stability checks.

Conserved quantities (mass, linear and angular momentum, total energy = kinetic + internal
+ gravitational potential) are measured on the particle state; errors are reported relative
to a scale that cannot vanish (the momentum error relative to sum m |v| over the run, the
energy error relative to the initial sum of the magnitudes of the energy terms), so a
system at rest or with zero total energy still gets a meaningful number.

Stability checks stop a run with :class:`NumericalInstability`, which names the check, the
particle (index, id, position, material), the offending value, the step and the time.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange


class NumericalInstability(RuntimeError):
    def __init__(self, check: str, particle: int, particle_id: int, position, material: str,
                 quantity: str, value: float, step: int, time: float, detail: str = ""):
        self.check = check
        self.particle = particle
        self.particle_id = particle_id
        self.quantity = quantity
        self.value = value
        self.step = step
        self.time = time
        pos = ", ".join(f"{x:.6g}" for x in position)
        msg = (f"{check}: particle {particle} (id {particle_id}, material {material}, "
               f"position [{pos}] m) has {quantity} = {value!r} at step {step}, t = {time:.6g} s")
        if detail:
            msg += f"; {detail}"
        super().__init__(msg)
        self.summary_text = f"unstable: {msg}"


@njit(cache=True, parallel=True)
def _first_bad(position, velocity, density, energy, smoothing_length, h_min, h_max,
               energy_tolerance, material_id):
    """Index and code of the first particle failing a check, or (-1, 0).

    codes: 1 non-finite position/velocity, 2 non-finite density/energy, 3 density <= 0,
    4 internal energy < -energy_tolerance[material], 5 smoothing length out of bounds.
    """
    n = position.shape[0]
    bad = np.full(n, 0, dtype=np.int64)
    for i in prange(n):
        code = 0
        for d in range(3):
            if not (math.isfinite(position[i, d]) and math.isfinite(velocity[i, d])):
                code = 1
        if code == 0 and not (math.isfinite(density[i]) and math.isfinite(energy[i])):
            code = 2
        if code == 0 and density[i] <= 0.0:
            code = 3
        if code == 0 and energy[i] < -energy_tolerance[material_id[i]]:
            code = 4
        h = smoothing_length[i]
        if code == 0 and (not math.isfinite(h) or h <= h_min or h > h_max):
            code = 5
        bad[i] = code
    for i in range(n):
        if bad[i] != 0:
            return i, bad[i]
    return -1, 0


CHECK_NAMES = {
    1: ("non-finite value", "position/velocity"),
    2: ("non-finite value", "density/specific_internal_energy"),
    3: ("negative density", "density"),
    4: ("negative internal energy", "specific_internal_energy"),
    5: ("smoothing length out of bounds", "smoothing_length"),
}


#: how far below zero u may dip before the run stops, as a fraction of the specific energy
#: of the state, sum m (|u| + v^2/2) / sum m, per kind of EOS (:func:`energy_tolerances`)
NEGATIVE_ENERGY_TOLERANCE_GAS = 1.0e-9
NEGATIVE_ENERGY_TOLERANCE_CLAMPED = 1.0e-3


def energy_tolerances(eos_codes) -> np.ndarray:
    """Per-material fraction of the state's specific energy by which u may go negative.

    * Ideal gas: ``P = (gamma - 1) rho u`` goes negative with u, so only round-off is
      tolerated (1e-9; a cold elastic body can hold u = -1e-80).
    * Tillotson: the EOS evaluates ``u < 0`` as ``u = 0`` (:mod:`sph.eos.tillotson`), so a
      cold solid whose u is pushed below its starting u = 0 by the discretisation error of
      the elastic and plastic work (``du = -P/rho div v + S:eps_dot/rho``, not exactly
      reversible in SPH) still has the right pressure. Seen: an intact cohesive 1 km target
      (1000 particles, Q_R = 683 J/kg) drifts to u = -6e-3 J/kg at t = 6 s and -1.1e-2 at
      26 s, 2e-5 of the state's 683 J/kg. The run stops at 1e-3 of it, ten times the energy
      error the runs report (1e-4), so a drift that would matter, or a blow-up, is caught.
    * Murnaghan: the pressure ignores u, which only books the elastic work: unchecked.
    """
    from sph.materials import EOS_IDEAL_GAS, EOS_MURNAGHAN
    codes = np.asarray(eos_codes)
    out = np.full(codes.shape, NEGATIVE_ENERGY_TOLERANCE_CLAMPED)
    out[codes == EOS_IDEAL_GAS] = NEGATIVE_ENERGY_TOLERANCE_GAS
    out[codes == EOS_MURNAGHAN] = np.inf
    return out


def check_state(particles, material_names, step: int, time: float, h_min: float,
                h_max: float, extra_arrays: dict | None = None, energy_tolerance=None) -> None:
    """Raise :class:`NumericalInstability` on the first particle that fails a check.

    ``energy_tolerance[m]``: how far below zero material m's u may go, as a fraction of the
    state's specific energy ``sum m (|u| + v^2/2) / sum m`` (:func:`energy_tolerances`;
    default round-off, 1e-9, for every material).
    """
    if energy_tolerance is None:
        energy_tolerance = np.full(len(material_names), NEGATIVE_ENERGY_TOLERANCE_GAS)
    u = particles.specific_internal_energy
    v2 = np.einsum("ij,ij->i", particles.velocity, particles.velocity)
    m = particles.mass
    scale = float(np.sum(m * (np.abs(u) + 0.5 * v2)) / m.sum()) if u.size else 0.0
    tolerance = np.asarray(energy_tolerance, dtype=np.float64)
    # an unchecked material (tolerance inf) stays unchecked in a state at rest and cold
    # (scale 0), where inf * 0 would be NaN
    allowed = (tolerance * scale if scale > 0.0
               else np.where(np.isinf(tolerance), np.inf, 0.0))
    i, code = _first_bad(particles.position, particles.velocity, particles.density,
                         u, particles.smoothing_length, h_min, h_max, allowed,
                         particles.material_id)
    if i >= 0:
        check, quantity = CHECK_NAMES[int(code)]
        value = _value_of(particles, quantity, i)
        raise NumericalInstability(check, i, int(particles.id[i]), particles.position[i],
                                   material_names[int(particles.material_id[i])], quantity,
                                   value, step, time)
    for name, array in (extra_arrays or {}).items():
        flat = array.reshape(array.shape[0], -1)
        finite = np.isfinite(flat).all(axis=1)
        if not finite.all():
            i = int(np.argmin(finite))
            raise NumericalInstability("non-finite value", i, int(particles.id[i]),
                                       particles.position[i],
                                       material_names[int(particles.material_id[i])], name,
                                       float(flat[i][~np.isfinite(flat[i])][0]), step, time)


def _value_of(particles, quantity, i):
    if quantity == "position/velocity":
        for arr in (particles.position[i], particles.velocity[i]):
            for x in arr:
                if not math.isfinite(x):
                    return float(x)
    if quantity == "density/specific_internal_energy":
        for x in (particles.density[i], particles.specific_internal_energy[i]):
            if not math.isfinite(x):
                return float(x)
    return float(getattr(particles, quantity.split("/")[0])[i])


def conserved_quantities(particles, potential_energy: float = 0.0) -> dict:
    """Mass, momentum, angular momentum and energies of the particle state (SI)."""
    m = particles.mass
    v = particles.velocity
    x = particles.position
    kinetic = 0.5 * float(np.sum(m * np.einsum("ij,ij->i", v, v)))
    internal = float(np.sum(m * particles.specific_internal_energy))
    momentum = np.sum(m[:, None] * v, axis=0)
    angular = np.sum(m[:, None] * np.cross(x, v), axis=0)
    return {
        "mass": float(np.sum(m)),
        "momentum": momentum,
        "momentum_scale": float(np.sum(m * np.linalg.norm(v, axis=1))),
        "angular_momentum": angular,
        "angular_momentum_scale": float(np.sum(m * np.linalg.norm(np.cross(x, v), axis=1))),
        "kinetic_energy": kinetic,
        "internal_energy": internal,
        "potential_energy": float(potential_energy),
        "total_energy": kinetic + internal + float(potential_energy),
        "energy_scale": kinetic + abs(internal) + abs(float(potential_energy)),
    }


class ConservationLog:
    """Keeps the initial conserved quantities and reports the errors against them."""

    def __init__(self, initial: dict):
        self.initial = initial
        self.momentum_scale = max(initial["momentum_scale"], 1e-300)
        self.angular_scale = max(initial["angular_momentum_scale"], 1e-300)
        self.energy_scale = max(initial["energy_scale"], 1e-300)
        self.history: list[dict] = []

    def errors(self, current: dict) -> dict:
        # the scale of momentum can grow (a blast wave starts at rest): use the largest seen
        self.momentum_scale = max(self.momentum_scale, current["momentum_scale"])
        self.angular_scale = max(self.angular_scale, current["angular_momentum_scale"])
        dp = np.linalg.norm(current["momentum"] - self.initial["momentum"])
        dl = np.linalg.norm(current["angular_momentum"] - self.initial["angular_momentum"])
        return {
            "mass_error": abs(current["mass"] - self.initial["mass"]) / self.initial["mass"],
            "momentum_error": float(dp / self.momentum_scale),
            "angular_momentum_error": float(dl / self.angular_scale),
            "energy_error": float((current["total_energy"] - self.initial["total_energy"])
                                  / self.energy_scale),
        }

    def record(self, time: float, step: int, current: dict) -> dict:
        err = self.errors(current)
        row = {"time": time, "step": step,
               "total_energy": current["total_energy"],
               "kinetic_energy": current["kinetic_energy"],
               "internal_energy": current["internal_energy"],
               "potential_energy": current["potential_energy"],
               **err}
        self.history.append(row)
        return row
