"""Stability checks: each fires on a crafted state and names the check, the particle
(index, id, position, material), the step and the time; a run that fails keeps
``last_good.h5`` and reports ``termination = "unstable: ..."``.

The ``extreme`` tests are quick versions of the extreme-case suite
(benchmarks/extreme/run_extreme.py runs the full set): each case is documented to run
stably, and must: it reaches its step limit with bounded conservation errors.
"""
import json
import os
import re

import numpy as np
import pytest

SMALL = ["impact.n_target=300", "impact.projectile_radius=3000", "output.snapshots=false",
         "gravity.self_gravity=false"]


@pytest.fixture()
def sim():
    from sph.run import build_simulation
    from sph.scene import load_scene
    s = build_simulation(load_scene("impact", SMALL))
    s.initialise()
    s.check()
    s.step_count, s.time = 17, 1.25
    return s


def _assert_names_everything(exc, check, i, sim):
    p = sim.particles
    text = str(exc)
    assert text.startswith(check + ":"), text
    assert f"particle {i} " in text and f"id {int(p.id[i])}" in text
    assert "material " + sim.materials.names[int(p.material_id[i])] in text
    assert "position [" in text and "step 17" in text and "t = 1.25 s" in text
    assert exc.check == check and exc.particle == i and exc.step == 17
    assert exc.summary_text.startswith("unstable: " + check)


@pytest.mark.parametrize("field, index, value, check", [
    ("velocity", (5, 1), np.nan, "non-finite value"),
    ("position", (9, 0), np.inf, "non-finite value"),
    ("density", 11, np.nan, "non-finite value"),
    ("specific_internal_energy", 12, np.inf, "non-finite value"),
    ("density", 13, -1.0, "negative density"),
    ("specific_internal_energy", 14, -1.0e6, "negative internal energy"),
    ("smoothing_length", 15, np.nan, "smoothing length out of bounds"),
    ("smoothing_length", 16, 0.0, "smoothing length out of bounds"),
])
def test_each_check_fires_on_a_crafted_state(sim, field, index, value, check):
    from sph.diagnostics import NumericalInstability
    sim.particles.fields[field][index] = value
    i = index[0] if isinstance(index, tuple) else index
    with pytest.raises(NumericalInstability) as info:
        sim.check()
    _assert_names_everything(info.value, check, i, sim)


def test_negative_energy_tolerance_follows_the_eos(sim):
    """u may dip below zero by 1e-3 of the state's specific energy where the EOS evaluates
    u < 0 as 0 (Tillotson: the work-discretisation drift of a cold solid), by round-off (1e-9)
    for an ideal gas whose pressure would turn negative, and without limit for Murnaghan
    (u does not enter P)."""
    from sph.diagnostics import NumericalInstability, energy_tolerances
    from sph.materials import EOS_IDEAL_GAS, EOS_MURNAGHAN, EOS_TILLOTSON
    assert list(energy_tolerances([EOS_IDEAL_GAS, EOS_TILLOTSON, EOS_MURNAGHAN])) == [
        1.0e-9, 1.0e-3, np.inf]
    assert set(sim.materials.eos.tolist()) == {EOS_TILLOTSON}
    p = sim.particles
    u = p.specific_internal_energy
    v2 = np.einsum("ij,ij->i", p.velocity, p.velocity)
    scale = float(np.dot(p.mass, np.abs(u) + 0.5 * v2) / p.mass.sum())
    u[14] = -0.5e-3 * scale        # inside the Tillotson tolerance (factor 2 margin)
    sim.check()
    u[14] = -2.0e-3 * scale        # outside it
    with pytest.raises(NumericalInstability, match="negative internal energy") as info:
        sim.check()
    _assert_names_everything(info.value, "negative internal energy", 14, sim)


def test_non_finite_acceleration(sim):
    from sph.diagnostics import NumericalInstability
    sim.acceleration[21, 2] = np.nan
    with pytest.raises(NumericalInstability, match="acceleration") as info:
        sim.check()
    _assert_names_everything(info.value, "non-finite value", 21, sim)


def test_time_step_collapse(sim):
    from sph.diagnostics import NumericalInstability
    sim.dt_min = 10.0 * sim.dt
    with pytest.raises(NumericalInstability, match="below dt_min") as info:
        sim.step()
    _assert_names_everything(info.value, "time step collapse", info.value.particle, sim)
    assert sim.limiter in str(info.value)


class _Saboteur:
    """A test process that spoils the state at a given step (in ``constrain``)."""

    def __init__(self, step, what):
        self.step, self.what = step, what

    def constrain(self, sim):
        if sim.step_count != self.step:
            return
        p = sim.particles
        if self.what == "nan":
            p.velocity[3, 0] = np.nan
        elif self.what == "crowd":              # 200 particles in one point: overflow
            p.position[:200] = p.position[0] + 1e-3 * np.random.default_rng(0).random((200, 3))


