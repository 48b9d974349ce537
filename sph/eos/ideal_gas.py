"""Ideal-gas equation of state: P = (gamma - 1) rho u, c^2 = gamma (gamma - 1) u.

The same interface as every EOS module: ``pressure_sound_speed(rho, u, params_row)`` ->
(P in Pa, c in m/s), with the adiabatic index read from ``params_row[GAMMA]``.
"""
from __future__ import annotations

import math

from numba import njit

from sph.materials import GAMMA


@njit(cache=True, inline="always")
def ideal_gas_pressure_sound_speed(rho, u, params_row):
    gamma = params_row[GAMMA]
    u_pos = u if u > 0.0 else 0.0
    pressure = (gamma - 1.0) * rho * u_pos
    return pressure, math.sqrt(gamma * (gamma - 1.0) * u_pos)


@njit(cache=True)
def ideal_gas_pressure_derivatives(rho, u, params_row):
    """``(P, dP/drho|_u, dP/du|_rho) = ((gamma-1) rho u, (gamma-1) u, (gamma-1) rho)``."""
    gamma = params_row[GAMMA]
    u_pos = u if u > 0.0 else 0.0
    return (gamma - 1.0) * rho * u_pos, (gamma - 1.0) * u_pos, (gamma - 1.0) * rho
