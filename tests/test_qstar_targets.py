"""The four Q* target types of Jutzi (2015) sec. 3.2 are one body: same bulk density, same
initial elastic wave speed; and every time scale of the impact scene follows the material.

The wave speeds are measured here by perturbing the pressure the simulation computes (the
Tillotson EOS; for the porous targets the P-alpha distention rate of the integrator), not
taken from sph.materials.wave_speed, which the library uses to build targets 1-2: the test
checks that function against the code it stands for, then the four targets against each
other.
"""
import math
import pytest

from sph.eos.tillotson import tillotson_eos, tillotson_pressure_derivatives
from sph.materials import MODEL_TABLES
from sph.materials.library import MATERIALS, params_row, resolve_material
from sph.materials.wave_speed import reference_wave_speeds

TARGETS = ["qstar_target_1", "qstar_target_2", "qstar_target_3", "qstar_target_4"]
#: Jutzi 2015 sec. 3.2: rho = 1.3 g/cm^3 for all targets
PAPER_BULK_DENSITY = 1300.0
#: relative step of the finite differences below; their truncation error is O(STRAIN) (one
#: sided, porous) or O(STRAIN^2) (central), and round-off ~1e-16 / STRAIN, so 1e-6 leaves
#: ~1e-6 relative error at most: tolerance 1e-5
STRAIN = 1.0e-6
FD_TOLERANCE = 1.0e-5


def _measured_bulk_sound_speed(name):
    """c^2 = dP/drho from the pressure the integrator computes for a small compression of
    the target at rest (u = 0, P = 0, the reference state)."""
    rec = MATERIALS[name]
    row = params_row(name)
    rho_s = rec["rho0"]
    if rec["porosity_model"] == "none":
        p_hi, _ = tillotson_eos(rho_s * (1.0 + STRAIN), 0.0, row)
        p_lo, _ = tillotson_eos(rho_s * (1.0 - STRAIN), 0.0, row)
        return math.sqrt((p_hi - p_lo) / (2.0 * STRAIN * rho_s)), rho_s
    from sph.porosity.p_alpha import distention_rate

    alpha = rec["alpha_0"]
    rho = rho_s / alpha
    # one step of dt = 1 s with drho/dt = STRAIN rho: the distention the integrator evolves
    p_s, dp_drho, dp_du = tillotson_pressure_derivatives(rho_s, 0.0, row)
    rate = distention_rate(MODEL_TABLES["porosity_model"][rec["porosity_model"]], row, alpha,
                           rho, 0.0, STRAIN * rho, 0.0, p_s, dp_drho, dp_du)
    alpha_new = alpha + rate
    rho_new = rho * (1.0 + STRAIN)
    p_new = tillotson_pressure_derivatives(alpha_new * rho_new, 0.0, row)[0] / alpha_new
    return math.sqrt(p_new / (rho_new - rho)), rho


@pytest.mark.parametrize("name", TARGETS + ["qstar_target_1_stiff", "basalt", "pumice"])
def test_reference_wave_speed_is_that_of_the_pressure_code(name):
    measured, rho = _measured_bulk_sound_speed(name)
    ref = reference_wave_speeds(resolve_material(name))
    assert ref["bulk_density"] == pytest.approx(rho, rel=1e-14)
    assert ref["bulk_sound_speed"] == pytest.approx(measured, rel=FD_TOLERANCE)
    assert ref["bulk_modulus"] == pytest.approx(rho * measured**2, rel=2 * FD_TOLERANCE)


def test_porous_reference_speed_is_the_elastic_law_of_jutzi_2008():
    """At P = 0 the elastic P-alpha law gives c = h(alpha_0) c_s with
    h = 1 + (alpha_0 - 1)(c_e - c_s)/(c_s (alpha_e - 1)) (Jutzi et al. 2008); the closed
    form and the code agree to round-off (1e-12). It is c_e only when alpha_0 = alpha_e:
    the Q* targets (alpha_0 = 2.08 on a curve with alpha_e = 4.64) start 1.7x faster."""
    m = MATERIALS["qstar_target_3"]
    c_s = math.sqrt(m["bulk_modulus"] / m["rho0"])
    c_e = m["porous_sound_speed"]
    h = 1.0 + (m["alpha_0"] - 1.0) * (c_e - c_s) / (c_s * (m["alpha_e"] - 1.0))
    c = reference_wave_speeds(resolve_material("qstar_target_3"))["bulk_sound_speed"]
    assert c == pytest.approx(h * c_s, rel=1e-12)
    assert c / c_e == pytest.approx(1.704, abs=1e-3)
    gypsum = resolve_material("gypsum")          # alpha_0 = alpha_e: c = c_e exactly
    assert reference_wave_speeds(gypsum)["bulk_sound_speed"] == pytest.approx(
        gypsum["porous_sound_speed"], rel=1e-12)


