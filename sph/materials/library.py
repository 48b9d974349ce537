"""Built-in named materials, every value with its source (SI units).

The table itself is data: ``library.yaml`` next to this module (shipped as package data).
It is loaded once at import by :func:`load_library`, which checks every entry (unknown
material fields, parameter names or model values, a missing source, a unit other than the SI
unit of :data:`sph.materials.PARAMETERS`, a value that is not a finite number, and the
physical checks of :func:`resolve_material`) and raises ``ValueError`` naming the material and
key. A value is written literally, as ``same_as`` another parameter (of this or another
material), or as ``derive: NAME``, one of the small, documented functions of
:data:`DERIVATIONS` below, so that every number has exactly one home; sources may name the
shared citations of the file's ``citations`` table in braces.

``MATERIALS[name]`` is a dict of parameter values keyed by the names of
:data:`sph.materials.PARAMETERS` and the model keys of :data:`sph.materials.MODEL_TABLES`
(``eos``, ``yield_model``, ``friction_law``, ``porosity_model``, ``damage_model``), plus
``"source"``: a dict giving, for every one of those keys, the paper, table or code file the
value comes from. A source containing ``check`` marks a value quoted from a secondary source
or not confirmed against the original; ``ASSUMED`` marks a choice of ours where no source
gives the value (each is listed in ``docs/materials.md``). Parameters a material does not
set take :data:`sph.materials.DEFAULTS` (0 otherwise) when packed.

A scene names a material and may override parameters::

    record = resolve_material("basalt", {"cohesion_Y0": 1e9})

which returns a copy with the overrides applied (their source becomes ``"override"``),
checked for unknown keys and unphysical values (``ValueError`` naming the key).

Unit conversions from cgs sources: 1 dyn/cm^2 = 0.1 Pa, 1 erg/g = 1e-4 J/kg,
1 g/cm^3 = 1000 kg/m^3, and a Weibull ``k`` per cm^3 is 1e6 times that per m^3.
"""
from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np

from sph.materials import (
    DEFAULTS,
    MODEL_DEFAULTS,
    MODEL_TABLES,
    PARAMETER_NAMES,
    PARAMETERS,
    MaterialTable,
)
from sph.yaml_loader import load_yaml

__all__ = ["MATERIALS", "DESCRIPTIONS", "list_materials", "resolve_material", "params_row",
           "parameter_tables_markdown", "load_library", "DERIVATIONS"]

_LIBRARY_FILE = Path(__file__).with_name("library.yaml")
_ALLOWED_KEYS = set(PARAMETER_NAMES) | set(MODEL_TABLES)
_UNITS = {name: unit for name, unit, _ in PARAMETERS}
_MATERIAL_FIELDS = {"description", "models", "inputs", "parameters"}
_INPUT_FIELDS = {"value", "unit", "source"}
_PARAMETER_FIELDS = {"value", "same_as", "derive", "input", "material", "unit", "source"}

# --- derivations: a parameter written {derive: NAME} in library.yaml is NAME(params, inputs,
# spec, library) below, with ``params`` the material's values resolved so far, ``inputs`` its
# `inputs` block, ``spec`` the YAML entry and ``library`` the loader (``library.material(name)``
# another material's record). Each function is the derivation its entry's source states.

#: Porous bulk elastic speed c_e where no measurement exists: the gypsum measurement
#: (c_l ~ 2 km/s, Jutzi 2015 sec. 2.3.2) is ~0.5 of its matrix bulk sound speed
#: sqrt(K/rho_s) = 3.9 km/s; the same ratio is ASSUMED for the bulk c_e of the other porous
#: materials (the Q* targets' runs were made with it; gypsum itself uses the bulk c_e that
#: gives c_l = 2 km/s, a ratio of 0.38).
POROUS_SPEED_RATIO = 0.5


def _bulk_modulus_from_young_poisson(params, inputs, spec, library):
    """Isotropic elasticity: K = E / (3 (1 - 2 nu))."""
    return inputs["young_modulus"] / (3.0 * (1.0 - 2.0 * inputs["poisson_ratio"]))


