"""Scenes: YAML files that say what to simulate, validated before any compute.

A scene names its dimension, its materials (a built-in library entry plus overrides, or
explicit parameters), its physics switches, its initial conditions (a built-in generator
with parameters, or ``initial_conditions: path.h5`` in the snapshot schema), its stopping
rule and its outputs. ``load_scene`` resolves a built-in name or a path, applies
``--set key.path=value`` overrides, fills defaults and validates; every error names the
key, the value and what was expected (:class:`SceneError`).
"""
from __future__ import annotations

import copy
import importlib.resources
import math
import os
from typing import NamedTuple

import jsonschema
import yaml

from sph.yaml_loader import DuplicateKeyError, load_yaml

from sph.constants import GRAVITATIONAL_CONSTANT
from sph.errors import SceneError
from sph.integrator import DEFAULT_ACCELERATION_FACTOR, DEFAULT_COURANT, DEFAULT_ENERGY_FACTOR
from sph.gravity.process import DEFAULT_GRAVITY_SUBSTEPS
from sph.gravity.tree import DEFAULT_REBUILD_DISPLACEMENT, DEFAULT_REBUILD_INTERVAL
from sph.neighbours import DEFAULT_MAX_NEIGHBOURS, DEFAULT_NEIGHBOUR_SKIN
from sph.scheme.viscosity_switch import DEFAULT_ALPHA_MIN, DEFAULT_DECAY
from sph.materials import MODEL_TABLES, PARAMETER_NAMES, MaterialTable
from sph.scene_schema import SCENE_SCHEMA

SCENE_DIR = "scenes"

DEFAULTS = {
    "seed": 1,
    "kernel": "cubic_spline",
    "smoothing": {"h_min": 0.0, "max_neighbours": DEFAULT_MAX_NEIGHBOURS,
                  "neighbour_skin": DEFAULT_NEIGHBOUR_SKIN},
    "density": "summation",
    "artificial_viscosity": {"alpha": 1.0, "beta": 2.0, "balsara": True, "switch": "none",
                             "alpha_min": DEFAULT_ALPHA_MIN, "decay": DEFAULT_DECAY},
    "artificial_conductivity": {"alpha": 0.0},
    "artificial_stress": {"enabled": False, "epsilon": 0.3, "exponent": 4.0},
    "strength": {"enabled": False, "corrected_gradients": False},
    "damage": {"enabled": False, "damage_factor": 0.15},
    "porosity": {"enabled": False, "distention_factor": 0.01},
    "gravity": {"self_gravity": False, "G": GRAVITATIONAL_CONSTANT, "theta": 0.5,
                "rebuild_displacement": DEFAULT_REBUILD_DISPLACEMENT,
                "rebuild_interval": DEFAULT_REBUILD_INTERVAL,
                "substeps": DEFAULT_GRAVITY_SUBSTEPS, "per_cycle": False},
    "walls": [],
    # courant 0.6 (was 0.3): with the signal speed c_i + c_j - 3 w_ij (two sound speeds at
    # rest, the longitudinal one for solids) this is dt = 0.3 h / c_l at rest. The linearised
    # KDK limit for cubic-spline SPH at eta = 1.2 is 1.8 h / c (Courant 3.6 here); on an
    # intact-basalt impact (benchmarks/timestep/README.md: 4 flaw seeds, n_target 4000 and
    # 8000) 0.6 against 0.3 moves M_lr/M_tot by +0.02 (flaw scatter 0.03-0.04, resolution
    # 4000 -> 8000 0.03-0.07) and the damage field by < 0.005 (scatter 0.01), with energy
    # errors 2-4e-4; 0.9 passes 1e-3 and saves only 1.3x more steps (the damage limiter
    # binds). 1.8x fewer steps than 0.3.
    "time": {"courant": DEFAULT_COURANT, "acceleration_factor": DEFAULT_ACCELERATION_FACTOR,
             "energy_factor": DEFAULT_ENERGY_FACTOR, "dt_min": 0.0},
    "stop": {"max_steps": 10_000_000},
    "output": {"snapshots": True, "diagnostics_interval_steps": 10, "xdmf": True,
               "checkpoint_interval_steps": 2000},
}




def builtin_scenes() -> dict[str, str]:
    """Built-in scene name -> path of its YAML file."""
    folder = importlib.resources.files("sph").joinpath(SCENE_DIR)
    out = {}
    for entry in folder.iterdir():
        if entry.name.endswith(".yaml"):
            out[entry.name[:-5]] = str(entry)
    return dict(sorted(out.items()))


