"""Yield strength and the plastic return step (Jutzi 2015, sec. 2.2, eqs. 3-9). SI units.

Per-particle compiled kernels that the integrator calls inside its ``prange`` loops. Every
kernel takes ``params_row`` (one material's float64 row of
:class:`sph.materials.MaterialTable.params`, read with the slot constants of
:mod:`sph.materials`) and the particle's state; the model is chosen by the integer codes
``YIELD_*`` and ``FRICTION_*`` so that Numba's on-disk cache stays valid for every scene.

Models (``yield_model``)
------------------------
``YIELD_NONE``
    fluid: ``Y = 0`` (the deviatoric stress is removed).
``YIELD_ELASTIC``
    never yields: ``Y = +inf``.
``YIELD_VON_MISES``
    Benz & Asphaug (1994, 1995): constant ``Y_0`` with melt softening (eq. 4), and
    damaged material loses its strength, ``Y = (1 - D) Y_0 (1 - u/u_melt)``; a fully
    damaged particle is a fluid (Benz & Asphaug 1994; Jutzi 2015 sec. 2.2: "fully damaged
    material was treated as strength-less").
``YIELD_PRESSURE_DEPENDENT``
    Jutzi (2015) eqs. 3-9, after Collins, Melosh & Ivanov (2004):

    * intact rock (eq. 3, the Lundborg curve)
      ``Y_i = Y_0 + mu_i P / (1 + mu_i P / (Y_M - Y_0))`` for ``P >= 0``;
    * melt softening (eq. 4): ``Y_i <- Y_i * clip(1 - u/u_melt, 0, 1)`` when ``u_melt > 0``;
    * damaged rock (eq. 5): ``Y_d = mu P`` for ``P > 0`` and ``0`` for ``P <= 0``, limited
      to ``Y_d <= Y_i``; ``mu = mu_d`` (eq. 9, ``FRICTION_CONSTANT``) or ``mu(I)``
      (eqs. 7-8, ``FRICTION_MU_OF_I``);
    * blend (eq. 6): ``Y = (1 - D) Y_i + D Y_d``, limited to ``Y <= Y_i``. The paper prints
      ``(D - 1) Y_i + D Y_d``, a typo: it would make intact rock (D = 0) have negative
      strength. ``(1 - D) Y_i + D Y_d`` is what Collins et al. (2004) and miluphcuda
      (``plasticity.cu``, COLLINS_PLASTICITY) use.

Tension (P < 0) for the intact curve
    Eq. 3 is written for compression. We continue it into tension *linearly with the
    slope it has at P = 0*, ``Y_i = max(0, Y_0 + mu_i P)``, so ``Y_i`` is C^1 at P = 0 and
    falls to zero at ``P = -Y_0 / mu_i`` (a Mohr-Coulomb tension cut-off). For
    ``mu_i = 0`` this is the constant ``Y_0``. The material parameter
    ``intact_tension_constant = 1`` selects instead the choice of miluphcuda
    COLLINS_PLASTICITY, ``Y_i = Y_0`` for all ``P <= 0`` (tensile failure is then left to
    the fracture model alone). Other codes differ again: miluphcuda's Mohr-Coulomb and
    COLLINS_PLASTICITY_SIMPLE variants decrease ``Y`` with slope 1 to zero at
    ``P = -Y_0``. The damaged curve carries no strength in tension (eq. 5).

Pitfall: because ``Y_d <= Y_i``, a material with ``Y_0 = 0`` *and* ``mu_i = 0`` has
``Y_i = 0`` and therefore no friction at all when damaged. A cohesionless frictional
material (Jutzi 2015 targets 2 and 3) needs ``mu_i > 0`` (e.g. ``mu_i >= mu_d``) and
``Y_M > 0``.

Conventions
-----------
* Stress tensors are ``(dim, dim)`` float64 arrays, dim = 1, 2 or 3, SI (Pa); ``S`` is
  the deviatoric stress the integrator evolves.
* Stress measure: ``sqrt(J2)`` with ``J2 = 0.5 S_ij S_ij`` summed over the stored
  ``(dim, dim)`` components, compared directly with ``Y`` as in Jutzi (2015) sec. 2.2
  ("if sqrt(J2) exceeds Y, the deviatoric stress is reduced by Y / sqrt(J2)"). Note the
  von Mises convention of Benz & Asphaug (1994) compares ``sqrt(3 J2)`` with ``Y_0`` and
  scales by ``min(1, Y_0^2 / (3 J2))``; we use the Jutzi (2015) measure for every model,
  so a von Mises ``Y_0`` here is a shear strength (``Y_0 / sqrt(3)`` of the uniaxial one).
* Shear-rate invariant for mu(I): ``|gamma_dot| = sqrt(2 e'_ij e'_ij)`` with
  ``e' = e - tr(e)/3 * 1`` the deviatoric strain rate (Jop, Forterre & Pouliquen 2006:
  ``|gamma_dot| = sqrt(gamma_dot_ij gamma_dot_ij / 2)`` with ``gamma_dot_ij = 2 e'_ij``),
  so that simple shear ``v_x = g y`` gives ``|gamma_dot| = g``. For dim < 3 the missing
  components of the strain rate are zero (plane / uniaxial strain), so the trace is
  divided by 3 and the out-of-plane deviatoric components ``-tr(e)/3`` are included.
* Order in a step (see docs/solid_physics.md): EOS pressure -> effective pressure of
  damaged material (:func:`damaged_pressure`) -> ``Y = yield_stress(...)`` with that
  pressure -> integrate ``S`` -> :func:`apply_yield_limit` (S, Y).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from sph.materials import (
    FRICTION_MU_OF_I,
    GRAIN_DENSITY,
    GRAIN_SIZE,
    I_0,
    MU_2,
    MU_D,
    MU_I,
    INTACT_TENSION_CONSTANT,
    MU_S,
    U_MELT,
    Y0,
    Y_M,
    YIELD_ELASTIC,
    YIELD_NONE,
    YIELD_PRESSURE_DEPENDENT,
    YIELD_VON_MISES,
)

__all__ = [
    "intact_yield_strength",
    "melt_softening_factor",
    "inertial_number",
    "friction_coefficient_mu_of_I",
    "friction_coefficient",
    "damaged_yield_strength",
    "blended_yield_strength",
    "von_mises_yield_strength",
    "yield_stress",
    "second_invariant_J2",
    "shear_rate_invariant",
    "apply_yield_limit",
    "damaged_pressure",
]


@njit(cache=True)
def melt_softening_factor(params_row, u):
    """Thermal softening factor of Jutzi (2015) eq. 4: ``clip(1 - u/u_melt, 0, 1)``.

    ``u`` is the specific internal energy (J/kg). Returns 1 when ``u_melt <= 0`` (softening
    off). Clipped at 1 so that a negative ``u`` never strengthens the material.
    """
    u_melt = params_row[U_MELT]
    if u_melt <= 0.0:
        return 1.0
    factor = 1.0 - u / u_melt
    if factor < 0.0:
        return 0.0
    if factor > 1.0:
        return 1.0
    return factor


@njit(cache=True)
def intact_yield_strength(params_row, pressure, u):
    """Intact-rock shear strength ``Y_i`` (Pa), Jutzi (2015) eqs. 3-4 (Collins et al. 2004).

    ``Y_i = Y_0 + mu_i P / (1 + mu_i P / (Y_M - Y_0))`` for ``P >= 0``, so ``Y_i(0) = Y_0``
    and ``Y_i -> Y_M`` as ``P -> inf``; for ``P < 0`` the linear continuation
    ``max(0, Y_0 + mu_i P)`` (module docstring). If ``Y_M <= Y_0`` the curve is the constant
    ``Y_0``. Multiplied by the melt-softening factor of eq. 4.
    """
    y0 = params_row[Y0]
    mu_i = params_row[MU_I]
    y_m = params_row[Y_M]
    if pressure >= 0.0:
        if y_m > y0 and mu_i > 0.0:
            y_i = y0 + mu_i * pressure / (1.0 + mu_i * pressure / (y_m - y0))
        else:
            y_i = y0
    else:
        y_i = y0
        if params_row[INTACT_TENSION_CONSTANT] == 0.0:
            y_i += mu_i * pressure
            if y_i < 0.0:
                y_i = 0.0
    return y_i * melt_softening_factor(params_row, u)


@njit(cache=True)
def inertial_number(strain_rate_invariant, grain_size, pressure, rho_s):
    """Inertial number ``I = |gamma_dot| d / sqrt(P / rho_s)``, Jutzi (2015) eq. 7.

    ``strain_rate_invariant`` is ``|gamma_dot|`` (1/s, see :func:`shear_rate_invariant`),
    ``grain_size`` d (m), ``rho_s`` the grain (matrix) density (kg/m^3). Returns ``+inf``
    for ``P <= 0`` with non-zero shear (no confinement), 0 without shear.
    """
    shear = abs(strain_rate_invariant) * grain_size
    if shear == 0.0:
        return 0.0
    if pressure <= 0.0 or rho_s <= 0.0:
        return np.inf
    return shear / math.sqrt(pressure / rho_s)


@njit(cache=True)
def friction_coefficient_mu_of_I(mu_s, mu_2, i_0, inertial):
    """``mu(I) = mu_s + (mu_2 - mu_s) / (I_0 / I + 1)``, Jutzi (2015) eq. 8 (Jop et al. 2006).

    Written as ``mu_s + (mu_2 - mu_s) I / (I_0 + I)`` (identical, and finite at I = 0):
    ``mu(0) = mu_s``, ``mu(I_0) = (mu_s + mu_2)/2``, ``mu(inf) = mu_2``.
    """
    if inertial <= 0.0:
        return mu_s
    if not math.isfinite(inertial):
        return mu_2
    return mu_s + (mu_2 - mu_s) * inertial / (i_0 + inertial)


@njit(cache=True)
def friction_coefficient(friction_law, params_row, pressure, strain_rate_invariant, rho_s,
                         particle_size):
    """Friction coefficient of damaged material: ``mu_d`` (eq. 9) or ``mu(I)`` (eqs. 7-8).

    For ``FRICTION_MU_OF_I`` the grain size d is the material's ``grain_size`` or, when that
    is 0, ``particle_size`` (m) as in Jutzi (2015) ("d is the particle size"). rho_s is the
    material's ``grain_density`` (the density of the grains, Jop et al. 2006) or, when that
    is 0, the ``rho_s`` passed in (the matrix density alpha rho of the integrator).
    """
    if friction_law == FRICTION_MU_OF_I:
        d = params_row[GRAIN_SIZE]
        if d <= 0.0:
            d = particle_size
        if params_row[GRAIN_DENSITY] > 0.0:
            rho_s = params_row[GRAIN_DENSITY]
        inertial = inertial_number(strain_rate_invariant, d, pressure, rho_s)
        return friction_coefficient_mu_of_I(params_row[MU_S], params_row[MU_2],
                                            params_row[I_0], inertial)
    return params_row[MU_D]


@njit(cache=True)
def damaged_yield_strength(mu, pressure, intact_strength):
    """Damaged-rock strength ``Y_d = mu P`` (``P > 0``; 0 otherwise), limited to ``Y_i``.

    Jutzi (2015) eq. 5 with the limit ``Y_d <= Y_i`` stated below it.
    """
    if pressure <= 0.0:
        return 0.0
    y_d = mu * pressure
    if y_d > intact_strength:
        y_d = intact_strength
    return y_d


@njit(cache=True)
def blended_yield_strength(damage, intact_strength, damaged_strength):
    """``Y = (1 - D) Y_i + D Y_d``, limited to ``Y <= Y_i``: Jutzi (2015) eq. 6 (typo fixed).

    ``damage`` D is clipped to [0, 1].
    """
    d = min(max(damage, 0.0), 1.0)
    y = (1.0 - d) * intact_strength + d * damaged_strength
    if y > intact_strength:
        y = intact_strength
    return y


@njit(cache=True)
def von_mises_yield_strength(params_row, u, damage):
    """Von Mises strength ``Y = (1 - D) Y_0 (1 - u/u_melt)`` (Benz & Asphaug 1994, 1995)."""
    d = min(max(damage, 0.0), 1.0)
    return (1.0 - d) * params_row[Y0] * melt_softening_factor(params_row, u)


@njit(cache=True)
def yield_stress(yield_model, friction_law, params_row, pressure, u, damage,
                 strain_rate_invariant, rho_s, particle_size):
    """Yield stress Y (Pa) of one particle, compared with ``sqrt(J2)``.

    Parameters
    ----------
    yield_model, friction_law : int
        ``YIELD_*`` and ``FRICTION_*`` codes of :mod:`sph.materials`.
    params_row : float64[N_PARAMS]
    pressure : float
        Pa; pass the effective pressure of damaged material (:func:`damaged_pressure`).
        For porous material see docs/solid_physics.md (bulk pressure ``P = P_s/alpha``).
    u : float
        specific internal energy, J/kg (melt softening, eq. 4).
    damage : float
        D in [0, 1] (not its cube root).
    strain_rate_invariant : float
        ``|gamma_dot|`` (1/s) of :func:`shear_rate_invariant`; used by mu(I) only.
    rho_s : float
        matrix (grain) density, kg/m^3; used by mu(I) only.
    particle_size : float
        m; the grain size for mu(I) when the material's ``grain_size`` is 0.

    Returns 0 for ``YIELD_NONE``, ``+inf`` for ``YIELD_ELASTIC``; unknown codes give NaN.
    """
    if yield_model == YIELD_NONE:
        return 0.0
    if yield_model == YIELD_ELASTIC:
        return np.inf
    if yield_model == YIELD_VON_MISES:
        return von_mises_yield_strength(params_row, u, damage)
    if yield_model == YIELD_PRESSURE_DEPENDENT:
        y_i = intact_yield_strength(params_row, pressure, u)
        if damage <= 0.0:
            return y_i
        mu = friction_coefficient(friction_law, params_row, pressure, strain_rate_invariant,
                                  rho_s, particle_size)
        y_d = damaged_yield_strength(mu, pressure, y_i)
        return blended_yield_strength(damage, y_i, y_d)
    return np.nan


@njit(cache=True)
def second_invariant_J2(S):
    """``J2 = 0.5 S_ij S_ij`` (Pa^2) over the stored ``(dim, dim)`` components of ``S``."""
    dim = S.shape[0]
    total = 0.0
    for a in range(dim):
        for b in range(dim):
            total += S[a, b] * S[a, b]
    return 0.5 * total


@njit(cache=True)
def shear_rate_invariant(strain_rate):
    """``|gamma_dot| = sqrt(2 e'_ij e'_ij)`` (1/s) of a ``(dim, dim)`` strain-rate tensor.

    The tensor is symmetrised first (a velocity gradient may be passed). ``e'`` is the 3D
    deviator ``e - tr(e)/3 * 1`` with the components beyond ``dim`` taken as zero strain
    rate (plane strain in 2D, uniaxial strain in 1D); simple shear ``v_x = g y`` gives
    ``g``. See the module docstring (Jop et al. 2006 definition).
    """
    dim = strain_rate.shape[0]
    trace = 0.0
    for a in range(dim):
        trace += strain_rate[a, a]
    third = trace / 3.0
    total = 0.0
    for a in range(dim):
        for b in range(dim):
            e = 0.5 * (strain_rate[a, b] + strain_rate[b, a])
            if a == b:
                e -= third
            total += e * e
    # the 3 - dim missing diagonal components of the deviator are each -tr/3
    total += (3 - dim) * third * third
    return math.sqrt(2.0 * total)


@njit(cache=True)
def apply_yield_limit(S, Y):
    """Return step: scale ``S`` in place by ``f = min(1, Y / sqrt(J2))``; return ``f``.

    Jutzi (2015) sec. 2.2 (after eq. 6). ``Y = +inf`` leaves ``S`` unchanged (f = 1);
    ``Y <= 0`` zeroes it (f = 0); ``J2 = 0`` gives f = 1. After the call
    ``sqrt(J2(S)) <= Y``; a state outside the surface lands on it.
    """
    j2 = second_invariant_J2(S)
    if j2 <= 0.0:
        return 1.0
    if Y <= 0.0:
        factor = 0.0
    else:
        factor = Y / math.sqrt(j2)
        if factor >= 1.0:
            return 1.0
    dim = S.shape[0]
    for a in range(dim):
        for b in range(dim):
            S[a, b] *= factor
    return factor


@njit(cache=True)
def damaged_pressure(pressure, damage):
    """Effective pressure of damaged material: ``P`` if ``P >= 0``, else ``(1 - D) P``.

    "Damaged material carries no tension": Benz & Asphaug (1994, 1995) reduce the
    negative (tensile) pressure by ``(1 - D)``, so a fully damaged particle carries no
    tension while compression is unaffected. miluphcuda (COLLINS_PLASTICITY) does the
    same, capped at a residual damaged cohesion (not modelled here). Apply it once per
    evaluation of the EOS pressure (the factor must not accumulate).
    """
    if pressure >= 0.0:
        return pressure
    d = min(max(damage, 0.0), 1.0)
    return (1.0 - d) * pressure