def _shear_modulus_from_young_poisson(params, inputs, spec, library):
    """Isotropic elasticity: G = E / (2 (1 + nu))."""
    return inputs["young_modulus"] / (2.0 * (1.0 + inputs["poisson_ratio"]))


def _distention_of_sphere(params, inputs, spec, library):
    """alpha_0 = rho0 / rho_bulk with rho_bulk = M / (pi D^3 / 6) of a spherical target."""
    return params["rho0"] / (inputs["target_mass"] / (math.pi / 6.0 * inputs["target_diameter"] ** 3))


def _distention_of_bulk_density(params, inputs, spec, library):
    """alpha_0 = rho0 / rho_bulk for a given bulk density."""
    return params["rho0"] / inputs["bulk_density"]


def _bulk_speed_from_longitudinal(params, inputs, spec, library):
    """Bulk c_e of a measured longitudinal speed c_l. In the elastic P-alpha regime both
    porous moduli are the matrix ones times the same factor (sph.porosity.p_alpha), so
    c_l^2 = c_e^2 (1 + 4 G_s / (3 K_s)) and c_e = c_l / sqrt(1 + 4 G_s / (3 K_s))."""
    ratio = 1.0 + 4.0 * params["shear_modulus"] / (3.0 * params["bulk_modulus"])
    return inputs["longitudinal_speed"] / math.sqrt(ratio)


def _friction_of_angle(params, inputs, spec, library):
    """Friction coefficient tan(angle) of the friction angle named by the entry's `input`."""
    return math.tan(math.radians(inputs[spec["input"]]))


def _porous_sound_speed_half_matrix(params, inputs, spec, library):
    """c_e = POROUS_SPEED_RATIO sqrt(A / rho0) of the matrix (ASSUMED, see the constant)."""
    return POROUS_SPEED_RATIO * math.sqrt(params["tillotson_A"] / params["rho0"])


def _elastic_match(spec, library) -> dict:
    """Reference-state wave speeds (sph.materials.wave_speed) of the material named by the
    entry's ``material``."""
    from sph.materials.wave_speed import reference_wave_speeds

    return reference_wave_speeds({**library.material(spec["material"]), "name": spec["material"]})


def _bulk_modulus_matched_to(params, inputs, spec, library):
    """K = rho c^2 of another material at its reference state (its bulk density and
    distention, through the EOS and P-alpha code): with it as A of a Tillotson material of
    that bulk density, both start with the same bulk sound speed."""
    return _elastic_match(spec, library)["bulk_modulus"]


def _shear_modulus_at_poisson_ratio_of(params, inputs, spec, library):
    """G = K G_m / K_m: this material's bulk modulus times the G/K ratio of another material
    (the entry's ``material``), i.e. the same Poisson ratio."""
    other = library.material(spec["material"])
    return params["bulk_modulus"] * other["shear_modulus"] / other["bulk_modulus"]


DERIVATIONS = {
    "bulk_modulus_matched_to": _bulk_modulus_matched_to,
    "shear_modulus_at_poisson_ratio_of": _shear_modulus_at_poisson_ratio_of,
    "bulk_modulus_from_young_poisson": _bulk_modulus_from_young_poisson,
    "shear_modulus_from_young_poisson": _shear_modulus_from_young_poisson,
    "distention_of_sphere": _distention_of_sphere,
    "distention_of_bulk_density": _distention_of_bulk_density,
    "bulk_speed_from_longitudinal": _bulk_speed_from_longitudinal,
    "friction_of_angle": _friction_of_angle,
    "porous_sound_speed_half_matrix": _porous_sound_speed_half_matrix,
}


# --- loading and validation of library.yaml ----------------------------------------------
def _fail(where: str, message: str):
    raise ValueError(f"{_LIBRARY_FILE.name}: {where}: {message}")


