"""Tillotson (1962) equation of state for rock and ice, in the form of Benz & Asphaug (1994).

Interface (as every EOS module, see :mod:`sph.eos`)::

    tillotson_pressure_sound_speed(rho, u, params_row) -> (P [Pa], c [m/s])

with the material constants read from one row of the packed material table
(:mod:`sph.materials`: ``TILL_A``, ``TILL_B``, ``TILL_E0``, ``TILL_EIV``, ``TILL_ECV``,
``TILL_SMALL_A``, ``TILL_SMALL_B``, ``TILL_ALPHA``, ``TILL_BETA``, ``RHO0``). SI units.

Equations (Tillotson 1962, GA-3216; Melosh 1989, *Impact Cratering*, ch. 3 and App. II;
Benz & Asphaug 1994, Icarus 107, 98, sec. 2). With ``eta = rho / rho0``, ``mu = eta - 1``,
``w = u / (E0 eta^2) + 1`` and ``z = 1/eta - 1``:

* compressed or cold expanded state (``eta >= 1``, or ``eta < 1`` and ``u <= E_iv``)::

      P_c = (a + b / w) rho u + A mu + B mu^2                               (T1)

* hot expanded state (``eta < 1`` and ``u >= E_cv``)::

      P_e = a rho u + [ b rho u / w + A mu exp(-beta z) ] exp(-alpha z^2)    (T2)

* partial vaporisation (``eta < 1`` and ``E_iv < u < E_cv``), linear in ``u``::

      P = [ (u - E_iv) P_e + (E_cv - u) P_c ] / (E_cv - E_iv)               (T3)

Sound speed. The adiabatic sound speed of an EOS ``P(rho, u)`` follows from the first law
along an isentrope (``du = P / rho^2 drho``)::

      c^2 = dP/drho|_s = dP/drho|_u + (P / rho^2) dP/du|_rho                (T4)

Differentiating (T1), with ``dw/drho = -2 (w - 1) / rho`` and ``dw/du = (w - 1) / u``::

      dP_c/drho|_u = (a + b/w) u + 2 b u (w - 1) / w^2 + (A + 2 B mu) / rho0
      dP_c/du|_rho = rho (a + b / w^2)

and (T2), with ``dz/drho = -rho0 / rho^2``, ``G = b rho u / w + A mu exp(-beta z)``,
``H = exp(-alpha z^2)``::

      dP_e/drho|_u = a u + H [ b u / w + 2 b u (w - 1) / w^2
                               + (A / rho0) exp(-beta z) (1 + beta mu / eta^2)
                               + 2 alpha z G rho0 / rho^2 ]
      dP_e/du|_rho = rho (a + H b / w^2)

In the partial-vaporisation region (T3) is differentiated exactly, i.e. with the weights
``f = (u - E_iv) / (E_cv - E_iv)`` and ``1 - f``::

      dP/drho|_u = f dP_e/drho + (1 - f) dP_c/drho
      dP/du|_rho = f dP_e/du + (1 - f) dP_c/du + (P_e - P_c) / (E_cv - E_iv)

and inserted in (T4), so that ``c`` is the true isentropic sound speed of the pressure
actually returned, in every region (tests check it against finite differences along
isentropes). ``c`` is therefore continuous where ``P`` is smooth, and jumps by the term
``(P/rho^2)(P_e - P_c)/(E_cv - E_iv)`` at ``u = E_iv`` and ``u = E_cv``, where ``P`` has a
kink in ``u``. (sphlatch, ``src/eos_tillotson.h``, interpolates ``c`` itself between the
branch values instead, which is smooth but not the derivative of the pressure it returns.)

Bounds (the behaviour the integrator can rely on):

* **Tension and the cold-expansion cut-off.** Solids keep tension: in the cold expanded
  state (T1) gives ``P < 0`` for ``eta < 1``, which the damage model needs to activate flaws
  and which it relieves itself (damaged material, Benz & Asphaug 1994). (T1) is only meant
  for small expansions: for ``A = B`` it has its minimum ``-A/4`` at ``eta = 1/2`` and
  ``dP/drho < 0`` below, an imaginary sound speed. Below ``eta_min =`` :data:`ETA_MIN`
  ``= 0.9`` the cold branch is therefore taken as fully cavitated: ``P_c = 0`` (also as the
  cold end of the interpolation (T3), so ``P`` stays continuous in ``u``). This is the
  ``rho_limit = 0.9`` convention of miluphcuda (``material_data/*.cfg``). The largest
  tension the EOS can produce is then ``|P_c(eta_min, 0)| ~ 0.09 A`` (2.4 GPa for basalt),
  far beyond any rock's tensile strength, so in a run with damage the flaws decide where
  tension is released, not this cut-off. ``P`` jumps from that value to 0 at
  ``eta = eta_min`` (documented in ``docs/materials.md``). A material without strength or
  damage that must not hold tension at all (a fluid) needs its negative pressures cleared
  by the strength/damage step, not by the EOS.
* **Sound-speed floor.** ``c^2 >= c_min^2 = f_c A / rho0`` with
  :data:`SOUND_SPEED_FLOOR_FRACTION` ``f_c = 1e-2`` (``c_min = 0.1 sqrt(A/rho0)``, 314 m/s
  for basalt). The floor binds only where (T4) is negative or tiny: cavitated and deeply
  stretched cold states. It keeps ``c`` real and the artificial viscosity and Courant
  condition supplied with a signal speed, while never costing more than a tenth of the
  intact solid's time step. It is deliberately smaller than sphlatch's
  ``c_min^2 = A/(4 rho0)`` (``src/eos_tillotson.h``) or miluphcuda's default
  ``cs_limit = sqrt(A/rho0)``, which would override the physical sound speed of hot
  expanded vapour, where ``c^2 ~ a (1 + a) u`` can be smaller than ``A / rho0``.
* ``u < 0`` (only from integration error) is evaluated as ``u = 0``; ``rho <= 0`` gives
  ``P = 0`` and ``c = c_min``.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from sph.materials import (
    RHO0,
    TILL_A,
    TILL_ALPHA,
    TILL_B,
    TILL_BETA,
    TILL_E0,
    TILL_ECV,
    TILL_EIV,
    TILL_SMALL_A,
    TILL_SMALL_B,
)

__all__ = [
    "ETA_MIN",
    "SOUND_SPEED_FLOOR_FRACTION",
    "REGION_COMPRESSED",
    "REGION_COLD_EXPANDED",
    "REGION_CAVITATED",
    "REGION_PARTIAL_VAPOUR",
    "REGION_HOT_EXPANDED",
    "tillotson_pressure_sound_speed",
    "tillotson_state",
    "tillotson_cold_pressure",
    "tillotson_cold_density",
    "tillotson_region",
    "tillotson_eos",
]

#: Cold-expansion cut-off eta_min = rho/rho0: below it (with u < E_cv) the cold branch (T1)
#: counts as cavitated, P_c = 0 (miluphcuda's ``rho_limit = 0.9``).
ETA_MIN = 0.9
#: Sound-speed floor: c^2 >= SOUND_SPEED_FLOOR_FRACTION * A / rho0.
SOUND_SPEED_FLOOR_FRACTION = 1.0e-2

# Region codes returned by tillotson_region (for tests, plots and diagnostics).
REGION_COMPRESSED = 0      # eta >= 1
REGION_COLD_EXPANDED = 1   # eta_min <= eta < 1, u <= E_iv  (tension allowed)
REGION_CAVITATED = 2       # eta < eta_min, u <= E_iv       (P = 0)
REGION_PARTIAL_VAPOUR = 3  # eta < 1, E_iv < u < E_cv        (T3)
REGION_HOT_EXPANDED = 4    # eta < 1, u >= E_cv              (T2)


@njit(cache=True)
def _cold_branch(rho, u, rho0, A, B, E0, a, b):
    """(T1) and its partial derivatives: (P_c, dP_c/drho|_u, dP_c/du|_rho)."""
    eta = rho / rho0
    mu = eta - 1.0
    w = u / (E0 * eta * eta) + 1.0
    p = (a + b / w) * rho * u + A * mu + B * mu * mu
    dp_drho = (a + b / w) * u + 2.0 * b * u * (w - 1.0) / (w * w) + (A + 2.0 * B * mu) / rho0
    dp_du = rho * (a + b / (w * w))
    return p, dp_drho, dp_du


@njit(cache=True)
def _hot_branch(rho, u, rho0, A, E0, a, b, alpha, beta):
    """(T2) and its partial derivatives: (P_e, dP_e/drho|_u, dP_e/du|_rho)."""
    eta = rho / rho0
    mu = eta - 1.0
    w = u / (E0 * eta * eta) + 1.0
    z = 1.0 / eta - 1.0
    h = math.exp(-alpha * z * z)
    if h == 0.0:
        # exp(-alpha z^2) underflowed: only the gas-like term a rho u is left, and the
        # derivative terms (finite factors times H) vanish with it.
        return a * rho * u, a * u, a * rho
    e_beta = math.exp(-beta * z)
    g = b * rho * u / w + A * mu * e_beta
    p = a * rho * u + g * h
    dg_drho = (b * u / w + 2.0 * b * u * (w - 1.0) / (w * w)
               + (A / rho0) * e_beta * (1.0 + beta * mu / (eta * eta)))
    dh_factor = 2.0 * alpha * z * rho0 / (rho * rho)   # (dH/drho) / H
    dp_drho = a * u + h * (dg_drho + g * dh_factor)
    dp_du = rho * (a + h * b / (w * w))
    return p, dp_drho, dp_du


@njit(cache=True, inline="always")
def _tillotson_pressure_and_derivatives(rho, u, params_row, eta_min):
    """The one implementation of the regions: ``(P, dP/drho|_u, dP/du|_rho, region)`` for
    ``rho > 0``, with the cold-expansion cut-off ``eta_min`` (cavitated: all zero) and the
    exact derivative of the interpolation (T3). :func:`tillotson_state` (pressure and c^2)
    and :func:`tillotson_pressure_derivatives` (P-alpha) both call it, inlined, so the two
    cannot drift apart."""
    rho0 = params_row[RHO0]
    A = params_row[TILL_A]
    B = params_row[TILL_B]
    E0 = params_row[TILL_E0]
    e_iv = params_row[TILL_EIV]
    e_cv = params_row[TILL_ECV]
    a = params_row[TILL_SMALL_A]
    b = params_row[TILL_SMALL_B]
    u_pos = u if u > 0.0 else 0.0
    eta = rho / rho0

    if eta >= 1.0:
        p, dp_drho, dp_du = _cold_branch(rho, u_pos, rho0, A, B, E0, a, b)
        return p, dp_drho, dp_du, REGION_COMPRESSED

    cavitated = eta < eta_min
    if u_pos <= e_iv:
        if cavitated:
            return 0.0, 0.0, 0.0, REGION_CAVITATED
        p, dp_drho, dp_du = _cold_branch(rho, u_pos, rho0, A, B, E0, a, b)
        return p, dp_drho, dp_du, REGION_COLD_EXPANDED

    pe, dpe_drho, dpe_du = _hot_branch(rho, u_pos, rho0, A, E0, a, b,
                                       params_row[TILL_ALPHA], params_row[TILL_BETA])
    if u_pos >= e_cv:
        return pe, dpe_drho, dpe_du, REGION_HOT_EXPANDED

    if cavitated:
        pc, dpc_drho, dpc_du = 0.0, 0.0, 0.0
    else:
        pc, dpc_drho, dpc_du = _cold_branch(rho, u_pos, rho0, A, B, E0, a, b)
    de = e_cv - e_iv
    f = (u_pos - e_iv) / de
    return (f * pe + (1.0 - f) * pc, f * dpe_drho + (1.0 - f) * dpc_drho,
            f * dpe_du + (1.0 - f) * dpc_du + (pe - pc) / de, REGION_PARTIAL_VAPOUR)


@njit(cache=True)
def tillotson_state(rho, u, params_row, eta_min, floor_fraction):
    """Tillotson pressure and *unfloored* c^2 with explicit bounds.

    Returns ``(P, c2, region)``: pressure (Pa), the isentropic derivative (T4) in m^2/s^2
    before the floor (may be negative), and the region code (``REGION_*``). ``eta_min`` is
    the cold-expansion cut-off (0 disables it: the bare Tillotson formulas); the floor
    fraction is only used for ``rho <= 0`` here. :func:`tillotson_pressure_sound_speed`
    applies the module defaults and the floor.
    """
    if not rho > 0.0:
        return 0.0, floor_fraction * params_row[TILL_A] / params_row[RHO0], REGION_CAVITATED
    p, dp_drho, dp_du, region = _tillotson_pressure_and_derivatives(rho, u, params_row, eta_min)
    return p, dp_drho + p / (rho * rho) * dp_du, region


@njit(cache=True)
def tillotson_pressure_sound_speed(rho, u, params_row):
    """Pressure (Pa) and sound speed (m/s) of one particle, eqs. (T1)-(T4) of the module
    docstring, with the cold-expansion cut-off :data:`ETA_MIN` and the floor
    ``c^2 >= SOUND_SPEED_FLOOR_FRACTION * A / rho0``."""
    p, c2, region = tillotson_state(rho, u, params_row, ETA_MIN, SOUND_SPEED_FLOOR_FRACTION)
    c2_min = SOUND_SPEED_FLOOR_FRACTION * params_row[TILL_A] / params_row[RHO0]
    if not c2 > c2_min:   # also catches NaN
        c2 = c2_min
    return p, math.sqrt(c2)


@njit(cache=True)
def tillotson_cold_pressure(rho, params_row):
    """Pressure (Pa) on the cold curve u = 0 (initial states): ``A mu + B mu^2`` for
    ``eta >= eta_min``, 0 below (cavitated)."""
    p, c2, region = tillotson_state(rho, 0.0, params_row, ETA_MIN, SOUND_SPEED_FLOOR_FRACTION)
    return p


@njit(cache=True)
def tillotson_cold_density(pressure, params_row):
    """Density (kg/m^3) on the cold curve u = 0 at a given pressure (Pa): the root
    ``mu = (sqrt(A^2 + 4 B P) - A) / (2 B)`` of ``A mu + B mu^2 = P`` (``mu = P/A`` for
    ``B = 0``), for lithostatic initial conditions. Tension below the cut-off's
    ``P_c(eta_min)`` is clipped to the density ``eta_min rho0``."""
    rho0 = params_row[RHO0]
    A = params_row[TILL_A]
    B = params_row[TILL_B]
    mu_min = ETA_MIN - 1.0
    p_min = A * mu_min + B * mu_min * mu_min
    if pressure <= p_min:
        return ETA_MIN * rho0
    if B > 0.0:
        # Written as 2P / (A + sqrt(A^2 + 4BP)) to avoid cancellation for small P.
        mu = 2.0 * pressure / (A + math.sqrt(A * A + 4.0 * B * pressure))
    else:
        mu = pressure / A
    return rho0 * (1.0 + mu)


@njit(cache=True)
def _tillotson_many(rho, u, params_row, eta_min, p_out, c_out, c2_out, region_out):
    c2_min = SOUND_SPEED_FLOOR_FRACTION * params_row[TILL_A] / params_row[RHO0]
    for i in range(rho.shape[0]):
        p, c2, region = tillotson_state(rho[i], u[i], params_row, eta_min,
                                        SOUND_SPEED_FLOOR_FRACTION)
        p_out[i] = p
        c2_out[i] = c2
        region_out[i] = region
        c_out[i] = math.sqrt(c2) if c2 > c2_min else math.sqrt(c2_min)


def tillotson_eos(rho, u, params_row, eta_min=ETA_MIN, unfloored=False):
    """Vectorised Tillotson EOS for tests and plots (not for the integrator).

    ``rho`` and ``u`` broadcast against each other; ``params_row`` is a material row
    (:func:`sph.materials.library.params_row`). Returns ``(P, c)`` arrays of the broadcast
    shape, with the floor applied to ``c``; with ``unfloored=True`` returns
    ``(P, c2_unfloored, region)`` instead.
    """
    rho_b, u_b = np.broadcast_arrays(np.asarray(rho, dtype=np.float64),
                                     np.asarray(u, dtype=np.float64))
    shape = rho_b.shape
    rho_f = np.ascontiguousarray(rho_b).ravel()
    u_f = np.ascontiguousarray(u_b).ravel()
    n = rho_f.shape[0]
    p = np.empty(n)
    c = np.empty(n)
    c2 = np.empty(n)
    region = np.empty(n, dtype=np.int64)
    _tillotson_many(rho_f, u_f, np.ascontiguousarray(params_row, dtype=np.float64),
                    float(eta_min), p, c, c2, region)
    if unfloored:
        return p.reshape(shape), c2.reshape(shape), region.reshape(shape)
    return p.reshape(shape), c.reshape(shape)


def tillotson_region(rho, u, params_row, eta_min=ETA_MIN):
    """Region code (``REGION_*``) of each (rho, u) state, vectorised."""
    return tillotson_eos(rho, u, params_row, eta_min=eta_min, unfloored=True)[2]


@njit(cache=True)
def tillotson_pressure_derivatives(rho, u, params_row):
    """Pressure and its partial derivatives ``(P, dP/drho|_u, dP/du|_rho)`` (Pa, m^2/s^2,
    kg/m^3) of exactly the pressure :func:`tillotson_pressure_sound_speed` returns: the
    same regions, cold-expansion cut-off :data:`ETA_MIN` (cavitated: all zero) and the
    exact derivative of the interpolation (T3) given in the module docstring, from the same
    inlined helper. Used by the P-alpha porosity model (Jutzi et al. 2008 eqs. 8-12), which
    needs the matrix EOS derivatives at ``(alpha rho, u)``. ``rho <= 0`` gives zeros.
    """
    if not rho > 0.0:
        return 0.0, 0.0, 0.0
    p, dp_drho, dp_du, region = _tillotson_pressure_and_derivatives(rho, u, params_row, ETA_MIN)
    return p, dp_drho, dp_du