def _run_with(tmp_path, monkeypatch, sets, saboteur=None):
    import sph.run as run
    from sph.scene import load_scene
    if saboteur is not None:
        original = run.build_processes

        def build(scene, particles, materials):
            scheme, processes = original(scene, particles, materials)
            return scheme, processes + [saboteur]
        monkeypatch.setattr(run, "build_processes", build)
    scene = load_scene("impact", SMALL + sets)
    summary = run.run_scene(scene, str(tmp_path))
    return summary


@pytest.mark.parametrize("case, sets, saboteur, check", [
    ("nan", [], _Saboteur(4, "nan"), "non-finite value"),
    ("overflow", ["smoothing.max_neighbours=150"], _Saboteur(4, "crowd"), "neighbour overflow"),
    ("dt", ["time.dt_min=1.0"], None, "time step collapse"),
])
def test_run_keeps_last_good_and_says_unstable(tmp_path, monkeypatch, case, sets, saboteur,
                                               check):
    from sph.io.snapshot import read_snapshot
    summary = _run_with(tmp_path, monkeypatch, sets + ["stop.max_steps=20"], saboteur)
    assert summary["termination"].startswith(f"unstable: {check}: particle ")
    assert re.search(r"at step \d+, t = ", summary["termination"])
    assert os.path.exists(tmp_path / "last_good.h5")
    assert not os.path.exists(tmp_path / "final.h5")
    good, attrs = read_snapshot(str(tmp_path / "last_good.h5"))
    assert np.isfinite(good.velocity).all() and np.isfinite(good.position).all()
    with open(tmp_path / "summary.json") as f:
        assert json.load(f)["termination"] == summary["termination"]


def test_cli_exit_code_for_an_unstable_run(tmp_path):
    from sph.cli import main
    code = main(["run", "impact", "-o", str(tmp_path)] + sum(
        (["--set", s] for s in SMALL + ["time.dt_min=1.0", "stop.max_steps=5"]), []))
    assert code == 3


# -- quick versions of the extreme-case suite ------------------------------------------------
def extreme_cases():
    """name -> --set list; the full-resolution suite is benchmarks/extreme/run_extreme.py."""
    from pathlib import Path
    folder = Path(__file__).resolve().parent.parent / "sph" / "scenes"
    return {p.stem: p for p in sorted(folder.glob("extreme_*.yaml"))}


@pytest.mark.extreme
@pytest.mark.parametrize("name", sorted(extreme_cases()))
def test_extreme_case_quick(tmp_path, name):
    """The outcome the suite documents (benchmarks/extreme/README.md,
    docs/impact_and_stability.md): every one of the eight cases runs stably -- at
    n_target = 1000 each reaches its stop with |energy error| <= 2e-4, momentum error
    <= 4e-5 and angular momentum error <= 8e-3 (at the default Courant number 0.6 as at 0.3:
    benchmarks/timestep/extreme_courant_0.6.json). None is documented to stop with a named
    failure, so a run that stops as unstable fails here (with the check's message).

    Quick version (300 target particles, 40 steps; measured at Courant 0.3: each ends at
    max_steps, |energy error| <= 1.7e-4 (head_on), momentum <= 4.7e-6 (the tree gravity of
    the 500 km target and the tiny projectile), angular momentum <= 2.0e-3; at the default
    0.6 the 40 steps span twice the model time and the angular momentum error of the coarse
    targets reaches 1.03e-2 (rubble friction, 1 m and 500 km targets)): bounds 1e-3 on
    energy (the suite's 2e-4 to the stop, with room for a coarser run), 1e-4 on momentum,
    2e-2 on angular momentum (deviatoric forces are not central and tree gravity is not
    antisymmetric, so it is conserved only to a resolution-dependent error: 1.03e-2 at 300
    particles here against <= 7.7e-3 at 1000 to the stop), mass to round-off.
    """
    from sph.run import run_scene
    from sph.scene import load_scene
    scene = load_scene(str(extreme_cases()[name]), [
        "impact.n_target=300", "stop.max_steps=40", "output.snapshots=false"])
    summary = run_scene(scene, str(tmp_path))
    # 40 steps end long before t_end or settling: the run must be stopped by max_steps
    assert summary["termination"] == "max_steps", summary["termination"]
    assert summary["steps"] == 40
    assert not os.path.exists(tmp_path / "last_good.h5")
    assert abs(summary["energy_error"]) < 1e-3
    assert summary["momentum_error"] < 1e-4
    assert abs(summary["angular_momentum_error"]) < 2e-2
    assert summary["mass_error"] < 1e-12      # the sum order changes with re-sorting
