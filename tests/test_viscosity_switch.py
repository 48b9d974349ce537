"""The time-dependent viscosity of Morris & Monaghan (1997) (sph.scheme.viscosity_switch).

Checked against the switch's own ODE where it has a closed form (exponential decay at rest,
the fixed point under steady compression), on the Sod and Noh tubes against their exact
solutions, and for bitwise restarts and individual steps. The scheme-level comparison with
the constant alpha on Toro's tests, Noh and the impacts is in benchmarks/shocks/README.md.
"""
import math
import os

import h5py
import numpy as np
import pytest

from sph.analysis.shock_tube import compare_snapshot
from sph.errors import SceneError
from sph.scheme.viscosity_switch import (DEFAULT_ALPHA_MIN, DEFAULT_DECAY, alpha_rates,
                                         steady_alpha)

SWITCH = "artificial_viscosity.switch=morris_monaghan"


def _particles(path):
    with h5py.File(path, "r") as f:
        return {name: d[()] for name, d in f["particles"].items()}


def test_rate_is_the_ode_and_vanishes_at_the_fixed_point():
    # the rate kernel against the equation written out, and steady_alpha as its zero
    rng = np.random.default_rng(3)
    n = 50
    alpha = rng.uniform(0.1, 1.0, n)
    div = rng.uniform(-50.0, 20.0, n)
    c = rng.uniform(0.5, 3.0, n)
    h = rng.uniform(0.001, 0.01, n)
    rate = np.empty(n)
    alpha_rates(alpha, div, c, h, 0.1, 1.0, 0.2, rate)
    expect = -(alpha - 0.1) * 0.2 * c / h + np.maximum(-div, 0.0) * (1.0 - alpha)
    assert np.allclose(rate, expect, rtol=1e-13, atol=0.0)
    fixed = np.array([steady_alpha(d, ci, hi, 0.1, 1.0, 0.2) for d, ci, hi in zip(div, c, h)])
    alpha_rates(fixed, div, c, h, 0.1, 1.0, 0.2, rate)
    assert np.max(np.abs(rate * h / c)) < 1e-12
    # expansion has no source: the fixed point is the floor; compression lifts it, bounded
    assert steady_alpha(+5.0, 1.0, 0.01, 0.1, 1.0, 0.2) == pytest.approx(0.1, abs=1e-15)
    assert 0.1 < steady_alpha(-5.0, 1.0, 0.01, 0.1, 1.0, 0.2) < 1.0


def test_alpha_decays_exponentially_where_the_gas_is_at_rest(run_scene_cached):
    """Sod at t = 0.02: the left state between the end rarefaction (x < -0.976) and the
    central one (x > -0.024) is still at rest, so alpha_i obeys d alpha/dt = -(alpha -
    alpha_min) ell c / h with c, h constant: alpha_min + (alpha_max - alpha_min)
    exp(-ell c t / h) = 0.1 + 0.9 exp(-1.89) there. The KDK integration of this linear ODE
    at dt / tau = 0.03 is second order, ~1e-4 relative; bound 1e-3 of alpha_max - alpha_min."""
    summary, out = run_scene_cached("sod", [SWITCH, "stop.t_end=0.02",
                                            "output.snapshots=false"])
    p = _particles(str(out / "final.h5"))
    x = p["position"][:, 0]
    quiet = (x > -0.8) & (x < -0.2)
    assert quiet.sum() > 200
    c, h = p["sound_speed"][quiet], p["smoothing_length"][quiet]
    assert np.ptp(c) < 1e-9 * c.mean() and np.ptp(h) < 1e-9 * h.mean()   # truly at rest
    exact = DEFAULT_ALPHA_MIN + (1.0 - DEFAULT_ALPHA_MIN) * np.exp(
        -DEFAULT_DECAY * c * summary["t_end"] / h)
    assert np.max(np.abs(p["viscosity_alpha"][quiet] - exact)) < 1e-3 * (1.0 - DEFAULT_ALPHA_MIN)


def test_sod_with_the_switch_meets_the_constant_alpha_bounds(run_scene_cached):
    """At the Sod scene's defaults (400 particles left) the constant alpha gives an L1
    density error of 0.0037 (tested below 0.0048 in test_hydro_core); with the switch,
    measured 0.0030 (the rarefaction and the contact are no longer smeared by alpha = 1).
    The same bound holds, and the shock keeps its viscosity: alpha there rises (measured
    0.49 within 0.02 of the shock: this weak shock, Mach 1.6, compresses its particles for
    only ~2 tau, the switch's known lag; bound 0.4, four times the floor) while the quiet
    left state sits at the floor."""
    summary, out = run_scene_cached("sod", [SWITCH, "output.snapshots=false"])
    result = compare_snapshot(str(out / "final.h5"))
    assert result["l1"]["density"]["L1"] < 0.0048
    assert abs(summary["energy_error"]) < 1e-4
    p = _particles(str(out / "final.h5"))
    x, alpha = p["position"][:, 0], p["viscosity_alpha"]
    shock = result["shocks"]["right"]["measured"]
    near = np.abs(x - shock) < 0.02
    assert alpha[near].max() >= 0.4
    assert np.all(alpha[(x > -0.6) & (x < -0.4)] < DEFAULT_ALPHA_MIN + 1e-6)
    assert np.all((alpha >= DEFAULT_ALPHA_MIN) & (alpha <= 1.0))


