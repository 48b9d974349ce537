"""The P-alpha porosity process in the integrator (Jutzi, Benz & Michel 2008).

References and tolerances:
* EOS partial derivatives dP/drho|_u, dP/du|_rho (Tillotson in every region, Murnaghan,
  ideal gas) against central finite differences of the pressure itself: 1e-6 relative
  (the step is 1e-6 relative; the error of a central difference is ~1e-12 of it, the
  floor is round-off ~1e-9);
* uniformly compressed block (1D SPH, v = -eps_dot x, no viscosity): the centre particle
  stays on the quadratic gypsum crush curve alpha_c(P) to 1 % once P > P_e (the kernel
  test reaches 6e-5 with a prescribed rate; here the rates come from the SPH density pass);
  alpha in [1, alpha_0] throughout;
* compaction wave (1D symmetric collision = piston problem): the compacted plateau
  (rho_1, alpha_1, P_1) against the two-wave Rankine-Hugoniot solution on the crush curve
  to 0.5 % (measured 0.1-0.25 %: the residual is the wall heating at the contact and the
  ramp's tail); the precursor state (P_e, rho_e, its velocity) to 0.5 %; the speed of the
  compaction front from the growth of the compacted mass to 3 % (measured +1.4 %: the front
  is a weak shock -- the characteristic speeds on its two sides differ from its speed by
  only ~15 % -- so its ~25-particle ramp is still widening at t_end and moves slightly
  faster than the steady front);
* with strength on, the deviatoric stress rate is the Hooke's-law rate times the porous
  factor f = 1 + (dalpha/drho) rho/alpha (Jutzi et al. 2008 sec. 2.3): 1e-10 relative.
"""
import math

import h5py
import numpy as np
import pytest

from sph import eos
from sph.materials import (EOS_IDEAL_GAS, EOS_MURNAGHAN, EOS_TILLOTSON, P_E, P_S,
                           POROSITY_PALPHA_QUADRATIC, SHEAR_MODULUS)
from sph.particles import Particles
from sph.porosity.p_alpha import crush_curve_distention
from sph.run import build_simulation, run_scene
from sph.scene import build_materials, load_scene


def _fd_check(code, row, rho, u):
    p, dpdrho, dpdu = eos.pressure_derivatives(code, row, rho, u)
    p_ref, _ = eos.pressure_sound_speed(code, row, rho, u)
    assert p == pytest.approx(p_ref, rel=1e-14, abs=1e-6)
    hr = 1e-6 * rho
    fd_rho = (eos.pressure_derivatives(code, row, rho + hr, u)[0]
              - eos.pressure_derivatives(code, row, rho - hr, u)[0]) / (2 * hr)
    assert dpdrho == pytest.approx(fd_rho, rel=1e-6, abs=1e-6 * abs(p / rho) + 1e-9)
    if u > 0:
        hu = 1e-6 * u
        fd_u = (eos.pressure_derivatives(code, row, rho, u + hu)[0]
                - eos.pressure_derivatives(code, row, rho, u - hu)[0]) / (2 * hu)
        assert dpdu == pytest.approx(fd_u, rel=1e-6, abs=1e-9 * rho)


@pytest.mark.parametrize("eta,u", [(1.3, 1e5), (1.0001, 0.0), (0.95, 1e3),   # compressed, cold
                                   (0.8, 1e7), (0.5, 3e7),                      # partial, hot
                                   (0.95, 1e7)])
def test_eos_derivatives_against_finite_differences(eta, u):
    from sph.materials.library import params_row
    row = params_row("basalt")
    _fd_check(EOS_TILLOTSON, row, eta * 2700.0, u)


def test_eos_derivatives_murnaghan_and_ideal_gas():
    from sph.materials.library import params_row
    _fd_check(EOS_MURNAGHAN, params_row("rubber"), 1.05 * params_row("rubber")[0], 0.0)
    _fd_check(EOS_IDEAL_GAS, params_row("ideal_gas"), 1.3, 2.0e5)


def block_simulation(strain_rate=2.0e4, length=0.3, n=600, strength=False):
    overrides = ["artificial_viscosity.alpha=0", "artificial_viscosity.beta=0",
                 "output.snapshots=false"]
    if strength:
        overrides.append("strength.enabled=true")
    scene = load_scene("compaction", overrides)
    materials = build_materials(scene)
    from sph.materials import ALPHA_0, RHO0
    rho = materials.params[0, RHO0] / materials.params[0, ALPHA_0]
    dx = length / n
    x = dx * (np.arange(n) + 0.5) - 0.5 * length
    p = Particles(n)
    p.set("position", x[:, None])
    p.mass[:] = rho * dx
    p.density[:] = rho
    p.velocity[:, 0] = -strain_rate * x
    return build_simulation(scene, particles=p)


