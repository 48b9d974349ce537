"""Scaling laws against hand-computed values (arithmetic in the comments).

References: Jutzi (2015) eq. 1; Leinhardt & Stewart (2012, LS2012) eqs. 1, 5, 11-12, 22-23,
28, 44; Benz & Asphaug (1999) Table III (see docs/references.md, "Scaling laws").
"""
import math

import numpy as np
import pytest

from reaccumulation import scaling_laws as sl


def test_constants_are_the_published_ones():
    assert sl.C_STAR == 1.9 and sl.MU_BAR == 0.36 and sl.RHO_1 == 1000.0
    assert sl.G == pytest.approx(6.6743e-11, rel=1e-12)


def test_specific_energies():
    # m_p = 1 kg, M_t = 3 kg, v = 4 m/s:
    # Q = 0.5 * 1 * 16 / 3 = 2.6666...; mu = 1*3/4 = 0.75; Q_R = 0.5 * 0.75 * 16 / 4 = 1.5
    assert sl.specific_impact_energy(1.0, 3.0, 4.0) == pytest.approx(8.0 / 3.0, rel=1e-15)
    assert sl.reduced_mass(1.0, 3.0) == pytest.approx(0.75, rel=1e-15)
    assert sl.reduced_specific_impact_energy(1.0, 3.0, 4.0) == pytest.approx(1.5, rel=1e-15)
    # Q_R = Q * (M_t / M_tot)^2 = 2.6666 * 9/16 = 1.5
    assert sl.reduced_specific_impact_energy(1.0, 3.0, 4.0) == pytest.approx(
        sl.specific_impact_energy(1.0, 3.0, 4.0) * 9.0 / 16.0, rel=1e-15)


def test_combined_radius():
    # M_tot = 4/3 pi * 1000 kg/m^3 * (1000 m)^3 = 4.18879e12 kg  ->  R_C1 = 1000 m exactly
    M_tot = 4.0 / 3.0 * math.pi * 1000.0 * 1000.0 ** 3
    assert sl.combined_radius(M_tot) == pytest.approx(1000.0, rel=1e-13)
    # A 1300 kg/m^3 body of radius R has R_C1 = R * 1.3^(1/3) = 1.0913929 R (no projectile)
    assert sl.combined_radius(sl.sphere_mass(1.0e4, 1300.0)) == pytest.approx(1.0913929e4, rel=1e-7)


def test_ls2012_gamma_one():
    # Q*_RD,gamma=1 = c* (4 pi/5) rho_1 G R_C1^2 at R_C1 = 100 km:
    # 4 pi / 5 = 2.5132741; * 1.9 = 4.7752208; * 1000 * 6.6743e-11 = 3.1871256e-7;
    # * (1e5)^2 = 3187.1256 J/kg.  gamma = 1: ((1+1)^2 / (4*1))^x = 1, same value.
    assert sl.qstar_rd_gamma1(1.0e5) == pytest.approx(3187.1256, rel=1e-7)
    assert sl.qstar_rd_ls2012(1.0e5, 1.0) == pytest.approx(3187.1256, rel=1e-7)


def test_ls2012_gamma_001_and_the_bracket_bug():
    # gamma = 0.01: (1.01)^2 / (4 * 0.01) = 1.0201 / 0.04 = 25.5025;
    # exponent 2 / (3 * 0.36) - 1 = 2/1.08 - 1 = 0.8518519;
    # 25.5025^0.8518519 = exp(0.8518519 * 3.2387765) = exp(2.7589582) = 15.783384;
    # Q*_RD = 3187.1256 * 15.783384 = 50303.63 J/kg
    assert sl.qstar_rd_ls2012(1.0e5, 0.01) == pytest.approx(50303.63, rel=1e-6)
    # the unbracketed (1+gamma)^2/4*gamma = 0.00255 would give a factor < 1 instead
    assert sl.qstar_rd_ls2012(1.0e5, 0.01) > sl.qstar_rd_gamma1(1.0e5)


def test_oblique_correction_45_degrees():
    # R = 1 m, r = 0.5 m, theta = 45 deg: l = 1.5 * (1 - sin 45) = 1.5 * 0.29289322 = 0.43933983
    # l^2 = 0.19301948, l^3 = 0.08480115;
    # alpha = (3 * 0.5 * 0.19301948 - 0.08480115) / (4 * 0.125) = (0.28952922 - 0.08480115)/0.5
    #       = 0.40945616
    alpha = sl.interacting_mass_fraction(1.0, 0.5, 45.0)
    assert alpha == pytest.approx(0.40945616, rel=1e-7)
    # same density: m_p / M_t = 0.125. With M_t = 1: mu = 0.125/1.125 = 0.11111111;
    # mu_alpha = alpha m_p / (alpha m_p + 1) = 0.05118202 / 1.05118202 = 0.04868997;
    # mu/mu_alpha = 2.2820124; exponent 2 - 3*0.36/2 = 1.46;
    # 2.2820124^1.46 = exp(1.46 * 0.82505767) = exp(1.2045842) = 3.3353719
    assert sl.oblique_qstar_correction(0.125, 1.0, alpha) == pytest.approx(3.3353719, rel=1e-7)
    head_on = sl.qstar_rd_ls2012(sl.combined_radius(1.125 * sl.sphere_mass(1.0, 1000.0)), 0.125)
    assert sl.qstar_rd_ls2012_oblique(1.0, 0.5, 1000.0, 1000.0, 45.0) == pytest.approx(
        3.3353719 * head_on, rel=1e-7)


