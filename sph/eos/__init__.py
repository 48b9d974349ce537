"""Equation-of-state dispatch: one compiled loop, the EOS chosen per material by code.

Each EOS lives in its own module with the interface
``pressure_sound_speed(rho, u, params_row) -> (P, c)`` (SWIFT's planetary EOS layout):

* :mod:`sph.eos.ideal_gas` -- ideal gas (tests: shock tubes, blast waves);
* :mod:`sph.eos.tillotson` -- Tillotson (1962), for rock and ice;
* :mod:`sph.eos.murnaghan` -- Murnaghan, a simple elastic solid for tests.

Porous materials (P-alpha, Jutzi et al. 2008) evaluate the matrix EOS at the matrix
density ``rho_s = alpha rho`` and return ``P = P_s / alpha`` (Jutzi et al. 2008, eq. 4);
the sound speed returned is the matrix value (the porous elastic sound speed enters
through :mod:`sph.porosity.p_alpha`).
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from sph.eos.ideal_gas import ideal_gas_pressure_derivatives, ideal_gas_pressure_sound_speed
from sph.eos.murnaghan import murnaghan_pressure_derivatives, murnaghan_pressure_sound_speed
from sph.eos.tillotson import tillotson_pressure_derivatives, tillotson_pressure_sound_speed
from sph.materials import EOS_IDEAL_GAS, EOS_MODELS, EOS_MURNAGHAN, EOS_TILLOTSON

__all__ = ["EOS_MODELS", "pressure_sound_speed", "update_pressure", "pressure_derivatives"]


@njit(cache=True)
def pressure_sound_speed(eos_code, params_row, rho, u):
    """Pressure (Pa) and sound speed (m/s) of one particle."""
    if eos_code == EOS_TILLOTSON:
        return tillotson_pressure_sound_speed(rho, u, params_row)
    if eos_code == EOS_MURNAGHAN:
        return murnaghan_pressure_sound_speed(rho, u, params_row)
    if eos_code == EOS_IDEAL_GAS:
        return ideal_gas_pressure_sound_speed(rho, u, params_row)
    return np.nan, np.nan


@njit(cache=True, parallel=True)
def update_pressure(eos_codes, params, material_id, density, specific_internal_energy,
                    distention, use_porosity, pressure_out, sound_speed_out):
    """Evaluate every particle's EOS; with porosity, at the matrix density alpha * rho."""
    n = density.shape[0]
    for i in prange(n):
        m = material_id[i]
        if use_porosity:
            alpha = distention[i]
            p_s, c = pressure_sound_speed(eos_codes[m], params[m], alpha * density[i],
                                          specific_internal_energy[i])
            pressure_out[i] = p_s / alpha
            sound_speed_out[i] = c
        else:
            p, c = pressure_sound_speed(eos_codes[m], params[m], density[i],
                                        specific_internal_energy[i])
            pressure_out[i] = p
            sound_speed_out[i] = c


@njit(cache=True)
def pressure_derivatives(eos_code, params_row, rho, u):
    """``(P, dP/drho|_u, dP/du|_rho)`` of one state (Pa, m^2/s^2, kg/m^3), dispatched to the
    EOS modules; the derivatives are those of the pressure :func:`pressure_sound_speed`
    returns. The P-alpha model needs them at the matrix state ``(alpha rho, u)``
    (Jutzi et al. 2008 eqs. 8-12)."""
    if eos_code == EOS_TILLOTSON:
        return tillotson_pressure_derivatives(rho, u, params_row)
    if eos_code == EOS_MURNAGHAN:
        return murnaghan_pressure_derivatives(rho, u, params_row)
    if eos_code == EOS_IDEAL_GAS:
        return ideal_gas_pressure_derivatives(rho, u, params_row)
    return np.nan, np.nan, np.nan
