"""SPH hydrodynamics core against analytic solutions and conservation laws."""
import json
import subprocess
import sys

import h5py
import numpy as np
import pytest
import yaml

from sph.analysis.analytic import sedov_shock_radius, sod_l1_density_error
from sph.errors import SceneError
from sph.scene import load_scene
from sph.io.snapshot import read_snapshot

SOD_QUIET = ["output.snapshots=false"]


def test_sod_converges_to_exact_riemann_solution(run_scene_cached):
    """L1 density error against the exact solution (Toro 2009) in |x| < 0.5 at t = 0.2.

    Measured (cubic spline, eta = 1, alpha = 1, beta = 2): 0.0074 (200 particles left of
    the interface), 0.0037 (400), 0.0019 (800). SPH with artificial viscosity converges at
    first order at the discontinuities; the tolerances are 30 % above the measured values,
    and the error must fall by at least 40 % from 400 to 800 (measured 49 %). At the old
    eta = 1.2 (0.0100, 0.0059, 0.0041) it fell by 31 %: the lattice error of that eta
    (docs/shocks.md) is a floor that this check catches.
    """
    errors = {}
    for n in (200, 400, 800):
        summary, out = run_scene_cached("sod", SOD_QUIET + [f"initial_conditions.parameters.n_left={n}"])
        assert summary["termination"] == "t_end"
        errors[n] = sod_l1_density_error(str(out / "final.h5"))
    assert errors[200] < 0.0096
    assert errors[400] < 0.0048
    assert errors[800] < 0.0025
    assert errors[800] < 0.6 * errors[400]


def velocity_total_variation_excess(snapshot_path, x_range=(-0.5, 0.5)):
    """Total variation of the SPH velocity in x_range beyond that of the exact solution.

    The exact Sod velocity rises monotonically through the rarefaction to u* = 0.92745,
    stays flat to the shock and drops to 0 there: its total variation is 2 u*. Every
    post-shock (and post-rarefaction) oscillation of amplitude a adds 2 a, so the excess,
    relative to 2 u*, measures the ringing that the artificial viscosity must damp.
    """
    from sph.analysis.analytic import riemann_exact
    particles, attrs = read_snapshot(snapshot_path)
    order = np.argsort(particles.position[:, 0])
    x = particles.position[order, 0]
    v = particles.velocity[order, 0]
    sel = (x > x_range[0]) & (x < x_range[1])
    _, v_exact, _ = riemann_exact(x[sel], float(attrs["time"]), (1.0, 0.0, 1.0),
                                  (0.125, 0.0, 0.1), 1.4)
    exact = np.sum(np.abs(np.diff(v_exact)))
    return float((np.sum(np.abs(np.diff(v[sel]))) - exact) / exact)


def test_sod_artificial_viscosity_damps_post_shock_oscillations(run_scene_cached):
    """The linear AV term (alpha) damps the velocity oscillations behind the shock and the
    rarefaction; the L1 density error alone does not see it (with alpha halved it is even
    smaller: 0.0065 / 0.0031 at 200 / 400 particles, because the quadratic beta term still
    holds the shock).

    Measured, total variation of v in |x| < 0.5 beyond the exact 2 u* (relative), at the
    scene's eta = 1: alpha = 1: 1.1 % (200 particles left of the interface), 1.7 % (400),
    1.1 % (800); alpha = 0.5 (beta = 2 kept): 4.8 %, 3.8 %, 2.5 % -- with alpha halved the
    region between contact and shock rings. Bound 3 %: 75 % above the worst alpha = 1 value
    and below both alpha = 0.5 values at the tested resolutions, so this check fails when
    alpha is halved (checked: 4.8 % and 3.8 %, both > 3 %). (At the old eta = 1.2, with the
    bound 5 %: 2.8 %, 3.6 %, 3.0 % and 9.8 %, 6.6 %, 5.9 %.)
    """
    for n in (200, 400):
        _, out = run_scene_cached("sod", SOD_QUIET + [f"initial_conditions.parameters.n_left={n}"])
        assert velocity_total_variation_excess(str(out / "final.h5")) < 0.03, n