def _expand_citations(citations: dict) -> dict:
    """Citation texts with the earlier citations they name in braces filled in."""
    expanded = {}
    for name, text in citations.items():
        if not isinstance(text, str) or not text.strip():
            _fail(f"citations.{name}", "expected a non-empty string")
        expanded[name] = _cite(text, expanded, f"citations.{name}")
    return expanded


def _cite(text, citations: dict, where: str) -> str:
    """A source string with its {CITATION} names replaced by their texts."""
    if not isinstance(text, str) or not text.strip():
        _fail(where, "missing source (every value cites where it comes from)")
    try:
        return text.format_map(citations)
    except KeyError as exc:
        _fail(where, f"unknown citation {{{exc.args[0]}}}; expected one of {sorted(citations)}")
    except (ValueError, IndexError) as exc:
        _fail(where, f"bad citation braces in {text!r} ({exc})")


def _checked_number(value, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        _fail(where, f"value {value!r}: expected a number (SI units)")
    if not math.isfinite(value):
        _fail(where, f"value {value!r}: expected a finite number")
    return float(value)


def _check_fields(entry, allowed: set, where: str) -> None:
    if not isinstance(entry, dict):
        _fail(where, f"expected a mapping, got {entry!r}")
    unknown = set(entry) - allowed
    if unknown:
        _fail(where, f"unknown field(s) {sorted(unknown)}; expected {sorted(allowed)}")


class _LibraryLoader:
    """Resolves the materials of library.yaml, each on first use (``same_as`` may name
    another material), checking every entry."""

    def __init__(self, data: dict):
        _check_fields(data, {"citations", "materials"}, "top level")
        self.citations = _expand_citations(data.get("citations") or {})
        self.raw = data.get("materials") or {}
        self.done: dict[str, dict] = {}
        self.descriptions: dict[str, str] = {}
        self.active: list[str] = []
        self.same_as: dict[str, dict[str, str]] = {}

    def value(self, material: str, key: str) -> float:
        if material not in self.raw:
            _fail(f"materials.{self.active[-1]}", f"same_as names unknown material {material!r}")
        record = self.material(material)
        if key not in record:
            _fail(f"materials.{self.active[-1]}", f"same_as {material}.{key}: {material!r} "
                  f"does not set {key!r}")
        return record[key]

    def material(self, name: str) -> dict:
        if name in self.done:
            return self.done[name]
        if name in self.active:
            _fail(f"materials.{name}", f"same_as cycle {' -> '.join(self.active + [name])}")
        self.active.append(name)
        entry = self.raw[name]
        where = f"materials.{name}"
        _check_fields(entry, _MATERIAL_FIELDS, where)
        description = entry.get("description")
        if not isinstance(description, str) or not description.strip():
            _fail(where + ".description", "expected a one-line description")
        record, source = self._models(entry.get("models") or {}, where + ".models")
        inputs = self._inputs(entry.get("inputs") or {}, where + ".inputs")
        self._parameters(entry.get("parameters") or {}, inputs, record, source, where)
        record["source"] = source
        try:
            _check_physical(record, name)
        except ValueError as exc:
            _fail(where, str(exc))
        self.active.pop()
        self.done[name] = record
        self.descriptions[name] = description
        return record

    def _models(self, models: dict, where: str):
        record, source = {}, {}
        missing = set(MODEL_TABLES) - set(models)
        if missing:
            _fail(where, f"missing model key(s) {sorted(missing)} (state every model)")
        for key, entry in models.items():
            here = f"{where}.{key}"
            if key not in MODEL_TABLES:
                _fail(here, f"unknown model key; expected one of {sorted(MODEL_TABLES)}")
            _check_fields(entry, {"value", "source"}, here)
            if entry.get("value") not in MODEL_TABLES[key]:
                _fail(here, f"value {entry.get('value')!r}: expected one of "
                      f"{sorted(MODEL_TABLES[key])}")
            record[key] = entry["value"]
            source[key] = _cite(entry.get("source"), self.citations, here)
        return record, source

    def _inputs(self, inputs: dict, where: str) -> dict:
        values = {}
        for key, entry in inputs.items():
            here = f"{where}.{key}"
            _check_fields(entry, _INPUT_FIELDS, here)
            if not isinstance(entry.get("unit"), str):
                _fail(here, "missing unit (SI, as a string)")
            _cite(entry.get("source"), self.citations, here)
            values[key] = _checked_number(entry.get("value"), here)
        return values

    def _parameters(self, parameters: dict, inputs: dict, record: dict, source: dict,
                    where: str) -> None:
        """Check every entry, then resolve them in passes (an entry may use one written
        below it) until all are set; an entry that never resolves is an error."""
        pending = {}
        for key, entry in parameters.items():
            here = f"{where}.parameters.{key}"
            if key not in _UNITS:
                _fail(here, "unknown parameter; expected a name of sph.materials.PARAMETERS")
            _check_fields(entry, _PARAMETER_FIELDS, here)
            if entry.get("unit") != _UNITS[key]:
                _fail(here, f"unit {entry.get('unit')!r}: expected {_UNITS[key]!r} (SI)")
            source[key] = _cite(entry.get("source"), self.citations, here)
            if len([k for k in ("value", "same_as", "derive") if k in entry]) != 1:
                _fail(here, "give exactly one of value, same_as, derive")
            if "derive" in entry and entry["derive"] not in DERIVATIONS:
                _fail(here, f"derive {entry['derive']!r}: expected one of {sorted(DERIVATIONS)}")
            if "value" in entry:
                record[key] = _checked_number(entry["value"], here)
            else:
                pending[key] = entry
        while pending:
            reasons = {}
            n_pending = len(pending)
            for key, entry in list(pending.items()):
                value = self._resolved(entry, record, inputs, reasons, key)
                if value is not None:
                    record[key] = _checked_number(value, f"{where}.parameters.{key}")
                    del pending[key]
            if len(pending) == n_pending:
                key = next(iter(pending))
                _fail(f"{where}.parameters.{key}", reasons[key])

    def _resolved(self, entry: dict, record: dict, inputs: dict, reasons: dict, key: str):
        """The value of a same_as/derive entry, or None (reason in ``reasons[key]``) while
        what it needs is not set yet."""
        if "same_as" in entry:
            ref = str(entry["same_as"])
            material, _, ref_key = ref.rpartition(".")
            if material:
                return self.value(material, ref_key)
            if ref_key in record:
                self.same_as.setdefault(self.active[-1], {})[key] = ref_key
                return record[ref_key]
            reasons[key] = f"same_as {ref!r}: not set in this material"
            return None
        try:
            return DERIVATIONS[entry["derive"]](record, inputs, entry, self)
        except KeyError as exc:
            reasons[key] = f"derive {entry['derive']!r} needs {exc.args[0]!r}"
            return None


def load_library(path=_LIBRARY_FILE) -> tuple[dict, dict, dict]:
    """``(materials, descriptions, same_as)`` from a library file (default: the shipped
    ``library.yaml``); ``same_as[material][key]`` names the parameter of the same material
    that ``key`` is written equal to. ``ValueError`` naming the material and key for any
    bad entry."""
    with open(path, encoding="utf-8") as stream:
        data = load_yaml(stream)
    loader = _LibraryLoader(data or {})
    for name in loader.raw:
        loader.material(name)
    order = list(loader.raw)
    return ({n: loader.done[n] for n in order}, {n: loader.descriptions[n] for n in order},
            loader.same_as)




def list_materials() -> list[str]:
    """Names of the built-in materials, sorted."""
    return sorted(MATERIALS)


def _number(key, value, name):
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"material {name!r}: {key} = {value!r}: expected a number (SI units)")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"material {name!r}: {key} = {value!r}: expected a finite number")
    return value