def test_oblique_small_projectile_interacts_fully():
    # r << R at 45 deg: l = 0.293 (R + r) >> 2 r, so alpha = 1 and no correction
    assert sl.interacting_mass_fraction(1.0e5, 1.0e3, 45.0) == 1.0
    assert sl.oblique_qstar_correction(1.0, 10.0, 1.0) == pytest.approx(1.0, rel=1e-15)
    # head-on: l = R + r >= 2 r always
    assert sl.interacting_mass_fraction(1.0, 1.0, 0.0) == 1.0


def test_universal_law_both_branches_and_inverse():
    # Q_R = Q*: 1 - 0.5 = 0.5; Q_R = 1.8 Q*: 1 - 0.9 = 0.1 = 0.1 * 1^-1.5 (continuous);
    # Q_R = 7.2 Q*: 0.1 * 4^-1.5 = 0.1/8 = 0.0125
    f = sl.largest_remnant_fraction(np.array([1.0, 1.8, 7.2]), 1.0)
    np.testing.assert_allclose(f, [0.5, 0.1, 0.0125], rtol=1e-14)
    q = np.geomspace(0.01, 50.0, 40)
    np.testing.assert_allclose(sl.energy_for_remnant_fraction(sl.largest_remnant_fraction(q, 3.0), 3.0),
                               q, rtol=1e-12)


@pytest.mark.parametrize("Q_R", [1.0, 3.0e2, 5.0e4, 1.0e6])
def test_projectile_radius_round_trip(Q_R):
    R_t, rho_t, rho_p, v = 1.0e4, 1300.0, 2700.0, 3.0e3
    r_p = sl.projectile_radius(Q_R, R_t, rho_t, rho_p, v)
    Q_back = sl.reduced_specific_impact_energy(sl.sphere_mass(r_p, rho_p), sl.sphere_mass(R_t, rho_t), v)
    assert Q_back == pytest.approx(Q_R, rel=1e-12)
    assert r_p < R_t * (rho_t / rho_p) ** (1.0 / 3.0)  # the smaller root: m_p < M_t


def test_projectile_radius_closed_form_value():
    # v = 3 km/s, Q_R = 1000 J/kg: k = 2 Q_R / v^2 = 2.2222e-4;
    # gamma = 2k / ((1 - 2k) + sqrt(1 - 4k)) = 4.4444e-4 / (0.99955556 + 0.99955546) = 2.2232104e-4
    # equal densities: r_p / R_t = gamma^(1/3) = 0.06057...
    gamma = sl.mass_ratio_for_energy(1000.0, 3000.0)
    assert gamma == pytest.approx(2.2232104e-4, rel=1e-7)
    assert sl.projectile_radius(1000.0, 1.0, 1.0, 1.0, 3000.0) == pytest.approx(gamma ** (1 / 3), rel=1e-13)


def test_projectile_radius_rejects_unreachable_energy():
    # Q_R can be at most v^2/8 (equal masses): 9e6/8 = 1.125e6 J/kg at 3 km/s
    with pytest.raises(ValueError, match="v\\^2/8"):
        sl.projectile_radius(1.2e6, 1.0e4, 1300.0, 1300.0, 3000.0)


def test_benz_asphaug_basalt_1km():
    # basalt 3 km/s (Q_0 = 3.5e7 erg/g, a = -0.38, B = 0.3, b = 1.36, rho = 2.7 g/cm^3), R = 1 km
    # = 1e5 cm:  3.5e7 * (1e5)^-0.38 = 3.5e7 * 10^-1.9 = 3.5e7 * 0.012589254 = 440623.9 erg/g
    #            0.3 * 2.7 * (1e5)^1.36 = 0.81 * 10^6.8 = 0.81 * 6309573.4 = 5110754.5 erg/g
    #            sum 5551378.4 erg/g = 555.13784 J/kg
    assert sl.qstar_d_benz_asphaug_table(1000.0, "basalt_3kms") == pytest.approx(555.13784, rel=1e-7)
    assert sl.qstar_d_benz_asphaug(1000.0, 3.5e7, -0.38, 0.3, 1.36, 2700.0) == pytest.approx(
        555.13784, rel=1e-7)


def test_ls2012_self_consistent_guess_is_a_fixed_point():
    R_t, rho, v = 1.0e4, 1300.0, 3.0e3
    q = sl.ls2012_qstar_for_target(R_t, rho, rho, v, 45.0)
    r_p = sl.projectile_radius(q, R_t, rho, rho, v)
    assert sl.qstar_rd_ls2012_oblique(R_t, r_p, rho, rho, 45.0) == pytest.approx(q, rel=1e-10)
    # gravity regime: bigger bodies are harder to disrupt
    assert sl.ls2012_qstar_for_target(1.0e5, rho, rho, v) > q > sl.ls2012_qstar_for_target(1.0e3, rho, rho, v)


def test_ls2012_guess_never_asks_for_more_than_equal_masses_can_give():
    # The bisection's upper end is Q_R = v^2/8 (equal masses). exp(log(v^2/8)) rounds one
    # ulp above v^2/8 for many speeds (185 of 400 between 1e2 and 1e10 m/s, 1.0e9 among
    # them), which the inverse problem rightly rejects; the solver must stay at or below
    # the bound for every speed.
    for v in np.geomspace(1.0e2, 1.0e10, 97):
        q = sl.ls2012_qstar_for_target(1.0e4, 1300.0, 1300.0, float(v))
        assert math.isnan(q) or 0.0 < q <= v * v / 8.0
