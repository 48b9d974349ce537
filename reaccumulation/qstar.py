"""Catastrophic disruption threshold Q*_RD from a table of collision outcomes.

Q*_RD is the reduced specific impact energy Q_R (Jutzi 2015 eq. 1) at which the largest
remnant holds half the total mass, M_lr / M_tot = 0.5. The input is an *outcome table*: one
row (a dict) per simulated collision with at least

    target_type, R_t (m), Q_R (J/kg), M_lr_over_M_tot (N-body end state),
    M_lr_over_M_tot_energy_balance (Benz & Asphaug 1999 estimate on the SPH end state),
    resolution (e.g. the number of target particles)

and optionally M_t (kg), speed (m/s) and R_C1 (m); further keys are carried along.

Estimators of Q*_RD for one (target type, radius, resolution) series, all in x = log10 Q_R:

``interpolate`` (default)
    linear interpolation of M_lr/M_tot in log Q_R between the two points that bracket 0.5.
    Uncertainty: half the log10 width of the bracketing interval (a half-width, i.e. a
    conservative bound rather than a Gaussian 1-sigma). With several crossings (noise near
    0.5) the estimate is the mean of the crossings and the half-width spans all of them.
``ls2012``
    least-squares fit of the Leinhardt & Stewart (2012) universal law (its slope fixed) with
    Q*_RD the only free parameter, using every point; 1-sigma from the fit covariance scaled by
    the residual variance (>= 2 points).
``logistic``
    least-squares fit of f = 1 / (1 + exp(k (x - x*))) with free x* = log10 Q*_RD and
    steepness k; 1-sigma of x* from the covariance (>= 3 points).

A series with no point on one side of 0.5 is *not bracketed*: the result carries
``bracketed = False``, ``Q_RD_star = None`` and a limit (``limit = "lower"`` when every
remnant is larger than half: Q*_RD exceeds the largest energy tried), plus an LS2012
extrapolation for guidance. Nothing raises on such a table.

The resolution error is the log10 difference between the Q*_RD of the two finest
resolutions that are bracketed; the reported value is the finest bracketed one, with total
uncertainty sqrt(sigma_estimator^2 + sigma_resolution^2) in dex.

:func:`fit_benz_asphaug` fits Q*_RD(R) in the Benz & Asphaug (1999) form (strength +
gravity terms) in log space with scipy.optimize; :func:`next_energies` proposes new Q_R
values (bisection in log Q_R inside a bracket, a step outward otherwise).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from reaccumulation import scaling_laws as sl

TARGET_FRACTION = 0.5
METHODS = ("interpolate", "ls2012", "logistic")
MEASURES = {"nbody": "M_lr_over_M_tot", "energy_balance": "M_lr_over_M_tot_energy_balance"}
#: each measure's per-run scatter (the N-body ensemble's sample std; the energy balance is a
#: deterministic function of the SPH end state)
MEASURE_STD = {"nbody": "M_lr_over_M_tot_std", "energy_balance": None}
#: the measures whose value at the end of the N-body run may still grow: the merged largest
#: body gains at most the mass bound to it but not yet merged (M_lr_bound - M_lr). On
#: friction targets this mass merges slowly, as t^-0.5 to t^-0.8 with no plateau
#: (benchmarks/reaccumulation/README.md), so it is carried as an error term, not waited out
MEASURE_HORIZON = {"nbody": ("M_lr_bound_over_M_tot", "M_lr_over_M_tot"), "energy_balance": None}
#: the cross-check's coverage factor: |N-body - energy balance| > K sigma_combined disagrees
CROSS_CHECK_K = 2.0
#: below this M_lr/M_tot (both measures) the cross-check gives no verdict: the energy
#: balance is accurate "as long as [the remnant] has a significant size (M_lr/M_tot >
#: 10-20 %)" (Jutzi 2015 sec. 3.1, after Jutzi et al. 2010); the upper end is taken
CROSS_CHECK_MIN_FRACTION = 0.2

# flags
OK = "ok"
NON_MONOTONIC = "non_monotonic"          # bracketed, but M_lr/M_tot crosses 0.5 more than once
ALL_INTACT = "no_bracket_all_above"     # every M_lr/M_tot > 0.5: Q*_RD above the energies tried
ALL_DISRUPTED = "no_bracket_all_below"  # every M_lr/M_tot < 0.5: Q*_RD below the energies tried
TOO_FEW = "too_few_points"
NO_DATA = "no_data"


@dataclass
class QstarEstimate:
    """Q*_RD of one series of runs (one target type, radius and resolution).

    ``sigma_dex`` is the uncertainty of log10 Q*_RD from the estimator alone (see module doc).
    ``limit`` is "lower" or "upper" for an unbracketed series (then ``Q_RD_star`` is None and
    ``limit_value`` the largest or smallest Q_R tried).
    """

    Q_RD_star: float | None
    sigma_dex: float | None
    bracketed: bool
    flag: str
    method: str
    n_points: int
    bracket: list | None = None
    limit: str | None = None
    limit_value: float | None = None
    extrapolated: float | None = None
    scatter_dex: float | None = None    # from the points' ensemble spread (None: none given)
    horizon_dex: float | None = None    # from the points' unmerged bound mass (None: none given)
    notes: list = field(default_factory=list)

    def to_dict(self):
        return asdict(self)


def _clean(Q_R, fraction):
    Q = np.asarray(Q_R, dtype=float)
    f = np.asarray(fraction, dtype=float)
    keep = np.isfinite(Q) & np.isfinite(f) & (Q > 0)
    order = np.argsort(Q[keep])
    return Q[keep][order], f[keep][order]


def _crossings(x, f, target):
    """Index pairs (i, i+1) whose remnant fractions straddle the target.

    A point exactly at the target counts as "not disrupted" (f >= target), so it opens one
    bracket with its higher-energy neighbour instead of two.
    """
    above = f >= target
    return [i for i in range(len(x) - 1) if above[i] != above[i + 1]]


def ls2012_point_estimates(Q_R, fraction):
    """Q*_RD implied by each single point through the LS2012 universal law (0 < f < 1)."""
    Q, f = _clean(Q_R, fraction)
    ok = (f > 0.0) & (f < 1.0)
    return Q[ok] / sl.energy_for_remnant_fraction(f[ok], 1.0)


def _fit_ls2012(Q, f):
    """Least-squares LS2012-law fit of log10 Q*_RD; returns (x*, sigma_dex or None)."""
    from scipy.optimize import least_squares

    starts = ls2012_point_estimates(Q, f)
    x0 = float(np.median(np.log10(starts))) if starts.size else float(np.log10(np.median(Q)))

    def residual(p):
        return sl.largest_remnant_fraction(Q, 10.0 ** p[0]) - f

    res = least_squares(residual, [x0], method="lm" if len(Q) > 1 else "trf")
    x_star = float(res.x[0])
    dof = len(Q) - 1
    if dof < 1:
        return x_star, None
    jtj = float(res.jac[:, 0] @ res.jac[:, 0])
    s2 = float(res.fun @ res.fun) / dof
    return x_star, (math.sqrt(s2 / jtj) if jtj > 0 else None)


def _fit_logistic(x, f, x_start):
    from scipy.optimize import curve_fit

    def logistic(xx, x_star, k):
        return 1.0 / (1.0 + np.exp(k * (xx - x_star)))

    span = max(float(x[-1] - x[0]), 1e-3)
    popt, pcov = curve_fit(logistic, x, f, p0=[x_start, 4.0 / span],
                           bounds=([x[0] - 3.0, 1e-6], [x[-1] + 3.0, 1e4]), maxfev=20000)
    sigma = float(np.sqrt(pcov[0, 0])) if np.all(np.isfinite(pcov)) else None
    return float(popt[0]), sigma


def _interpolated_crossing(x, f, target):
    """Mean log10 Q_R of the interpolated crossings of ``target`` (None: not bracketed)."""
    pairs = _crossings(x, f, target)
    if not pairs:
        return None
    return float(np.mean([x[i] + (target - f[i]) * (x[i + 1] - x[i]) / (f[i + 1] - f[i])
                          for i in pairs]))


def scatter_dex(Q_R, fraction, fraction_std, target=TARGET_FRACTION, step=1e-6):
    """1-sigma of log10 Q*_RD from the points' own scatter (e.g. the N-body ensemble std).

    Linear propagation through the interpolated crossing: sigma^2 = sum_i (dx*/df_i
    sigma_i)^2, the derivatives by central differences of step ``step`` in f (a crossing
    moves continuously with f_i as long as no point crosses the target). None if no point
    carries a scatter or the series is not bracketed.
    """
    Q = np.asarray(Q_R, dtype=float)
    f = np.asarray(fraction, dtype=float)
    sd = np.array([np.nan if s is None else float(s) for s in fraction_std], dtype=float)
    keep = np.isfinite(Q) & np.isfinite(f) & (Q > 0)
    Q, f, sd = Q[keep], f[keep], sd[keep]
    order = np.argsort(Q)
    x, f, sd = np.log10(Q[order]), f[order], sd[order]
    if not np.isfinite(sd).any() or _interpolated_crossing(x, f, target) is None:
        return None
    var = 0.0
    for i in np.flatnonzero(np.isfinite(sd) & (sd > 0)):
        up, down = f.copy(), f.copy()
        up[i] += step
        down[i] -= step
        xu, xd = _interpolated_crossing(x, up, target), _interpolated_crossing(x, down, target)
        if xu is None or xd is None:
            continue
        var += ((xu - xd) / (2 * step) * sd[i]) ** 2
    return math.sqrt(var)


def estimate_qstar(Q_R, fraction, method="interpolate", target=TARGET_FRACTION,
                   fraction_std=None, fraction_horizon=None):
    """Q*_RD of one series from energies ``Q_R`` (J/kg) and remnant fractions M_lr/M_tot.

    ``fraction_std`` (optional, one per point, None where unknown) is each point's own
    scatter; it gives :attr:`QstarEstimate.scatter_dex`. ``fraction_horizon`` (optional, the
    same form) is what each point's M_lr/M_tot may still gain after its run stopped (the
    unmerged bound mass); propagated the same way, as a 1-sigma, it gives
    :attr:`QstarEstimate.horizon_dex`. Returns a :class:`QstarEstimate`; never raises on
    unbracketed or tiny tables.
    """
    if method not in METHODS:
        raise ValueError(f"method: unknown value {method!r}; expected one of {list(METHODS)}")
    Q, f = _clean(Q_R, fraction)
    n = len(Q)
    if n == 0:
        return QstarEstimate(None, None, False, NO_DATA, method, 0)
    x = np.log10(Q)
    extrapolated = None
    starts = ls2012_point_estimates(Q, f)
    if starts.size:
        extrapolated = float(10.0 ** _fit_ls2012(Q, f)[0])
    pairs = _crossings(x, f, target)
    if not pairs:
        intact = bool(np.all(f >= target))
        return QstarEstimate(
            None, None, False, ALL_INTACT if intact else ALL_DISRUPTED, method, n,
            limit="lower" if intact else "upper",
            limit_value=float(Q[-1] if intact else Q[0]), extrapolated=extrapolated,
            notes=["not bracketed: every M_lr/M_tot is "
                   + ("above" if intact else "below") + f" {target}; extend the energies"])
    # interpolation in log Q_R for every crossing pair
    x_cross = [x[i] + (target - f[i]) * (x[i + 1] - x[i]) / (f[i + 1] - f[i]) for i in pairs]
    lo = float(x[pairs[0]])
    hi = float(x[pairs[-1] + 1])
    flag = OK if len(pairs) == 1 else NON_MONOTONIC
    x_star = float(np.mean(x_cross))
    sigma = 0.5 * (hi - lo)
    notes = []
    if method == "ls2012":
        x_star, sigma = _fit_ls2012(Q, f)
    elif method == "logistic":
        if n >= 3:
            x_star, sigma = _fit_logistic(x, f, x_star)
        else:
            method = "interpolate"
            notes.append("logistic needs >= 3 points; fell back to interpolate")
    if flag == NON_MONOTONIC:
        notes.append(f"M_lr/M_tot crosses {target} {len(pairs)} times (noise or resolution)")
    scatter = (None if fraction_std is None
               else scatter_dex(Q_R, fraction, fraction_std, target))
    horizon = (None if fraction_horizon is None
               else scatter_dex(Q_R, fraction, fraction_horizon, target))
    return QstarEstimate(float(10.0 ** x_star), sigma, True, flag, method, n,
                         bracket=[float(10.0 ** lo), float(10.0 ** hi)],
                         extrapolated=extrapolated, scatter_dex=scatter,
                         horizon_dex=horizon, notes=notes)


def combine_resolutions(estimates):
    """Nominal Q*_RD and error budget from estimates at several resolutions.

    ``estimates`` maps resolution (a number; larger = finer) to :class:`QstarEstimate`.
    The nominal value is the finest bracketed estimate; the resolution error is the absolute
    log10 difference to the next-finest bracketed one (None with a single resolution).
    The scatter term (the bracketing points' ensemble spread, :func:`scatter_dex`) and the
    horizon term (their unmerged bound mass) of the nominal estimate join the total in
    quadrature.
    Returns a dict with Q_RD_star, sigma_dex (total), bracket_dex, resolution_dex,
    scatter_dex, horizon_dex, resolution.
    """
    bracketed = sorted((r for r, e in estimates.items() if e.bracketed), reverse=True)
    finest = max(estimates) if estimates else None
    out = {"Q_RD_star": None, "sigma_dex": None, "bracket_dex": None, "resolution_dex": None,
           "scatter_dex": None, "horizon_dex": None, "resolution": finest, "resolution_compared": None,
           "bracketed": bool(bracketed), "notes": []}
    if not bracketed:
        return out
    best = estimates[bracketed[0]]
    out.update(Q_RD_star=best.Q_RD_star, bracket_dex=best.sigma_dex, resolution=bracketed[0],
               scatter_dex=best.scatter_dex, horizon_dex=best.horizon_dex)
    if bracketed[0] != finest:
        out["notes"].append(f"finest resolution {finest} is not bracketed; using {bracketed[0]}")
    if len(bracketed) >= 2:
        other = estimates[bracketed[1]]
        out["resolution_dex"] = abs(math.log10(best.Q_RD_star) - math.log10(other.Q_RD_star))
        out["resolution_compared"] = bracketed[1]
    else:
        out["notes"].append("single bracketed resolution: the error bar has no resolution term")
    parts = [p for p in (out["bracket_dex"], out["resolution_dex"], out["scatter_dex"],
                         out["horizon_dex"]) if p is not None]
    out["sigma_dex"] = math.sqrt(sum(p * p for p in parts)) if parts else None
    return out


def next_energies(Q_R, fraction, n_new=1, target=TARGET_FRACTION, step_dex=None,
                  Q_max=None, min_separation_dex=0.01):
    """Propose new Q_R values (J/kg) to refine Q*_RD of one series.

    Inside a bracket: ``n_new`` points evenly spaced in log Q_R between the two bracketing
    energies (n_new = 1: their geometric mean, a bisection in log). Without a bracket: ``n_new``
    points stepping outward from the extreme energy by ``step_dex`` (default: the median
    log spacing of the series, or 0.5 dex for a single point). ``Q_max`` (e.g. v^2/8, the most
    a projectile no heavier than the target can deliver) caps the proposals. Returns
    {"Q_R": [...], "reason": "bisect" | "extend_up" | "extend_down" | "none"}.
    """
    Q, f = _clean(Q_R, fraction)
    if len(Q) == 0:
        return {"Q_R": [], "reason": "none"}
    x = np.log10(Q)
    pairs = _crossings(x, f, target)
    if pairs:
        # the tightest bracket is the one whose interpolated crossing matters most
        i = min(pairs, key=lambda j: x[j + 1] - x[j])
        new = x[i] + (x[i + 1] - x[i]) * np.arange(1, n_new + 1) / (n_new + 1)
        reason = "bisect"
    else:
        if step_dex is None:
            step_dex = float(np.median(np.diff(x))) if len(x) > 1 else 0.5
            step_dex = max(step_dex, 0.1)
        if np.all(f >= target):
            new = x[-1] + step_dex * np.arange(1, n_new + 1)
            reason = "extend_up"
        else:
            new = x[0] - step_dex * np.arange(1, n_new + 1)
            reason = "extend_down"
    if Q_max is not None:
        new = np.minimum(new, math.log10(Q_max))
    kept = []
    for value in new:
        if np.min(np.abs(x - value)) >= min_separation_dex and all(
                abs(value - k) >= min_separation_dex for k in kept):
            kept.append(float(value))
    return {"Q_R": [float(10.0 ** v) for v in kept], "reason": reason}


def _r_c1_at(rows, Q_star):
    """R_C1 (m) of the impact that delivers Q*_RD: M_tot = M_t (1 + gamma(Q*_RD, v))."""
    if Q_star is None:
        return None
    with_mass = [r for r in rows if r.get("M_t") and r.get("speed")]
    if with_mass:
        M_t, v = float(with_mass[0]["M_t"]), float(with_mass[0]["speed"])
        if Q_star <= v * v / 8.0:
            return float(sl.combined_radius(M_t * (1.0 + sl.mass_ratio_for_energy(Q_star, v))))
    with_rc1 = sorted((float(r["Q_R"]), float(r["R_C1"])) for r in rows if r.get("R_C1"))
    if with_rc1:
        q, rc = np.array(with_rc1).T
        return float(10.0 ** np.interp(math.log10(Q_star), np.log10(q), np.log10(rc)))
    return None


#: SPH terminations whose end state is a collision's outcome (the run reached its stop time
#: or the settling criterion); a run stopped by a wall-time or step cap, an interrupt or
#: numerical trouble ended before the outcome and must not enter a Q*_RD estimate (seen: a
#: run capped by max_wall_time before contact read as an intact target, M_lr/M_tot = 0.99)
FINAL_TERMINATIONS = ("settled", "t_end", "at_rest")


def outcome_is_final(row) -> bool:
    """True if a run's SPH stage ended on a stop rule that makes its state an outcome (rows
    without a ``termination`` -- synthetic or older tables -- count as final)."""
    termination = row.get("termination")
    if termination is None:
        return True
    return str(termination).split(":")[0].strip() in FINAL_TERMINATIONS


def _still_to_gain(row, bound_key, merged_key):
    """What a run's merged M_lr/M_tot may still gain: its bound minus its merged value."""
    bound, merged = row.get(bound_key), row.get(merged_key)
    if bound is None or merged is None:
        return None
    return max(float(bound) - float(merged), 0.0)