def scene_descriptions() -> dict[str, str]:
    out = {}
    for name, path in builtin_scenes().items():
        with open(path) as f:
            data = load_yaml(f)
        out[name] = str(data.get("description", "")).strip().splitlines()[0]
    return out


def _read_yaml(source: str) -> tuple[dict, str]:
    scenes = builtin_scenes()
    if source in scenes:
        path = scenes[source]
    elif os.path.exists(source):
        path = source
    else:
        raise SceneError(f"scene {source!r}: not a built-in scene ({', '.join(scenes)}) "
                         f"and no such file")
    with open(path) as f:
        try:
            data = load_yaml(f)
        except DuplicateKeyError as exc:     # YAML 1.2.2 sec. 3.2.1.1: keys are unique
            raise SceneError(f"scene file {path}: {exc}") from None
        except yaml.YAMLError as exc:
            raise SceneError(f"scene file {path}: not valid YAML: {exc}") from None
    if not isinstance(data, dict):
        raise SceneError(f"scene file {path}: expected a mapping at the top level")
    return data, os.path.dirname(os.path.abspath(path))


def parse_assignment(text: str) -> tuple[list[str], object]:
    if "=" not in text:
        raise SceneError(f"--set {text!r}: expected key.path=value")
    key, raw = text.split("=", 1)
    key = key.strip()
    if not key:
        raise SceneError(f"--set {text!r}: empty key")
    try:
        value = load_yaml(raw) if raw.strip() != "" else ""
    except DuplicateKeyError as exc:     # a flow mapping written on the command line
        raise SceneError(f"--set {text!r}: duplicate key {key}.{exc.key_path} in the value "
                         f"(each key may appear once in a mapping)") from None
    except yaml.YAMLError:
        value = raw
    if isinstance(value, str):
        # YAML 1.1 reads '1e-6' as a string; numbers in exponent form are meant here
        try:
            value = float(value)
        except ValueError:
            pass
    return key.split("."), value


def apply_override(scene: dict, path: list[str], value) -> None:
    node = scene
    for depth, part in enumerate(path[:-1]):
        if isinstance(node, list):
            try:
                node = node[int(part)]
            except (ValueError, IndexError):
                raise SceneError(f"--set {'.'.join(path)}: {part!r} is not an index of the "
                                 f"list at {'.'.join(path[:depth]) or '<root>'}") from None
            continue
        if part not in node or node[part] is None:
            node[part] = {}
        node = node[part]
        if not isinstance(node, (dict, list)):
            raise SceneError(f"--set {'.'.join(path)}: {'.'.join(path[:depth + 1])} is a value,"
                             f" not a mapping")
    last = path[-1]
    if isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value


def _merge_defaults(scene: dict, defaults: dict) -> None:
    for key, value in defaults.items():
        if key not in scene:
            scene[key] = copy.deepcopy(value)
        elif isinstance(value, dict) and isinstance(scene[key], dict):
            _merge_defaults(scene[key], value)


def _format_path(path) -> str:
    return ".".join(str(p) for p in path) or "<root>"


# -- derived values: errors that name what the user wrote ---------------------------------
class Derivation(NamedTuple):
    """How a generator derived a scene key from keys the user set.

    ``sources``: ``[(key path, value, units), ...]`` the keys the value follows from (the
    ones the user set where the generator can tell); ``formula``: the derivation in those
    keys' names (e.g. ``stop.t_end / 10``); ``units`` of the derived value. When the derived
    value is invalid the error names the sources first (:func:`derived_error`).
    """
    sources: list
    formula: str
    units: str = ""


def _quantity(value, units: str = "") -> str:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return repr(value)
    return f"{value:g}" + (f" {units}" if units else "")


class DerivedValueError(SceneError):
    """An invalid value derived from keys the user set; the message names those keys."""

    def __init__(self, sources, key, value, expected, formula="", units=""):
        self.sources, self.key, self.value = list(sources), key, value
        self.expected, self.formula, self.units = expected, formula, units
        given = " and ".join(f"{k} = {_quantity(v, u)}" for k, v, u in self.sources)
        plural = len(self.sources) > 1
        result = f"{formula} = {_quantity(value, units)}" if formula else _quantity(value, units)
        super().__init__(f"scene key{'s' if plural else ''} {given} "
                         f"{'give' if plural else 'gives'} {key} = {result}: expected {expected}")

    def naming_only(self, keys) -> "DerivedValueError":
        """The same error naming only those of its sources among ``keys`` (the ``--set``
        keys: what the user just typed), or itself if it has none of them."""
        chosen = [s for s in self.sources if s[0] in keys]
        if not chosen or len(chosen) == len(self.sources):
            return self
        return DerivedValueError(chosen, self.key, self.value, self.expected, self.formula,
                                 self.units)


