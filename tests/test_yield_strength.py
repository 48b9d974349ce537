"""Yield strength and return step (Jutzi 2015 eqs. 3-9): limits against the closed forms.

References: analytic limits of eqs. 3-8 (Jutzi 2015 sec. 2.2; Collins et al. 2004; Jop et
al. 2006). Tolerances: 1e-12 relative for closed-form identities (round-off only).
"""
import math

import numpy as np
import pytest

from sph import materials as mat
from sph.strength import yield_strength as ys

REL = 1e-12


def make_params(**values):
    row = np.zeros(mat.N_PARAMS)
    for name, value in values.items():
        row[mat.SLOT[name]] = value
    return row


# Gypsum-like set of Jutzi (2015) sec. 2.3.2 with a cohesion and a melt energy.
ROCK = make_params(cohesion_Y0=1.0e7, internal_friction_mu_i=1.5, limiting_strength_Y_M=3.5e9,
                   damaged_friction_mu_d=0.55, melt_energy_u_melt=1.0e6,
                   mu_s=math.tan(math.radians(20.9)), mu_2=math.tan(math.radians(32.76)),
                   I_0=0.279, grain_size=1.0e-3)
PD = mat.YIELD_PRESSURE_DEPENDENT
CONST = mat.FRICTION_CONSTANT
MUI = mat.FRICTION_MU_OF_I


def intact(P, u=0.0):
    return ys.intact_yield_strength(ROCK, P, u)


def test_intact_at_zero_pressure_is_cohesion():
    assert intact(0.0) == pytest.approx(1.0e7, rel=REL)


def test_intact_tends_to_limiting_strength():
    assert intact(1.0e16) == pytest.approx(3.5e9, rel=1e-5)
    assert intact(1.0e9) < 3.5e9
    # closed form at one pressure
    P = 2.0e8
    expected = 1.0e7 + 1.5 * P / (1.0 + 1.5 * P / (3.5e9 - 1.0e7))
    assert intact(P) == pytest.approx(expected, rel=REL)


def test_intact_in_tension_linear_then_zero():
    assert intact(-1.0e6) == pytest.approx(1.0e7 - 1.5e6, rel=REL)
    assert intact(-1.0e7 / 1.5 * 1.01) == 0.0
    # C1 at P = 0: one-sided slopes both mu_i
    dp = 1.0
    assert (intact(dp) - intact(-dp)) / (2 * dp) == pytest.approx(1.5, rel=1e-6)


def test_intact_in_tension_constant_option():
    # intact_tension_constant = 1 (miluphcuda COLLINS_PLASTICITY): Y_i = Y_0 for P < 0,
    # unchanged in compression
    row = ROCK.copy()
    row[mat.INTACT_TENSION_CONSTANT] = 1.0
    for P in (-1.0e6, -1.0e8, -1.0e12):
        assert ys.intact_yield_strength(row, P, 0.0) == pytest.approx(1.0e7, rel=REL)
    for P in (0.0, 1.0e6, 2.0e8):
        assert ys.intact_yield_strength(row, P, 0.0) == pytest.approx(intact(P), rel=REL)


def test_melt_softening():
    assert intact(1e8, u=1.0e6) == 0.0            # u = u_melt
    assert intact(1e8, u=2.0e6) == 0.0            # beyond melt: floored
    assert intact(1e8, u=0.25e6) == pytest.approx(0.75 * intact(1e8), rel=REL)
    assert intact(1e8, u=-1e6) == pytest.approx(intact(1e8), rel=REL)   # no hardening
    no_melt = ROCK.copy()
    no_melt[mat.U_MELT] = 0.0
    assert ys.intact_yield_strength(no_melt, 1e8, 5e9) == pytest.approx(intact(1e8), rel=REL)


def Y(P, D, u=0.0, friction=CONST, gamma_dot=0.0, rho_s=2300.0, size=0.01, model=PD):
    return ys.yield_stress(model, friction, ROCK, P, u, D, gamma_dot, rho_s, size)


@pytest.mark.parametrize("P", [-5e6, 0.0, 1e6, 3e7, 1e9, 1e12])
def test_blend_limits(P):
    assert Y(P, 0.0) == pytest.approx(intact(P), rel=REL)                # D = 0: Y_i
    y_d = min(0.55 * max(P, 0.0), intact(P))
    assert Y(P, 1.0) == pytest.approx(y_d, rel=REL, abs=0.0)             # D = 1: min(mu_d P, Y_i)
    half = 0.5 * intact(P) + 0.5 * y_d
    assert Y(P, 0.5) == pytest.approx(min(half, intact(P)), rel=REL)      # eq. 6, (1-D) Y_i + D Y_d
    assert Y(P, 0.5) <= intact(P) * (1 + REL)


def test_damaged_friction_capped_by_intact():
    # at very high pressure mu_d P > Y_i -> Y_d = Y_i
    assert Y(1e12, 1.0) == pytest.approx(intact(1e12), rel=REL)
    # damaged material carries no strength at P <= 0
    assert Y(0.0, 1.0) == 0.0
    assert Y(-1e6, 1.0) == 0.0