def test_sod_conservation(run_scene_cached):
    summary, _ = run_scene_cached("sod", SOD_QUIET + ["initial_conditions.parameters.n_left=400"])
    # pairwise-antisymmetric forces: momentum conserved to round-off (1e-16 x N x steps)
    assert summary["momentum_error"] < 1e-12
    # KDK with predicted rates: measured drift -2.6e-6 of the total energy (eta = 1); bound 1e-4
    assert abs(summary["energy_error"]) < 1e-4
    assert summary["mass_error"] == 0.0


def sedov_peak_radius(particles):
    """Radius of the maximum of the spherically averaged density profile.

    The profile is a Gaussian-weighted average of the particle densities (sigma = half the
    lattice spacing), which removes the noise of the lattice shells without moving the peak.
    """
    r = np.linalg.norm(particles.position, axis=1)
    spacing = (particles.mass[0] / particles.density.max()) ** (1 / 3)
    sigma = 0.5 * (particles.mass[0] / 1.0) ** (1 / 3)
    radii = np.linspace(0.1, 0.48, 381)
    w = np.exp(-0.5 * ((r[None, :] - radii[:, None]) / sigma) ** 2)
    profile = (w * particles.density[None, :]).sum(axis=1) / w.sum(axis=1)
    return radii[np.argmax(profile)], spacing


def test_sedov_shock_radius(run_scene_cached):
    """Shock radius against R = 1.152 (E t^2 / rho)^(1/5) (gamma = 5/3), within 5 %, at the
    scene's defaults (32^3 particles: a user running `sph run sedov` gets this accuracy).

    The shock is located at the peak of the averaged density profile. SPH spreads the
    shock over ~2h and its density peak trails the true front: measured 0.952 R at
    32^3 particles (0.90-0.93 R at 16^3-24^3, see benchmarks/README.md), so 32^3 is
    the smallest lattice that meets the 5 % goal.
    """
    summary, out = run_scene_cached("sedov", ["output.snapshots=false"])
    particles, attrs = read_snapshot(str(out / "final.h5"))
    r_peak, _ = sedov_peak_radius(particles)
    r_exact = sedov_shock_radius(1.0, 1.0, float(attrs["time"]), 5.0 / 3.0)
    assert abs(r_peak - r_exact) / r_exact < 0.05
    assert summary["momentum_error"] < 1e-12
    # measured energy drift -7e-4 (the blast starts from a tiny hot region); bound 3e-3
    assert abs(summary["energy_error"]) < 3e-3


@pytest.mark.slow
def test_sedov_shock_radius_at_64_cubed():
    """Issue 23's goal: Sedov's shock radius within 2 % at 64^3. With individual time steps
    (the blast's hot centre and cold ambient spread the steps over 6 levels; 112 s on one
    loaded thread instead of the hours of global steps, docs/shocks.md) the density peak
    sits at 0.981 R (measured -1.9 %; 0.952 at 32^3, 0.903 at 16^3: first order). Energy:
    measured -2.9e-3 (individual steps: the time-integration error of the sub-steps at the
    blast's start; -9.4e-4 at 32^3); bound 5e-3."""
    import tempfile
    from sph.io.snapshot import read_snapshot
    from sph.run import run_scene
    scene = load_scene("sedov", ["output.snapshots=false", "time.individual_steps=true",
                                 "initial_conditions.parameters.n_per_side=64"])
    with tempfile.TemporaryDirectory() as out:
        summary = run_scene(scene, out)
        particles, attrs = read_snapshot(f"{out}/final.h5")
    r_peak, _ = sedov_peak_radius(particles)
    r_exact = sedov_shock_radius(1.0, 1.0, float(attrs["time"]), 5.0 / 3.0)
    assert abs(r_peak - r_exact) / r_exact < 0.02
    assert abs(summary["energy_error"]) < 5e-3


@pytest.mark.parametrize("override,key", [
    ("initial_conditions.parameters.left.density=-1", "initial_conditions.parameters.left.density"),
    ("materials.gas.gamma=0.9", "materials.gas.gamma"),
    ("stop.t_end=-1", "stop.t_end"),
    ("smoothing.etaa=1.2", "smoothing"),
    ("dim=4", "dim"),
    ("materials.gas.no_such_parameter=3", "materials.gas.no_such_parameter"),
    ("initial_conditions.parameters.n_leftt=3", "initial_conditions.parameters"),
])
def test_bad_scene_names_the_key(override, key):
    with pytest.raises(SceneError) as info:
        load_scene("sod", [override])
    assert key in str(info.value)


