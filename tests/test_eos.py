"""Tillotson and Murnaghan EOS against independent closed forms and thermodynamics.

References and tolerances:

* Tillotson pressure vs. an independent vectorised evaluation of eqs. (T1)-(T3) of
  ``sph.eos.tillotson`` (Tillotson 1962; Benz & Asphaug 1994): ``|dP| <= 1e-12 max(|P|, A)``.
* Continuity of ``P`` across ``u = E_iv``, ``u = E_cv`` (``eta < 1``) and ``eta = 1``:
  jumps over a relative step of 1e-10 below ``1e-9 A``.
* Sound speed vs. a finite difference of ``P`` along the isentrope ``du = (P / rho^2) drho``
  (first law; central differences with steps 1e-4 rho and 2e-4 rho,
  Richardson-extrapolated): relative error below ``1e-7``
  in every region (the analytic c^2 is the exact derivative of the P returned).
* Murnaghan vs. ``P = K0/n (eta^n - 1)``, ``c^2 = K0/rho0 eta^(n-1)``: 1e-13 relative;
  ``c^2`` vs. a central difference of ``P`` (step 1e-4 rho): 2e-5 relative.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit

from sph.eos import tillotson as till
from sph.eos.murnaghan import murnaghan_cold_density, murnaghan_eos, murnaghan_pressure_sound_speed
from sph.materials.library import MATERIALS, params_row
from sph.materials import MURN_K0, MURN_N, N_PARAMS, RHO0, SLOT

TILLOTSON_MATERIALS = sorted(n for n, m in MATERIALS.items() if m["eos"] == "tillotson")
# Distinct parameter shapes: A = B (basalt), A != B and E_iv close to E_cv (nylon), ice.
CLOSED_FORM_MATERIALS = ["basalt", "ice", "nylon", "granite"]


def _constants(row):
    names = ["rho0", "tillotson_A", "tillotson_B", "tillotson_E0", "tillotson_Eiv",
             "tillotson_Ecv", "tillotson_a", "tillotson_b", "tillotson_alpha", "tillotson_beta"]
    return [row[SLOT[n]] for n in names]


def reference_pressure(rho, u, row, eta_min):
    """Independent numpy evaluation of the Tillotson pressure, region by region."""
    rho0, A, B, E0, Eiv, Ecv, a, b, alpha, beta = _constants(row)
    eta = rho / rho0
    mu = eta - 1.0
    omega = u / (E0 * eta ** 2) + 1.0
    z = rho0 / rho - 1.0
    p_cold = (a + b / omega) * rho * u + A * mu + B * mu ** 2
    with np.errstate(over="ignore", under="ignore"):
        p_hot = a * rho * u + (b * rho * u / omega + A * mu * np.exp(-beta * z)) \
            * np.exp(-alpha * z ** 2)
    p_cold_cut = np.where(eta < eta_min, 0.0, p_cold)
    p_mixed = ((u - Eiv) * p_hot + (Ecv - u) * p_cold_cut) / (Ecv - Eiv)
    expanded = np.where(u <= Eiv, p_cold_cut, np.where(u >= Ecv, p_hot, p_mixed))
    return np.where(eta >= 1.0, p_cold, expanded)


def state_grid(row, n_rho=160, n_u=120):
    """(rho, u) covering every region: rho in [1e-3, 3] rho0, u in [0, 100 E_cv]."""
    rho0, Ecv, Eiv = row[SLOT["rho0"]], row[SLOT["tillotson_Ecv"]], row[SLOT["tillotson_Eiv"]]
    eta = np.concatenate([np.geomspace(1e-3, 3.0, n_rho),
                          np.linspace(0.85, 1.1, 40), [till.ETA_MIN, 1.0]])
    u = np.concatenate([[0.0], np.geomspace(1e-4 * Eiv, 100.0 * Ecv, n_u),
                        np.linspace(Eiv, Ecv, 30)])
    rho_g, u_g = np.meshgrid(eta * rho0, u, indexing="ij")
    return rho_g.ravel(), u_g.ravel()


@pytest.fixture(scope="module", params=CLOSED_FORM_MATERIALS)
def row(request):
    return params_row(request.param)


@pytest.mark.parametrize("eta_min", [till.ETA_MIN, 0.0])
def test_tillotson_pressure_matches_closed_form(row, eta_min):
    rho, u = state_grid(row)
    p, c2, region = till.tillotson_eos(rho, u, row, eta_min=eta_min, unfloored=True)
    p_ref = reference_pressure(rho, u, row, eta_min)
    scale = np.maximum(np.abs(p_ref), row[SLOT["tillotson_A"]])
    assert np.all(np.abs(p - p_ref) <= 1e-12 * scale)
    expected = {till.REGION_COMPRESSED, till.REGION_COLD_EXPANDED, till.REGION_PARTIAL_VAPOUR,
                till.REGION_HOT_EXPANDED}
    if eta_min > 0:
        expected.add(till.REGION_CAVITATED)
    assert set(np.unique(region)) == expected


def test_public_kernel_equals_vectorised_helper(row):
    rho, u = state_grid(row, n_rho=25, n_u=20)
    p_vec, c_vec = till.tillotson_eos(rho, u, row)
    for i in range(0, rho.size, 7):
        p, c = till.tillotson_pressure_sound_speed(rho[i], u[i], row)
        assert p == p_vec[i] and c == c_vec[i]
        assert till.tillotson_cold_pressure(rho[i], row) == till.tillotson_eos(rho[i], 0.0, row)[0]


def test_callable_from_compiled_code(row):
    @njit
    def kernel(rho, u, r):
        return till.tillotson_pressure_sound_speed(rho, u, r)

    rho0 = row[SLOT["rho0"]]
    assert kernel(1.2 * rho0, 1e5, row) == till.tillotson_pressure_sound_speed(1.2 * rho0, 1e5, row)


@pytest.mark.parametrize("boundary", ["Eiv", "Ecv"])
def test_pressure_continuous_in_energy(row, boundary):
    rho0, A = row[SLOT["rho0"]], row[SLOT["tillotson_A"]]
    e_b = row[SLOT["tillotson_" + boundary]]
    eta = np.concatenate([np.geomspace(1e-3, 0.999, 60), np.linspace(till.ETA_MIN, 0.999, 20)])
    below = till.tillotson_eos(eta * rho0, e_b * (1.0 - 1e-10), row)[0]
    above = till.tillotson_eos(eta * rho0, e_b * (1.0 + 1e-10), row)[0]
    assert np.all(np.abs(above - below) <= 1e-9 * A)


def test_pressure_continuous_in_density_at_reference(row):
    rho0, A, Ecv = row[SLOT["rho0"]], row[SLOT["tillotson_A"]], row[SLOT["tillotson_Ecv"]]
    u = np.concatenate([[0.0], np.geomspace(1e-3 * Ecv, 100.0 * Ecv, 80)])
    below = till.tillotson_eos(rho0 * (1.0 - 1e-12), u, row)[0]
    above = till.tillotson_eos(rho0 * (1.0 + 1e-12), u, row)[0]
    assert np.all(np.abs(above - below) <= 1e-9 * A)


def test_cold_expansion_cutoff_is_the_documented_jump(row):
    rho0, A, B = row[SLOT["rho0"]], row[SLOT["tillotson_A"]], row[SLOT["tillotson_B"]]
    mu = till.ETA_MIN - 1.0
    assert till.tillotson_cold_pressure(till.ETA_MIN * rho0, row) == pytest.approx(
        A * mu + B * mu * mu, rel=1e-12)
    assert till.tillotson_cold_pressure(till.ETA_MIN * rho0 * (1 - 1e-9), row) == 0.0
    assert till.tillotson_cold_pressure(0.3 * rho0, row) == 0.0
    # Tension is kept between eta_min and 1.
    assert till.tillotson_cold_pressure(0.95 * rho0, row) < 0.0


@pytest.mark.parametrize("name", TILLOTSON_MATERIALS)
def test_sound_speed_real_positive_finite_on_wide_grid(name):
    row = params_row(name)
    rho0, A, Ecv = row[SLOT["rho0"]], row[SLOT["tillotson_A"]], row[SLOT["tillotson_Ecv"]]
    eta = np.geomspace(1e-3, 3.0, 300)
    u = np.concatenate([[0.0], np.geomspace(1e-6 * Ecv, 100.0 * Ecv, 300)])
    rho_g, u_g = np.meshgrid(eta * rho0, u, indexing="ij")
    p, c = till.tillotson_eos(rho_g, u_g, row)
    c_min = math.sqrt(till.SOUND_SPEED_FLOOR_FRACTION * A / rho0)
    assert np.all(np.isfinite(p))
    assert np.all(np.isfinite(c)) and np.all(c >= c_min * (1 - 1e-15)) and np.all(c > 0)
    # Negative u (integration error) is evaluated as u = 0.
    assert till.tillotson_pressure_sound_speed(rho0, -1.0, row) == \
        till.tillotson_pressure_sound_speed(rho0, 0.0, row)
    # Reference state: P = 0, c = sqrt(A / rho0) (the bulk sound speed).
    p0, c0 = till.tillotson_pressure_sound_speed(rho0, 0.0, row)
    assert p0 == 0.0 and c0 == pytest.approx(math.sqrt(A / rho0), rel=1e-14)
    # Cavitated states sit on the floor.
    assert till.tillotson_pressure_sound_speed(0.5 * rho0, 0.0, row)[1] == pytest.approx(c_min)


def _isentropic_fd_c2(rho, u, row, eta_min, rel_step):
    """dP/drho along the isentrope du = (P/rho^2) drho: central differences with steps h and
    2h combined by Richardson extrapolation (error O(h^4)). Returns the estimate, the
    regions reached at the outer ends, and a mask of states whose stencil stays at u >= 0."""
    p, _, _ = till.tillotson_eos(rho, u, row, eta_min=eta_min, unfloored=True)
    slope = p / rho ** 2                     # du/drho along the isentrope (first law)
    h = rel_step * rho
    # The EOS evaluates u < 0 as 0, which would bend the path: keep the stencil at u >= 0.
    inside = u - 2.0 * np.abs(slope) * h >= 0.0

    def central(step):
        step = (rho + step) - rho           # a step exactly representable at rho
        p_plus, _, reg_plus = till.tillotson_eos(rho + step, u + slope * step, row,
                                                 eta_min=eta_min, unfloored=True)
        p_minus, _, reg_minus = till.tillotson_eos(rho - step, u - slope * step, row,
                                                   eta_min=eta_min, unfloored=True)
        return (p_plus - p_minus) / (2.0 * step), reg_plus, reg_minus

    d1, _, _ = central(h)
    d2, reg_plus, reg_minus = central(2.0 * h)
    return (4.0 * d1 - d2) / 3.0, reg_plus, reg_minus, inside


@pytest.mark.parametrize("eta_min", [till.ETA_MIN, 0.0])
def test_sound_speed_is_isentropic_derivative(row, eta_min):
    rho0, A = row[SLOT["rho0"]], row[SLOT["tillotson_A"]]
    rho, u = state_grid(row, n_rho=70, n_u=50)
    _, c2, region = till.tillotson_eos(rho, u, row, eta_min=eta_min, unfloored=True)
    fd, reg_plus, reg_minus, inside = _isentropic_fd_c2(rho, u, row, eta_min, 1e-4)
    # Away from region boundaries, from the cut-off eta_min (a jump of P_c inside the
    # partial-vaporisation region) and from the floor (where c^2 has no meaning).
    use = inside & (region == reg_plus) & (region == reg_minus) \
        & (region != till.REGION_CAVITATED) \
        & (np.abs(rho / rho0 - eta_min) > 1e-3) \
        & (c2 > 10.0 * till.SOUND_SPEED_FLOOR_FRACTION * A / rho0)
    if eta_min == 0.0:
        # The bare cold branch far below eta_min is never used (it is cut off); there its
        # isentrope slope P/rho^2 is so large that the stencil's u-steps are not small.
        use &= (rho >= 0.5 * rho0) | (region != till.REGION_COLD_EXPANDED)
    for r in (till.REGION_COMPRESSED, till.REGION_COLD_EXPANDED, till.REGION_PARTIAL_VAPOUR,
              till.REGION_HOT_EXPANDED):
        assert np.count_nonzero(use & (region == r)) > 20, f"too few points in region {r}"
    rel = np.abs(fd[use] - c2[use]) / c2[use]
    assert rel.max() < 1e-7


def test_cold_density_inverts_cold_pressure(row):
    rho0 = row[SLOT["rho0"]]
    rho = np.linspace(till.ETA_MIN, 3.0, 200) * rho0
    back = np.array([till.tillotson_cold_density(till.tillotson_cold_pressure(r, row), row)
                     for r in rho])
    assert np.allclose(back, rho, rtol=1e-12, atol=0.0)
    assert till.tillotson_cold_density(-1e30, row) == till.ETA_MIN * rho0


def test_zero_density_is_harmless(row):
    p, c = till.tillotson_pressure_sound_speed(0.0, 1e6, row)
    assert p == 0.0 and c > 0.0 and math.isfinite(c)


# --- Murnaghan ---------------------------------------------------------------------------

def _murnaghan_row(rho0, k0, n):
    row = np.zeros(N_PARAMS)
    row[RHO0], row[MURN_K0], row[MURN_N] = rho0, k0, n
    return row


@pytest.mark.parametrize("n", [1.0, 4.0, 5.5, 0.5, 0.0])
def test_murnaghan_closed_form(n):
    rho0, k0 = 2860.0, 19.3e9
    row = _murnaghan_row(rho0, k0, n)
    eta = np.geomspace(0.05, 3.0, 400)
    p, c = murnaghan_eos(eta * rho0, row)
    if n == 0.0:
        p_ref, c2_ref = k0 * np.log(eta), k0 / (eta * rho0)
    else:
        p_ref, c2_ref = k0 / n * (eta ** n - 1.0), k0 / rho0 * eta ** (n - 1.0)
    assert np.allclose(p, p_ref, rtol=1e-13, atol=1e-13 * k0)
    assert np.allclose(c ** 2, c2_ref, rtol=1e-13, atol=0.0)
    # c^2 = dP/drho (the EOS is cold: no u dependence).
    h = 1e-4 * eta * rho0
    fd = (murnaghan_eos(eta * rho0 + h, row)[0] - murnaghan_eos(eta * rho0 - h, row)[0]) / (2 * h)
    assert np.allclose(fd, c ** 2, rtol=2e-5)
    assert murnaghan_pressure_sound_speed(1.3 * rho0, 1e9, row) == \
        murnaghan_pressure_sound_speed(1.3 * rho0, 0.0, row)
    # Inverse, where 1 + n P / K0 = eta^n is not lost to cancellation.
    ok = eta >= 0.3
    back = np.array([murnaghan_cold_density(pi, row) for pi in p[ok]])
    assert np.allclose(back, eta[ok] * rho0, rtol=1e-12)


def test_murnaghan_linear_is_constant_sound_speed_elastic():
    """n = 1 (rubber rings): P = c0^2 (rho - rho0), c = c0 everywhere, tension kept."""
    row = params_row("rubber")
    rho0, k0 = row[RHO0], row[MURN_K0]
    rho = np.linspace(0.5, 1.5, 101) * rho0
    p, c = murnaghan_eos(rho, row)
    c0 = math.sqrt(k0 / rho0)
    assert np.allclose(c, c0, rtol=1e-15)
    assert np.allclose(p, c0 ** 2 * (rho - rho0), rtol=1e-12, atol=1e-9 * k0)
    assert p[0] < 0.0 < p[-1]
    assert murnaghan_pressure_sound_speed(0.0, 0.0, row) == (-k0, 0.0)
