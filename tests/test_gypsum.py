"""Gypsum impacts of Okamoto & Arakawa (2009), Jutzi (2015) Table 1, end to end at low
resolution (the published fragment masses need the benchmark resolutions and run times;
see benchmarks/gypsum/README.md).

References and tolerances:
* set-up against Table 1: target mass exact to rounding (1e-12), bulk density
  M_t / (pi D^3 / 6), projectile mass from Q = m_p V_i^2 / (2 M_t) giving back the
  published Q to 1e-12; initial pressure zero (stress-free start, |P| < 1 Pa);
* the run reaches t_end with all physics on (strength, damage, porosity);
* conservation: momentum to 1e-10 of sum m|v| (pairwise forces), mass to rounding, energy to
  1e-2 of the energy scale (measured ~4e-5 at 1500 particles; short, coarse run);
* bounds: D in [0, 1], alpha in [1, alpha_max] with alpha_max the elastic tension bound
  of the reversible elastic branch (sph.porosity.p_alpha.elastic_tension_distention, ~alpha_0 + 0.01);
  the impact compacts (alpha < alpha_0) and damages (D > 0) the target near the impact
  point, not at the antipode this early;
* the library gypsum's porous longitudinal sound speed is the measured 2 km/s (Jutzi 2015
  sec. 2.3.2): sqrt((K_b + 4 G_b / 3) / rho) with the elastic P-alpha moduli, to 1e-9.
"""
import math

import h5py
import numpy as np
import pytest

from sph.porosity import p_alpha as por
from sph.eos import pressure_derivatives
from sph.setup.generators.gypsum_impact import TABLE_1
from sph.materials.library import resolve_material
from sph.materials import SLOT, MaterialTable
from sph.run import build_simulation, run_scene
from sph.scene import load_scene

# lowered from the scenes' 12000 target particles and 60 us for speed: these tests check the
# set-up, bounds and conservation, not Table 1 (that is the slow test at the defaults)
LOW_RES = ["initial_conditions.parameters.n_target=400", "stop.t_end=8.0e-6",
           "output.snapshots=false"]


@pytest.mark.parametrize("run", [1, 2])
def test_initial_state_matches_table_1(run):
    sim = build_simulation(load_scene(f"gypsum_impact_run{run}", LOW_RES))
    geo = sim.scene_summary["gypsum_impact"]
    table = TABLE_1[run]
    p = sim.particles
    target = p.material_id == 0
    assert p.mass[target].sum() == pytest.approx(table["target_mass"], rel=1e-12)
    volume = math.pi / 6.0 * table["target_diameter"] ** 3
    assert geo["target_bulk_density"] == pytest.approx(table["target_mass"] / volume, rel=1e-12)
    q = 0.5 * p.mass[~target].sum() * table["impact_speed"] ** 2 / table["target_mass"]
    assert q == pytest.approx(table["specific_energy"], rel=1e-12)
    assert geo["projectile_mass"] == pytest.approx(7.0e-6, rel=0.01)     # ~7 mg both runs
    sim.update_eos()
    assert np.max(np.abs(p.pressure)) < 1.0


@pytest.fixture(scope="module", params=[1, 2])
def gypsum_run(request, tmp_path_factory):
    scene = load_scene(f"gypsum_impact_run{request.param}", LOW_RES)
    folder = tmp_path_factory.mktemp(f"gypsum{request.param}")
    return request.param, run_scene(scene, str(folder)), folder


