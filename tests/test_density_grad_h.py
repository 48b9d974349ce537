"""The continuity density with the dh/dt term of a variable h (``density: continuity_grad_h``).

The plain continuity equation, d rho_i/dt = sum_j m_j v_ij . grad_i W_ij, is the time
derivative of the summation density at fixed h only; across a strong shock h falls by the
compression ratio, and the missing sum_j m_j (dW_ij/dh) dh/dt integrates to a fixed fraction
of the jump: +10.4 % in the shells of Toro's tests 3 and 4 and +5.7 % in 1D Noh at every
resolution, where the summation density is exact (docs/shocks.md). With the term the
continuity density follows the summation density: the exact solutions are the reference.
"""
import numpy as np
import pytest

from sph.analysis.shock_tube import compare_snapshot
from sph.errors import SceneError

GRAD_H = "density=continuity_grad_h"


@pytest.mark.parametrize("test, side", [(3, "right"), (4, "left")])
def test_blast_wave_shell_with_the_grad_h_continuity(run_scene_cached, test, side):
    """Toro 3 and 4 at the scenes' defaults (400 per unit length): shell density +0.43 %
    (measured; plain continuity +10.4 %, summation -0.01 %), bound 1 %; L1 density 0.0108 /
    0.0112 (plain continuity 0.039 / 0.034, summation 0.0109 / 0.0114), bound 0.013; total
    energy to the integrator's 1e-4."""
    summary, out = run_scene_cached(f"toro{test}", [GRAD_H, "output.snapshots=false"])
    r = compare_snapshot(str(out / "final.h5"))
    assert abs(r["plateaus"][side]["density"]["relative_error"]) < 0.01
    assert r["l1"]["density"]["L1"] < 0.013
    assert abs(summary["energy_error"]) < 1e-4


def test_planar_noh_with_the_grad_h_continuity(run_scene_cached):
    """1D Noh (100 per radius): post-shock density +0.38 % of 4 (measured; plain continuity
    +5.7 %), bound 1 %."""
    from sph.analysis.noh import measure_snapshot
    _, out = run_scene_cached("noh_1d", [GRAD_H, "output.snapshots=false",
                                         "initial_conditions.parameters.n_per_radius=100"])
    m = measure_snapshot(str(out / "final.h5"))
    assert abs(m["post_shock_density_error"]) < 0.01


def test_grad_h_rate_vanishes_for_a_body_at_rest():
    """A uniform lattice at rest: every v_ij = 0, so d rho/dt = 0 exactly, with or without
    the term (the term is proportional to the rates themselves), and the density is kept."""
    from sph.run import build_simulation
    from sph.scene import load_scene
    scene = load_scene("sedov", [GRAD_H, "initial_conditions.parameters.n_per_side=8",
                                 "initial_conditions.parameters.energy=1e-12"])
    sim = build_simulation(scene)
    sim.particles.velocity[:] = 0.0
    sim.compute_rates()
    assert np.all(sim.density_rate == 0.0)


def test_grad_h_continuity_is_refused_with_strength():
    from sph.scene import load_scene, validate_scene
    with pytest.raises(SceneError, match="fluid scheme only"):
        validate_scene(load_scene("elastic_wave", [GRAD_H]))
