"""Q*_RD analysis on synthetic outcome tables with a known answer.

Truth: remnant fractions generated with the Leinhardt & Stewart (2012) universal law
(reaccumulation.scaling_laws.largest_remnant_fraction) from a chosen Q*_RD, plus Gaussian
noise of 0.02 in M_lr/M_tot where stated; Q*_RD(R) generated from the Benz & Asphaug (1999)
basalt 3 km/s law.
"""
import math

import numpy as np
import pytest

from reaccumulation import qstar
from reaccumulation import scaling_laws as sl


def series(q_true, lo_dex=-0.6, hi_dex=0.6, n=5, noise=0.0, seed=0):
    Q = q_true * np.logspace(lo_dex, hi_dex, n)
    f = sl.largest_remnant_fraction(Q, q_true)
    if noise:
        f = f + np.random.default_rng(seed).normal(0.0, noise, n)
    return Q, f


def test_interpolation_noise_free_is_within_half_bracket():
    q_true = 1234.0
    Q, f = series(q_true)                       # spacing 0.3 dex
    est = qstar.estimate_qstar(Q, f)
    assert est.bracketed and est.flag == qstar.OK
    assert est.sigma_dex == pytest.approx(0.15)  # half of the 0.3 dex bracket
    # interpolating the (linear-in-Q) law in log Q is accurate to a few % inside 0.3 dex
    assert abs(math.log10(est.Q_RD_star / q_true)) < 0.02
    assert est.bracket[0] < q_true < est.bracket[1]


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("method,tol_dex", [("interpolate", 0.06), ("ls2012", 0.03), ("logistic", 0.08)])
def test_methods_recover_qstar_with_noise(method, tol_dex, seed):
    # noise 0.02 in f maps to ~0.02 / (0.5 ln10) ~ 0.017 dex in Q* through the linear branch
    q_true = 5.0e4
    Q, f = series(q_true, -0.9, 0.5, n=8, noise=0.02, seed=seed)
    est = qstar.estimate_qstar(Q, f, method=method)
    assert est.bracketed and est.method == method
    err = abs(math.log10(est.Q_RD_star / q_true))
    assert err < tol_dex
    assert est.sigma_dex is not None and est.sigma_dex > 0


def test_no_bracket_all_intact_gives_lower_limit():
    Q, f = series(1.0e3, -1.5, -0.5, n=3)      # every run leaves > half the mass
    est = qstar.estimate_qstar(Q, f)
    assert not est.bracketed and est.Q_RD_star is None
    assert est.flag == qstar.ALL_INTACT and est.limit == "lower"
    assert est.limit_value == pytest.approx(Q.max())
    # the LS2012 extrapolation still points the right way
    assert est.extrapolated == pytest.approx(1.0e3, rel=1e-6)
    prop = qstar.next_energies(Q, f, n_new=2)
    assert prop["reason"] == "extend_up" and min(prop["Q_R"]) > Q.max()


def test_no_bracket_all_disrupted_gives_upper_limit():
    Q, f = series(1.0e3, 0.5, 1.0, n=2)
    est = qstar.estimate_qstar(Q, f, method="logistic")
    assert not est.bracketed and est.flag == qstar.ALL_DISRUPTED and est.limit == "upper"
    prop = qstar.next_energies(Q, f)
    assert prop["reason"] == "extend_down" and prop["Q_R"][0] < Q.min()


def test_empty_and_single_point_tables_do_not_crash():
    assert qstar.estimate_qstar([], []).flag == qstar.NO_DATA
    est = qstar.estimate_qstar([100.0], [0.7], method="ls2012")
    assert not est.bracketed
    assert qstar.next_energies([100.0], [0.7])["Q_R"] == [pytest.approx(100.0 * 10 ** 0.5)]


def test_non_monotonic_series_is_flagged_and_spans_all_crossings():
    Q = np.array([1.0, 2.0, 3.0, 4.0, 8.0]) * 100.0
    f = np.array([0.8, 0.45, 0.55, 0.4, 0.2])
    est = qstar.estimate_qstar(Q, f)
    assert est.bracketed and est.flag == qstar.NON_MONOTONIC
    assert est.bracket == [pytest.approx(100.0), pytest.approx(400.0)]
    assert est.sigma_dex == pytest.approx(0.5 * math.log10(4.0))