def derived_error(sources, key: str, value, expected: str, formula: str = "",
                  units: str = "") -> DerivedValueError:
    """The one-line error for an invalid derived value: the user's keys, the derivation,
    the value it gave and what was expected, e.g. ``scene key stop.t_end = -1 s gives
    output.snapshot_interval = stop.t_end / 10 = -0.1 s: expected > 0 s``. ``sources``:
    ``[(key path, value, units)]``; :func:`load_scene` narrows them to the ``--set`` keys
    when some of them were set there."""
    return DerivedValueError(sources, key, value, expected, formula, units)


def _expected_text(schema: dict, units: str = "") -> str:
    """What a schema fragment asks for, in words (``> 0 s``, ``>= 0``, ``one of [...]``)."""
    unit = f" {units}" if units else ""
    parts = []
    if "exclusiveMinimum" in schema:
        parts.append(f"> {schema['exclusiveMinimum']:g}{unit}")
    if "minimum" in schema:
        parts.append(f">= {schema['minimum']:g}{unit}")
    if "maximum" in schema:
        parts.append(f"<= {schema['maximum']:g}{unit}")
    if "enum" in schema:
        parts.append(f"one of {schema['enum']}")
    if not parts and "type" in schema:
        parts.append(f"a value of type {schema['type']}")
    return " and ".join(parts) or "a valid value"


def validate_scene(scene: dict, derived: dict | None = None) -> None:
    """Schema and physical checks of a resolved scene. ``derived``: key path -> Derivation
    of the keys a generator filled (:func:`load_scene`); an invalid one is reported as
    what the user wrote and how it was derived."""
    derived = derived or {}
    # derived keys first, in the order they were derived (upstream first: stop.t_end before
    # the output.snapshot_interval that follows from it), then the rest by path
    order = {key: rank for rank, key in enumerate(derived)}
    errors = sorted(jsonschema.Draft202012Validator(SCENE_SCHEMA).iter_errors(scene),
                    key=lambda e: (order.get(_format_path(e.absolute_path), len(order)),
                                   [str(p) for p in e.absolute_path]))
    if errors:
        e = errors[0]
        where = _format_path(e.absolute_path)
        if where in derived and e.validator not in ("additionalProperties", "required"):
            d = derived[where]
            raise derived_error(d.sources, where, e.instance, _expected_text(e.schema, d.units),
                                d.formula, d.units)
        if e.validator == "additionalProperties":
            allowed = sorted(e.schema.get("properties", {}))
            raise SceneError(f"scene key {where}: {e.message}; allowed keys: {allowed}")
        if e.validator == "required":
            raise SceneError(f"scene key {where}: {e.message}")
        expected = {k: v for k, v in e.schema.items() if k in (
            "type", "enum", "minimum", "exclusiveMinimum", "maximum", "pattern")}
        raise SceneError(f"scene key {where}: value {e.instance!r} is invalid: {e.message}"
                         f" (expected {expected})")
    for key, d in derived.items():          # upstream first, as above
        value = _lookup(scene, key)
        if isinstance(value, float) and not math.isfinite(value):
            raise derived_error(d.sources, key, value, "a finite number", d.formula, d.units)
    _check_finite(scene)
    if scene.get("time", {}).get("individual_steps"):
        from sph.individual_steps import refusal
        reason = refusal(scene)
        if reason:
            raise SceneError(reason)
    elif scene.get("gravity", {}).get("per_cycle"):
        raise SceneError("scene key gravity.per_cycle: gravity once per cycle needs "
                         "time.individual_steps: true (with global steps, gravity.substeps "
                         "sets how many steps share one gravity evaluation)")
    if scene.get("density") == "continuity_grad_h" and scene.get("strength", {}).get("enabled"):
        raise SceneError("scene key density: continuity_grad_h is implemented in the fluid "
                         "scheme only; set strength.enabled: false or density: continuity")
    if (scene.get("artificial_conductivity", {}).get("alpha", 0.0) > 0.0
            and scene.get("strength", {}).get("enabled")):
        raise SceneError("scene key artificial_conductivity.alpha: the artificial conductivity "
                         "is implemented in the fluid scheme only; set strength.enabled: false "
                         "or artificial_conductivity.alpha: 0")
    av = scene.get("artificial_viscosity", {})
    if av.get("switch", "none") != "none":
        if not av.get("alpha", 1.0) > 0.0:
            raise SceneError("scene key artificial_viscosity.switch: a viscosity switch needs "
                             "artificial_viscosity.alpha > 0 (its ceiling alpha_max)")
        if av.get("alpha_min", DEFAULT_ALPHA_MIN) > av.get("alpha", 1.0):
            raise SceneError(f"scene key artificial_viscosity.alpha_min: value "
                             f"{av.get('alpha_min')!r} must not exceed artificial_viscosity."
                             f"alpha = {av.get('alpha', 1.0)!r} (the switch's ceiling)")
    smoothing = scene.get("smoothing", {})
    if "h_max" in smoothing and smoothing["h_max"] <= smoothing.get("h_min", 0.0):
        raise SceneError(f"scene key smoothing.h_max: value {smoothing['h_max']!r} must exceed "
                         f"smoothing.h_min = {smoothing.get('h_min', 0.0)!r}")


