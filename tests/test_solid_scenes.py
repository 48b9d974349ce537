"""Solid-body scenes against closed forms and published results (issue: strength)."""
import glob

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


def test_elastic_wave_speed(run_scene_cached):
    """Longitudinal pulse speed in a rubber bar (uniaxial strain) against
    c_l = sqrt((K + 4G/3) / rho) = 145.0 m/s, within 3 % (measured +1.9 % at 400 particles,
    the dispersion of the discretised wave)."""
    summary, out = run_scene_cached("elastic_wave", ["stop.t_end=0.003"])
    files = sorted(glob.glob(str(out / "snapshot_*.h5")))
    # snapshot 1 at t = 1 ms and the final state at 3 ms, before the pulse reaches the end
    (t1, x1), (t3, x3) = _pulse_centroid(files[1]), _pulse_centroid(str(out / "final.h5"))
    speed = (x3 - x1) / (t3 - t1)
    assert abs(speed / summary["longitudinal_speed"] - 1.0) < 0.03
    # elastic energy is booked in u: total energy is conserved to the integrator's error
    assert abs(summary["energy_error"]) < 1e-3
    assert summary["momentum_error"] < 1e-12


def _components(particles, link):
    tree = cKDTree(particles.position[:, :2])
    pairs = tree.query_pairs(link, output_type="ndarray")
    graph = sparse.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])),
                              shape=(particles.n, particles.n))
    return connected_components(graph, directed=False)


RINGS = ["initial_conditions.parameters.spacing=0.2", "stop.t_end=160",
         "output.snapshot_interval=40"]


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


CLIFF_FAST = ["initial_conditions.parameters.n_height=10", "output.snapshots=false"]
CLIFF_FAST_A2 = ["initial_conditions.parameters.aspect_ratio=2.0",
                 "initial_conditions.parameters.n_height=20", "output.snapshots=false"]
MU_OF_I = ["materials.beads.library=glass_beads_mu_of_I"]


def _cliff_runout(out):
    from sph.analysis.granular import runout
    p, attrs = read_snapshot(str(out / "final.h5"))
    return runout(p, attrs)


def test_cliff_collapse_comes_to_rest_with_lajeunesse_runout(run_scene_cached):
    """Run-out of a fully damaged column (constant mu_d = tan 20.9 deg, no-slip floor)
    against Lajeunesse et al. (2005): (L_inf - L_0)/L_0 = 1.8 a, at a = 0.5 and a = 2.

    The coarse columns of this fast test (200 particles each, ~15 s together) run out
    short: measured 0.663 against 0.9 (a = 0.5, 10 particles across H_0, -26 %) and 2.50
    against 3.6 (a = 2, 20 particles, -31 %). The run-out rises with resolution to the law
    (-1 % at 40 and 60 particles across H_0: the slow test and benchmarks/cliff/), because
    what holds it back shrinks with dx: the no-slip floor stops a layer one particle thick,
    and the artificial viscosity (~ alpha c h; without it 2.74 here at a = 2) acts on the
    shear flow. So this test holds the coarse agreement: within 35 % (the measured 31 %
    plus 1.5 particle spacings of the front at a = 2), and short of the law. Each run must end because the flow came to rest (kinetic energy
    below 1e-4 of its maximum), not at the time limit.
    """
    for overrides, law in ((CLIFF_FAST, 0.9), (CLIFF_FAST_A2, 3.6)):
        summary, out = run_scene_cached("cliff_collapse", overrides)
        assert summary["termination"] == "at_rest"
        runout = _cliff_runout(out)
        assert 0.65 * law < runout < law


def test_cliff_collapse_mu_of_I_close_to_constant_friction(run_scene_cached):
    """Jutzi 2015 Fig. 1: mu(I) (Jop et al. 2006: mu_s = tan 20.9 deg, mu_2 = tan 32.76 deg,
    I_0 = 0.279) and a constant mu_d = mu_s give nearly the same run-out because the
    inertial number stays small. With the glass beads' grain size and density (d = 1.15 mm,
    rho_s = 2500 kg/m^3, the material defaults; median I of the flowing particles
    0.014-0.058) mu(I) - mu_s is 0.01-0.045 (median) and the run-out is 4-15 % shorter at
    every resolution measured (benchmarks/cliff/); here (a = 0.5, 10 particles across H_0)
    0.596 against 0.663, ratio 0.90. With d = the SPH smoothing length (the former default)
    I was ~10 times larger and the ratio 0.81.
    Test: mu(I) runs out no farther than constant friction and by at most 15 % less (the
    measured 10 % plus a margin: the front moves in steps of one particle spacing, 8 % of
    the run-out at this resolution)."""
    _, out_const = run_scene_cached("cliff_collapse", CLIFF_FAST)
    _, out_mui = run_scene_cached("cliff_collapse", CLIFF_FAST + MU_OF_I)
    r_const, r_mui = _cliff_runout(out_const), _cliff_runout(out_mui)
    assert 0.85 * r_const < r_mui <= r_const


@pytest.mark.slow
@pytest.mark.parametrize("aspect_ratio, n_height", [(0.5, 40), (2.0, 60)])
def test_cliff_collapse_resolved_runout(run_scene_cached, aspect_ratio, n_height):
    """The best agreement reached (benchmarks/cliff/README.md): at 40 particles across H_0
    for a = 0.5 (3200 particles, ~4 min) and 60 for a = 2 (1800 particles, ~2 min) the
    run-out is within 5 % of 1.8 a: measured 0.889 against 0.9 (-1.2 %) and 3.575 against
    3.6 (-0.7 %). Tolerance 5 %: the measured error plus
    the run-to-run scatter of the front (it advances in jumps of about one particle spacing,
    1-2 % of the run-out; reruns differing only in output times differ by 1.5 %) and a
    margin. The run-out is not converged: it still rises with resolution and passes the
    law (+5 % at a = 0.5 with 50 particles, +7 % at a = 2 with 80), so this is the
    agreement at these resolutions, not a converged value."""
    summary, out = run_scene_cached("cliff_collapse", [
        f"initial_conditions.parameters.aspect_ratio={aspect_ratio}",
        f"initial_conditions.parameters.n_height={n_height}", "output.snapshots=false"])
    assert summary["termination"] == "at_rest"
    assert abs(_cliff_runout(out) / (1.8 * aspect_ratio) - 1.0) < 0.05


def test_cliff_collapse_3d_channel_runs_to_rest(run_scene_cached):
    """The 3D column between free-slip side walls slumps and comes to rest; the walls keep
    every particle in the channel (a kinematic wall never lets one through). Run-out is not
    validated in 3D at this resolution (measured 0.51 at 10 particles across H_0, 5
    across the width, against 0.66 in 2D); the test checks it is forward and below the law."""
    summary, out = run_scene_cached("cliff_collapse_3d", CLIFF_FAST)
    assert summary["termination"] == "at_rest"
    p, attrs = read_snapshot(str(out / "final.h5"))
    assert p.position[:, 2].min() >= 0.0 and p.position[:, 2].max() <= 0.05
    assert p.position[:, 1].min() >= 0.0
    from sph.analysis.granular import runout
    assert 0.2 < runout(p, attrs) < 0.9
