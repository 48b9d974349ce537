"""P-alpha porosity (Jutzi et al. 2008, 2009): crush curves and quasi-static compaction.

References and tolerances:
* quasi-static compression of one particle with a linear matrix EOS written here,
  alpha integrated with distention_rate (explicit Euler, steps limited to 1e-3 relative
  change of alpha and 1e-3 (P_s - P_e) in pressure), follows the crush curve within 1 %;
* continuity of the curves at P_e, P_t, P_s: 1e-9 (analytic, round-off);
* derivatives against centred differences: 1e-6 relative;
* elastic law: porous sound speed c_e at alpha_e (Jutzi et al. 2008 construction): 1e-6.
"""
import math

import numpy as np
import pytest

from sph import materials as mat
from sph.porosity import p_alpha as por

QUAD = mat.POROSITY_PALPHA_QUADRATIC
TWO = mat.POROSITY_PALPHA_TWO_POWER
RHO_S0 = 2300.0      # kg/m^3, matrix (gypsum-like)
K_S = 4.0e10         # Pa, matrix bulk modulus


def make_params(**values):
    row = np.zeros(mat.N_PARAMS)
    for name, value in values.items():
        row[mat.SLOT[name]] = value
    return row


# Gypsum crush curve of Jutzi (2015) sec. 2.3.2: P_e = 1e7 Pa, P_s = 4e8 Pa.
GYPSUM = make_params(rho0=RHO_S0, bulk_modulus=K_S, alpha_0=2.0, alpha_e=2.0,
                     P_e=1.0e7, P_s=4.0e8)
# Pumice two-power curve (Jutzi et al. 2009 via the miluphcuda docs, docs/references.md)
# with alpha_0 = alpha_e so the state starts on the curve.
PUMICE = make_params(rho0=RHO_S0, bulk_modulus=K_S, alpha_0=4.64, alpha_e=4.64, alpha_t=1.90,
                     P_e=1.0e6, P_t=6.8e7, P_s=2.13e8, crush_n1=12.0, crush_n2=3.0)


def linear_matrix_eos(rho_s):
    """P_s = K (rho_s / rho_s0 - 1); returns (P_s, dP_s/drho_s, dP_s/du)."""
    return K_S * (rho_s / RHO_S0 - 1.0), K_S / RHO_S0, 0.0


def compress(model, params, alpha_0, rho_rate=1.0, max_steps=200_000):
    """Raise the bulk density of one particle slowly until it is fully compacted."""
    alpha = alpha_0
    rho = RHO_S0 / alpha_0
    states = []
    p_span = params[mat.P_S] - params[mat.P_E]
    for _ in range(max_steps):
        P_s, dPdrho_s, dPdu_s = linear_matrix_eos(alpha * rho)
        P = por.porous_pressure(P_s, alpha)
        states.append((P, alpha))
        if P > 1.05 * params[mat.P_S]:
            break
        dalpha_dt = por.distention_rate(model, params, alpha, rho, 0.0, rho_rate, 0.0,
                                        P_s, dPdrho_s, dPdu_s)
        slope = por.distention_pressure_slope(model, params, alpha, P, True)
        dP_dt = alpha * dPdrho_s * rho_rate / (alpha + slope * (P - rho * dPdrho_s))
        dt = min(por.distention_time_step(alpha, dalpha_dt, 1e-3), 1e-3 * p_span / dP_dt)
        alpha += dt * dalpha_dt
        rho += dt * rho_rate
        P_s, dPdrho_s, _ = linear_matrix_eos(alpha * rho)
        alpha = por.return_to_crush_curve(model, params, alpha, rho, P_s, dPdrho_s)
        alpha = por.clamp_distention(alpha, alpha_0)
    return np.array(states)


@pytest.mark.parametrize("model,params", [(QUAD, GYPSUM), (TWO, PUMICE)])
def test_quasi_static_compression_follows_crush_curve(model, params):
    alpha_0 = params[mat.ALPHA_0]
    states = compress(model, params, alpha_0)
    P, alpha = states[:, 0], states[:, 1]
    assert P[-1] > params[mat.P_S]                      # reached full compaction
    assert np.all(alpha >= 1.0) and np.all(alpha <= alpha_0)
    assert np.all(np.diff(alpha) <= 0.0)                # only compaction
    on_curve = (P > params[mat.P_E]) & (P < params[mat.P_S])
    assert on_curve.sum() > 100
    curve = np.array([por.crush_curve_distention(model, params, p) for p in P[on_curve]])
    np.testing.assert_allclose(alpha[on_curve], curve, rtol=0.01)
    assert alpha[-1] == 1.0
    # below P_e (no elastic slope configured) the distention does not change
    np.testing.assert_array_equal(alpha[P <= params[mat.P_E]], alpha_0)