def test_next_energies_bisects_in_log():
    Q = np.array([100.0, 1000.0, 10000.0])
    f = np.array([0.9, 0.6, 0.3])
    assert qstar.next_energies(Q, f)["Q_R"] == [pytest.approx(10 ** 3.5)]
    two = qstar.next_energies(Q, f, n_new=2)["Q_R"]
    np.testing.assert_allclose(np.log10(two), [3.0 + 1 / 3, 3.0 + 2 / 3])
    # capped at Q_max and never duplicating an existing point
    capped = qstar.next_energies(Q, np.array([0.9, 0.8, 0.7]), n_new=2, Q_max=10000.0)
    assert capped["Q_R"] == []


def test_resolution_error_and_total():
    q_lo_res, q_hi_res = 1000.0, 1200.0
    Q1, f1 = series(q_lo_res)
    Q2, f2 = series(q_hi_res)
    rows = ([dict(target_type="hydro", R_t=1e4, Q_R=q, M_lr_over_M_tot=x,
                  M_lr_over_M_tot_energy_balance=x, resolution=1000) for q, x in zip(Q1, f1)]
            + [dict(target_type="hydro", R_t=1e4, Q_R=q, M_lr_over_M_tot=x,
                    M_lr_over_M_tot_energy_balance=min(1.0, x * 1.1), resolution=8000)
               for q, x in zip(Q2, f2)])
    res = qstar.analyse_outcomes(rows)["hydro"][0]
    assert res["resolution"] == 8000 and res["bracketed"]
    budget = res["error_budget"]
    assert budget["resolution_dex"] == pytest.approx(math.log10(1.2), abs=0.02)
    assert budget["total_dex"] == pytest.approx(math.hypot(budget["estimator_dex"], budget["resolution_dex"]))
    assert abs(math.log10(res["Q_RD_star"] / q_hi_res)) < 0.02
    lo, hi = res["Q_RD_star_interval"]
    assert lo < res["Q_RD_star"] < hi
    # the energy-balance measure is analysed alongside
    assert res["energy_balance"]["bracketed"]
    assert res["energy_balance"]["Q_RD_star"] > res["Q_RD_star"]


def test_analyse_outcomes_flags_unbracketed_radius_and_r_c1():
    rho, v = 1300.0, 3000.0
    M_t = float(sl.sphere_mass(1.0e4, rho))
    Q, f = series(500.0, -1.2, -0.6, n=3)
    rows = [dict(target_type="friction", R_t=1e4, Q_R=q, M_lr_over_M_tot=x,
                 M_lr_over_M_tot_energy_balance=x, resolution=300, M_t=M_t, speed=v)
            for q, x in zip(Q, f)]
    Q, f = series(500.0)
    rows += [dict(target_type="friction", R_t=2e4, Q_R=q, M_lr_over_M_tot=x,
                  M_lr_over_M_tot_energy_balance=x, resolution=300, M_t=8 * M_t, speed=v)
             for q, x in zip(Q, f)]
    out = qstar.analyse_outcomes(rows)["friction"]
    assert [r["R_t"] for r in out] == [1e4, 2e4]
    assert out[0]["bracketed"] is False and out[0]["Q_RD_star"] is None and out[0]["limit"] == "lower"
    assert out[0]["next_energies"]["reason"] == "extend_up"
    # R_C1 at Q*: M_tot = M_t (1 + gamma); gamma ~ 2 Q/v^2 = 1.1e-4, so R_C1 ~ 1.3^(1/3) R_t
    assert out[1]["R_C1"] == pytest.approx(2e4 * 1.3 ** (1 / 3), rel=1e-4)


def test_benz_asphaug_fit_recovers_parameters():
    # B&A 1999 basalt 3 km/s, 12 radii from 1 m to 100 km, 2 % scatter (0.0086 dex)
    truth = sl.BENZ_ASPHAUG_1999["basalt_3kms"]
    R = np.logspace(0, 5, 12)
    Q = sl.qstar_d_benz_asphaug_table(R) * 10 ** np.random.default_rng(1).normal(0, 0.0086, R.size)
    fit = qstar.fit_benz_asphaug(R, Q, sigma_dex=np.full(R.size, 0.0086), rho=truth["rho"],
                                 radius_measure="R_t")
    assert fit["ok"] and fit["terms"] == "both" and fit["dof"] == 8
    p, e = fit["params"], fit["errors"]
    for key in ("a", "b"):
        assert abs(p[key] - truth[key]) < max(3 * e[key], 0.01)
        assert abs(p[key] - truth[key]) < 0.05
    for key in ("Q_0", "B"):
        assert abs(math.log10(p[key] / truth[key])) < 0.15
    np.testing.assert_allclose(qstar.benz_asphaug_curve(R, fit), sl.qstar_d_benz_asphaug_table(R), rtol=0.05)