def _check_physical(rec: dict, name: str) -> None:
    """Raise ValueError naming the first unphysical parameter of a resolved record."""
    def get(key):
        return rec.get(key, DEFAULTS.get(key, 0.0))

    def fail(key, expected):
        raise ValueError(f"material {name!r}: {key} = {get(key)!r}: expected {expected}")

    for key, table in MODEL_TABLES.items():
        value = rec.get(key, MODEL_DEFAULTS[key])
        if value not in table:
            raise ValueError(f"material {name!r}: {key} = {value!r}: expected one of "
                             f"{sorted(table)}")
    eos = rec.get("eos", MODEL_DEFAULTS["eos"])
    yield_model = rec.get("yield_model", MODEL_DEFAULTS["yield_model"])
    friction_law = rec.get("friction_law", MODEL_DEFAULTS["friction_law"])
    porosity = rec.get("porosity_model", MODEL_DEFAULTS["porosity_model"])
    damage = rec.get("damage_model", MODEL_DEFAULTS["damage_model"])

    if not get("rho0") > 0.0:
        fail("rho0", "> 0 kg/m^3")
    if eos == "ideal_gas" and not get("gamma") > 1.0:
        fail("gamma", "> 1")
    if "gamma" in rec and not get("gamma") > 1.0:
        fail("gamma", "> 1")
    nonnegative = ["tillotson_A", "tillotson_B", "tillotson_E0", "tillotson_Eiv",
                   "tillotson_Ecv", "tillotson_a", "tillotson_b", "tillotson_alpha",
                   "tillotson_beta", "murnaghan_K0", "murnaghan_n", "bulk_modulus",
                   "shear_modulus", "cohesion_Y0", "internal_friction_mu_i",
                   "limiting_strength_Y_M", "damaged_friction_mu_d", "melt_energy_u_melt",
                   "mu_s", "mu_2", "I_0", "grain_size", "weibull_k", "weibull_m", "P_e",
                   "P_t", "P_s", "crush_n1", "crush_n2", "porous_sound_speed",
                   "vaporisation_energy", "grain_density"]
    for key in nonnegative:
        if get(key) < 0.0:
            fail(key, ">= 0 (no negative moduli, energies, strengths or friction)")
    if eos == "tillotson":
        for key in ("tillotson_A", "tillotson_E0"):
            if not get(key) > 0.0:
                fail(key, "> 0 for the Tillotson EOS")
        if not get("tillotson_Ecv") > get("tillotson_Eiv"):
            fail("tillotson_Ecv", f"> tillotson_Eiv = {get('tillotson_Eiv')!r}")
    if eos == "murnaghan" and not get("murnaghan_K0") > 0.0:
        fail("murnaghan_K0", "> 0 for the Murnaghan EOS")
    if yield_model in ("elastic", "von_mises", "pressure_dependent") and not get("shear_modulus") > 0.0:
        fail("shear_modulus", f"> 0 for yield_model {yield_model!r}")
    if yield_model == "pressure_dependent" and not get("limiting_strength_Y_M") > get("cohesion_Y0"):
        fail("limiting_strength_Y_M", f"> cohesion_Y0 = {get('cohesion_Y0')!r} (eq. 3)")
    if friction_law == "mu_of_I":
        if not get("I_0") > 0.0:
            fail("I_0", "> 0 for friction_law 'mu_of_I'")
        if get("mu_2") < get("mu_s"):
            fail("mu_2", f">= mu_s = {get('mu_s')!r}")
    if damage == "grady_kipp":
        for key in ("weibull_k", "weibull_m"):
            if not get(key) > 0.0:
                fail(key, "> 0 for damage_model 'grady_kipp'")
    cf = get("crack_speed_fraction")
    if not 0.0 < cf <= 1.0:
        fail("crack_speed_fraction", "in (0, 1]")
    for key in ("alpha_0", "alpha_e", "alpha_t"):
        if get(key) < 1.0:
            fail(key, ">= 1 (distention alpha = rho_s / rho)")
    if porosity != "none":
        if not get("P_e") > 0.0:
            fail("P_e", "> 0 Pa")
        if not get("P_s") > get("P_e"):
            fail("P_s", f"> P_e = {get('P_e')!r}")
        if not get("porous_sound_speed") > 0.0:
            fail("porous_sound_speed", "> 0 m/s for a porous material")
    if porosity == "palpha_two_power":
        if not get("P_e") <= get("P_t") <= get("P_s"):
            fail("P_t", f"between P_e = {get('P_e')!r} and P_s = {get('P_s')!r}")
        for key in ("crush_n1", "crush_n2"):
            if not get(key) > 0.0:
                fail(key, "> 0 for porosity_model 'palpha_two_power'")
    if not 0.0 <= get("density_floor_fraction") < 1.0:
        fail("density_floor_fraction", "in [0, 1)")