def test_four_target_types_are_one_body():
    """Same bulk density (the paper's 1300 kg/m^3) and the same initial bulk elastic wave
    speed, measured through the pressure code, within the finite-difference tolerance; the
    stiff variants (basalt A at 1300 kg/m^3) are sqrt(26.7 GPa / 9.33 GPa) = 1.69x faster."""
    speeds = {}
    for name in TARGETS:
        c, rho = _measured_bulk_sound_speed(name)
        assert rho == pytest.approx(PAPER_BULK_DENSITY, rel=1e-12), name
        speeds[name] = c
    for name in TARGETS[1:]:
        assert speeds[name] == pytest.approx(speeds["qstar_target_1"], rel=2 * FD_TOLERANCE), name
    for number in (1, 2):
        stiff, _ = _measured_bulk_sound_speed(f"qstar_target_{number}_stiff")
        assert stiff == pytest.approx(math.sqrt(26.7e9 / PAPER_BULK_DENSITY), rel=FD_TOLERANCE)
        assert stiff / speeds[f"qstar_target_{number}"] > 1.6
    # the matrix of targets 3-4 apart from the stiffness: same Tillotson shape and energies,
    # and the same Poisson ratio (G/K) as the basalt matrix
    for number in (1, 2):
        m, porous = MATERIALS[f"qstar_target_{number}"], MATERIALS["qstar_target_3"]
        for key in ("tillotson_E0", "tillotson_Eiv", "tillotson_Ecv", "tillotson_a",
                    "tillotson_b", "tillotson_alpha", "tillotson_beta"):
            assert m[key] == porous[key], key
        assert m["tillotson_B"] / m["tillotson_A"] == porous["tillotson_B"] / porous["tillotson_A"]
        assert m["shear_modulus"] / m["bulk_modulus"] == pytest.approx(
            porous["shear_modulus"] / porous["bulk_modulus"], rel=1e-14)


def _time_scales(sets):
    from sph.scene import build_materials, load_scene
    from sph.setup.generators import resolved_parameters
    from sph.setup.generators.impact import summary as impact_summary

    scene = load_scene("impact", ["impact.target_radius=100000", "impact.n_target=200",
                                  "output.snapshots=false"] + sets)
    summary = impact_summary(resolved_parameters(scene), scene, build_materials(scene))
    t_contact = summary["impact"]["t_contact"]
    return {"t_end": scene["stop"]["t_end"] - t_contact,
            "settle_t_min": scene["stop"]["settle"]["t_min"] - t_contact,
            "dt_min": scene["time"]["dt_min"],
            "crossing_time": summary["crossing_time"],      # sets the settling window
            "summary_sound_speed": summary["impact"]["sound_speed"]}, scene


@pytest.mark.parametrize("target_type, library", [("hydro", "qstar_target_1"),
                                                   ("friction_crushing", "qstar_target_3")])
def test_eos_override_moves_every_derived_time_scale(target_type, library):
    """Overriding the Tillotson stiffness alone (materials.target.overrides.tillotson_A)
    changes the stop time, the settling start and window and dt_min by the ratio of the
    target's reference wave speeds; each is a fixed multiple of R_t / c or dx / c, so the
    ratios agree to round-off (1e-12)."""
    base, _ = _time_scales([f"impact.target_type={target_type}"])
    soft_A = 0.1 * MATERIALS[library]["tillotson_A"]
    soft, scene = _time_scales([f"impact.target_type={target_type}",
                                f"materials.target.overrides.tillotson_A={soft_A!r}"])
    c_base = reference_wave_speeds(resolve_material(library))["bulk_sound_speed"]
    c_soft = reference_wave_speeds(resolve_material(library, {"tillotson_A": soft_A}))[
        "bulk_sound_speed"]
    assert c_soft < 0.5 * c_base
    assert soft["summary_sound_speed"] == pytest.approx(c_soft, rel=1e-12)
    for key in ("t_end", "settle_t_min", "dt_min", "crossing_time"):
        assert soft[key] / base[key] == pytest.approx(c_base / c_soft, rel=1e-12), key


def test_override_of_a_parameter_moves_the_ones_written_same_as_it():
    """bulk_modulus (and B) are written same_as tillotson_A: an override of A moves them
    unless they are overridden themselves."""
    rec = resolve_material("qstar_target_1", {"tillotson_A": 2.0e9})
    assert rec["bulk_modulus"] == 2.0e9 and rec["tillotson_B"] == 2.0e9
    assert rec["source"]["bulk_modulus"] == "override (same_as tillotson_A)"
    rec = resolve_material("qstar_target_1", {"tillotson_A": 2.0e9, "tillotson_B": 3.0e9})
    assert rec["tillotson_B"] == 3.0e9 and rec["bulk_modulus"] == 2.0e9
    rec = resolve_material("basalt", {"tillotson_A": 2.0e10})
    assert rec["bulk_modulus"] == 2.0e10
    assert rec["tillotson_B"] == MATERIALS["basalt"]["tillotson_B"]   # basalt's B is its own


def test_stiff_variant_selectable_from_the_scene():
    scales, scene = _time_scales(["impact.target_type=hydro",
                                  "materials.target.library=qstar_target_1_stiff"])
    assert scene["materials"]["projectile"]["library"] == "qstar_target_1_stiff"
    assert scales["summary_sound_speed"] == pytest.approx(math.sqrt(26.7e9 / 1300.0), rel=1e-12)