def analyse_outcomes(rows, method="interpolate", measure="nbody", n_new=1, Q_max=None):
    """Q*_RD for every (target type, radius) of an outcome table.

    Returns {target_type: [result per R_t, ascending]}; each result holds the nominal value
    (measure ``measure``, finest bracketed resolution), its error budget in dex, the same
    analysis for the other measure, the per-resolution estimates and refinement proposals.
    ``Q_RD_star_err`` is the symmetric linear error (J/kg) equivalent to the total dex error,
    ``Q_RD_star_interval`` the asymmetric 10^(+-sigma) interval.
    """
    if measure not in MEASURES:
        raise ValueError(f"measure: unknown value {measure!r}; expected one of {list(MEASURES)}")
    groups, excluded = {}, {}
    for row in rows:
        key = (str(row["target_type"]), float(row["R_t"]))
        if outcome_is_final(row):
            groups.setdefault(key, []).append(row)
        else:
            excluded.setdefault(key, []).append(row)
            groups.setdefault(key, [])
    out = {}
    for (target_type, R_t), group in sorted(groups.items()):
        per_measure = {}
        for name, key in MEASURES.items():
            series = {}
            for row in group:
                if row.get(key) is not None:
                    series.setdefault(row.get("resolution", 0), []).append(row)
            std_key, horizon_keys = MEASURE_STD[name], MEASURE_HORIZON[name]
            estimates = {res: estimate_qstar(
                [r["Q_R"] for r in rs], [r[key] for r in rs], method,
                fraction_std=None if std_key is None else [r.get(std_key) for r in rs],
                fraction_horizon=(None if horizon_keys is None
                                  else [_still_to_gain(r, *horizon_keys) for r in rs]))
                for res, rs in series.items()}
            per_measure[name] = (series, estimates, combine_resolutions(estimates))
        series, estimates, combined = per_measure[measure]
        Q_star, sigma = combined["Q_RD_star"], combined["sigma_dex"]
        finest = combined["resolution"]
        nominal = estimates.get(finest)
        refine_rows = series.get(finest, [])
        other = "energy_balance" if measure == "nbody" else "nbody"
        result = {
            "target_type": target_type,
            "R_t": R_t,
            "R_C1": _r_c1_at(group, Q_star),
            "Q_RD_star": Q_star,
            "Q_RD_star_err": (None if Q_star is None or sigma is None
                              else 0.5 * Q_star * (10.0 ** sigma - 10.0 ** -sigma)),
            "Q_RD_star_err_dex": sigma,
            "Q_RD_star_interval": (None if Q_star is None or sigma is None
                                   else [Q_star * 10.0 ** -sigma, Q_star * 10.0 ** sigma]),
            "bracketed": combined["bracketed"],
            "flag": nominal.flag if nominal else NO_DATA,
            "limit": None if combined["bracketed"] or nominal is None else nominal.limit,
            "limit_value": None if combined["bracketed"] or nominal is None else nominal.limit_value,
            "method": method,
            "measure": measure,
            "resolution": finest,
            "error_budget": {"estimator_dex": combined["bracket_dex"],
                             "resolution_dex": combined["resolution_dex"],
                             "resolution_compared": combined["resolution_compared"],
                             "scatter_dex": combined["scatter_dex"],
                             "horizon_dex": combined["horizon_dex"],
                             "total_dex": sigma, "notes": combined["notes"]},
            "cross_check": cross_check_summary(group),
            "by_resolution": [dict(resolution=res, **est.to_dict())
                              for res, est in sorted(estimates.items())],
            other: {"Q_RD_star": per_measure[other][2]["Q_RD_star"],
                    "Q_RD_star_err_dex": per_measure[other][2]["sigma_dex"],
                    "bracketed": per_measure[other][2]["bracketed"]},
            "next_energies": next_energies([r["Q_R"] for r in refine_rows],
                                           [r[MEASURES[measure]] for r in refine_rows],
                                           n_new=n_new, Q_max=Q_max),
        }
        dropped = excluded.get((target_type, R_t), [])
        if dropped:
            result["excluded_runs"] = [{"Q_R": r.get("Q_R"), "resolution": r.get("resolution"),
                                        "termination": r.get("termination")} for r in dropped]
            result["error_budget"]["notes"] = list(result["error_budget"]["notes"]) + [
                f"{len(dropped)} run(s) excluded: stopped before the outcome was final "
                f"({', '.join(sorted({str(r.get('termination')).split(':')[0] for r in dropped}))})"]
        if Q_star is not None and per_measure[other][2]["Q_RD_star"] is not None:
            result[other]["log10_ratio_to_" + measure] = (
                math.log10(per_measure[other][2]["Q_RD_star"]) - math.log10(Q_star))
        out.setdefault(target_type, []).append(result)
    return out


