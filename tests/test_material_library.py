"""Built-in material library: every entry resolves, every value is cited, overrides checked.

Published figures (docs/references.md) are checked exactly or to the stated rounding.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from sph.materials.library import (
    DESCRIPTIONS,
    MATERIALS,
    list_materials,
    params_row,
    resolve_material,
)
from sph.materials import MODEL_TABLES, PARAMETER_NAMES, SLOT, MaterialTable

ALLOWED = set(PARAMETER_NAMES) | set(MODEL_TABLES)
REQUIRED = ["basalt", "granite", "ice", "glass_beads", "rubber", "gypsum", "pumice", "nylon",
            "qstar_target_1", "qstar_target_2", "qstar_target_3", "qstar_target_4"]


def test_required_materials_listed():
    names = list_materials()
    assert names == sorted(MATERIALS)
    for name in REQUIRED:
        assert name in names
    assert set(DESCRIPTIONS) == set(MATERIALS)


@pytest.mark.parametrize("name", sorted(MATERIALS))
def test_entry_resolves_and_every_value_is_cited(name):
    entry = MATERIALS[name]
    keys = set(entry) - {"source"}
    assert keys <= ALLOWED, f"unknown keys {keys - ALLOWED}"
    assert set(MODEL_TABLES) <= keys, "every model key is stated explicitly"
    assert set(entry["source"]) == keys, "exactly one source per value"
    for key in keys:
        src = entry["source"][key]
        assert isinstance(src, str) and len(src) > 10, f"{key}: source {src!r}"
        value = entry[key]
        if key in MODEL_TABLES:
            assert value in MODEL_TABLES[key]
        else:
            assert isinstance(value, float) and math.isfinite(value), f"{key} = {value!r}"
    record = resolve_material(name)
    assert record["name"] == name
    row = params_row(record)
    assert row.shape == (len(PARAMETER_NAMES),) and np.all(np.isfinite(row))


def test_all_materials_pack_into_one_table():
    table = MaterialTable([resolve_material(n) for n in list_materials()])
    assert table.params.shape == (len(MATERIALS), len(PARAMETER_NAMES))
    assert table.names == list_materials()


def test_resolve_returns_a_copy():
    record = resolve_material("basalt", {"cohesion_Y0": 1.0e9, "yield_model": "pressure_dependent",
                                         "internal_friction_mu_i": 1.2})
    assert record["cohesion_Y0"] == 1.0e9 and record["yield_model"] == "pressure_dependent"
    assert record["source"]["cohesion_Y0"] == "override"
    assert record["source"]["internal_friction_mu_i"] == "override"
    assert MATERIALS["basalt"]["cohesion_Y0"] == 3.5e9
    assert "internal_friction_mu_i" not in MATERIALS["basalt"]
    record["source"]["rho0"] = "changed"
    assert MATERIALS["basalt"]["source"]["rho0"] != "changed"
    assert isinstance(resolve_material("rubber", {"rho0": 1100})["rho0"], float)


@pytest.mark.parametrize("name, overrides, key", [
    ("basalt", {"not_a_parameter": 1.0}, "not_a_parameter"),
    ("basalt", {"source": {}}, "source"),
    ("basalt", {"rho0": -2700.0}, "rho0"),
    ("basalt", {"rho0": 0.0}, "rho0"),
    ("ideal_gas", {"gamma": 1.0}, "gamma"),
    ("basalt", {"gamma": 0.9}, "gamma"),
    ("basalt", {"shear_modulus": -1.0}, "shear_modulus"),
    ("basalt", {"tillotson_A": -1.0}, "tillotson_A"),
    ("rubber", {"murnaghan_K0": 0.0}, "murnaghan_K0"),
    ("rubber", {"bulk_modulus": -5.0}, "bulk_modulus"),
    ("basalt", {"tillotson_Ecv": 1.0e6}, "tillotson_Ecv"),
    ("gypsum", {"damaged_friction_mu_d": -0.1}, "damaged_friction_mu_d"),
    ("gypsum", {"internal_friction_mu_i": -1.5}, "internal_friction_mu_i"),
    ("gypsum", {"alpha_0": 0.5}, "alpha_0"),
    ("gypsum", {"P_s": 1.0e7}, "P_s"),
    ("gypsum", {"P_s": 1.0e6}, "P_s"),
    ("gypsum", {"porous_sound_speed": 0.0}, "porous_sound_speed"),
    ("pumice", {"P_t": 1.0e9}, "P_t"),
    ("qstar_target_4", {"cohesion_Y0": 4.0e9}, "limiting_strength_Y_M"),
    ("basalt", {"weibull_m": 0.0}, "weibull_m"),
    ("basalt", {"crack_speed_fraction": 1.5}, "crack_speed_fraction"),
    ("glass_beads_mu_of_I", {"mu_2": 0.1}, "mu_2"),
    ("glass_beads_mu_of_I", {"I_0": 0.0}, "I_0"),
    ("basalt", {"eos": "aneos"}, "eos"),
    ("basalt", {"yield_model": "drucker"}, "yield_model"),
    ("basalt", {"rho0": "heavy"}, "rho0"),
    ("basalt", {"rho0": True}, "rho0"),
    ("basalt", {"rho0": float("nan")}, "rho0"),
])
def test_bad_override_raises_naming_the_key(name, overrides, key):
    with pytest.raises(ValueError, match=key):
        resolve_material(name, overrides)


# --- the data file: library.yaml is validated when loaded ----------------------------------
def _library_with(tmp_path, edit):
    """Write a copy of the shipped library.yaml changed by ``edit(data)`` and load it."""
    import yaml

    from sph.materials.library import _LIBRARY_FILE, load_library
    from sph.yaml_loader import load_yaml

    data = load_yaml(_LIBRARY_FILE.read_text())
    edit(data)
    path = tmp_path / "library.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return load_library(path)


def _param(data, material, key):
    return data["materials"][material]["parameters"][key]


def test_library_file_round_trips(tmp_path):
    """Dumping and reloading the shipped file gives the same table (the loader is not fooled
    by formatting, and the test helper below edits only what it says)."""
    from sph.materials.library import SAME_AS

    materials, descriptions, same_as = _library_with(tmp_path, lambda data: None)
    assert materials == MATERIALS and descriptions == DESCRIPTIONS and same_as == SAME_AS


@pytest.mark.parametrize("edit, where", [
    (lambda d: _param(d, "basalt", "rho0").update(unit="g/cm^3"), "basalt.parameters.rho0"),
    (lambda d: _param(d, "granite", "cohesion_Y0").pop("source"), "granite.parameters.cohesion_Y0"),
    (lambda d: _param(d, "ice", "weibull_m").update(source="{NO_SUCH_CITATION}"),
     "ice.parameters.weibull_m"),
    (lambda d: _param(d, "basalt", "tillotson_A").update(value=float("inf")),
     "basalt.parameters.tillotson_A"),
    (lambda d: _param(d, "basalt", "tillotson_A").update(value="26.7 GPa"),
     "basalt.parameters.tillotson_A"),
    (lambda d: d["materials"]["nylon"]["parameters"].update(
        young_modulus={"value": 1.0, "unit": "Pa", "source": "made up for the test"}),
     "nylon.parameters.young_modulus"),
    (lambda d: d["materials"]["rubber"]["models"]["eos"].update(value="aneos"),
     "rubber.models.eos"),
    (lambda d: d["materials"]["rubber"]["models"].pop("damage_model"), "rubber.models"),
    (lambda d: (_param(d, "pumice", "rho0").pop("value"),
                _param(d, "pumice", "rho0").update(same_as="basalt.no_such_key")),
     "materials.pumice: same_as basalt.no_such_key"),
    (lambda d: _param(d, "gypsum", "shear_modulus").update(derive="no_such_function"),
     "gypsum.parameters.shear_modulus"),
    (lambda d: _param(d, "basalt", "rho0").update(value=-1.0), "basalt"),
])
def test_bad_library_entry_raises_naming_material_and_key(tmp_path, edit, where):
    with pytest.raises(ValueError, match=where.replace(".", r"\.")):
        _library_with(tmp_path, edit)


def test_unknown_material_raises():
    with pytest.raises(ValueError, match="no_such_rock"):
        resolve_material("no_such_rock")


# --- published figures (docs/references.md) ------------------------------------------------

def test_basalt_benz_asphaug_1999():
    m = MATERIALS["basalt"]
    expected = {"rho0": 2700.0, "tillotson_A": 26.7e9, "tillotson_B": 26.7e9,
                "tillotson_E0": 487e6, "tillotson_Eiv": 4.72e6, "tillotson_Ecv": 18.2e6,
                "tillotson_a": 0.5, "tillotson_b": 1.5, "tillotson_alpha": 5.0,
                "tillotson_beta": 5.0, "shear_modulus": 22.7e9, "cohesion_Y0": 3.5e9,
                "weibull_k": 4e35, "weibull_m": 9.0}
    for key, value in expected.items():
        assert m[key] == pytest.approx(value, rel=1e-12), key


def test_granite_and_ice_tillotson():
    g, i = MATERIALS["granite"], MATERIALS["ice"]
    assert (g["rho0"], g["tillotson_A"], g["tillotson_E0"], g["tillotson_Eiv"],
            g["tillotson_Ecv"], g["tillotson_b"], g["shear_modulus"]) == \
        (2680.0, 18e9, 16e6, 3.5e6, 18e6, 1.3, 27e9)
    assert (i["rho0"], i["tillotson_A"], i["tillotson_E0"], i["tillotson_Eiv"],
            i["tillotson_Ecv"], i["tillotson_a"], i["tillotson_b"], i["tillotson_alpha"],
            i["shear_modulus"]) == (917.0, 9.47e9, 10e6, 0.773e6, 3.04e6, 0.3, 0.1, 10.0, 2.8e9)


def test_gypsum_jutzi_2015():
    m = MATERIALS["gypsum"]
    assert m["P_e"] == 1e7 and m["P_s"] == 4e8
    assert m["weibull_m"] == 9.5
    # k calibrated on run 1 (benchmarks/gypsum); its weakest run-1 flaw lies between the
    # paper's "~3e-5" and the 7.9e-5 of the paper's own k = 8e37 per cm^3
    volume = math.pi / 6 * 0.0288 ** 3
    weakest = (m["weibull_k"] * volume) ** (-1.0 / m["weibull_m"])
    paper = (8e37 * 1e6 * volume) ** (-1.0 / 9.5)
    assert paper == pytest.approx(7.85e-5, rel=1e-3)
    assert 3e-5 < weakest < paper
    assert "CALIBRATED" in m["source"]["weibull_k"]
    assert (m["damaged_friction_mu_d"], m["internal_friction_mu_i"],
            m["limiting_strength_Y_M"]) == (0.55, 1.5, 3.5e9)
    # bulk c_e from the measured longitudinal c_l = 2 km/s: c_e^2 (1 + 4 G / 3 K) = c_l^2
    ratio = 1.0 + 4.0 * m["shear_modulus"] / (3.0 * m["bulk_modulus"])
    assert m["porous_sound_speed"] ** 2 * ratio == pytest.approx(2000.0 ** 2, rel=1e-12)
    # Young's modulus 53 GPa recovered from K and G: E = 9 K G / (3 K + G).
    k, g = m["bulk_modulus"], m["shear_modulus"]
    assert 9 * k * g / (3 * k + g) == pytest.approx(53e9, rel=1e-12)
    # Bulk density of run 1 (12.1 g, 28.8 mm) ~ 970 kg/m^3.
    bulk = m["rho0"] / m["alpha_0"]
    assert bulk == pytest.approx(12.1e-3 / (math.pi / 6 * 0.0288 ** 3), rel=1e-12)
    assert 960.0 < bulk < 975.0


def test_qstar_targets_jutzi_2015():
    for n in (1, 2, 3, 4):
        m = MATERIALS[f"qstar_target_{n}"]
        assert m["rho0"] / m["alpha_0"] == pytest.approx(1300.0, rel=1e-12)
        assert m["damaged_friction_mu_d"] == 0.8 and m["limiting_strength_Y_M"] == 3.5e9
    t1, t2, t3, t4 = (MATERIALS[f"qstar_target_{n}"] for n in (1, 2, 3, 4))
    assert t1["yield_model"] == "none" and t1["alpha_0"] == 1.0
    assert t1["porosity_model"] == "none" and t1["damage_model"] == "none"
    assert t2["yield_model"] == "pressure_dependent" and t2["cohesion_Y0"] == 0.0
    assert t2["porosity_model"] == "none" and t2["alpha_0"] == 1.0
    assert t3["porosity_model"] == "palpha_two_power" and t3["alpha_0"] > 1.0
    assert t3["cohesion_Y0"] == 0.0 and t3["damage_model"] == "none"
    assert (t4["cohesion_Y0"], t4["internal_friction_mu_i"]) == (100e6, 1.5)
    assert t4["damage_model"] == "grady_kipp" and t4["porosity_model"] == "palpha_two_power"
    for t in (t3, t4):
        assert (t["P_e"], t["P_t"], t["P_s"], t["alpha_e"], t["alpha_t"], t["crush_n1"],
                t["crush_n2"]) == (1e6, 6.8e7, 2.13e8, 4.64, 1.90, 12.0, 3.0)


def test_glass_beads_cliff_collapse():
    for name in ("glass_beads", "glass_beads_mu_of_I"):
        m = MATERIALS[name]
        assert m["mu_s"] == pytest.approx(math.tan(math.radians(20.9)), rel=1e-14)
        assert m["mu_2"] == pytest.approx(math.tan(math.radians(32.76)), rel=1e-14)
        assert m["I_0"] == 0.279 and m["cohesion_Y0"] == 0.0
        assert m["damaged_friction_mu_d"] == m["mu_s"]
    assert MATERIALS["glass_beads"]["friction_law"] == "constant"
    assert MATERIALS["glass_beads_mu_of_I"]["friction_law"] == "mu_of_I"


def test_rubber_gray_monaghan_swift():
    m = MATERIALS["rubber"]
    k, g = m["bulk_modulus"], m["shear_modulus"]
    assert g / k == pytest.approx(0.22, abs=5e-4)
    assert 9 * k * g / (3 * k + g) == pytest.approx(1e7, rel=1e-12)            # E
    assert (3 * k - 2 * g) / (2 * (3 * k + g)) == pytest.approx(0.3975, rel=1e-12)  # nu
    assert m["murnaghan_K0"] == k and m["murnaghan_n"] == 1.0
    d = MATERIALS["rubber_dimensionless"]
    assert (d["rho0"], d["murnaghan_K0"], d["shear_modulus"]) == (1.0, 1.0, 0.22)


def test_tillotson_bulk_modulus_consistent_with_eos():
    from sph.eos.tillotson import tillotson_pressure_sound_speed

    for name, m in MATERIALS.items():
        if m["eos"] != "tillotson":
            continue
        row = params_row(name)
        p0, c0 = tillotson_pressure_sound_speed(m["rho0"], 0.0, row)
        assert p0 == 0.0
        assert c0 == pytest.approx(math.sqrt(m["bulk_modulus"] / m["rho0"]), rel=1e-14), name
        assert row[SLOT["vaporisation_energy"]] == row[SLOT["tillotson_Ecv"]]


def test_docs_tables_in_sync_with_library():
    """docs/materials.md embeds parameter_tables_markdown(); regenerate it when values change."""
    from pathlib import Path

    from sph.materials.library import parameter_tables_markdown

    doc = Path(__file__).resolve().parents[1] / "docs" / "materials.md"
    if not doc.exists():
        pytest.skip("docs/materials.md not present (merged elsewhere)")
    assert parameter_tables_markdown() in doc.read_text()
