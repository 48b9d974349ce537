"""Solid-body scenes against closed forms and published results (issue: strength)."""
import glob
import math

import numpy as np
import pytest
import scipy.sparse as sparse
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from sph.io.snapshot import read_snapshot


def _pulse_centroid(path):
    p, attrs = read_snapshot(path)
    x = p.position[:, 0]
    v = p.velocity[:, 0]
    right = x > 0.5
    w = v[right] ** 2
    return float(attrs["time"]), float(np.sum(x[right] * w) / np.sum(w))


# The bar's material, library `rubber` (sph/materials/library.py): the SI variant of the
# rubber of Gray, Monaghan & Swift (2001, CMAME 190, 6641), E = 1e7 Pa, nu = 0.3975, with
# rho_0 = 1000 kg/m^3 (assumed there: rubber is ~1000-1200 kg/m^3).
RUBBER_E = 1.0e7          # Pa
RUBBER_NU = 0.3975
RUBBER_RHO = 1000.0       # kg/m^3
# P-wave (uniaxial-strain) modulus M = K + 4G/3 = E (1 - nu) / ((1 + nu) (1 - 2 nu))
# (Landau & Lifshitz, Theory of Elasticity, sec. 22): c_l = sqrt(M / rho) = 145.0 m/s
RUBBER_C_L = math.sqrt(RUBBER_E * (1.0 - RUBBER_NU)
                       / ((1.0 + RUBBER_NU) * (1.0 - 2.0 * RUBBER_NU)) / RUBBER_RHO)


def test_elastic_wave_speed(run_scene_cached):
    """Longitudinal pulse speed in a rubber bar (uniaxial strain), at the scene's defaults
    (400 particles, t_end = 3 ms), against the closed form c_l = sqrt((K + 4G/3) / rho)
    = 145.0 m/s written above from the material's published numbers, within 3 %
    (measured +1.9 % at 400 particles: the dispersion of the discretised wave)."""
    assert RUBBER_C_L == pytest.approx(145.0, abs=0.05)
    summary, out = run_scene_cached("elastic_wave")
    # the code's own c_l (from its material table) must be the closed form: the bar is the
    # material the literals above describe
    assert summary["longitudinal_speed"] == pytest.approx(RUBBER_C_L, rel=1e-9)
    files = sorted(glob.glob(str(out / "snapshot_*.h5")))
    # snapshot 1 at t = 1 ms and the final state at 3 ms, before the pulse reaches the end
    (t1, x1), (t3, x3) = _pulse_centroid(files[1]), _pulse_centroid(str(out / "final.h5"))
    assert t1 == pytest.approx(1.0e-3) and t3 == pytest.approx(3.0e-3)
    speed = (x3 - x1) / (t3 - t1)
    assert abs(speed / RUBBER_C_L - 1.0) < 0.03
    # elastic energy is booked in u: total energy is conserved to the integrator's error
    assert abs(summary["energy_error"]) < 1e-3
    assert summary["momentum_error"] < 1e-12


def _components(particles, link):
    tree = cKDTree(particles.position[:, :2])
    pairs = tree.query_pairs(link, output_type="ndarray")
    graph = sparse.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])),
                              shape=(particles.n, particles.n))
    return connected_components(graph, directed=False)


# the scene's defaults (spacing 0.2, 1120 particles, t_end = 160: benchmarks/README.md)
RINGS = ["output.snapshots=false"]


def test_rubber_rings_bounce_intact(run_scene_cached):
    """With the artificial stress (eps = 0.3, n = 4) the rings of Gray et al. (2001) bounce
    and separate as two intact bodies; total energy is conserved (measured drift 1.7e-6;
    bound 1e-4) and momentum to round-off."""
    summary, out = run_scene_cached("rubber_rings", RINGS)
    p, _ = read_snapshot(str(out / "final.h5"))
    n_left = p.n // 2
    left = p.id < n_left
    n_comp, labels = _components(p, 1.5 * 0.2)
    assert n_comp == 2
    assert set(np.bincount(labels)) == {n_left}
    # they move apart again: the left ring now moves left
    assert p.velocity[left, 0].mean() < -0.5 * 0.059 * 0.5
    assert abs(summary["energy_error"]) < 1e-4
    assert summary["momentum_error"] < 1e-12


def test_rubber_rings_fragment_without_artificial_stress(run_scene_cached):
    """The known failure (Gray et al. 2001, Fig. 4): without the artificial stress the
    tensile instability breaks the rings into several pieces during the rebound."""
    summary, out = run_scene_cached("rubber_rings", RINGS + ["artificial_stress.enabled=false"])
    p, _ = read_snapshot(str(out / "final.h5"))
    n_comp, _ = _components(p, 1.5 * 0.2)
    assert n_comp > 2