# --- the cross-check: N-body against energy balance, run by run ----------------------------

def cross_check(row, k=CROSS_CHECK_K):
    """The verdict on one run: do its N-body and energy-balance M_lr/M_tot agree?

    Combined 1-sigma: sigma^2 = sigma_ensemble^2 + u^2, where sigma_ensemble is the N-body
    ensemble's sample std (``M_lr_over_M_tot_std``; 0 without replicas) and u the mass bound
    to the largest body but not merged when the N-body run stopped
    (``M_lr_bound_over_M_tot - M_lr_over_M_tot``: what the merged value may still gain; 0 if
    unknown). The energy balance is a deterministic function of the SPH end state and adds
    no term of its own. Verdict ``agree`` if |N-body - energy balance| <= k sigma,
    ``disagree`` otherwise, ``below_range`` if both values are below
    :data:`CROSS_CHECK_MIN_FRACTION` (where the energy balance is not accurate), ``n/a`` if a
    value is missing. The difference is split into what had not merged (``unmerged_bound``)
    and what the N-body encounters unbound (``unbound_in_nbody`` = energy balance - bound
    M_lr on the N-body end state): the measurement that explains a disagreement.
    """
    f_n = row.get("M_lr_over_M_tot")
    f_e = row.get("M_lr_over_M_tot_energy_balance")
    if f_n is None or f_e is None:
        return {"verdict": "n/a", "difference": None, "sigma_combined": None, "k": k}
    if max(f_n, f_e) < CROSS_CHECK_MIN_FRACTION:
        return {"verdict": "below_range", "difference": f_n - f_e, "sigma_combined": None,
                "k": k}
    s_ens = row.get("M_lr_over_M_tot_std") or 0.0
    f_b = row.get("M_lr_bound_over_M_tot")
    u = max(f_b - f_n, 0.0) if f_b is not None else 0.0
    sigma = math.sqrt(s_ens ** 2 + u ** 2)
    diff = f_n - f_e
    return {"verdict": "agree" if abs(diff) <= k * sigma else "disagree",
            "difference": diff, "sigma_combined": sigma, "sigma_ensemble": s_ens,
            "unmerged_bound": u, "k": k,
            "unbound_in_nbody": None if f_b is None else f_e - f_b,
            "z": abs(diff) / sigma if sigma > 0 else None}