def test_elastic_regime_reaches_alpha_e_then_follows_curve():
    params = GYPSUM.copy()
    c_s = math.sqrt(K_S / RHO_S0)
    params[mat.POROUS_SOUND_SPEED] = 0.5 * c_s
    alpha_0 = 2.0
    # alpha_e consistent with alpha_0 (Jutzi et al. 2008): iterate h's reference value
    for _ in range(5):
        params[mat.ALPHA_E] = por.elastic_limit_distention(params, alpha_0)
    alpha_e = params[mat.ALPHA_E]
    assert 1.0 < alpha_e < alpha_0
    states = compress(QUAD, params, alpha_0)
    P, alpha = states[:, 0], states[:, 1]
    elastic = P <= params[mat.P_E]
    assert alpha[elastic].min() == pytest.approx(alpha_e, rel=1e-3)
    on_curve = (P > params[mat.P_E]) & (P < params[mat.P_S])
    curve = np.array([por.crush_curve_distention(QUAD, params, p) for p in P[on_curve]])
    np.testing.assert_allclose(alpha[on_curve], curve, rtol=0.01)


def test_elastic_slope_gives_porous_sound_speed():
    # c^2 = dP/drho = alpha dP_s/drho_s / (alpha + dalpha/dP (P - rho dP_s/drho_s)) at P -> 0
    params = GYPSUM.copy()
    c_s = math.sqrt(K_S / RHO_S0)
    c_e = 0.4 * c_s
    params[mat.POROUS_SOUND_SPEED] = c_e
    for alpha, expected in ((params[mat.ALPHA_E], c_e), (1.0 + 1e-9, c_s)):
        rho = RHO_S0 / alpha
        slope = por.elastic_distention_slope(params, alpha)
        c2 = alpha * (K_S / RHO_S0) / (alpha + slope * (0.0 - rho * K_S / RHO_S0))
        assert math.sqrt(c2) == pytest.approx(expected, rel=1e-6)
    no_elastic = GYPSUM.copy()        # porous_sound_speed = 0: elastic law off
    assert por.elastic_distention_slope(no_elastic, 1.5) == 0.0


@pytest.mark.parametrize("model,params", [(QUAD, GYPSUM), (TWO, PUMICE)])
def test_crush_curve_continuity_and_derivative(model, params):
    f = lambda p: por.crush_curve_distention(model, params, p)      # noqa: E731
    g = lambda p: por.crush_curve_slope(model, params, p)           # noqa: E731
    p_e, p_s = params[mat.P_E], params[mat.P_S]
    eps = 1e-9 * p_s
    assert f(p_e) == params[mat.ALPHA_E]
    assert f(p_e + eps) == pytest.approx(params[mat.ALPHA_E], rel=1e-6)
    assert f(p_s) == 1.0 and f(p_s - eps) == pytest.approx(1.0, abs=1e-9)
    assert f(0.5 * p_e) == params[mat.ALPHA_E] and f(2 * p_s) == 1.0
    # slope continuous at P_s (-> 0) and, for the two-power curve, at P_t
    assert abs(g(p_s - eps)) < 1e-12
    if model == TWO:
        p_t = params[mat.P_T]
        assert f(p_t - eps) == pytest.approx(f(p_t + eps), abs=4 * eps * abs(g(p_t)) + 1e-12)
        assert g(p_t - eps) == pytest.approx(g(p_t + eps), rel=1e-6)
    # analytic slope against centred differences inside (P_e, P_s)
    for p in np.linspace(p_e, p_s, 41)[1:-1]:
        h = 1e-6 * (p_s - p_e)
        fd = (f(p + h) - f(p - h)) / (2 * h)
        assert g(p) == pytest.approx(fd, rel=1e-6, abs=1e-20)
        assert g(p) <= 0.0
    # monotone non-increasing curve
    values = [f(p) for p in np.linspace(0, 1.2 * p_s, 500)]
    assert np.all(np.diff(values) <= 0.0)


def test_quadratic_closed_form():
    p = 1.0e8
    expected = 1.0 + (2.0 - 1.0) * ((4e8 - p) / (4e8 - 1e7)) ** 2
    assert por.crush_curve_distention(QUAD, GYPSUM, p) == pytest.approx(expected, rel=1e-14)


