"""Individual (hierarchical, power-of-two) time steps (sph.individual_steps).

The same analytic checks and tolerances as the global step (tests/test_hydro_core.py), the
scheme's own invariants (one level = the global step bit for bit; a woken particle makes an
exact kick-drift-kick step of the shortened length; the Saitoh & Makino level contrast),
conservation, and a bitwise resume.
"""
import os

import h5py
import numpy as np
import pytest

from sph.analysis.analytic import sedov_shock_radius, sod_l1_density_error
from sph.errors import SceneError
from sph.io.snapshot import read_snapshot
from sph.scene import load_scene

INDIVIDUAL = ["time.individual_steps=true"]
SOD_QUIET = ["output.snapshots=false"]


def _sim(scene_name, sets):
    from sph.run import build_simulation
    sim = build_simulation(load_scene(scene_name, sets))
    sim.initialise()
    return sim


def test_one_level_is_the_global_step_bit_for_bit():
    """max_level = 0 puts every particle on level 0 (the Sod tube needs no finer one here):
    the cycle is then the global kick-drift-kick step, and the arithmetic is the same."""
    sets = SOD_QUIET + ["initial_conditions.parameters.n_left=100"]
    a = _sim("sod", sets)
    b = _sim("sod", sets + INDIVIDUAL + ["time.max_level=0"])
    for _ in range(15):
        a.step()
        b.step()
    assert int(b.stepper.level_updates[1:].sum()) == 0
    assert a.time == b.time
    for name, value in a.particles.fields.items():
        assert np.array_equal(value, b.particles.fields[name]), name


def test_sod_with_individual_steps(run_scene_cached):
    """The Sod tolerances of test_hydro_core (30 % above the global step's measured L1
    errors 0.0074 / 0.0037 at the scene's eta = 1); measured with individual steps: 0.0073
    (200) and 0.0037 (400). (At the old eta = 1.2: 0.0101 and 0.0060 against 0.0100 and
    0.0059.)
    """
    errors = {}
    for n in (200, 400):
        summary, out = run_scene_cached(
            "sod", SOD_QUIET + INDIVIDUAL + [f"initial_conditions.parameters.n_left={n}"])
        assert summary["termination"] == "t_end"
        errors[n] = sod_l1_density_error(str(out / "final.h5"))
        steps = summary["individual_steps"]
        # several levels in use, and fewer particle updates than sub-steps x N
        assert len(steps["particle_updates_per_level"]) >= 3
        assert steps["active_fraction"] < 0.9
        # measured -1.1e-5 (200) and 4.6e-6 (400) at eta = 1: the global step's bound 1e-4
        assert abs(summary["energy_error"]) < 1e-4
        # a pair's impulses act over the two particles' own steps, so momentum is conserved
        # to the time-integration error, not to round-off: measured 5.3e-4 (200) and
        # 3.3e-4 (400) of sum m|v| at eta = 1 (1.1e-4 and 7.9e-5 at the old eta = 1.2),
        # falling with the step; bound 1e-3
        assert summary["momentum_error"] < 1e-3
        assert summary["mass_error"] == 0.0
    assert errors[200] < 0.0096
    assert errors[400] < 0.0048
    assert errors[400] < 0.75 * errors[200]


def _sedov(run_scene_cached, n, sets):
    from test_hydro_core import sedov_peak_radius
    summary, out = run_scene_cached("sedov", ["output.snapshots=false",
                                              f"initial_conditions.parameters.n_per_side={n}"]
                                    + sets)
    particles, attrs = read_snapshot(str(out / "final.h5"))
    r_peak, _ = sedov_peak_radius(particles)
    return summary, r_peak / sedov_shock_radius(1.0, 1.0, float(attrs["time"]), 5.0 / 3.0)


def test_sedov_individual_steps_agree_with_global(run_scene_cached):
    """16^3 lattice: the shock radius with individual steps against the global step's.

    Measured r_peak / R = 0.9034 (global) and 0.9005 (individual): within 1 %. The cold
    ambient gas takes far longer steps than the hot centre, so most particles are inactive
    in most sub-steps (measured active fraction 0.22; bound 0.5).
    """
    glob, r_global = _sedov(run_scene_cached, 16, [])
    ind, r_individual = _sedov(run_scene_cached, 16, INDIVIDUAL)
    assert abs(r_individual - r_global) < 0.01 * r_global
    assert ind["individual_steps"]["active_fraction"] < 0.5
    # spherical symmetry: momentum stays at round-off of the (growing) scale
    assert ind["momentum_error"] < 1e-9
    # measured -1.1e-3 (global: -6e-4); the global test's bound 3e-3
    assert abs(ind["energy_error"]) < 3e-3