def test_gypsum_impact_runs_end_to_end(gypsum_run):
    run, summary, folder = gypsum_run
    assert summary["termination"] == "t_end"
    assert summary["processes"] == ["PorosityProcess", "DamageProcess"]
    assert summary["scheme"] == "solid"
    for key in ("energy_error", "momentum_error", "mass_error"):
        assert math.isfinite(summary[key])
    assert abs(summary["momentum_error"]) < 1e-10
    assert abs(summary["mass_error"]) < 1e-14     # masses never change: rounding only
    assert abs(summary["energy_error"]) < 1e-2
    assert summary["gypsum_impact"]["published"]["largest_fragment"] == \
        TABLE_1[run]["largest_fragment"]
    with h5py.File(folder / "final.h5") as f:
        g = f["particles"]
        d = g["damage"][:]
        alpha = g["distention"][:]
        x = g["position"][:]
        mat = g["material_id"][:]
    target = mat == 0
    alpha_0 = summary["gypsum_impact"]["target_distention"]
    assert d.min() >= 0.0 and d.max() <= 1.0
    row = MaterialTable([dict(resolve_material("gypsum"), name="gypsum")]).params[0]
    alpha_max = por.elastic_tension_distention(row, alpha_0)
    assert alpha_0 < alpha_max < alpha_0 + 0.02
    assert alpha.min() >= 1.0 and alpha[target].max() <= alpha_max * (1 + 1e-12)
    radius = summary["gypsum_impact"]["target_radius"]
    impact_side = target & (x[:, 0] < -0.5 * radius)
    antipode = target & (x[:, 0] > 0.5 * radius)
    # crushed under the projectile (at 400 particles and 8 us the crushed zone is one or two
    # particles deep, and the reversible elastic unloading gives back a few per cent)
    assert alpha[impact_side].min() < 0.98 * alpha_0
    assert d[impact_side].max() > 0.5                      # and fractured there
    assert d[antipode].max() < d[impact_side].max()


def test_library_gypsum_longitudinal_sound_speed_is_2_km_s():
    """Elastic P-alpha regime at alpha_0: bulk modulus rho dP/drho along the elastic law
    (rho c_e^2), shear modulus f G_s / alpha (Jutzi et al. 2008 sec. 2.3)."""
    rec = dict(resolve_material("gypsum"), name="gypsum")
    table = MaterialTable([rec])
    row = table.params[0]
    alpha = row[SLOT["alpha_0"]]
    rho = row[SLOT["rho0"]] / alpha
    p_s, dp_drho, dp_du = pressure_derivatives(table.eos[0], row, alpha * rho, 0.0)
    slope = por.elastic_distention_slope(row, alpha)
    dalpha_drho = por.distention_density_slope(slope, alpha, rho, p_s, dp_drho, dp_du)
    # P = P_s(alpha rho) / alpha: dP/drho = dP_s/drho_s (alpha + rho dalpha/drho) / alpha
    #                                       - P_s / alpha^2 dalpha/drho
    bulk_c2 = dp_drho * (alpha + rho * dalpha_drho) / alpha - p_s / alpha ** 2 * dalpha_drho
    f = por.deviatoric_stress_rate_factor(slope, alpha, rho, p_s, dp_drho, dp_du)
    shear = f * row[SLOT["shear_modulus"]] / alpha
    c_l = math.sqrt(bulk_c2 + 4.0 / 3.0 * shear / rho)
    assert c_l == pytest.approx(2000.0, rel=1e-9)
    assert math.sqrt(bulk_c2) == pytest.approx(row[SLOT["porous_sound_speed"]], rel=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("run", [1, 2])
def test_table_1_largest_fragment_at_12000_particles(run, tmp_path):
    """Jutzi (2015) Table 1 within the issue's 0.05 in m_l/M_t, at the calibration resolution
    (12000 target particles, t = 60 us: the scenes' defaults; ~1-2 min each on 2 idle cores,
    13 min on one loaded core). Run 1 is the calibration
    point of the library Weibull k (so it checks that the library still holds the fit);
    run 2 is the prediction (0.288 measured against 0.281). The antipodal speed is checked
    against the paper's simulated 4-5 m/s with 1 m/s of slack (3.99 and 4.95 measured)."""
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks" / "gypsum"))
    from analyse import analyse
    # the scenes' defaults: 12000 target particles (a user's `sph run gypsum_impact_runN`)
    scene = load_scene(f"gypsum_impact_run{run}", ["output.snapshots=false"])
    summary = run_scene(scene, str(tmp_path))
    assert summary["termination"] == "t_end"
    result = analyse(str(tmp_path))
    assert result["largest_fragment"] == pytest.approx(TABLE_1[run]["largest_fragment"],
                                                       abs=0.05)
    assert 3.0 <= result["antipodal_velocity"] <= 6.0