def cross_check_summary(rows, k=CROSS_CHECK_K):
    """Counts of agreeing / disagreeing runs and the disagreeing ones (Q_R, resolution)."""
    checks = [(r, cross_check(r, k)) for r in rows]
    flagged = [{"Q_R": r.get("Q_R"), "resolution": r.get("resolution"),
                "run_dir": r.get("run_dir"),
                "M_lr_over_M_tot": r.get("M_lr_over_M_tot"),
                "M_lr_over_M_tot_energy_balance": r.get("M_lr_over_M_tot_energy_balance"),
                "difference": c["difference"], "sigma_combined": c["sigma_combined"],
                "unmerged_bound": c["unmerged_bound"],
                "unbound_in_nbody": c["unbound_in_nbody"]}
               for r, c in checks if c["verdict"] == "disagree"]
    return {"k": k, "n_agree": sum(c["verdict"] == "agree" for _, c in checks),
            "n_disagree": len(flagged), "n_na": sum(c["verdict"] == "n/a" for _, c in checks),
            "n_below_range": sum(c["verdict"] == "below_range" for _, c in checks),
            "min_fraction": CROSS_CHECK_MIN_FRACTION,
            "disagreeing_runs": flagged,
            "rule": "disagree if |N-body - energy balance| > k sqrt(sigma_ensemble^2 + "
                    "unmerged_bound^2); no verdict where both are below min_fraction "
                    "(reaccumulation.qstar.cross_check)"}


