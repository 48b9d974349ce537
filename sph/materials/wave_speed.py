"""Elastic wave speeds of a material at its reference state, through the EOS code (SI units).

The reference state is the one a body starts from before self-gravity loads it: zero
pressure, ``u = 0``, the matrix at its reference density ``rho0`` and, for a material with a
P-alpha porosity model, the initial distention ``alpha_0`` (bulk density ``rho0 / alpha_0``).
The bulk sound speed there is the adiabatic ``c^2 = dP/drho`` of the pressure the
integrator computes:

* without porosity, ``c^2 = dP/drho|_u + (P / rho^2) dP/du|_rho`` of the material's EOS
  (:func:`sph.eos.pressure_derivatives`); for Tillotson and Murnaghan at ``rho0`` this is
  ``A / rho0`` and ``K_0 / rho0``;
* with porosity, ``P = P_s(alpha rho, u) / alpha`` with ``alpha`` following the elastic
  P-alpha law on loading (:func:`sph.porosity.p_alpha.distention_pressure_slope`), which
  gives (Jutzi et al. 2008 eqs. 8-12, the same chain rule as
  :func:`sph.porosity.p_alpha.distention_rate`)
  ``c^2 = (alpha dP_s/drho_s + (P/rho^2) dP_s/du) / (alpha + (dalpha/dP) (P - rho dP_s/drho_s))``,
  i.e. ``c = h(alpha_0) c_s`` of the Jutzi et al. (2008) elastic law at ``P = 0``. This is
  ``porous_sound_speed`` (``c_e``) only when ``alpha_0 = alpha_e``: a pumice-like crush
  curve with ``alpha_e = 4.64`` on a body at ``alpha_0 = 2.08`` starts stiffer than ``c_e``.

:func:`reference_wave_speeds` is the one function of a material that every derived time
scale goes through (the impact scene's stop time, settling window and ``dt_min``) and that
the library uses to give the non-crushing Q* targets the crushing targets' elastic response.
"""
from __future__ import annotations

import math

from sph.materials import ALPHA_0, POROSITY_NONE, RHO0, MaterialTable

__all__ = ["reference_wave_speeds"]


def reference_wave_speeds(record: dict) -> dict:
    """Bulk elastic response of a material record (a resolved library record, overrides
    included) at its reference state: ``{"bulk_density", "distention", "bulk_sound_speed",
    "bulk_modulus"}`` (SI; ``bulk_modulus = bulk_density bulk_sound_speed^2``).
    ``ValueError`` naming the material when the EOS gives no positive ``c^2`` there (an
    ideal gas at u = 0, for example).
    """
    from sph.eos import pressure_derivatives
    from sph.porosity.p_alpha import distention_pressure_slope

    name = record.get("name", "material")
    table = MaterialTable([{**record, "name": name}])
    row = table.params[0]
    porosity = int(table.porosity_model[0])
    rho_s = float(row[RHO0])
    alpha = max(float(row[ALPHA_0]), 1.0) if porosity != POROSITY_NONE else 1.0
    rho = rho_s / alpha
    p_s, dps_drho, dps_du = pressure_derivatives(int(table.eos[0]), row, rho_s, 0.0)
    pressure = p_s / alpha
    if porosity != POROSITY_NONE and alpha > 1.0:
        slope = distention_pressure_slope(porosity, row, alpha, pressure, True)
        c2 = ((alpha * dps_drho + pressure / (rho * rho) * dps_du)
              / (alpha + slope * (pressure - rho * dps_drho)))
    else:
        c2 = dps_drho + pressure / (rho * rho) * dps_du
    if not (math.isfinite(c2) and c2 > 0.0):
        raise ValueError(f"material {name!r}: no elastic wave speed at its reference state "
                         f"(rho0 = {rho_s!r}, alpha_0 = {alpha!r}, u = 0: c^2 = {c2!r})")
    return {"bulk_density": rho, "distention": alpha, "bulk_sound_speed": math.sqrt(c2),
            "bulk_modulus": rho * c2}