#: the only scene keys where infinity is meaningful ("no limit"); NaN is never valid
INFINITE_ALLOWED = {("smoothing", "h_max"), ("time", "dt_max"), ("stop", "max_wall_time_s")}


def _lookup(scene: dict, key: str):
    node = scene
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def _check_finite(node, path=()) -> None:
    """Every number a user gives must be finite (YAML's .nan/.inf, or 1e400, which YAML
    reads as inf): a NaN density or an infinite t_end would otherwise reach the compute."""
    if isinstance(node, dict):
        for key, value in node.items():
            _check_finite(value, path + (key,))
    elif isinstance(node, list):
        for index, value in enumerate(node):
            _check_finite(value, path + (index,))
    elif isinstance(node, float) and not math.isfinite(node):
        if math.isinf(node) and node > 0 and tuple(path) in INFINITE_ALLOWED:
            return
        raise SceneError(f"scene key {_format_path(path)}: value {node!r} is not a finite "
                         f"number" + (" (a number beyond 1.8e308 reads as inf)"
                                      if math.isinf(node) else ""))


def _check_initial_conditions_file(scene: dict) -> None:
    """An ``initial_conditions`` file is read and checked now, before any compute."""
    from sph.io.snapshot import read_snapshot
    from sph.errors import InputFileError
    ic = scene["initial_conditions"]
    try:
        particles, attrs = read_snapshot(ic)
    except InputFileError as exc:
        raise SceneError(f"scene key initial_conditions: {exc}") from None
    if int(attrs["dim"]) != scene["dim"]:
        raise SceneError(f"scene key initial_conditions: {ic} has dim = {attrs['dim']}, "
                         f"the scene has dim = {scene['dim']}")
    n_materials = len(scene["materials"])
    if int(particles.material_id.max()) >= n_materials or int(particles.material_id.min()) < 0:
        raise SceneError(f"scene key initial_conditions: {ic} uses material_id "
                         f"{int(particles.material_id.min())}-{int(particles.material_id.max())}"
                         f" but the scene defines {n_materials} material(s)")


def resolve_material_record(name: str, spec: dict) -> dict:
    """A scene material spec -> a full parameter record (library entry + overrides)."""
    spec = dict(spec or {})
    library = spec.pop("library", None)
    overrides = dict(spec.pop("overrides", {}) or {})
    overrides.update(spec)     # direct parameters at the top level act as overrides
    if library is not None:
        from sph.materials.library import resolve_material
        try:
            record = resolve_material(library, overrides)
        except (KeyError, ValueError) as exc:
            raise SceneError(f"scene key materials.{name}: {exc}") from None
        record = dict(record)
        record["library"] = library
    else:
        record = {}
        for key, value in overrides.items():
            if key not in PARAMETER_NAMES and key not in MODEL_TABLES and key != "source":
                raise SceneError(f"scene key materials.{name}.{key}: unknown material "
                                 f"parameter (value {value!r}); expected one of "
                                 f"{sorted(PARAMETER_NAMES) + sorted(MODEL_TABLES)}")
            record[key] = value
    record["name"] = name
    _check_material(name, record)
    return record