@pytest.mark.parametrize("model,params", [(QUAD, GYPSUM), (TWO, PUMICE)])
def test_no_change_under_expansion(model, params):
    alpha = 1.5
    rho = RHO_S0 * 1.005 / alpha           # on the curve's pressure range
    P_s, dPdrho_s, dPdu_s = linear_matrix_eos(alpha * rho)
    for drho_dt in (-1.0, 0.0):
        assert por.distention_rate(model, params, alpha, rho, 0.0, drho_dt, 0.0,
                                   P_s, dPdrho_s, dPdu_s) == 0.0
    # heating at constant density with dP_s/du > 0 is loading; cooling is not
    assert por.distention_rate(model, params, alpha, rho, 0.0, 0.0, -1.0, P_s, dPdrho_s,
                               1.0) == 0.0
    assert por.distention_rate(model, params, alpha, rho, 0.0, 1.0, 0.0, P_s, dPdrho_s,
                               dPdu_s) <= 0.0
    # no porosity model or alpha = 1: nothing to compact
    assert por.distention_rate(mat.POROSITY_NONE, params, alpha, rho, 0.0, 1.0, 0.0, P_s,
                               dPdrho_s, dPdu_s) == 0.0
    assert por.distention_rate(model, params, 1.0, rho, 0.0, 1.0, 0.0, P_s, dPdrho_s,
                               dPdu_s) == 0.0


def test_clamp_bound_and_time_step():
    assert por.clamp_distention(0.9, 2.0) == 1.0
    assert por.clamp_distention(2.5, 2.0) == 2.0
    assert por.clamp_distention(1.7, 2.0) == 1.7
    assert por.distention_time_step(2.0, 0.0) == np.inf
    assert por.distention_time_step(2.0, -4.0) == pytest.approx(1e-2 * 2.0 / 4.0)


def test_deviatoric_stress_rate_factor():
    alpha = 1.5
    rho = RHO_S0 * 1.005 / alpha
    P_s, dPdrho_s, dPdu_s = linear_matrix_eos(alpha * rho)
    assert por.deviatoric_stress_rate_factor(0.0, alpha, rho, P_s, dPdrho_s, dPdu_s) == 1.0
    slope = por.distention_pressure_slope(QUAD, GYPSUM, alpha, P_s / alpha, True)
    f = por.deviatoric_stress_rate_factor(slope, alpha, rho, P_s, dPdrho_s, dPdu_s)
    dalpha_drho = por.distention_density_slope(slope, alpha, rho, P_s, dPdrho_s, dPdu_s)
    assert dalpha_drho < 0.0
    assert f == pytest.approx(min(1.0, max(0.0, 1.0 + dalpha_drho * rho / alpha)), rel=1e-14)
    assert 0.0 <= f <= 1.0
    assert por.porous_stress_scale(2.0) == 0.5
    assert por.matrix_density(1000.0, 2.0) == 2000.0


@pytest.mark.parametrize("model,params", [(QUAD, GYPSUM), (TWO, PUMICE)])
def test_return_to_crush_curve_after_overshoot(model, params):
    # a state that a shock left far above the curve (P beyond P_s, alpha = alpha_0)
    alpha = params[mat.ALPHA_0]
    for overshoot in (0.5, 1.05, 3.0):
        rho = RHO_S0 * (1.0 + overshoot * params[mat.P_S] * alpha / K_S) / alpha
        P_s, dPdrho_s, _ = linear_matrix_eos(alpha * rho)
        x = por.return_to_crush_curve(model, params, alpha, rho, P_s, dPdrho_s)
        P_x = por.porous_pressure(linear_matrix_eos(x * rho)[0], x)
        curve = por.crush_curve_distention(model, params, P_x)
        assert 1.0 <= x < alpha
        # exact for a linear matrix EOS: the state lands on the curve
        assert x == pytest.approx(curve, rel=1e-10)
        assert P_x > params[mat.P_E]
    # states on or below the curve, or below P_e, are untouched
    rho = RHO_S0 / alpha * (1.0 + 0.5 * params[mat.P_E] * alpha / K_S)
    P_s, dPdrho_s, _ = linear_matrix_eos(alpha * rho)
    assert por.return_to_crush_curve(model, params, alpha, rho, P_s, dPdrho_s) == alpha
    assert por.return_to_crush_curve(model, params, 1.0, rho, P_s, dPdrho_s) == 1.0