def test_mu_of_I_limits():
    mu_s, mu_2, i_0 = ROCK[mat.MU_S], ROCK[mat.MU_2], ROCK[mat.I_0]
    f = ys.friction_coefficient_mu_of_I
    assert f(mu_s, mu_2, i_0, 0.0) == pytest.approx(mu_s, rel=REL)
    assert f(mu_s, mu_2, i_0, 1e-12) == pytest.approx(mu_s, rel=1e-10)
    assert f(mu_s, mu_2, i_0, 1e12) == pytest.approx(mu_2, rel=1e-10)
    assert f(mu_s, mu_2, i_0, np.inf) == pytest.approx(mu_2, rel=REL)
    assert f(mu_s, mu_2, i_0, i_0) == pytest.approx(0.5 * (mu_s + mu_2), rel=REL)


def test_inertial_number_and_mu_of_I_in_yield():
    P, rho_s, d, gd = 1.0e5, 2500.0, 1.0e-3, 50.0
    inertial = gd * d / math.sqrt(P / rho_s)
    assert ys.inertial_number(gd, d, P, rho_s) == pytest.approx(inertial, rel=REL)
    mu = ys.friction_coefficient_mu_of_I(ROCK[mat.MU_S], ROCK[mat.MU_2], ROCK[mat.I_0], inertial)
    assert Y(P, 1.0, friction=MUI, gamma_dot=gd, rho_s=rho_s) == pytest.approx(mu * P, rel=REL)
    # grain_size = 0 -> the particle size is the grain size
    row = ROCK.copy()
    row[mat.GRAIN_SIZE] = 0.0
    got = ys.friction_coefficient(MUI, row, P, gd, rho_s, d)
    assert got == pytest.approx(mu, rel=REL)
    # grain_density > 0 replaces the density passed in (the bulk density of a packing)
    row = ROCK.copy()
    row[mat.GRAIN_DENSITY] = rho_s
    assert ys.friction_coefficient(MUI, row, P, gd, 1500.0, 0.0) == pytest.approx(mu, rel=REL)
    assert ys.friction_coefficient(MUI, ROCK, P, gd, 1500.0, 0.0) < mu
    # no shear -> mu_s; constant law ignores the shear rate
    assert Y(P, 1.0, friction=MUI, gamma_dot=0.0) == pytest.approx(ROCK[mat.MU_S] * P, rel=REL)
    assert Y(P, 1.0, friction=CONST, gamma_dot=gd) == pytest.approx(0.55 * P, rel=REL)


def test_other_models():
    assert Y(1e8, 0.0, model=mat.YIELD_NONE) == 0.0
    assert Y(1e8, 0.7, model=mat.YIELD_ELASTIC) == np.inf
    assert Y(1e8, 0.0, model=mat.YIELD_VON_MISES) == pytest.approx(1.0e7, rel=REL)
    assert Y(1e8, 0.25, u=0.5e6, model=mat.YIELD_VON_MISES) == pytest.approx(
        0.75 * 0.5 * 1.0e7, rel=REL)
    assert Y(1e8, 1.0, model=mat.YIELD_VON_MISES) == 0.0


def test_shear_rate_invariant_simple_shear_and_uniaxial():
    g = 3.0
    for dim in (2, 3):
        grad = np.zeros((dim, dim))
        grad[0, 1] = g          # v_x = g y: velocity gradient dv_x/dy
        assert ys.shear_rate_invariant(grad) == pytest.approx(g, rel=REL)
    # 1D uniaxial strain rate e: deviator (2e/3, -e/3, -e/3) -> sqrt(2 * 6 e^2 / 9)
    e = 2.0
    assert ys.shear_rate_invariant(np.array([[e]])) == pytest.approx(
        math.sqrt(4.0 / 3.0) * e, rel=REL)
    # pure isotropic compression has no shear
    assert ys.shear_rate_invariant(-np.eye(3)) == pytest.approx(0.0, abs=1e-15)


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_return_step_lands_on_or_inside_surface(dim):
    rng = np.random.default_rng(dim)
    for _ in range(200):
        a = rng.normal(scale=1e8, size=(dim, dim))
        S = a + a.T
        S -= np.trace(S) / dim * np.eye(dim)
        j2 = 0.5 * np.sum(S * S)
        Yv = rng.uniform(0.0, 2.0) * math.sqrt(j2)
        S_before = S.copy()
        factor = ys.apply_yield_limit(S, Yv)
        j2_after = 0.5 * np.sum(S * S)
        assert math.sqrt(j2_after) <= Yv * (1 + 1e-12) + 1e-300
        if math.sqrt(j2) > Yv:                    # outside: exactly on the surface
            assert math.sqrt(j2_after) == pytest.approx(Yv, rel=1e-12)
            assert factor == pytest.approx(Yv / math.sqrt(j2), rel=1e-12)
        else:                                     # inside: untouched
            assert factor == 1.0
            np.testing.assert_array_equal(S, S_before)


def test_return_step_special_values():
    S = np.array([[1.0, 2.0], [2.0, -1.0]])
    assert ys.apply_yield_limit(S, np.inf) == 1.0
    assert ys.apply_yield_limit(S, 0.0) == 0.0
    assert np.all(S == 0.0)
    assert ys.apply_yield_limit(np.zeros((3, 3)), 1.0) == 1.0


def test_damaged_pressure():
    assert ys.damaged_pressure(1e6, 0.9) == 1e6
    assert ys.damaged_pressure(-1e6, 0.0) == -1e6
    assert ys.damaged_pressure(-1e6, 0.25) == pytest.approx(-0.75e6, rel=REL)
    assert ys.damaged_pressure(-1e6, 1.0) == 0.0