# -- cliff collapse against Lajeunesse et al. (2005) ------------------------------------------
# The law: (L_inf - L_0) / L_0 = 1.8 a for aspect ratios a = H_0 / L_0 < 3.
def lajeunesse_runout(aspect_ratio):
    return 1.8 * aspect_ratio


# Measured error of the run-out against the law, runout / 1.8 a - 1, by (a, particles across
# H_0), scene defaults otherwise (no-slip floor, constant mu_d): benchmarks/cliff/README.md.
# The run-out rises with resolution and crosses the law between 40 and 50 (a = 0.5) and
# between 60 and 80 (a = 2) particles across H_0.
CLIFF_RESOLUTION_ERROR = {
    (0.5, 10): -0.264, (0.5, 20): -0.167, (0.5, 30): -0.068, (0.5, 40): -0.012, (0.5, 50): +0.050,
    (2.0, 20): -0.306, (2.0, 30): -0.242, (2.0, 40): -0.119, (2.0, 60): -0.007, (2.0, 80): +0.072,
}
CLIFF_SCATTER = 0.015   # reruns that differ only in their output times differ by 1.5 %


def cliff_tolerance(aspect_ratio, n_height):
    """Allowed |runout / law - 1| at a resolution: the measured resolution error there, plus
    one step of the front (the tip advances by about one spacing dx = H_0 / n, which is
    dx / L_0 = a / n of the run-out, 1 / (1.8 n) of the law), plus the run-to-run scatter."""
    return (abs(CLIFF_RESOLUTION_ERROR[(aspect_ratio, n_height)]) + 1.0 / (1.8 * n_height)
            + CLIFF_SCATTER)


def cliff_overrides(aspect_ratio, n_height):
    """--set list of a column of aspect ratio a at n particles across H_0 (the scene's
    default is a = 0.5 at 40; the default test suite lowers n for speed)."""
    return [f"initial_conditions.parameters.aspect_ratio={aspect_ratio}",
            f"initial_conditions.parameters.n_height={n_height}", "output.snapshots=false"]


# fast columns of the default test run, lowered from the scene's 40 particles across H_0
CLIFF_FAST = cliff_overrides(0.5, 10)          # 200 particles, ~10 s
CLIFF_FAST_A2 = cliff_overrides(2.0, 20)       # 200 particles, ~6 s
CLIFF_FAST_FINER = cliff_overrides(0.5, 20)    # 800 particles, ~25 s
MU_OF_I = ["materials.beads.library=glass_beads_mu_of_I"]


def _cliff_runout(out):
    from sph.analysis.granular import runout
    p, attrs = read_snapshot(str(out / "final.h5"))
    return runout(p, attrs)


def test_cliff_collapse_runout_approaches_lajeunesse_law(run_scene_cached):
    """Run-out of a fully damaged column (constant mu_d = tan 20.9 deg, no-slip floor)
    against Lajeunesse et al. (2005), 1.8 a, at resolutions lowered for speed (the scene's
    default, 40 particles across H_0, is the slow test below).

    Per resolution the tolerance is the benchmark's resolution error plus one front step plus
    the scatter (`cliff_tolerance`): a = 0.5 at 10 particles across H_0 within 33.5 % (benchmark
    -26.4 %; these runs, without snapshots, 2026-12-17: -27.1 %), at 20 within 21 % (-16.7 %;
    -16.9 %); a = 2 at 20 within 35 % (-30.6 %; -32.0 %). At these
    resolutions the run-out is short of the law (what holds it back -- the layer one particle
    thick that the no-slip floor stops, and the artificial viscosity ~ alpha c h in the shear
    flow -- shrinks with dx), and it must move towards the law when the resolution doubles
    (a = 0.5: 0.656 -> 0.748). Each run must end because the flow came to rest (kinetic
    energy below 1e-4 of its maximum), not at the time limit."""
    runouts = {}
    for (a, n), overrides in (((0.5, 10), CLIFF_FAST), ((2.0, 20), CLIFF_FAST_A2),
                              ((0.5, 20), CLIFF_FAST_FINER)):
        summary, out = run_scene_cached("cliff_collapse", overrides)
        assert summary["termination"] == "at_rest"
        runouts[a, n] = _cliff_runout(out)
        error = runouts[a, n] / lajeunesse_runout(a) - 1.0
        assert abs(error) < cliff_tolerance(a, n), (a, n, error)
        assert error < 0.0, (a, n, error)
    assert runouts[0.5, 20] > runouts[0.5, 10]