def _follow_overrides(record: dict, name: str, overridden: set) -> None:
    """A parameter the library writes ``same_as`` another of the same material (bulk_modulus
    = tillotson_A, ...) follows an override of that one unless it is overridden itself, so
    an override cannot leave the two inconsistent."""
    links = SAME_AS.get(name, {})
    changed = True
    while changed:
        changed = False
        for key, ref in links.items():
            if key not in overridden and ref in overridden and record[key] != record[ref]:
                record[key] = record[ref]
                record["source"][key] = f"override (same_as {ref})"
                overridden = overridden | {key}
                changed = True


def resolve_material(name: str, overrides: dict | None = None) -> dict:
    """A copy of library material ``name`` with ``overrides`` applied and checked.

    ``overrides`` maps parameter names (:data:`sph.materials.PARAMETERS`) or model keys to
    values; an overridden value's source becomes ``"override"``, and a parameter written
    ``same_as`` an overridden one follows it (source ``"override (same_as KEY)"``). The returned record has a
    ``"name"`` key and is ready for :class:`sph.materials.MaterialTable`. Raises
    ``ValueError`` naming the material and key for an unknown material or key, a value of
    the wrong type, or an unphysical value.
    """
    if name not in MATERIALS:
        raise ValueError(f"material {name!r}: unknown; expected one of {list_materials()}")
    record = copy.deepcopy(MATERIALS[name])
    for key, value in (overrides or {}).items():
        if key not in _ALLOWED_KEYS:
            raise ValueError(f"material {name!r}: unknown parameter {key!r}; expected a "
                             f"parameter of sph.materials.PARAMETERS or one of "
                             f"{sorted(MODEL_TABLES)}")
        if key in MODEL_TABLES:
            if value not in MODEL_TABLES[key]:
                raise ValueError(f"material {name!r}: {key} = {value!r}: expected one of "
                                 f"{sorted(MODEL_TABLES[key])}")
        else:
            value = _number(key, value, name)
        record[key] = value
        record["source"][key] = "override"
    _follow_overrides(record, name, set(overrides or {}))
    _check_physical(record, name)
    record["name"] = name
    return record


