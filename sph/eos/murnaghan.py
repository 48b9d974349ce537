"""Murnaghan equation of state: a simple elastic solid for tests (rubber rings, elastic waves).

Interface (as every EOS module, see :mod:`sph.eos`)::

    murnaghan_pressure_sound_speed(rho, u, params_row) -> (P [Pa], c [m/s])

with ``K0 = params_row[MURN_K0]``, ``n = params_row[MURN_N]``, ``rho0 = params_row[RHO0]``.
SI units. With ``eta = rho / rho0`` (Murnaghan 1944, PNAS 30, 244; Melosh 1989, *Impact
Cratering*, ch. 3)::

    P   = (K0 / n) (eta^n - 1)                                             (M1)
    c^2 = dP/drho = (K0 / rho0) eta^(n - 1)                                (M2)

The pressure does not depend on the specific internal energy ``u`` (a cold, isentropic
EOS: ``dP/du = 0``, so (M2) is the isentropic sound speed exactly).

* ``n = 1`` is the linear elastic EOS ``P = K0 (eta - 1) = c0^2 (rho - rho0)`` with a
  constant sound speed ``c0 = sqrt(K0 / rho0)``: the EOS of the colliding rubber rings of
  Gray, Monaghan & Swift (2001, CMAME 190, 6641) and Monaghan (2000, JCP 159, 290).
* ``n -> 0`` is the limit ``P = K0 ln(eta)``, ``c^2 = K0 / rho``; it is used for
  ``|n| < 1e-12`` so the formula never divides by zero.

Tension is kept (``P < 0`` for ``eta < 1``): the elastic tests need it. ``c^2 > 0`` for
every ``rho > 0``; ``rho <= 0`` (never physical) gives ``P = -K0/n`` (the ``eta -> 0``
limit, ``-inf`` for ``n <= 0`` is replaced by 0) and ``c = 0``.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from sph.materials import MURN_K0, MURN_N, RHO0

__all__ = [
    "murnaghan_pressure_sound_speed",
    "murnaghan_cold_density",
    "murnaghan_eos",
]

_N_LINEAR_LOG = 1.0e-12   # below this |n| the logarithmic limit of (M1) is used


@njit(cache=True)
def murnaghan_pressure_sound_speed(rho, u, params_row):
    """Pressure (Pa) and sound speed (m/s), eqs. (M1)-(M2); ``u`` is not used."""
    rho0 = params_row[RHO0]
    k0 = params_row[MURN_K0]
    n = params_row[MURN_N]
    if not rho > 0.0:
        if n > _N_LINEAR_LOG:
            return -k0 / n, 0.0
        return 0.0, 0.0
    eta = rho / rho0
    if abs(n) < _N_LINEAR_LOG:
        return k0 * math.log(eta), math.sqrt(k0 / rho)
    if n == 1.0:
        # Linear elastic: no pow() call, exact c0.
        return k0 * (eta - 1.0), math.sqrt(k0 / rho0)
    eta_nm1 = eta ** (n - 1.0)
    pressure = (k0 / n) * (eta_nm1 * eta - 1.0)
    return pressure, math.sqrt((k0 / rho0) * eta_nm1)


@njit(cache=True)
def murnaghan_cold_density(pressure, params_row):
    """Density (kg/m^3) at a given pressure (Pa), the inverse of (M1):
    ``rho = rho0 (1 + n P / K0)^(1/n)`` (``rho0 exp(P/K0)`` for ``n -> 0``), for lithostatic
    initial conditions. Tension beyond ``-K0/n`` (infinite expansion) returns 0."""
    rho0 = params_row[RHO0]
    k0 = params_row[MURN_K0]
    n = params_row[MURN_N]
    if abs(n) < _N_LINEAR_LOG:
        return rho0 * math.exp(pressure / k0)
    base = 1.0 + n * pressure / k0
    if not base > 0.0:
        return 0.0
    return rho0 * base ** (1.0 / n)


@njit(cache=True)
def _murnaghan_many(rho, params_row, p_out, c_out):
    for i in range(rho.shape[0]):
        p, c = murnaghan_pressure_sound_speed(rho[i], 0.0, params_row)
        p_out[i] = p
        c_out[i] = c


def murnaghan_eos(rho, params_row):
    """Vectorised (M1)-(M2) for tests and plots: returns ``(P, c)`` arrays shaped as ``rho``."""
    rho_a = np.asarray(rho, dtype=np.float64)
    flat = np.ascontiguousarray(rho_a).ravel()
    p = np.empty(flat.shape[0])
    c = np.empty(flat.shape[0])
    _murnaghan_many(flat, np.ascontiguousarray(params_row, dtype=np.float64), p, c)
    return p.reshape(rho_a.shape), c.reshape(rho_a.shape)


@njit(cache=True)
def murnaghan_pressure_derivatives(rho, u, params_row):
    """``(P, dP/drho|_u, dP/du|_rho)`` of (M1): ``dP/drho = (K0/rho0) eta^(n-1)`` (= c^2 of
    (M2)) and ``dP/du = 0`` (the EOS does not depend on u). For the P-alpha model."""
    p, c = murnaghan_pressure_sound_speed(rho, u, params_row)
    return p, c * c, 0.0