@pytest.mark.slow
def test_sedov_shock_radius_individual_steps(run_scene_cached):
    """The 32^3 check of test_hydro_core.test_sedov_shock_radius (within 5 %)."""
    summary, ratio = _sedov(run_scene_cached, 32, INDIVIDUAL)
    assert abs(ratio - 1.0) < 0.05
    assert abs(summary["energy_error"]) < 3e-3


def test_woken_particle_makes_an_exact_shortened_step():
    """Constant acceleration: kick-drift-kick is exact, x = x0 + v0 t + a t^2 / 2. A particle
    opened on a step of 16 ticks and woken at tick 4 to end at tick 8 (corrected opening
    kick and drift) must land on the parabola at tick 8, to round-off."""
    from sph.individual_steps import half_kick, shorten_drift, shorten_steps
    from sph.integrator import drift
    dt_tick = 0.25
    x = np.zeros((1, 3))
    v = np.array([[1.0, -2.0, 0.5]])
    a = np.array([[3.0, 1.0, -4.0]])
    x0, v0 = x.copy(), v.copy()
    one = np.array([0])
    begin = np.array([0])
    length = np.array([16])
    v_half = np.empty_like(v)
    half_kick(v_half, v, a, one, length, dt_tick)
    drift(x, v_half, 4 * dt_tick)
    new_length = np.array([8])
    shorten_steps(one, length, new_length, dt_tick, v_half, a)
    shorten_drift(one, length, new_length, begin, 4, dt_tick, x, a)
    drift(x, v_half, 4 * dt_tick)
    half_kick(v, v_half, a, one, new_length, dt_tick)
    t = 8 * dt_tick
    assert np.allclose(x, x0 + v0 * t + 0.5 * a * t * t, rtol=0, atol=1e-14)
    assert np.allclose(v, v0 + a * t, rtol=0, atol=1e-14)