def test_snapshot_schema_and_restart_from_snapshot(run_scene_cached, tmp_path):
    summary, out = run_scene_cached("sod", SOD_QUIET + ["initial_conditions.parameters.n_left=200"])
    final = out / "final.h5"
    with h5py.File(final, "r") as f:
        assert f.attrs["units"] == "SI" and int(f.attrs["dim"]) == 1
        yaml.safe_load(f.attrs["scene"])
        for name in ("id", "position", "velocity", "mass", "density", "specific_internal_energy",
                     "pressure", "smoothing_length", "material_id", "sound_speed"):
            dset = f["particles"][name]
            assert "units" in dset.attrs and "description" in dset.attrs
        assert f["particles/position"].shape[1] == 1
        assert "gas" in f["materials"]
    # a scene can start from that file (initial_conditions: path.h5)
    scene = load_scene("sod", ["output.snapshots=false", f"initial_conditions={final}",
                               "stop.t_end=0.21"])
    from sph.run import run_scene
    s2 = run_scene(scene, str(tmp_path / "continued"))
    assert s2["termination"] == "t_end" and s2["n_particles"] == summary["n_particles"]


def test_summary_keys(run_scene_cached):
    summary, out = run_scene_cached("sod", SOD_QUIET + ["initial_conditions.parameters.n_left=200"])
    on_disk = json.loads((out / "summary.json").read_text())
    for key in ("n_particles", "dim", "steps", "t_end", "wall_time_s", "termination",
                "energy_error", "momentum_error", "pair_interactions_per_s"):
        assert key in on_disk
    assert on_disk["time_step_limiters"]
    # the rates count the steps this run made: the loop is part of the wall time, so
    # particle-steps/s can only be at or above N * steps / wall time (it once read 0 for
    # every fresh run: the step count at the start, 0, was taken for "unset")
    assert on_disk["steps"] > 0
    assert (on_disk["particle_steps_per_s"] * on_disk["wall_time_s"]
            >= on_disk["n_particles"] * on_disk["steps"] * (1 - 1e-9))


def test_cli_scenes_and_inspect(run_scene_cached):
    out = subprocess.run([sys.executable, "-m", "sph.cli", "scenes"], capture_output=True,
                         text=True, check=True).stdout
    assert "sod" in out and "sedov" in out
    _, run_dir = run_scene_cached("sod", SOD_QUIET + ["initial_conditions.parameters.n_left=200"])
    out = subprocess.run([sys.executable, "-m", "sph.cli", "inspect", str(run_dir / "final.h5")],
                         capture_output=True, text=True, check=True).stdout
    assert "density" in out and "N = " in out


def test_neighbour_skin_changes_nothing_but_round_off():
    # a Verlet skin only changes which lists are reused; every sum runs over the same pairs
    # inside the support, in another order. After 30 steps of a 3D blast wave the states
    # agree to 1e-9 relative (round-off, amplified a little by the flow), the list was
    # rebuilt fewer times, and the pair count is that of the pairs inside the support.
    from sph.run import build_simulation
    sims = []
    for skin in (0.0, 0.2):
        scene = load_scene("sedov", ["initial_conditions.parameters.n_per_side=12",
                                     f"smoothing.neighbour_skin={skin}"])
        sim = build_simulation(scene)
        sim.initialise()
        for _ in range(30):
            sim.step()
        sims.append(sim)
    a, b = sims
    assert b.neighbours.builds < a.neighbours.builds
    assert b.pair_interactions == a.pair_interactions
    # the spatial re-sort follows the last build, so compare particle by particle id
    ia = np.argsort(a.particles.id)
    ib = np.argsort(b.particles.id)
    assert np.array_equal(a.pair_count[ia], b.pair_count[ib])
    for name in ("position", "velocity", "density", "specific_internal_energy"):
        x, y = a.particles.fields[name][ia], b.particles.fields[name][ib]
        assert np.max(np.abs(x - y)) <= 1e-9 * np.max(np.abs(x)), name
