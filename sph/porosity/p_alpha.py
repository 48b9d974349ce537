"""Sub-resolution porosity: the P-alpha model (Herrmann 1969; Carroll & Holt 1972) as in
Jutzi, Benz & Michel (2008, Icarus 198, 242, sec. 2) and Jutzi et al. (2009). SI units.

State and pressure
    The distention ``alpha = rho_s / rho >= 1`` relates the bulk density ``rho`` of the
    porous material to the density ``rho_s = alpha rho`` of its solid matrix. The matrix
    EOS is evaluated at ``(rho_s, u)`` and the bulk pressure is
    ``P = P_s(alpha rho, u) / alpha`` (Jutzi et al. 2008 eq. 4; :func:`porous_pressure`).

Crush curves ``alpha_c(P)`` (plastic compaction; ``P`` is the bulk pressure)
    * ``POROSITY_PALPHA_QUADRATIC`` (Jutzi et al. 2008):
      ``alpha_c = alpha_e`` for ``P <= P_e``;
      ``1 + (alpha_e - 1) ((P_s - P) / (P_s - P_e))^2`` for ``P_e < P < P_s``;
      ``1`` for ``P >= P_s``.
    * ``POROSITY_PALPHA_TWO_POWER`` (Jutzi et al. 2009; the form of the miluphcuda
      documentation and of Spheral's ``PalphaPorosity``):
      ``1 + (alpha_e - alpha_t) ((P_t - P)/(P_t - P_e))^n1 + (alpha_t - 1) ((P_s - P)/(P_s - P_e))^n2``
      for ``P_e < P < P_t``; ``1 + (alpha_t - 1) ((P_s - P)/(P_s - P_e))^n2`` for
      ``P_t <= P < P_s``; ``alpha_e`` below ``P_e`` and 1 above ``P_s``.

    Both are continuous; their slope is continuous at ``P_s`` (exponent > 1) and at ``P_t``
    (n1 > 1), and jumps at ``P_e`` (the kink at the elastic limit: the flat branch below
    ``P_e`` is not a loading path, the elastic law below is). The curve is used as
    published, anchored at ``alpha_e``. miluphcuda instead rescales the plastic branch by
    ``(alpha_0 - 1)/(alpha_e - 1)`` so that it starts at the initial distention; here a
    state that starts *below* the curve (``alpha_0 < alpha_e``, e.g. the pumice set of
    docs/references.md) stays elastic until the curve comes down to it.

Elastic regime
    Below the crush curve (``P <= P_e``, or unloading) the distention follows the elastic
    law of Jutzi et al. (2008, after Herrmann 1969)
    ``d alpha / dP = alpha^2 / K_s (1 - 1 / h^2)``,
    ``h = 1 + (alpha - 1) (c_e - c_s) / (c_s (alpha_e - 1))``,
    with ``K_s`` the matrix bulk modulus (``bulk_modulus``), ``c_s = sqrt(K_s / rho0)`` the
    matrix bulk sound speed and ``c_e`` (``porous_sound_speed``) the bulk sound speed of the
    porous material at ``alpha_e``. With it the porous sound speed at low pressure is
    ``c = h(alpha) c_s``: ``c_e`` at ``alpha_e`` and ``c_s`` at ``alpha = 1``. It is off
    (slope 0) when ``c_e <= 0`` or ``c_e >= c_s``. For a consistent curve choose
    ``alpha_e = elastic_limit_distention(params_row, alpha_0)``, the distention reached
    elastically at ``P_e`` from ``alpha_0`` at ``P = 0`` (as Jutzi et al. 2008 define it).

Evolution (:func:`distention_rate`; Jutzi et al. 2008 eqs. 8-12)
    ``d alpha/dt = (d alpha/dP) dP/dt`` with, from ``P alpha = P_s(alpha rho, u)``,
    ``dP/dt = (alpha dP_s/drho_s drho/dt + dP_s/du du/dt) / (alpha + dalpha/dP (P - rho dP_s/drho_s))``.
    ``d alpha/dP`` is the crush-curve slope when the state is on the curve
    (``P > P_e`` and ``alpha >= alpha_c(P)``) and loading, else the elastic slope.
    Unloading (``dP/dt <= 0``), scene option ``porosity.elastic_unloading``:
    ``irreversible`` (default): the distention only decreases (``d alpha/dt <= 0``), the
    small elastic compaction is not recovered and tension does not open pores, so an
    unloading or stretched porous solid is as stiff as its matrix (``K_s / alpha``).
    ``reversible``: as in Jutzi et al. (2008), unloading follows the elastic law
    (``d alpha/dt = (d alpha/dP) dP/dt > 0``), so loading, unloading and small tension all
    see the porous sound speed ``c_e``; in tension alpha may exceed its start up to
    :func:`elastic_tension_distention` (tension equal to ``P_e``). The deviatoric factor
    ``f`` then uses the elastic slope in both directions. Crushing stays irreversible.

Limits (:func:`return_to_crush_curve`, :func:`clamp_distention`)
    ``1 <= alpha <= alpha_initial`` (reversible unloading: ``<=
    elastic_tension_distention(alpha_initial)``) and the state never lies above the crush curve,
    ``alpha <= alpha_c(P)`` for ``P > P_e``. After every update the integrator calls
    :func:`return_to_crush_curve`, which moves a state that ended above the curve (an
    explicit step on a convex curve, or a shock that carries a particle past ``P_s`` within
    one step) back onto it *at fixed bulk density and energy*: it solves
    ``alpha = alpha_c(P(alpha))`` with ``P(alpha) = P_s(alpha rho, u)/alpha`` and ``P_s``
    linearised in the matrix density. Clamping alpha to ``alpha_c(P)`` of
    the trial pressure instead would be wrong: lowering alpha at fixed rho lowers
    ``P = P_s(alpha rho)/alpha`` by ``K_s dalpha/alpha^2``, far more than the curve moves.

Deviatoric stress (Jutzi et al. 2008 sec. 2.3)
    Carroll & Holt (1972): the bulk stress is the matrix stress over alpha,
    ``sigma = sigma_s / alpha`` (:func:`porous_stress_scale`), as for the pressure. Jutzi
    et al. (2008) evolve the bulk deviatoric stress with Hooke's law multiplied by
    ``f = 1 + (d alpha/d rho) rho / alpha`` (:func:`deviatoric_stress_rate_factor`; the
    ``f`` of miluphcuda and ``fDS`` of Spheral, clipped to [0, 1]), where
    ``d alpha/d rho`` follows from the same chain rule along an adiabat
    (``du = P / rho^2 drho``).

Time step
    :func:`distention_time_step` keeps the relative change of alpha per step below
    ``max_relative_change`` (default 1e-2, the order of miluphcuda's limiter quoted in
    docs/references.md).

Integrator order per step (see docs/solid_physics.md): EOS at ``rho_s = alpha rho`` gives
``P_s, dP_s/drho_s, dP_s/du``; ``P = P_s / alpha``; the hydro loop gives ``drho/dt, du/dt``;
``dalpha/dt = distention_rate(...)``; after the update of alpha and rho, with the EOS at the
new state, ``alpha = clamp_distention(return_to_crush_curve(...), alpha_initial)``.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from sph.materials import (
    ALPHA_0,
    ALPHA_E,
    ALPHA_T,
    BULK_MODULUS,
    CRUSH_N1,
    CRUSH_N2,
    P_E,
    P_S,
    P_T,
    POROSITY_PALPHA_QUADRATIC,
    POROSITY_PALPHA_TWO_POWER,
    POROUS_SOUND_SPEED,
    RHO0,
)

__all__ = [
    "crush_curve_distention",
    "crush_curve_slope",
    "elastic_distention_slope",
    "elastic_limit_distention",
    "elastic_tension_distention",
    "distention_pressure_slope",
    "distention_rate",
    "distention_density_slope",
    "deviatoric_stress_rate_factor",
    "porous_pressure",
    "matrix_density",
    "porous_stress_scale",
    "return_to_crush_curve",
    "clamp_distention",
    "distention_time_step",
    "DISTENTION_MAX_RELATIVE_CHANGE_PER_STEP",
]

#: Largest relative change of alpha per time step (order of miluphcuda's limiter).
DISTENTION_MAX_RELATIVE_CHANGE_PER_STEP = 1.0e-2

# A state within this relative distance of the crush curve counts as on it (explicit steps
# leave it slightly below a convex curve).
_ON_CURVE_TOLERANCE = 1.0e-9


@njit(cache=True)
def crush_curve_distention(porosity_model, params_row, pressure):
    """Distention ``alpha_c(P)`` on the crush curve (module docstring); 1 for other models."""
    p_e = params_row[P_E]
    p_s = params_row[P_S]
    alpha_e = params_row[ALPHA_E]
    if porosity_model == POROSITY_PALPHA_QUADRATIC:
        if pressure <= p_e:
            return alpha_e
        if pressure >= p_s:
            return 1.0
        x = (p_s - pressure) / (p_s - p_e)
        return 1.0 + (alpha_e - 1.0) * x * x
    if porosity_model == POROSITY_PALPHA_TWO_POWER:
        if pressure <= p_e:
            return alpha_e
        if pressure >= p_s:
            return 1.0
        p_t = params_row[P_T]
        alpha_t = params_row[ALPHA_T]
        alpha = 1.0 + (alpha_t - 1.0) * ((p_s - pressure) / (p_s - p_e)) ** params_row[CRUSH_N2]
        if pressure < p_t:
            alpha += (alpha_e - alpha_t) * ((p_t - pressure) / (p_t - p_e)) ** params_row[CRUSH_N1]
        return alpha
    return 1.0


@njit(cache=True)
def crush_curve_slope(porosity_model, params_row, pressure):
    """``d alpha_c / dP`` (1/Pa) of the crush curve; 0 outside ``(P_e, P_s)``.

    At ``P_e`` the right-hand (plastic) slope is returned for ``P > P_e`` only.
    """
    p_e = params_row[P_E]
    p_s = params_row[P_S]
    if pressure <= p_e or pressure >= p_s:
        return 0.0
    alpha_e = params_row[ALPHA_E]
    if porosity_model == POROSITY_PALPHA_QUADRATIC:
        return -2.0 * (alpha_e - 1.0) * (p_s - pressure) / ((p_s - p_e) * (p_s - p_e))
    if porosity_model == POROSITY_PALPHA_TWO_POWER:
        p_t = params_row[P_T]
        alpha_t = params_row[ALPHA_T]
        n1 = params_row[CRUSH_N1]
        n2 = params_row[CRUSH_N2]
        slope = -n2 * (alpha_t - 1.0) * ((p_s - pressure) / (p_s - p_e)) ** (n2 - 1.0) / (p_s - p_e)
        if pressure < p_t:
            slope -= n1 * (alpha_e - alpha_t) * ((p_t - pressure) / (p_t - p_e)) ** (n1 - 1.0) / (p_t - p_e)
        return slope
    return 0.0


@njit(cache=True)
def elastic_distention_slope(params_row, alpha):
    """Elastic ``d alpha/dP = alpha^2 / K_s (1 - 1/h^2)`` (1/Pa), Jutzi et al. (2008).

    ``h = 1 + (alpha - 1)(c_e - c_s) / (c_s (alpha_e - 1))``, ``c_s = sqrt(K_s / rho0)``,
    ``K_s = bulk_modulus``, ``c_e = porous_sound_speed``; ``alpha_e`` is the material's
    ``alpha_e`` (``alpha_0`` if ``alpha_e <= 1``). Returns 0 (no elastic compaction) when
    ``c_e <= 0``, ``c_e >= c_s``, ``K_s <= 0``, ``alpha <= 1`` or ``h <= 0``.
    """
    bulk = params_row[BULK_MODULUS]
    rho0 = params_row[RHO0]
    c_e = params_row[POROUS_SOUND_SPEED]
    if bulk <= 0.0 or rho0 <= 0.0 or c_e <= 0.0 or alpha <= 1.0:
        return 0.0
    c_s = math.sqrt(bulk / rho0)
    if c_e >= c_s:
        return 0.0
    alpha_ref = params_row[ALPHA_E]
    if alpha_ref <= 1.0:
        alpha_ref = params_row[ALPHA_0]
    if alpha_ref <= 1.0:
        return 0.0
    h = 1.0 + (alpha - 1.0) * (c_e - c_s) / (c_s * (alpha_ref - 1.0))
    if h <= 0.0:
        return 0.0
    return alpha * alpha / bulk * (1.0 - 1.0 / (h * h))


@njit(cache=True)
def elastic_limit_distention(params_row, alpha_0, n_steps=1000):
    """Distention at ``P_e`` reached along the elastic law from ``alpha_0`` at ``P = 0``.

    Classical RK4 in P with ``n_steps`` steps. Use it to choose ``alpha_e`` consistent with
    ``alpha_0`` and ``c_e`` (Jutzi et al. 2008). Note the slope's ``h`` uses the material's
    ``alpha_e`` itself, so iterate (set ``alpha_e``, recompute) if that matters; the
    change is second order in ``alpha_0 - alpha_e``.
    """
    p_e = params_row[P_E]
    if p_e <= 0.0:
        return alpha_0
    dp = p_e / n_steps
    alpha = alpha_0
    for _ in range(n_steps):
        k1 = elastic_distention_slope(params_row, alpha)
        k2 = elastic_distention_slope(params_row, alpha + 0.5 * dp * k1)
        k3 = elastic_distention_slope(params_row, alpha + 0.5 * dp * k2)
        k4 = elastic_distention_slope(params_row, alpha + dp * k3)
        alpha += dp * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0
    return max(alpha, 1.0)


@njit(cache=True)
def distention_pressure_slope(porosity_model, params_row, alpha, pressure, loading,
                              reversible=False):
    """``d alpha/dP`` (1/Pa, <= 0) for the current state.

    Crush-curve slope if ``loading`` and the state is on the crush curve (``P > P_e`` and
    ``alpha >= alpha_c(P)``, to a relative 1e-9); the elastic slope if loading below the
    curve, and, with ``reversible``, also when unloading (elastic unloading, Jutzi et al.
    2008); 0 when not loading without ``reversible``, for ``alpha <= 1`` or without a
    P-alpha model.
    """
    if alpha <= 1.0 or not (loading or reversible):
        return 0.0
    if porosity_model != POROSITY_PALPHA_QUADRATIC and porosity_model != POROSITY_PALPHA_TWO_POWER:
        return 0.0
    if loading and pressure > params_row[P_E]:
        alpha_c = crush_curve_distention(porosity_model, params_row, pressure)
        if alpha >= alpha_c * (1.0 - _ON_CURVE_TOLERANCE):
            return crush_curve_slope(porosity_model, params_row, pressure)
    slope = elastic_distention_slope(params_row, alpha)
    return slope if slope < 0.0 else 0.0


@njit(cache=True)
def distention_rate(porosity_model, params_row, alpha, rho, u, drho_dt, du_dt,
                    P_s_matrix, dPdrho_s, dPdu_s, reversible=False):
    """``d alpha/dt`` (1/s) of Jutzi et al. (2008) eqs. 8-12; ``<= 0`` unless ``reversible``.

    Parameters
    ----------
    porosity_model : int  ``POROSITY_*`` code
    params_row : float64[N_PARAMS]
    alpha : float  distention (>= 1)
    rho : float  bulk density, kg/m^3
    u : float  specific internal energy, J/kg (the EOS derivatives carry its effect)
    drho_dt, du_dt : float  rates of the bulk density (kg/m^3/s) and of u (J/kg/s)
    P_s_matrix : float  matrix pressure ``P_s(alpha rho, u)``, Pa
    dPdrho_s, dPdu_s : float  matrix EOS partial derivatives ``dP_s/drho_s`` (m^2/s^2) and
        ``dP_s/du`` (kg/m^3), at ``(alpha rho, u)``

    reversible : bool  elastic unloading (module docstring, "Evolution")

    Loading means ``alpha dP_s/drho_s drho/dt + dP_s/du du/dt > 0`` (the numerator of
    dP/dt). Under unloading or expansion the rate is 0 (irreversible, the default) or,
    with ``reversible``, follows the elastic law, so that alpha grows back (and above
    its start in tension) as the pressure falls.
    """
    if alpha <= 1.0:
        return 0.0
    numerator = alpha * dPdrho_s * drho_dt + dPdu_s * du_dt
    loading = numerator > 0.0
    if not loading and (not reversible or numerator == 0.0):
        return 0.0
    pressure = P_s_matrix / alpha
    slope = distention_pressure_slope(porosity_model, params_row, alpha, pressure, loading,
                                      reversible)
    if slope == 0.0:
        return 0.0
    denominator = alpha + slope * (pressure - rho * dPdrho_s)
    if denominator <= 0.0:  # not reached for slope <= 0 and rho dP_s/drho_s >= P
        denominator = alpha
    rate = slope * numerator / denominator
    if loading:
        return rate if rate < 0.0 else 0.0
    return rate if rate > 0.0 else 0.0


@njit(cache=True)
def distention_density_slope(dalpha_dP, alpha, rho, P_s_matrix, dPdrho_s, dPdu_s):
    """``d alpha / d rho`` (m^3/kg) along an adiabat (``du = P / rho^2 drho``).

    ``= dalpha/dP (P / rho^2 dP_s/du + alpha dP_s/drho_s) / (alpha + dalpha/dP (P - rho dP_s/drho_s))``
    with ``P = P_s / alpha`` (Jutzi et al. 2008; miluphcuda ``dalphadrho``).
    """
    if dalpha_dP == 0.0:
        return 0.0
    pressure = P_s_matrix / alpha
    denominator = alpha + dalpha_dP * (pressure - rho * dPdrho_s)
    if denominator <= 0.0:
        denominator = alpha
    return dalpha_dP * (pressure / (rho * rho) * dPdu_s + alpha * dPdrho_s) / denominator


@njit(cache=True)
def deviatoric_stress_rate_factor(dalpha_dP, alpha, rho, P_s_matrix, dPdrho_s, dPdu_s):
    """``f = 1 + (d alpha/d rho) rho / alpha``, clipped to [0, 1] (Jutzi et al. 2008 sec. 2.3).

    Multiplies the Hooke's-law deviatoric stress rate of porous material (miluphcuda
    ``f``, Spheral ``fDS``). 1 when the distention does not change.
    """
    dalpha_drho = distention_density_slope(dalpha_dP, alpha, rho, P_s_matrix, dPdrho_s, dPdu_s)
    f = 1.0 + dalpha_drho * rho / alpha
    if f < 0.0:
        return 0.0
    if f > 1.0:
        return 1.0
    return f


@njit(cache=True)
def porous_pressure(P_s_matrix, alpha):
    """Bulk pressure ``P = P_s / alpha`` (Pa), Jutzi et al. (2008) eq. 4."""
    return P_s_matrix / alpha


@njit(cache=True)
def matrix_density(rho, alpha):
    """Matrix density ``rho_s = alpha rho`` (kg/m^3)."""
    return alpha * rho


@njit(cache=True)
def porous_stress_scale(alpha):
    """``1 / alpha``: bulk stress = matrix stress / alpha (Carroll & Holt 1972)."""
    return 1.0 / alpha


@njit(cache=True)
def return_to_crush_curve(porosity_model, params_row, alpha, rho, P_s_matrix, dPdrho_s):
    """Move a state above the crush curve back onto it at fixed bulk density and energy.

    Parameters as in :func:`distention_rate`, at the *updated* state (``P_s_matrix`` and
    ``dPdrho_s`` from the EOS at ``(alpha rho, u)``). If ``P = P_s/alpha > P_e`` and
    ``alpha > alpha_c(P)``, solves ``x = alpha_c(P(x))`` with
    ``P(x) = (P_s + rho dP_s/drho_s (x - alpha)) / x`` (the matrix EOS linearised in the
    matrix density, exact for a linear EOS) by Newton's method (the residual is
    increasing in x with slope >= 1, so the root in ``[1, alpha]`` is unique; a bracket
    guards the Newton steps); otherwise returns ``alpha``.
    The result lies in ``[1, alpha]``.
    """
    if alpha <= 1.0:
        return 1.0
    if porosity_model != POROSITY_PALPHA_QUADRATIC and porosity_model != POROSITY_PALPHA_TWO_POWER:
        return alpha
    pressure = P_s_matrix / alpha
    if pressure <= params_row[P_E]:
        return alpha
    alpha_c = crush_curve_distention(porosity_model, params_row, pressure)
    if alpha <= alpha_c:
        return alpha
    # P(x) = P_s(x rho) / x with P_s linearised in the matrix density about x = alpha
    stiffness = rho * dPdrho_s          # dP_s / dx at fixed rho
    if stiffness * alpha <= P_s_matrix:  # dP/dx <= 0: not a compressible state
        return max(alpha_c, 1.0)
    # g(x) = x - alpha_c(P_lin(x)) increases (g' >= 1) from g(1) <= 0 to g(alpha) > 0; the
    # crush curve's kink at P_e can make plain Newton cycle, so keep a bracket and bisect
    # whenever a Newton step leaves it.
    lo = 1.0
    hi = alpha
    x = alpha
    for _ in range(100):
        p_x = (P_s_matrix + stiffness * (x - alpha)) / x
        dP_dx = (stiffness * alpha - P_s_matrix) / (x * x)
        residual = x - crush_curve_distention(porosity_model, params_row, p_x)
        if residual > 0.0:
            hi = x
        else:
            lo = x
        derivative = 1.0 - crush_curve_slope(porosity_model, params_row, p_x) * dP_dx
        x_new = x - residual / derivative
        if not (lo < x_new < hi):
            x_new = 0.5 * (lo + hi)
        if abs(x_new - x) <= 1.0e-14 * x or hi - lo <= 1.0e-14 * hi:
            x = x_new
            break
        x = x_new
    if x > alpha:
        x = alpha
    if x < 1.0:
        x = 1.0
    return x


@njit(cache=True)
def elastic_tension_distention(params_row, alpha_start):
    """Upper bound of alpha with reversible elastic unloading: the pores open elastically
    in tension up to a tension equal to the elastic limit, ``alpha_start - (d alpha/dP) P_e``
    (linear elastic slope at ``alpha_start``); beyond it the porous solid is as stiff as its
    matrix. ``alpha_start`` if the elastic slope is off."""
    slope = elastic_distention_slope(params_row, alpha_start)
    return alpha_start - slope * params_row[P_E]


@njit(cache=True)
def clamp_distention(alpha, alpha_max):
    """``alpha`` clipped to ``[1, alpha_max]`` (``alpha_max``: the particle's initial
    distention, so alpha never exceeds its starting value)."""
    if alpha > alpha_max:
        alpha = alpha_max
    if alpha < 1.0:
        alpha = 1.0
    return alpha


@njit(cache=True)
def distention_time_step(alpha, dalpha_dt,
                         max_relative_change=DISTENTION_MAX_RELATIVE_CHANGE_PER_STEP):
    """Time step (s) keeping ``|d alpha| / alpha <= max_relative_change``; inf if static."""
    if dalpha_dt == 0.0:
        return np.inf
    return max_relative_change * alpha / abs(dalpha_dt)