# --- Q*_RD(R) in the Benz & Asphaug (1999) form -------------------------------------------

TERMS = ("both", "gravity", "strength")
_PARAM_NAMES = {"both": ("log10_Q_0", "a", "log10_B", "b"), "gravity": ("log10_B", "b"),
                "strength": ("log10_Q_0", "a")}


def _ba_model(terms, p, R_cm, rho_cgs):
    if terms == "both":
        q = 10.0 ** p[0] * R_cm ** p[1] + 10.0 ** p[2] * rho_cgs * R_cm ** p[3]
    elif terms == "gravity":
        q = 10.0 ** p[0] * rho_cgs * R_cm ** p[1]
    else:
        q = 10.0 ** p[0] * R_cm ** p[1]
    return np.log10(sl.ERG_PER_G * q)


def _ba_start(terms, R_cm, rho_cgs, Q_cgs):
    """Starting point: best (a, b) on a grid with Q_0, B from a non-negative linear fit."""
    from scipy.optimize import nnls

    y = np.log10(Q_cgs)
    if terms != "both":
        X = np.vstack([np.log10(R_cm), np.ones_like(R_cm)]).T
        slope, icpt = np.linalg.lstsq(X, y, rcond=None)[0]
        return [icpt - (np.log10(rho_cgs) if terms == "gravity" else 0.0), slope]
    best = None
    for a in np.linspace(-1.0, 0.0, 11):
        for b in np.linspace(0.5, 2.5, 21):
            A = np.vstack([R_cm ** a, rho_cgs * R_cm ** b]).T / Q_cgs[:, None]  # relative weights
            coef, _ = nnls(A, np.ones_like(Q_cgs))
            if np.any(coef <= 0):
                continue
            resid = np.log10(A @ coef)
            cost = float(resid @ resid)
            if best is None or cost < best[0]:
                best = (cost, [math.log10(coef[0]), a, math.log10(coef[1]), b])
    if best is None:
        return [math.log10(3.5e7), -0.38, math.log10(0.3), 1.36]
    return best[1]