def test_cliff_collapse_mu_of_I_close_to_constant_friction(run_scene_cached):
    """Jutzi 2015 Fig. 1: mu(I) (Jop et al. 2006: mu_s = tan 20.9 deg, mu_2 = tan 32.76 deg,
    I_0 = 0.279) and a constant mu_d = mu_s give nearly the same run-out because the
    inertial number stays small. With the glass beads' grain size and density (d = 1.15 mm,
    rho_s = 2500 kg/m^3, the material defaults; median I of the flowing particles
    0.014-0.058) mu(I) - mu_s is 0.01-0.045 (median) and the run-out is 4-15 % shorter at
    every resolution measured (benchmarks/cliff/); here (a = 0.5, 10 particles across H_0,
    lowered from the scene's 40 for speed) 0.596 against 0.656, ratio 0.91. With d = the SPH
    smoothing length (the former default) I was ~10 times larger and the ratio 0.81.
    Test: mu(I) runs out no farther than constant friction and by at most 15 % less (the
    measured 10 % plus a margin: the front moves in steps of one particle spacing, 8 % of
    the run-out at this resolution)."""
    _, out_const = run_scene_cached("cliff_collapse", CLIFF_FAST)
    _, out_mui = run_scene_cached("cliff_collapse", CLIFF_FAST + MU_OF_I)
    r_const, r_mui = _cliff_runout(out_const), _cliff_runout(out_mui)
    assert 0.85 * r_const < r_mui <= r_const


@pytest.mark.slow
@pytest.mark.parametrize("overrides, aspect_ratio", [
    (["output.snapshots=false"], 0.5),                 # the scene's defaults: 40 across H_0
    (cliff_overrides(2.0, 60), 2.0)], ids=["scene_defaults_a0.5_n40", "a2_n60"])
def test_cliff_collapse_resolved_runout(run_scene_cached, overrides, aspect_ratio):
    """The best agreement reached (benchmarks/cliff/README.md), within 5 % of 1.8 a: the scene
    at its defaults (a = 0.5, 40 particles across H_0, 3200 particles, ~3-5 min) measured
    0.889 against 0.9 (-1.2 %), and a = 2 at 60 particles across H_0 (1800 particles,
    ~2 min) 3.575 against 3.6 (-0.7 %). Tolerance 5 %, above `cliff_tolerance` there (4.1 %
    and 3.1 %: the measured error, one front step of 1.4 % / 0.9 % of the law, and the 1.5 %
    scatter). The run-out is not converged: it still rises with resolution and passes the
    law (+5 % at a = 0.5 with 50 particles, +7 % at a = 2 with 80), so this is the
    agreement at these resolutions, not a converged value."""
    summary, out = run_scene_cached("cliff_collapse", overrides)
    assert summary["termination"] == "at_rest"
    assert abs(_cliff_runout(out) / lajeunesse_runout(aspect_ratio) - 1.0) < 0.05


# 3D channel (free-slip side walls 5 particles apart at 10 across H_0): measured run-out 0.51
# against the law's 0.9 (-43 %; 0.508 on 2026-12-17), farther short than the 2D column at the
# same resolution (-27 %); no convergence series in 3D (benchmarks/cliff/README.md)
CLIFF_3D_ERROR_10 = -0.43


def test_cliff_collapse_3d_channel_runs_to_rest(run_scene_cached):
    """The 3D column between free-slip side walls slumps and comes to rest; the walls keep
    every particle in the channel (a kinematic wall never lets one through). The run-out
    is not validated in 3D: at 10 particles across H_0 (lowered from the scene's 12 for
    speed) it is held to the law with the measured 3D resolution error, one front step and
    the scatter (50 %), and short of it, as every coarse column is."""
    summary, out = run_scene_cached("cliff_collapse_3d", CLIFF_FAST)
    assert summary["termination"] == "at_rest"
    p, attrs = read_snapshot(str(out / "final.h5"))
    assert p.position[:, 2].min() >= 0.0 and p.position[:, 2].max() <= 0.05
    assert p.position[:, 1].min() >= 0.0
    from sph.analysis.granular import runout
    error = runout(p, attrs) / lajeunesse_runout(0.5) - 1.0
    tolerance = abs(CLIFF_3D_ERROR_10) + 1.0 / (1.8 * 10) + CLIFF_SCATTER
    assert -tolerance < error < 0.0, error