def _check_material(name: str, record: dict) -> None:
    def bad(key, expected):
        raise SceneError(f"scene key materials.{name}.{key}: value {record.get(key)!r} is "
                         f"unphysical; expected {expected}")

    for key, table in MODEL_TABLES.items():
        if key in record and record[key] not in table:
            raise SceneError(f"scene key materials.{name}.{key}: value {record[key]!r} is not "
                             f"one of {sorted(table)}")
    for key, value in record.items():
        if key in PARAMETER_NAMES:
            if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
                raise SceneError(f"scene key materials.{name}.{key}: value {value!r} is not a "
                                 f"finite number")
    eos = record.get("eos", "ideal_gas")
    if eos == "ideal_gas" and record.get("gamma", 5.0 / 3.0) <= 1.0:
        bad("gamma", "gamma > 1 for an ideal gas")
    if eos != "ideal_gas" and record.get("rho0", 0.0) <= 0.0:
        bad("rho0", "a reference density > 0 kg/m^3")
    for key in ("shear_modulus", "bulk_modulus", "cohesion_Y0", "limiting_strength_Y_M",
                "damaged_friction_mu_d", "internal_friction_mu_i", "weibull_k", "weibull_m"):
        if record.get(key, 0.0) < 0.0:
            bad(key, ">= 0")
    if record.get("alpha_0", 1.0) < 1.0:
        bad("alpha_0", "alpha_0 >= 1 (distention = rho_s / rho)")


def _configure_from_generator(scene: dict) -> dict:
    """Let the generator fill the scene keys that follow from its parameters.

    A generator module may define ``configure_scene(scene)``; it runs after the ``--set``
    overrides and before the defaults, so it can tell keys the user gave from keys left
    out (it must only fill keys that are absent, which also makes it idempotent on the
    resolved scene that a run directory keeps for ``--resume``). It returns the
    :class:`Derivation` of each key it filled (key path -> Derivation), so that an invalid
    derived value is reported as the keys the user set and how it followed from them.
    """
    ic = scene.get("initial_conditions")
    if isinstance(ic, dict) and isinstance(ic.get("generator"), str):
        from sph.setup.generators import get_generator
        module = get_generator(ic["generator"])
        if hasattr(module, "configure_scene"):
            return module.configure_scene(scene) or {}
    return {}


def load_scene(source: str | dict, overrides: list[str] | None = None) -> dict:
    """Read (name, path or dict), apply ``key.path=value`` overrides, fill defaults, validate.

    An invalid value a generator derived names the ``--set`` keys it follows from when the
    user set some of them there (else the scene's keys it follows from)."""
    set_keys = set()
    for text in overrides or []:
        if "=" in text:
            set_keys.add(text.split("=", 1)[0].strip())
    try:
        return _load_scene(source, overrides)
    except DerivedValueError as exc:
        raise exc.naming_only(set_keys) from None


def _load_scene(source, overrides) -> dict:
    if isinstance(source, dict):
        scene, base_dir = copy.deepcopy(source), os.getcwd()
    else:
        scene, base_dir = _read_yaml(source)
    for text in overrides or []:
        path, value = parse_assignment(text)
        apply_override(scene, path, value)
    _check_finite(scene)           # before a generator derives anything from the values
    derived = _configure_from_generator(scene)
    _merge_defaults(scene, DEFAULTS)
    validate_scene(scene, derived)
    ic = scene["initial_conditions"]
    if isinstance(ic, str) and not os.path.isabs(ic):
        candidate = os.path.join(base_dir, ic)
        scene["initial_conditions"] = candidate if os.path.exists(candidate) else os.path.abspath(ic)
    if isinstance(scene["initial_conditions"], str) and not os.path.exists(scene["initial_conditions"]):
        raise SceneError(f"scene key initial_conditions: file {scene['initial_conditions']!r} "
                         f"does not exist")
    if isinstance(scene["initial_conditions"], str):
        _check_initial_conditions_file(scene)
    if isinstance(scene["initial_conditions"], dict):
        from sph.setup.generators import check_generator, get_generator, resolved_parameters
        check_generator(scene)
        module = get_generator(scene["initial_conditions"]["generator"])
        if hasattr(module, "material_overrides"):
            # a generator may derive material values from its own parameters (documented
            # there); values the scene sets explicitly win
            for name, values in module.material_overrides(resolved_parameters(scene), scene).items():
                spec = scene["materials"].setdefault(name, {}) or {}
                overrides = spec.setdefault("overrides", {}) or {}
                for key, value in values.items():
                    overrides.setdefault(key, float(value))
                spec["overrides"] = overrides
                scene["materials"][name] = spec
    build_materials(scene)   # resolves and checks every material now, before any compute
    return scene


def build_materials(scene: dict) -> MaterialTable:
    records = [resolve_material_record(name, spec) for name, spec in scene["materials"].items()]
    return MaterialTable(records)


def scene_to_yaml(scene: dict) -> str:
    return yaml.safe_dump(scene, sort_keys=False)