def fit_benz_asphaug(R, Q, sigma_dex=None, rho=sl.RHO_1, terms="auto", sigma_floor_dex=0.01,
                     radius_measure="R_C1"):
    """Least-squares fit of Q*(R) = Q_0 (R/1 cm)^a + B rho (R/1 cm)^b (cgs; Benz & Asphaug 1999).

    R in m, Q in J/kg, rho in kg/m^3 (the density that goes with the radius measure: rho_1 =
    1000 kg/m^3 for R_C1, the target density for R_t). The residuals are in log10 Q, weighted
    by ``sigma_dex`` (floored at ``sigma_floor_dex``; unweighted if None) and the covariance is
    scaled by the reduced chi^2 (as scipy's curve_fit with absolute_sigma=False), because the
    error bars are half-widths rather than Gaussian sigmas. ``terms``: "both" (4 parameters),
    "gravity", "strength" or "auto" (both with >= 5 points, gravity with 2-4).
    Returns a dict: ok, terms, params {Q_0 (erg/g), a, B (cgs), b}, errors (same keys),
    covariance (of the fitted parameters, log10 for Q_0 and B), param_names, chi2, dof, n_points.
    """
    from scipy.optimize import least_squares

    R = np.asarray(R, dtype=float)
    Q = np.asarray(Q, dtype=float)
    keep = np.isfinite(R) & np.isfinite(Q) & (R > 0) & (Q > 0)
    R, Q = R[keep], Q[keep]
    sig = (np.ones_like(Q) if sigma_dex is None
           else np.maximum(np.nan_to_num(np.asarray(sigma_dex, dtype=float)[keep], nan=sigma_floor_dex),
                           sigma_floor_dex))
    n = len(R)
    if terms == "auto":
        terms = "both" if n >= 5 else "gravity"
    if terms not in TERMS:
        raise ValueError(f"terms: unknown value {terms!r}; expected 'auto' or one of {list(TERMS)}")
    n_par = len(_PARAM_NAMES[terms])
    base = {"units": "cgs parameters (Q_0 erg/g, B erg cm^3 g^-2, R in cm); Q in J/kg",
            "terms": terms, "rho": float(rho), "radius_measure": radius_measure, "n_points": n}
    if n < n_par:
        return dict(base, ok=False, reason=f"{n} points for {n_par} parameters")
    R_cm, rho_cgs = 100.0 * R, 1.0e-3 * float(rho)
    y = np.log10(Q)

    def residual(p):
        return (_ba_model(terms, p, R_cm, rho_cgs) - y) / sig

    res = least_squares(residual, _ba_start(terms, R_cm, rho_cgs, Q / sl.ERG_PER_G), method="trf",
                        x_scale="jac", max_nfev=20000)
    p = res.x
    dof = n - n_par
    chi2 = float(res.fun @ res.fun)
    try:
        cov = np.linalg.inv(res.jac.T @ res.jac)
        if dof > 0:
            cov = cov * chi2 / dof
        else:
            cov = np.full_like(cov, np.nan)
    except np.linalg.LinAlgError:
        cov = np.full((n_par, n_par), np.nan)
    err = np.sqrt(np.abs(np.diag(cov)))
    named = dict(zip(_PARAM_NAMES[terms], p))
    named_err = dict(zip(_PARAM_NAMES[terms], err))
    params, errors = {}, {}
    for key in ("Q_0", "B"):
        lk = "log10_" + key
        if lk in named:
            params[key] = float(10.0 ** named[lk])
            errors[key] = float(params[key] * math.log(10.0) * named_err[lk])
    for key in ("a", "b"):
        if key in named:
            params[key] = float(named[key])
            errors[key] = float(named_err[key])
    if terms == "gravity" and "a" not in params:
        params.update(Q_0=0.0, a=0.0)
    if terms == "strength":
        params.update(B=0.0, b=0.0)
    errors = {k: (None if not math.isfinite(v) else v) for k, v in errors.items()}
    return dict(base, ok=bool(res.success), params=params, errors=errors,
                param_names=list(_PARAM_NAMES[terms]),
                covariance=[[None if not math.isfinite(c) else float(c) for c in row] for row in cov],
                chi2=chi2, dof=dof, message=str(res.message))


def benz_asphaug_curve(R, fit):
    """Evaluate a :func:`fit_benz_asphaug` result at radii R (m); J/kg."""
    p = fit["params"]
    return sl.qstar_d_benz_asphaug(R, p["Q_0"], p["a"], p["B"], p["b"], fit["rho"])