def test_uniformly_compressed_block_follows_crush_curve():
    sim = block_simulation()
    row = sim.materials.params[0]
    alpha_0 = sim.particles.distention.max()
    sim.initialise()
    checked = 0
    worst = 0.0
    while sim.time < 2.2e-5:
        sim.step()
        p = sim.particles
        assert p.distention.min() >= 1.0 and p.distention.max() <= alpha_0
        centre = int(np.argmin(np.abs(p.position[:, 0])))
        pressure = p.pressure[centre]
        if pressure > 1.05 * row[P_E]:
            alpha_c = crush_curve_distention(POROSITY_PALPHA_QUADRATIC, row, pressure)
            worst = max(worst, abs(p.distention[centre] / alpha_c - 1.0))
            checked += 1
    centre = int(np.argmin(np.abs(sim.particles.position[:, 0])))
    assert sim.particles.distention[centre] < 1.6, "compress far along the curve"
    assert checked > 50
    assert worst < 0.01, worst


def test_porous_factor_scales_deviatoric_stress_rate():
    sim = block_simulation(strength=True)
    sim.initialise()
    for _ in range(150):
        sim.step()
    sim.compute_rates()
    p = sim.particles
    centre = int(np.argmin(np.abs(p.position[:, 0])))
    grad = sim.arrays["velocity_gradient"][centre]
    shear = sim.materials.params[0, SHEAR_MODULUS]
    hooke_xx = 2.0 * shear * (grad[0, 0] - np.trace(grad) / 3.0)   # no rotation in 1D
    factor = sim.arrays["stress_rate_porous_factor"][centre]
    assert 0.0 < factor < 0.9          # compacting on the crush curve: a real reduction
    assert sim.arrays["stress_rate"][centre, 0, 0] == pytest.approx(factor * hooke_xx,
                                                                    rel=1e-10)


@pytest.fixture(scope="module")
def compaction_run(tmp_path_factory):
    scene = load_scene("compaction")
    folder = tmp_path_factory.mktemp("compaction")
    summary = run_scene(scene, str(folder))
    return summary, folder


def _state(path):
    with h5py.File(path) as f:
        g = f["particles"]
        out = {k: g[k][:] for k in ("density", "distention", "pressure", "mass")}
        out["x"] = g["position"][:, 0]
        out["v"] = g["velocity"][:, 0]
        out["time"] = float(f.attrs["time"])
    order = np.argsort(out["x"])
    return {k: (v[order] if isinstance(v, np.ndarray) else v) for k, v in out.items()}


def test_compaction_wave_against_jump_conditions(compaction_run):
    summary, folder = compaction_run
    sol = summary["compaction"]
    assert summary["termination"] == "t_end"
    assert sol["release_arrival_time"] > summary["t_end"]     # ends still unfelt
    assert abs(summary["momentum_error"]) < 1e-12
    assert abs(summary["energy_error"]) < 1e-3
    final = _state(folder / "final.h5")
    alpha_0 = sol["alpha_0"]
    assert final["distention"].min() >= 1.0 and final["distention"].max() <= alpha_0 + 1e-12
    right = final["x"] > 0
    # the plateau: the compacted material between 2 and 12 particle spacings from the
    # contact plane (excluding the wall-heating layer at the contact)
    dx = 0.15 / 375
    plateau = right & (final["x"] > 2 * dx) & (final["x"] < 12 * dx)
    for key, name in (("density", "rho_1"), ("distention", "alpha_1"), ("pressure", "P_1")):
        assert np.mean(final[key][plateau]) == pytest.approx(sol[name], rel=5e-3), key
    assert np.max(np.abs(final["v"][plateau])) < 0.01 * 250.0
    # the precursor state, between the compaction front and the precursor head
    ahead = right & (final["x"] > 0.04) & (final["x"] < 0.06)
    assert np.mean(final["pressure"][ahead]) == pytest.approx(sol["P_e"], rel=5e-3)
    assert np.mean(final["density"][ahead]) == pytest.approx(sol["rho_e"], rel=5e-3)
    assert np.mean(final["v"][ahead]) == pytest.approx(-(250.0 - sol["dv_e"]), rel=5e-3)
    # front speed: the compacted mass sum m (alpha_0 - alpha)/(alpha_0 - alpha_1) grows
    # at rho_1 * front_speed for a steady wave
    times, lengths = [], []
    for name in ("snapshot_0001.h5", "snapshot_0002.h5", "final.h5"):
        s = _state(folder / name)
        r = s["x"] > 0
        compacted = np.sum(s["mass"][r] * (alpha_0 - s["distention"][r])
                           / (alpha_0 - sol["alpha_1"]))
        times.append(s["time"])
        lengths.append(compacted / sol["rho_1"])
    speed = np.polyfit(times, lengths, 1)[0]
    assert speed == pytest.approx(sol["front_speed"], rel=0.03)