def test_noh_planar_with_the_switch(run_scene_cached):
    """1D Noh (100 per radius): the post-shock density stays 4 within the 0.1 % the constant
    alpha meets (test_noh.test_noh_planar): the switch keeps the viscosity where the shock
    is. The inflow ahead of the shock is uniform and cold (div v = 0, c ~ 0), so its alpha
    barely decays: tau = h / (ell c) is long against t where the sound speed is small. There
    alpha follows alpha_min + (alpha_max - alpha_min) exp(-ell c t / h) with the inflow's own
    c and h (both constant in planar Noh), to the KDK's 1e-3. This is the Morris & Monaghan
    switch's known weakness in cold converging flow (Cullen & Dehnen 2010), measured, not
    hidden: the inflow keeps alpha ~ 0.99."""
    from sph.analysis.noh import measure_snapshot
    summary, out = run_scene_cached("noh_1d", [SWITCH, "output.snapshots=false",
                                               "initial_conditions.parameters.n_per_radius=100"])
    m = measure_snapshot(str(out / "final.h5"))
    assert abs(m["post_shock_density_error"]) < 1e-3
    p = _particles(str(out / "final.h5"))
    r = np.abs(p["position"][:, 0])
    inflow = (r > m["shock_radius"] + 0.05) & (r < r.max() - 0.05)   # 5 spacings clear
    assert inflow.sum() > 10
    c, h = p["sound_speed"][inflow], p["smoothing_length"][inflow]
    exact = DEFAULT_ALPHA_MIN + (1.0 - DEFAULT_ALPHA_MIN) * np.exp(
        -DEFAULT_DECAY * c * summary["t_end"] / h)
    assert np.max(np.abs(p["viscosity_alpha"][inflow] - exact)) < 1e-3


def test_scene_errors_before_any_compute():
    from sph.scene import load_scene, validate_scene
    with pytest.raises(SceneError, match="alpha > 0"):
        validate_scene(load_scene("sod", [SWITCH, "artificial_viscosity.alpha=0"]))
    with pytest.raises(SceneError, match="alpha_min"):
        validate_scene(load_scene("sod", [SWITCH, "artificial_viscosity.alpha_min=2"]))
    with pytest.raises(SceneError, match="switch"):
        validate_scene(load_scene("sod", ["artificial_viscosity.switch=cullen"]))


def test_citations_name_the_switch_only_when_on():
    from sph.citations import scene_citations
    from sph.scene import load_scene
    keys = {c["key"] for c in scene_citations(load_scene("sod", [SWITCH]))}
    assert {"Morris1997", "Rosswog2000"} <= keys
    assert "Morris1997" not in {c["key"] for c in scene_citations(load_scene("sod"))}


def test_resume_with_the_switch_is_bitwise(tmp_path):
    # alpha_i is an evolved particle field: the checkpoint holds it and its rate
    from sph.cli import main
    from tests.test_restart import KILL_AT, N_STEPS, SETS, _fields, _scene_run
    sets = SETS + ["impact.target_type=hydro", SWITCH]
    full, killed = str(tmp_path / "full"), str(tmp_path / "killed")
    _scene_run(full, sets + [f"stop.max_steps={N_STEPS}"])
    _scene_run(killed, sets + [f"stop.max_steps={KILL_AT}"])
    os.remove(os.path.join(killed, "final.h5"))
    assert main(["run", "--resume", killed, "--set", f"stop.max_steps={N_STEPS}"]) == 0
    fa = _fields(os.path.join(full, "final.h5"))
    fb = _fields(os.path.join(killed, "final.h5"))
    assert "viscosity_alpha" in fa and set(fa) == set(fb)
    for name in fa:
        assert np.array_equal(fa[name], fb[name]), name


def test_individual_steps_carry_the_switch(run_scene_cached):
    """Sod with individual time steps: alpha_i is predicted and kicked like u; the result
    meets the same L1 bound and conserves energy as the global-step run (benchmarks/
    individual_steps: the Sod energy error with individual steps is ~1e-5)."""
    summary, out = run_scene_cached("sod", [SWITCH, "time.individual_steps=true",
                                            "output.snapshots=false"])
    result = compare_snapshot(str(out / "final.h5"))
    assert result["l1"]["density"]["L1"] < 0.0048
    assert abs(summary["energy_error"]) < 1e-4
    alpha = _particles(str(out / "final.h5"))["viscosity_alpha"]
    assert np.all((alpha >= DEFAULT_ALPHA_MIN) & (alpha <= 1.0)) and alpha.max() > 0.4
    assert math.isfinite(summary["wall_time_s"])
