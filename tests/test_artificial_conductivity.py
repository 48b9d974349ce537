"""The artificial conductivity of Price (2008) (sph.scheme.artificial_conductivity).

Checked for what the term must do whatever the problem: heat flows from hot to cold and
total energy is conserved (the pair term is antisymmetric), nothing flows across a contact
in pressure equilibrium (its signal speed vanishes), and on the Noh implosion, the problem
it is for, the wall-heating error at the centre falls. The measured effect on Toro's tests
and Noh: benchmarks/shocks/README.md.

The two runs with the term are `slow` tests: its compiled variant of the fluid force pass
takes ~45 s to compile in a fresh clone (measured 2026-12-18), a tenth of the default run's
budget, for an option that is off by default; the pair term itself and the scene checks
run by default.
"""
import numpy as np
import pytest

from sph.errors import SceneError
from sph.scheme.artificial_conductivity import conduction_pair

COND = "artificial_conductivity.alpha=1"


def test_pair_term_sends_heat_down_the_gradient_and_conserves_energy():
    # du_i = m_j C_ij (f r) and du_j = m_i C_ji (f r) with f r <= 0: the hotter particle
    # cools, and m_i du_i + m_j du_j = 0 exactly (C_ij = -C_ji)
    p_i, p_j, u_i, u_j, rho = 2.0, 1.0, 3.0, 1.0, 1.5
    c_ij = conduction_pair(p_i, p_j, u_i, u_j, rho, 1.0)
    c_ji = conduction_pair(p_j, p_i, u_j, u_i, rho, 1.0)
    f_r = -0.7
    m_i, m_j = 0.3, 0.5
    assert m_j * c_ij * f_r < 0.0 < m_i * c_ji * f_r
    assert m_i * m_j * c_ij * f_r + m_j * m_i * c_ji * f_r == 0.0
    assert c_ij == pytest.approx(np.sqrt(1.0 / 1.5) * 2.0 / 1.5, rel=1e-15)
    # a contact in pressure equilibrium keeps its jump in u: v_sig,u = 0
    assert conduction_pair(1.0, 1.0, 3.0, 1.0, rho, 1.0) == 0.0


@pytest.mark.slow
def test_sod_with_conductivity_conserves_energy(run_scene_cached):
    """Sod (the scene's defaults, 450 particles): the conductivity moves energy between
    particles only, so the total-energy error stays that of the time integration (measured
    -2.7e-6, as without it: -2.6e-6; bound 1e-4); the L1 density error rises (0.0037 ->
    0.0049, measured: Sod's contact carries an SPH pressure blip, which the conductivity
    smooths) and stays below 0.006."""
    from sph.analysis.shock_tube import compare_snapshot
    summary, out = run_scene_cached("sod", [COND, "output.snapshots=false"])
    assert abs(summary["energy_error"]) < 1e-4
    assert summary["momentum_error"] < 1e-12
    assert compare_snapshot(str(out / "final.h5"))["l1"]["density"]["L1"] < 0.006


@pytest.mark.slow
def test_noh_cylindrical_wall_heating_falls_with_conductivity(run_scene_cached):
    """Noh 2D at its defaults (32 per radius): the conductivity removes part of the excess
    entropy of the first-shocked gas, so the centre (r < 0.25 r_s) is less underdense
    (measured -43.9 % without, -35.3 % with; docs/shocks.md; bound: 3 points better), the
    plateau outside the wall-heating zone no worse (-9.5 % -> -8.2 %) and energy conserved
    (measured 3e-5)."""
    from sph.analysis.noh import measure_snapshot
    _, out_off = run_scene_cached("noh_2d", ["output.snapshots=false"])
    summary, out_on = run_scene_cached("noh_2d", [COND, "output.snapshots=false"])
    off = measure_snapshot(str(out_off / "final.h5"))
    on = measure_snapshot(str(out_on / "final.h5"))
    assert on["centre_density_error"] > off["centre_density_error"] + 0.03
    assert on["post_shock_density_error"] > off["post_shock_density_error"] - 0.005
    assert abs(summary["energy_error"]) < 1e-4


def test_conductivity_is_refused_with_strength_and_cited_when_on():
    from sph.citations import scene_citations
    from sph.scene import load_scene, validate_scene
    with pytest.raises(SceneError, match="fluid scheme only"):
        validate_scene(load_scene("elastic_wave", [COND]))
    keys = {c["key"] for c in scene_citations(load_scene("sod", [COND]))}
    assert "Price2008" in keys
    assert "Price2008" not in {c["key"] for c in scene_citations(load_scene("sod"))}