def params_row(material) -> np.ndarray:
    """The packed float64 parameter row of a material (a library name or a resolved record),
    for calling the compiled EOS kernels directly in tests and plots."""
    record = resolve_material(material) if isinstance(material, str) else dict(material)
    record.setdefault("name", "material")
    return MaterialTable([record]).params[0].copy()


def parameter_tables_markdown() -> str:
    """One Markdown table per material (key, value, SI unit, source), for docs/materials.md."""
    from sph.materials import PARAMETERS

    units = {name: unit for name, unit, _ in PARAMETERS}
    lines = []
    for name in list_materials():
        entry = MATERIALS[name]
        lines += [f"### `{name}`", "", f"{DESCRIPTIONS[name]}.", "",
                  "| key | value | unit | source |", "|---|---|---|---|"]
        for key in MODEL_TABLES:
            lines.append(f"| {key} | `{entry[key]}` | | {entry['source'][key]} |")
        for key in PARAMETER_NAMES:
            if key in entry:
                lines.append(f"| {key} | {entry[key]:.6g} | {units[key]} | "
                             f"{entry['source'][key]} |")
        lines.append("")
    return "\n".join(lines) + "\n"


MATERIALS: dict[str, dict]
DESCRIPTIONS: dict[str, str]
#: per material, {key: other key of the same material it is written ``same_as``}
SAME_AS: dict[str, dict[str, str]]
MATERIALS, DESCRIPTIONS, SAME_AS = load_library()
