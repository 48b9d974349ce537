"""Artificial stress against the tensile instability (Monaghan 2000; Gray, Monaghan & Swift 2001).

In tension, SPH particles clump in pairs (the tensile instability). Gray et al. (2001,
Comput. Methods Appl. Mech. Engrg. 190, 6641, eqs. 23-27) add a short-range repulsion
that acts only where a principal stress is tensile:

    R'_aa = -epsilon sigma'_aa / rho^2   if sigma'_aa > 0, else 0     (principal frame)
    R     = Q R' Q^T                                                   (back to x, y, z)

and, in the momentum equation, the pair term ``m_j (R_i + R_j) f_ij^n grad_i W_ij`` with
``f_ij = W(r_ij) / W(dp)``, where dp is the mean particle spacing; n = 4 and
epsilon = 0.2-0.3 are the recommended values. The energy equation receives the matching
half of the pair work so that total energy stays conserved.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange


@njit(cache=True)
def symmetric_eigen_3x3(a, values_out, vectors_out):
    """Cyclic Jacobi rotations: a = V diag(values) V^T (columns of V are eigenvectors)."""
    m = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            m[i, j] = a[i, j]
            vectors_out[i, j] = 1.0 if i == j else 0.0
    for sweep in range(50):
        off = m[0, 1] ** 2 + m[0, 2] ** 2 + m[1, 2] ** 2
        scale = m[0, 0] ** 2 + m[1, 1] ** 2 + m[2, 2] ** 2 + off
        if off <= 1e-30 * scale or off == 0.0:
            break
        for p in range(2):
            for q in range(p + 1, 3):
                if m[p, q] == 0.0:
                    continue
                theta = (m[q, q] - m[p, p]) / (2.0 * m[p, q])
                t = (1.0 if theta >= 0.0 else -1.0) / (abs(theta) + math.sqrt(theta * theta + 1.0))
                c = 1.0 / math.sqrt(t * t + 1.0)
                s = t * c
                for k in range(3):
                    mkp = m[k, p]
                    mkq = m[k, q]
                    m[k, p] = c * mkp - s * mkq
                    m[k, q] = s * mkp + c * mkq
                for k in range(3):
                    mpk = m[p, k]
                    mqk = m[q, k]
                    m[p, k] = c * mpk - s * mqk
                    m[q, k] = s * mpk + c * mqk
                for k in range(3):
                    vkp = vectors_out[k, p]
                    vkq = vectors_out[k, q]
                    vectors_out[k, p] = c * vkp - s * vkq
                    vectors_out[k, q] = s * vkp + c * vkq
    for i in range(3):
        values_out[i] = m[i, i]


@njit(cache=True, parallel=True)
def artificial_stress_tensors(deviatoric_stress, pressure, density, epsilon, out):
    """R_i (m^2/s^2 per unit ... : Pa / (kg/m^3)^2) for every particle; zero in compression."""
    n = density.shape[0]
    for i in prange(n):
        sigma = np.empty((3, 3))
        for a in range(3):
            for b in range(3):
                sigma[a, b] = deviatoric_stress[i, a, b]
            sigma[a, a] -= pressure[i]
        values = np.empty(3)
        vectors = np.empty((3, 3))
        symmetric_eigen_3x3(sigma, values, vectors)
        rho2 = density[i] * density[i]
        r_principal = np.zeros(3)
        any_tension = False
        for a in range(3):
            if values[a] > 0.0:
                r_principal[a] = -epsilon * values[a] / rho2
                any_tension = True
        for a in range(3):
            for b in range(3):
                total = 0.0
                if any_tension:
                    for k in range(3):
                        total += vectors[a, k] * r_principal[k] * vectors[b, k]
                out[i, a, b] = total