def test_benz_asphaug_fit_noise_free_is_exact():
    truth = sl.BENZ_ASPHAUG_1999["ice_3kms"]
    R = np.logspace(-1, 5, 10)
    fit = qstar.fit_benz_asphaug(R, sl.qstar_d_benz_asphaug_table(R, "ice_3kms"), rho=truth["rho"])
    for key in ("Q_0", "a", "B", "b"):
        assert fit["params"][key] == pytest.approx(truth[key], rel=1e-5)


def test_benz_asphaug_fit_gravity_only_and_too_few_points():
    R = np.array([1e4, 3e4, 1e5])
    Q = 1e-4 * 0.5 * 1.0 * (100 * R) ** 1.3        # B = 0.5, b = 1.3, rho = 1 g/cm^3
    fit = qstar.fit_benz_asphaug(R, Q)
    assert fit["terms"] == "gravity"
    assert fit["params"]["b"] == pytest.approx(1.3, rel=1e-8)
    assert fit["params"]["B"] == pytest.approx(0.5, rel=1e-6)
    one = qstar.fit_benz_asphaug(R[:1], Q[:1])
    assert one["ok"] is False and "points" in one["reason"]


def test_unknown_method_is_rejected_with_the_key():
    with pytest.raises(ValueError, match="method"):
        qstar.estimate_qstar([1.0, 2.0], [0.6, 0.4], method="spline")


def test_runs_stopped_before_their_outcome_are_excluded():
    # a run capped by max_wall_time before contact reads as an intact target (M_lr = 1): if it
    # entered the series it would move the crossing; excluded, the estimate is that of the
    # clean series exactly (the same rows without it), and a note says what was dropped
    rho, v = 1300.0, 3000.0
    M_t = float(sl.sphere_mass(1.0e4, rho))
    Q, f = series(500.0, n=5)
    base = dict(target_type="hydro", R_t=1e4, resolution=300, M_t=M_t, speed=v)
    rows = [dict(base, Q_R=q, M_lr_over_M_tot=x, M_lr_over_M_tot_energy_balance=x,
                 termination="settled: over the window ...") for q, x in zip(Q, f)]
    clean = qstar.analyse_outcomes(rows)["hydro"][0]
    capped = dict(base, Q_R=float(Q[3]) * 1.01, M_lr_over_M_tot=0.99,
                  M_lr_over_M_tot_energy_balance=0.99, termination="max_wall_time")
    out = qstar.analyse_outcomes(rows + [capped])["hydro"][0]
    assert out["Q_RD_star"] == clean["Q_RD_star"]
    assert out["excluded_runs"][0]["termination"] == "max_wall_time"
    assert any("1 run(s) excluded" in n for n in out["error_budget"]["notes"])
    # a (type, radius) with only unfinished runs has no estimate, and says why
    only = qstar.analyse_outcomes([dict(capped, R_t=2e4)])["hydro"][0]
    assert only["Q_RD_star"] is None and only["excluded_runs"]


def test_ensemble_scatter_propagates_through_the_crossing():
    # two points bracketing 0.5 at x = log10 Q_R = 0 and 1 with f = 0.6 and 0.4: the crossing
    # is x* = 0 + (0.5 - 0.6) (1 - 0) / (0.4 - 0.6) = 0.5; dx*/df1 = s (0.5 - f2) / (f2 - f1)
    # and dx*/df2 = -s (0.5 - f1) / (f2 - f1) with s = (x2 - x1) / (f2 - f1) = -5, both 2.5:
    # sigma = 2.5 sqrt(0.02^2 + 0.03^2) = 0.0901 dex (central differences: exact for a
    # crossing linear in each f_i, to round-off)
    Q, f, sd = [1.0, 10.0], [0.6, 0.4], [0.02, 0.03]
    expect = 2.5 * math.sqrt(0.02 ** 2 + 0.03 ** 2)
    assert qstar.scatter_dex(Q, f, sd) == pytest.approx(expect, rel=1e-6)
    est = qstar.estimate_qstar(Q, f, fraction_std=sd)
    assert est.scatter_dex == pytest.approx(expect, rel=1e-6)
    # a point without a scatter contributes nothing; no scatter at all gives None
    assert qstar.scatter_dex(Q, f, [None, 0.03]) == pytest.approx(2.5 * 0.03, rel=1e-6)
    assert qstar.scatter_dex(Q, f, [None, None]) is None
    # the total error budget adds it in quadrature (bracket half-width 0.5 dex here)
    rows = [dict(target_type="hydro", R_t=1e4, resolution=300, Q_R=q, M_lr_over_M_tot=x,
                 M_lr_over_M_tot_std=s, M_lr_over_M_tot_energy_balance=x)
            for q, x, s in zip(Q, f, sd)]
    out = qstar.analyse_outcomes(rows)["hydro"][0]
    budget = out["error_budget"]
    assert budget["scatter_dex"] == pytest.approx(expect, rel=1e-6)
    assert budget["total_dex"] == pytest.approx(math.sqrt(0.5 ** 2 + expect ** 2), rel=1e-6)


