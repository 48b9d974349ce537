"""Artificial viscosity: Monaghan & Gingold (1983) with the Balsara (1995) switch.

Pair term (Monaghan 1992, eq. 4.2), for approaching pairs (v_ij . x_ij < 0) only:

    mu_ij = h_ij (v_ij . x_ij) / (r_ij^2 + eps h_ij^2),   eps = 0.01
    Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij

with pair means c_ij, rho_ij, h_ij. It enters the momentum equation as
``-sum_j m_j Pi_ij grad_i W_ij`` and the energy equation as
``+1/2 sum_j m_j Pi_ij v_ij . grad_i W_ij``, which together conserve total energy.

Balsara switch (Balsara 1995, J. Comput. Phys. 121, 357):

    f_i = |div v|_i / (|div v|_i + |curl v|_i + 1e-4 c_i / h_i)

and Pi_ij is multiplied by (f_i + f_j) / 2, which removes most of the viscosity in shear
flows (rotating bodies, sliding granular material) while keeping it in shocks.
"""
from __future__ import annotations

from numba import njit

MU_EPSILON = 0.01          # Monaghan 1992: keeps mu finite for close pairs
BALSARA_EPSILON = 1.0e-4   # Balsara 1995: stops 0/0 in uniform flow


@njit(cache=True, inline="always")
def viscosity_pair(vdotx, r2, h_ij, c_ij, rho_ij, alpha, beta):
    """Pi_ij (m^5 / (kg s^2)); zero for receding pairs. Returns (Pi_ij, mu_ij).

    Written without a branch (mu = 0 for v_ij . x_ij >= 0), so the pair loops that call it
    vectorise."""
    mu = h_ij * min(vdotx, 0.0) / (r2 + MU_EPSILON * h_ij * h_ij)
    return (-alpha * c_ij * mu + beta * mu * mu) / rho_ij, mu


@njit(cache=True, inline="always")
def balsara_factor(divergence, curl_magnitude, sound_speed, smoothing_length):
    a = abs(divergence)
    return a / (a + curl_magnitude + BALSARA_EPSILON * sound_speed / smoothing_length)
