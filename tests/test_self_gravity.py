"""Self-gravity as a process: the field of a uniform sphere, and a body in equilibrium.

References: the uniform sphere g(r) = -G M r / R^3 inside, -G M / r^2 outside, potential
inside -G M (3 R^2 - r^2) / (2 R^3) (docs/references.md); a self-gravitating body in
lithostatic equilibrium (sph.setup.hydrostatic) must stay put.
"""
import glob
import json
import math
import os

import numpy as np
import pytest

from sph.gravity.tree import GRAVITATIONAL_CONSTANT as G


def _uniform_sphere_sim(n=3000, radius=1.0e4, rho=2000.0, n_probe=200):
    """A Simulation of a uniform ball plus massless probe particles outside it."""
    from sph.setup.bodies import sphere_particles
    from sph.materials import MaterialTable
    from sph.particles import Particles
    from sph.gravity.process import SelfGravity
    from sph.simulation import Simulation

    pos, vol = sphere_particles(radius, n, 3, "shells", seed=3)
    rng = np.random.default_rng(4)
    d = rng.normal(size=(n_probe, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    probes = d * rng.uniform(1.2 * radius, 3.0 * radius, size=n_probe)[:, None]
    p = Particles(n + n_probe)
    p.position[:n] = pos
    p.position[n:] = probes
    p.mass[:n] = rho * vol
    p.density[:] = rho
    p.smoothing_length[:n] = 1.2 * (vol ** (1.0 / 3.0))
    p.smoothing_length[n:] = 1.2 * np.median(vol) ** (1.0 / 3.0)
    materials = MaterialTable([{"name": "gas", "eos": "ideal_gas", "gamma": 5.0 / 3.0,
                                "rho0": rho}])
    proc = SelfGravity(G, 0.5)
    sim = Simulation(p, materials, 3, kernel=0, eta=1.2, processes=[proc])
    return sim, proc, n, radius, float(p.mass.sum())


def test_uniform_sphere_field_through_the_process():
    sim, proc, n, radius, mass = _uniform_sphere_sim()
    sim.acceleration[:] = 0.0
    proc.add_rates(sim)
    x = sim.particles.position
    r = np.linalg.norm(x, axis=1)
    a_r = np.einsum("ij,ij->i", sim.acceleration, x) / r
    h = sim.particles.smoothing_length
    inside = (np.arange(r.size) < n) & (r < radius - 2.0 * h) & (r > 0.2 * radius)
    outside = np.arange(r.size) >= n
    g_in = -G * mass * r[inside] / radius**3
    g_out = -G * mass / r[outside] ** 2
    err_in = np.abs(a_r[inside] / g_in - 1.0)
    err_out = np.abs(a_r[outside] / g_out - 1.0)
    # particle noise of the shells (not the tree: theta = 0.5 gives ~6e-4) sets the inside
    assert np.median(err_in) < 0.01 and err_in.max() < 0.05
    assert np.median(err_out) < 1e-3 and err_out.max() < 5e-3
    # potential inside, and the potential energy of the process vs -3/5 G M^2 / R
    phi = sim.arrays["gravity_potential"][inside]
    phi_exact = -G * mass * (3 * radius**2 - r[inside] ** 2) / (2 * radius**3)
    # softening spreads the surface mass outward by ~h: the potential is ~0.5 % shallower
    assert np.median(np.abs(phi / phi_exact - 1.0)) < 1e-2
    e_exact = -0.6 * G * mass**2 / radius
    assert abs(proc.potential_energy(sim) / e_exact - 1.0) < 0.02
    assert proc.summary(sim)["self_gravity"]["evaluations"] == 1


def test_self_gravity_refuses_2d():
    from sph.run import build_simulation
    from sph.errors import SceneError
    from sph.scene import load_scene
    scene = load_scene("elastic_wave", ["dim=2", "gravity.self_gravity=true",
                                        "initial_conditions.parameters.n_along=40"])
    with pytest.raises(SceneError, match="self-gravity is 3D only"):
        build_simulation(scene)


def _profile_state(path, radius):
    from sph.io.snapshot import read_snapshot
    p, attrs = read_snapshot(path)
    m = p.mass
    com = np.average(p.position, axis=0, weights=m)
    r = np.linalg.norm(p.position - com, axis=1)
    rms_radius = math.sqrt(5.0 / 3.0 * np.average(r**2, weights=m))
    order = np.argsort(r)
    inner = order[np.cumsum(m[order]) / m.sum() < 0.1]
    central_pressure = np.average(p.pressure[inner], weights=m[inner])
    kinetic = 0.5 * float(np.sum(m * np.einsum("ij,ij->i", p.velocity, p.velocity)))
    return float(attrs["time"]), rms_radius, central_pressure, kinetic


def test_hydrostatic_body_stays_put(run_scene_cached):
    """Radius and central pressure within 2 % over ~4 dynamical times; KE << binding energy."""
    summary, out = run_scene_cached("hydrostatic_body")
    assert summary["termination"] == "t_end"
    body = summary["body"]
    t_dyn = body["dynamical_time"]
    assert summary["t_end"] > 4.0 * t_dyn
    files = sorted(glob.glob(os.path.join(out, "snapshot_*.h5"))) + [os.path.join(out, "final.h5")]
    states = [_profile_state(f, body["radius"]) for f in files]
    t0, r0, pc0, _ = states[0]
    binding = body["binding_energy_uniform"]
    for t, radius, pc, kinetic in states[1:]:
        assert abs(radius / r0 - 1.0) < 0.02, (t, radius, r0)
        assert abs(pc / pc0 - 1.0) < 0.02, (t, pc, pc0)
        assert kinetic < 1e-3 * binding, (t, kinetic, binding)
    # the initial central pressure is the lithostatic one (profile P_c, inner-10 % mean below it)
    assert 0.8 * body["central_pressure"] < pc0 < body["central_pressure"]
    assert abs(summary["energy_error"]) < 1e-3
    assert summary["self_gravity"]["evaluations"] == summary["steps"] + 1


def test_tree_reuse_follows_the_scene_keys():
    """gravity.rebuild_* reach the process (sph.run.build_processes passes them): with
    rebuild_interval = 1 every evaluation rebuilds; with the default rule unmoved particles
    reuse the tree, and the reused tree gives the same field bit for bit (same topology, same
    positions)."""
    from sph.gravity.process import SelfGravity
    from sph.run import build_processes
    from sph.scene import load_scene
    scene = load_scene("hydrostatic_body", ["gravity.rebuild_interval=1"])
    assert scene["gravity"]["rebuild_displacement"] == 0.25
    _, built = build_processes(scene, None, None)
    gravity = next(p for p in built if isinstance(p, SelfGravity))
    assert gravity.rebuild_interval == 1 and gravity.rebuild_displacement == 0.25
    for interval, builds in ((1, 2), (0, 1)):
        sim, proc, *_ = _uniform_sphere_sim(n=1000, n_probe=10)
        proc.rebuild_interval = interval
        proc.add_rates(sim)
        first = sim.arrays["gravity_acceleration"].copy()
        proc.add_rates(sim)
        assert proc.solver.builds == builds
        assert np.array_equal(sim.arrays["gravity_acceleration"], first)
        assert proc.summary(sim)["self_gravity"]["tree_builds"] == builds