def test_level_contrast_is_limited():
    """A chain of particles, one of which gets a step 2^6 times shorter than the rest: after
    the Saitoh & Makino limiter no neighbour pair differs by more than max_level_difference
    levels, and a woken particle's step ends at the next tick of its new level."""
    from sph.individual_steps import CYCLE_TICKS, limit_level_contrast
    from sph.kernels import SUPPORT
    n = 20
    position = np.zeros((n, 3))
    position[:, 0] = np.arange(n, dtype=float)
    h = np.full(n, 0.6)          # support 2h = 1.2: nearest neighbours only
    neighbours = np.zeros(3 * n, dtype=np.int32)           # rows of 2 entries and a spare
    start = 3 * np.arange(n + 1)
    count = np.zeros(n, dtype=np.int64)
    for i in range(n):
        for j in (i - 1, i + 1):
            if 0 <= j < n:
                neighbours[start[i] + count[i]] = j
                count[i] += 1
    level = np.full(n, 2, dtype=np.int64)
    level[10] = 8
    tick = 3 * (CYCLE_TICKS >> 8)          # particle 10 starts a new step here
    begin = np.zeros(n, dtype=np.int64)
    begin[10] = tick
    length = CYCLE_TICKS >> level
    new_length = length.copy()
    starts_now = np.zeros(n, dtype=np.bool_)
    starts_now[10] = True
    limit_level_contrast(np.array([10]), starts_now, tick, 2, level, begin, new_length,
                         position, h, neighbours, start, count, SUPPORT)
    assert np.all(np.abs(np.diff(level)) <= 2)
    assert level[9] == 6 and level[8] == 4 and level[7] == 2
    step6 = CYCLE_TICKS >> 6
    assert new_length[9] == (tick // step6 + 1) * step6      # the next tick of level 6
    assert new_length[7] == length[7]                         # not woken


# a porous, cohesive, intact target (Jutzi 2015 target 4: strength with the pressure-dependent
# yield, Grady-Kipp damage, P-alpha compaction) hit at 3 km/s: every solid process at once
SOLID_IMPACT = ["impact.target_type=friction_crushing_cohesion", "impact.n_target=400",
                "impact.target_radius=1000", "impact.projectile_radius=200",
                "impact.angle_deg=30", "gravity.substeps=1", "output.snapshots=false"]


def test_one_level_is_the_global_step_bit_for_bit_for_solids():
    """Strength, damage, porosity and self-gravity: with max_level = 0 the cycle is the
    global step (the per-particle damage and distention limiters give the same shortest
    step as the global caps), bit for bit, through contact."""
    base = SOLID_IMPACT[:-1]
    a = _sim("impact", base)
    # gravity as a rate (per_cycle off): the global step's arithmetic
    b = _sim("impact", base + INDIVIDUAL + ["time.max_level=0", "gravity.per_cycle=false"])
    for _ in range(30):
        a.step()
        b.step()
    assert int(b.stepper.level_updates[1:].sum()) == 0
    assert a.time == b.time
    assert float(np.max(a.particles.damage)) > 0.0      # damage has started
    for name, value in a.particles.fields.items():
        assert np.array_equal(value, b.particles.fields[name]), name


def test_solid_impact_individual_steps_agree_with_global(run_scene_cached):
    """The target-4 impact above to t = 0.3 s, while damage is still growing (mean D ~ 0.44).

    Measured (global / individual / global at half the Courant number): mean damage 0.4371 /
    0.4285 / 0.4369; fully damaged mass 0.345 / 0.337 / 0.347; mass-weighted distention
    2.0542 / 2.0553 / 2.0544; projectile kinetic-energy fraction 0.3263 / 0.3262 / 0.3262.
    Individual steps delay damage growth slightly (a particle's own damage rate limits only
    its own step, so a flaw that activates mid-step acts at the step's end): 0.009 in mean D,
    inside the flaw-seed scatter of the mean damage on an impact, 0.003-0.014
    (benchmarks/impact/README.md, dt-convergence study); bound 0.02. Distention: bound 1e-3
    relative (measured 5e-4); kinetic-energy fraction: bound 0.005 (measured 1e-4).
    """
    glob, _ = run_scene_cached("impact", SOLID_IMPACT + ["stop.t_end=0.3"])
    ind, _ = run_scene_cached("impact", SOLID_IMPACT + ["stop.t_end=0.3"] + INDIVIDUAL)
    assert glob["termination"] == ind["termination"] == "t_end"
    assert abs(ind["damage"]["mean_damage"] - glob["damage"]["mean_damage"]) < 0.02
    assert 0.2 < glob["damage"]["mean_damage"] < 0.8       # mid-growth, not saturated
    rel = (ind["porosity"]["mass_weighted_distention"]
           / glob["porosity"]["mass_weighted_distention"] - 1.0)
    assert abs(rel) < 1e-3
    assert abs(ind["outcome"]["projectile_kinetic_energy_fraction"]
               - glob["outcome"]["projectile_kinetic_energy_fraction"]) < 0.005
    steps = ind["individual_steps"]
    # the shocked region takes the short steps: measured active fraction 0.33 and 0.44 of the
    # global run's pair interactions
    assert steps["active_fraction"] < 0.5
    assert len(steps["particle_updates_per_level"]) >= 3
    assert ind["pair_interactions"] < 0.6 * glob["pair_interactions"]
    # conservation: measured energy 2.4e-4 (global 2.3e-5), momentum 5.8e-4 of sum m|v|
    # (global 1e-10: a pair's impulses act over the two particles' own steps, so momentum is
    # conserved to the integration error); bounds 1e-3 and 2e-3
    assert abs(ind["energy_error"]) < 1e-3
    assert ind["momentum_error"] < 2e-3
    assert ind["mass_error"] == 0.0


def test_gravity_once_per_cycle_agrees_with_gravity_per_sub_step(tmp_path):
    """gravity.per_cycle: the tree at the cycle ends only, as two impulses, against gravity
    as a rate of the active particles at every sub-step. The Fig. 4 geometry (R_t = 100 km,
    hydro, 3 km/s, 45 deg) at 300 target particles to t = 200 s, where the debris moves at
    ~10^2 m/s against an escape speed of 85 m/s, so gravity shapes the velocities.

    Measured: rms velocity difference 9.6e-5 of the rms speed (bound 1e-3, an order of
    magnitude above: the trapezoid impulses differ from the per-sub-step field by
    O(Delta^2) of the gravity's variation); energy error 1.2e-4 against 0.9e-4 (bound the
    global step's 1e-3); 38 tree evaluations against 100. With the tree every 4 cycles
    (gravity.substeps: 4): rms difference 3.5e-4, energy error 0.9e-4, 11 evaluations
    (at 8 cycles, not tested: 9.1e-4, 1.4e-4, 6).
    """
    from sph.run import run_scene
    base = ["impact.target_type=hydro", "impact.n_target=300", "impact.target_radius=100000",
            "impact.projectile_radius=27000", "impact.angle_deg=45", "impact.speed=3000",
            "stop.t_end=200", "output.snapshots=false"] + INDIVIDUAL
    runs = {}
    for name, extra in (("rate", ["gravity.per_cycle=false"]),
                        ("cycle", ["gravity.per_cycle=true"]),
                        ("four_cycles", ["gravity.per_cycle=true", "gravity.substeps=4"])):
        out = tmp_path / name
        summary = run_scene(load_scene("impact", base + extra), str(out))
        particles, _ = read_snapshot(str(out / "final.h5"))
        order = np.argsort(particles.id)
        runs[name] = (summary, particles.velocity[order])
    rate, v_rate = runs["rate"]
    cycle, v_cycle = runs["cycle"]
    assert rate["t_end"] == cycle["t_end"] == 200.0
    rms = np.sqrt(np.mean(np.sum(v_rate ** 2, axis=1)))
    assert np.sqrt(np.mean(np.sum((v_cycle - v_rate) ** 2, axis=1))) < 1e-3 * rms
    assert abs(cycle["energy_error"]) < 1e-3
    assert cycle["momentum_error"] < 2e-3
    gravity = cycle["self_gravity"]
    assert gravity["per_cycle"] and gravity["cycles"] == cycle["steps"]
    # one evaluation per cycle (and one at t = 0), fewer than one per sub-step
    assert gravity["evaluations"] == cycle["steps"] + 1
    assert gravity["evaluations"] < 0.5 * rate["self_gravity"]["evaluations"]
    # the tree every 4 cycles (gravity.substeps: 4): same bounds; one evaluation per
    # interval of 4 cycles, plus t = 0 and an interval closed early on landing at t_end
    four, v_four = runs["four_cycles"]
    assert four["t_end"] == 200.0
    assert np.sqrt(np.mean(np.sum((v_four - v_rate) ** 2, axis=1))) < 1e-3 * rms
    assert abs(four["energy_error"]) < 1e-3
    assert four["momentum_error"] < 2e-3
    g4 = four["self_gravity"]
    assert g4["cycles"] == -(-four["steps"] // 4)
    assert g4["evaluations"] == g4["cycles"] + 1


def test_gravity_per_cycle_needs_individual_steps():
    with pytest.raises(SceneError, match="gravity.per_cycle"):
        load_scene("impact", ["impact.n_target=300", "gravity.per_cycle=true"])


def _fields(path):
    with h5py.File(path, "r") as f:
        out = {name: d[()] for name, d in f["particles"].items()}
        out["time"] = f.attrs["time"]
    return out


@pytest.mark.parametrize("target_type, gravity, substeps",
                         [("hydro", "false", 1), ("friction_crushing_cohesion", "false", 1),
                          ("friction", "true", 1), ("hydro", "true", 4)])
def test_resume_is_bitwise_with_individual_steps(tmp_path, target_type, gravity, substeps):
    """An impact with self-gravity on individual steps -- the hydro target (continuity
    density, the fluid scheme) and target 4 (the solid scheme with damage and porosity) --
    killed after a checkpoint and resumed: the end state is the same bit for bit
    (checkpoints fall between cycles, where every particle is synchronised; the levels and
    particle steps are registered arrays); with gravity once per cycle too (no cycle is
    open between cycles), and with the tree every 4 cycles, where the checkpoints (every 5
    cycles) fall inside an open gravity interval."""
    from sph.cli import main
    from sph.run import run_scene
    from sph.scene import scene_to_yaml
    sets = [f"impact.target_type={target_type}", "impact.n_target=300",
            f"gravity.per_cycle={gravity}", f"gravity.substeps={substeps}",
            "impact.projectile_radius=3000", "impact.angle_deg=30",
            "output.checkpoint_interval_steps=5", "output.diagnostics_interval_steps=5",
            "stop.settle.window=0.5", "stop.settle.t_min=0.5",
            "stop.settle.velocity_tolerance=1e-12"] + INDIVIDUAL

    def run(out, steps):
        scene = load_scene("impact", sets + [f"stop.max_steps={steps}"])
        os.makedirs(out, exist_ok=True)
        with open(os.path.join(out, "scene.yaml"), "w") as f:
            f.write(scene_to_yaml(scene))
        return run_scene(scene, out)

    full, killed = str(tmp_path / "full"), str(tmp_path / "killed")
    a = run(full, 24)
    b = run(killed, 17)
    assert b["steps"] == 17
    assert a["individual_steps"]["sub_steps"] > a["steps"]
    os.remove(os.path.join(killed, "final.h5"))
    assert main(["run", "--resume", killed, "--set", "stop.max_steps=24"]) == 0
    fa = _fields(os.path.join(full, "final.h5"))
    fb = _fields(os.path.join(killed, "final.h5"))
    assert set(fa) == set(fb)
    for name in fa:
        assert np.array_equal(fa[name], fb[name]), name
