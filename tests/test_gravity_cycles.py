"""Gravity cycles (scene key gravity.substeps, sph.gravity.process): the field evaluated once
per k SPH steps and applied as an opening and a closing impulse (Tuckerman et al. 1992).

Checks against the every-step gravity of the same impact (a hydro target of the Jutzi 2015
Fig. 4 geometry at low resolution): conservation (momentum to the tree force error, energy
to the integrator's), the same model time in the same number of steps (the SPH steps keep
their own sizes), the velocity field, and the bookkeeping (cycles close on landing times and
when a run stops inside one). Bitwise resume inside a cycle: tests/test_restart.py.
"""
import numpy as np
import pytest

SETS = ["impact.target_type=hydro", "impact.target_radius=100000",
        "impact.projectile_radius=27000", "impact.n_target=300", "impact.angle_deg=45"]
STEPS = 120


def _run(substeps, steps=STEPS, landing=None):
    from sph.diagnostics import ConservationLog
    from sph.run import build_simulation
    from sph.scene import load_scene
    sim = build_simulation(load_scene("impact", SETS + [f"gravity.substeps={substeps}"]))
    sim.initialise()
    log = ConservationLog(sim.conserved())
    if landing is not None:
        sim.landing_time = landing
    for _ in range(steps):
        if landing is not None and sim.time + sim.dt > landing:
            sim.step(landing - sim.time)
            break
        sim.step()
    sim.close_cycles()
    row = log.record(sim.time, sim.step_count, sim.conserved())
    gravity = next(p for p in sim.processes if type(p).__name__ == "SelfGravity")
    order = np.argsort(sim.particles.id)
    return sim, row, gravity, sim.particles.velocity[order]


@pytest.fixture(scope="module")
def every_step():
    return _run(1)


@pytest.mark.parametrize("substeps", [2, 4])
def test_cycles_conserve_and_follow_every_step_gravity(every_step, substeps):
    sim1, row1, g1, v1 = every_step
    sim, row, g, v = _run(substeps)
    # the SPH steps are the same limiters' (gravity's own limit, C_a sqrt(h/|a|)/k, does not
    # bind here), so the same steps reach the same time
    assert sim.step_count == sim1.step_count == STEPS
    assert sim.time == pytest.approx(sim1.time, rel=1e-3)
    # one evaluation per cycle plus the one at t = 0 (the run ends on a cycle's end)
    assert g.evaluations == STEPS // substeps + 1 and g.cycles == STEPS // substeps
    # momentum: the tree force error (1.3e-6 - 1.4e-6 here with and without cycles); bound 1e-5
    assert abs(row["momentum_error"]) < 1e-5 and abs(row1["momentum_error"]) < 1e-5
    # energy: the every-step run's error is 1.6e-4 of the energy terms; the cycles must not
    # add more than 1e-4 to it (measured: 1.3e-4 at k = 2 and 4, 3e-5 below it)
    assert abs(row["energy_error"] - row1["energy_error"]) < 1e-4
    # velocities: the impulse splitting changes the field by O(Delta^2); measured rms
    # difference 1.0e-4 (k = 2) and 1.3e-4 (k = 4) of the rms speed here, 1e-4 - 3e-4 at
    # 2000 target particles over 300 steps (k = 2 - 8); bound 2e-3
    rms = np.sqrt(np.mean((v - v1) ** 2) / np.mean(v1 ** 2))
    assert rms < 2e-3, rms


def test_a_cycle_closes_on_the_landing_time():
    # the run loop's next output or t_end: the cycle open there ends on it, whatever k
    sim, row, g, _ = _run(8, steps=10_000, landing=40.0)
    assert sim.time == pytest.approx(40.0, rel=1e-12)
    assert g.steps_left == 0 and g.cycles >= 1


def test_a_run_stopped_inside_a_cycle_is_closed(every_step):
    # 7 steps with k = 4: the second cycle is open after 3 of its steps; closing it gives
    # the final state the gravity impulse of the elapsed time, so its energy matches the
    # every-step run's over the same 7 steps (5.0e-6 against 1.6e-6: 3.5e-6 apart; without
    # the closing impulse the pending half-kick's work would be missing)
    sim1, row1, _, _ = _run(1, steps=7)
    sim, row, g, _ = _run(4, steps=7)
    assert g.steps_left == 0 and g.cycles == 2
    assert abs(row["energy_error"] - row1["energy_error"]) < 1e-5
    assert abs(row["momentum_error"]) < 1e-5


def test_substeps_with_individual_steps_need_gravity_once_per_cycle():
    """With individual steps, k > 1 means the tree every k cycles (gravity.per_cycle, the
    impact's default there); with the field as a rate of each sub-step it is refused."""
    from sph.errors import SceneError
    from sph.scene import load_scene
    with pytest.raises(SceneError, match="gravity.substeps"):
        load_scene("impact", SETS + ["gravity.substeps=2", "time.individual_steps=true",
                                     "gravity.per_cycle=false"])
    scene = load_scene("impact", SETS + ["gravity.substeps=2", "time.individual_steps=true"])
    assert scene["gravity"]["per_cycle"] and scene["gravity"]["substeps"] == 2
    with pytest.raises(SceneError, match="substeps"):
        load_scene("impact", SETS + ["gravity.substeps=0"])