def _elastic_cycle(params, reversible, rho_path, substeps=400):
    """Quasi-static path of one particle through the bulk densities ``rho_path`` (linear
    matrix EOS, explicit midpoint steps); returns the (rho, P, alpha) states."""
    alpha = params[mat.ALPHA_0]
    alpha_max = alpha
    if reversible:
        alpha_max = por.elastic_tension_distention(params, alpha)
    states = []
    for rho_a, rho_b in zip(rho_path[:-1], rho_path[1:]):
        d_rho = (rho_b - rho_a) / substeps
        rho = rho_a
        for _ in range(substeps):
            def rate(a, r):
                P_s, dPdrho_s, dPdu_s = linear_matrix_eos(a * r)
                return por.distention_rate(QUAD, params, a, r, 0.0, np.sign(d_rho), 0.0,
                                           P_s, dPdrho_s, dPdu_s, reversible)
            k1 = rate(alpha, rho)
            half = alpha + 0.5 * abs(d_rho) * k1
            alpha += abs(d_rho) * rate(half, rho + 0.5 * d_rho)
            rho += d_rho
            alpha = por.clamp_distention(alpha, alpha_max)
            P = por.porous_pressure(linear_matrix_eos(alpha * rho)[0], alpha)
            states.append((rho, P, alpha))
    return np.array(states)


def test_reversible_elastic_unloading_is_symmetric_and_returns():
    """Jutzi et al. (2008) elastic regime, reversible: a load-unload-tension-unload cycle
    below P_e returns alpha to alpha_0 (to 1e-6: midpoint steps on a smooth law), and the
    porous sound speed sqrt(dP/drho) is c_e in compression and in small tension alike (1 %:
    the slope varies by ~0.1 % over the cycle). Irreversible unloading instead leaves the
    elastic compaction in place and is as stiff as the matrix (c_s) in tension."""
    c_s = math.sqrt(K_S / RHO_S0)
    params = GYPSUM.copy()
    params[mat.POROUS_SOUND_SPEED] = 0.4 * c_s
    c_e = params[mat.POROUS_SOUND_SPEED]
    alpha_0 = params[mat.ALPHA_0]
    rho_0 = RHO_S0 / alpha_0
    # strain amplitudes that stay below P_e in compression and below P_e in tension
    strain = 0.5 * params[mat.P_E] / (rho_0 * c_e ** 2)
    path = rho_0 * np.array([1.0, 1.0 + strain, 1.0, 1.0 - strain, 1.0])
    rev = _elastic_cycle(params, True, path)
    irr = _elastic_cycle(params, False, path)
    assert rev[-1, 2] == pytest.approx(alpha_0, rel=1e-6)
    assert irr[-1, 2] < alpha_0 * (1.0 - 1e-4)             # compaction kept
    assert np.all(rev[:, 1] < params[mat.P_E])
    assert np.all(rev[:, 2] <= por.elastic_tension_distention(params, alpha_0))

    def speed(states, lo, hi):
        sel = (states[:, 0] > lo) & (states[:, 0] < hi)
        slope = np.polyfit(states[sel, 0], states[sel, 1], 1)[0]
        return math.sqrt(slope)

    n = 400   # states per leg
    compression = rev[:n]
    tension = rev[2 * n:3 * n]
    assert speed(compression, rho_0, rho_0 * (1 + strain)) == pytest.approx(c_e, rel=1e-2)
    assert speed(tension, rho_0 * (1 - strain), rho_0) == pytest.approx(c_e, rel=1e-2)
    # irreversible tension: alpha frozen, dP/drho = dP_s/drho_s = c_s^2
    assert speed(irr[2 * n:3 * n], rho_0 * (1 - strain), rho_0) == pytest.approx(c_s, rel=1e-2)


def test_reversible_rate_signs_and_tension_bound():
    c_s = math.sqrt(K_S / RHO_S0)
    params = GYPSUM.copy()
    params[mat.POROUS_SOUND_SPEED] = 0.4 * c_s
    alpha = params[mat.ALPHA_0]
    rho = RHO_S0 / alpha
    P_s, dPdrho_s, dPdu_s = linear_matrix_eos(alpha * rho)
    load = por.distention_rate(QUAD, params, alpha, rho, 0.0, 1.0, 0.0, P_s, dPdrho_s,
                               dPdu_s, True)
    unload = por.distention_rate(QUAD, params, alpha, rho, 0.0, -1.0, 0.0, P_s, dPdrho_s,
                                 dPdu_s, True)
    assert load < 0.0 < unload
    assert unload == pytest.approx(-load, rel=1e-12)       # same elastic slope both ways
    assert por.distention_rate(QUAD, params, alpha, rho, 0.0, 0.0, 0.0, P_s, dPdrho_s,
                               dPdu_s, True) == 0.0
    # the tension bound: linear elastic opening up to a tension of P_e
    bound = por.elastic_tension_distention(params, alpha)
    slope = por.elastic_distention_slope(params, alpha)
    assert bound == pytest.approx(alpha - slope * params[mat.P_E], rel=1e-14)
    assert bound > alpha
    assert por.elastic_tension_distention(GYPSUM, alpha) == alpha   # elastic law off