def test_unmerged_bound_mass_enters_the_error_budget_as_the_horizon_term():
    # the same two points as above (derivatives 2.5 dex per unit f each); the merged M_lr may
    # still gain its unmerged bound mass, 0.01 and 0.04 of M_tot: horizon 2.5 sqrt(0.01^2 +
    # 0.04^2) = 0.1031 dex, added in quadrature to the bracket's 0.5 and the scatter
    Q, f, sd, bound = [1.0, 10.0], [0.6, 0.4], [0.02, 0.03], [0.61, 0.44]
    horizon = 2.5 * math.sqrt(0.01 ** 2 + 0.04 ** 2)
    scatter = 2.5 * math.sqrt(0.02 ** 2 + 0.03 ** 2)
    rows = [dict(target_type="hydro", R_t=1e4, resolution=300, Q_R=q, M_lr_over_M_tot=x,
                 M_lr_over_M_tot_std=s, M_lr_bound_over_M_tot=b,
                 M_lr_over_M_tot_energy_balance=x)
            for q, x, s, b in zip(Q, f, sd, bound)]
    budget = qstar.analyse_outcomes(rows)["hydro"][0]["error_budget"]
    assert budget["horizon_dex"] == pytest.approx(horizon, rel=1e-6)
    assert budget["total_dex"] == pytest.approx(
        math.sqrt(0.5 ** 2 + scatter ** 2 + horizon ** 2), rel=1e-6)
    # the energy-balance measure is a function of the SPH end state: no horizon term
    eb = qstar.analyse_outcomes(rows, measure="energy_balance")["hydro"][0]["error_budget"]
    assert eb["horizon_dex"] is None
    # a bound value below the merged one (mass unbound by encounters) gains nothing
    rows[1]["M_lr_bound_over_M_tot"] = 0.39
    budget = qstar.analyse_outcomes(rows)["hydro"][0]["error_budget"]
    assert budget["horizon_dex"] == pytest.approx(2.5 * 0.01, rel=1e-6)


def test_cross_check_verdict_against_combined_uncertainty():
    # sigma^2 = sigma_ensemble^2 + (bound - merged)^2; disagree beyond k = 2 sigma
    row = dict(M_lr_over_M_tot=0.30, M_lr_over_M_tot_energy_balance=0.44,
               M_lr_over_M_tot_std=0.03, M_lr_bound_over_M_tot=0.34)
    c = qstar.cross_check(row)
    assert c["sigma_combined"] == pytest.approx(0.05, rel=1e-12)       # sqrt(0.03^2 + 0.04^2)
    assert c["verdict"] == "disagree"                                   # 0.14 > 0.10
    c = qstar.cross_check(dict(row, M_lr_over_M_tot_energy_balance=0.39))
    assert c["verdict"] == "agree"                                      # 0.09 <= 0.10
    assert qstar.cross_check(dict(row, M_lr_over_M_tot=None))["verdict"] == "n/a"
    # the split of the difference: 0.39 - 0.34 unbound in the N-body phase, 0.04 unmerged
    assert c["unbound_in_nbody"] == pytest.approx(0.05, abs=1e-12)
    # where both measures are below 0.2 the energy balance is not accurate: no verdict
    tiny = dict(M_lr_over_M_tot=0.010, M_lr_over_M_tot_energy_balance=0.012)
    assert qstar.cross_check(tiny)["verdict"] == "below_range"
    summary = qstar.cross_check_summary([row, dict(row, M_lr_over_M_tot_energy_balance=0.39)])
    assert (summary["n_agree"], summary["n_disagree"]) == (1, 1)
    assert summary["disagreeing_runs"][0]["M_lr_over_M_tot_energy_balance"] == 0.44
