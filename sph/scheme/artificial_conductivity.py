"""Artificial thermal conductivity: the energy equation's dissipation term (Price 2008).

The artificial viscosity smooths the velocity across a discontinuity; nothing smooths the
internal energy. Where a jump in u is not matched by a jump in density (the wall-heating
start-up of the Noh implosion, a contact that formed out of a shock), the SPH pressure is
then noisy and the excess entropy stays where it formed. Price (2008, J. Comput. Phys.
227, 10040) adds the diffusion term that a Riemann solver would supply, written here as

    du_i/dt += sum_j m_j alpha_u v_sig,u (u_i - u_j) / rho_ij  (r_ij-hat . grad_i W_ij)

with rho_ij the pair's mean density, r_ij-hat . grad_i W_ij <= 0 for every kernel used
here, so heat flows from the hotter particle to the colder one, and Price's signal speed

    v_sig,u = sqrt(|P_i - P_j| / rho_ij),

which vanishes across a contact in pressure equilibrium: a contact at rest keeps its jump
in u, only pressure blips (where SPH is wrong) are smoothed. The pair term is
antisymmetric in i, j with symmetric weights, so sum_i m_i du_i/dt of the term is zero:
total energy is conserved exactly by the semi-discrete equations. Scene key
``artificial_conductivity.alpha`` (0 = off, the default; 1 in Price 2008); the fluid scheme
only (a scene with strength refuses it, :func:`sph.scene.validate_scene`).
"""
from __future__ import annotations

import math

from numba import njit


@njit(cache=True, inline="always")
def conduction_pair(p_i, p_j, u_i, u_j, rho_ij, alpha_u):
    """alpha_u v_sig,u (u_i - u_j) / rho_ij (m^5 / (kg s^3) per unit r-hat . grad W)."""
    return alpha_u * math.sqrt(abs(p_i - p_j) / rho_ij) * (u_i - u_j) / rho_ij
