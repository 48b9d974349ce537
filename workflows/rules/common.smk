# Configuration, target types and the grid of runs. Plain Python (math, json, shlex) plus
# reaccumulation.scaling_laws (numpy only), so planning stays fast on a login node; the one
# heavier step, loading the sph scene for each distinct run (sph.scene, ~2 s with numba), runs
# once when the workflow starts and not in cluster jobs.
#
# Every config value is checked when the workflow starts (dry runs too): YAML 1.2 numbers,
# finite, the schema, target types, energies, the stage arguments and the sph scene with
# each run's --set values. A bad value ends the workflow with one line naming its key and
# exit status 2 (workflows/config_checks.py).
import json
import math
import shlex
import sys
from pathlib import Path

from snakemake.utils import validate

REPO = Path(workflow.basedir).parent
for _path in (REPO, Path(workflow.basedir)):  # the project may be used from a checkout
    if str(_path) not in sys.path:
        sys.path.insert(0, str(_path))

from reaccumulation import scaling_laws  # noqa: E402
import config_checks  # noqa: E402

SCHEMA = Path(workflow.basedir) / "schemas" / "config.schema.yaml"


def _stop(err):
    """A config error: one line on stderr, exit status 2, nothing planned."""
    print(f"snakemake: {err}", file=sys.stderr)
    sys.exit(2)


try:
    # Snakemake's configfile reader is YAML 1.1 (2e-1, 1.0e9 are strings there)
    config_checks.normalise_numbers(config, [f for f in workflow.configfiles if Path(f).is_file()])
    config_checks.check_finite(config)
    config_checks.check_schema(config, SCHEMA)
except config_checks.ConfigError as _err:
    _stop(_err)
validate(config, str(SCHEMA))  # fills the schema defaults

PYTHON = shlex.quote(sys.executable)
SCRIPTS = Path(workflow.basedir) / "scripts"

# Built-in target types: the four of Jutzi (2015) sec. 3.2 (bulk density 1.3 g/cm^3 for all)
# and the intact basalt of Benz & Asphaug (1999) (rho_0 = 2.7 g/cm^3). The value is passed as
# impact.target_type; the sph stage owns the materials and physics switches of each type.
# First guesses: LS2012 c* = 1.9 is taken for the hydrodynamic target; friction raises Q*_RD
# 5-10x and crushing a further 2-3x (Jutzi 2015 sec. 3.2, Fig. 5), hence factors 5 and 15;
# the cohesive target coincides with target 3 for R_t >= 1 km.
BUILTIN_TARGET_TYPES = {
    "hydro": {"density": 1300.0, "first_guess": {"law": "ls2012", "factor": 1.0}},
    "friction": {"density": 1300.0, "first_guess": {"law": "ls2012", "factor": 5.0}},
    "friction_crushing": {"density": 1300.0, "first_guess": {"law": "ls2012", "factor": 15.0}},
    "friction_crushing_cohesion": {"density": 1300.0,
                                   "first_guess": {"law": "ls2012", "factor": 15.0}},
    "basalt_intact": {"density": 2700.0, "first_guess": {"law": "ba99_basalt_3kms", "factor": 1.0}},
}

SPEED = float(config["impact"]["speed"])
ANGLE = float(config["impact"]["angle_deg"])
DIGITS = int(config["energies"]["significant_digits"])
#: the largest Q_R a projectile no heavier than the target can deliver (gamma = 1): v^2/8
Q_R_MAX = SPEED ** 2 / 8.0


def _config_error(key, value, expected):
    raise config_checks.ConfigError(f"config: {key} = {value!r}: {expected}")


def target_type_spec(name):
    """Resolved description of a target type: base, library, overrides, density, first_guess."""
    custom = config.get("custom_target_types", {})
    if name in custom:
        entry = custom[name]
        base = BUILTIN_TARGET_TYPES[entry["base"]]
        spec = {"base": entry["base"], "library": entry.get("library"),
                "overrides": dict(entry.get("overrides", {})),
                "density": float(entry.get("density", base["density"])),
                "first_guess": dict(entry.get("first_guess", base["first_guess"]))}
    elif name in BUILTIN_TARGET_TYPES:
        b = BUILTIN_TARGET_TYPES[name]
        spec = {"base": name, "library": None, "overrides": {}, "density": b["density"],
                "first_guess": dict(b["first_guess"])}
    else:
        raise KeyError(name)
    spec["first_guess"].update(config.get("first_guess", {}).get(name, {}))
    return spec


def _check_config():
    known = sorted(BUILTIN_TARGET_TYPES) + sorted(config.get("custom_target_types", {}))
    for i, name in enumerate(config["target_types"]):
        if name not in known:
            _config_error(f"target_types[{i}]", name,
                          f"unknown target type; expected one of {known} "
                          "(define new ones under custom_target_types)")
    for name in config.get("custom_target_types", {}):
        if name in BUILTIN_TARGET_TYPES:
            _config_error(f"custom_target_types.{name}", name, "shadows a built-in target type")
    for name, guess in config.get("first_guess", {}).items():
        if name not in known:
            _config_error(f"first_guess.{name}", name, f"unknown target type; expected one of {known}")
    for name in config["target_types"]:
        guess = target_type_spec(name)["first_guess"]
        if guess["law"] == "fixed" and "Q_R" not in guess:
            _config_error(f"first_guess.{name}.Q_R", None, "law 'fixed' needs a Q_R (J/kg)")
    for i, extra in enumerate(config.get("extra_energies", [])):
        if extra["target_type"] not in known:
            _config_error(f"extra_energies[{i}].target_type", extra["target_type"],
                          f"unknown target type; expected one of {known}")
        for q in extra["Q_R"]:
            if q > Q_R_MAX:
                _config_error(f"extra_energies[{i}].Q_R", q,
                              f"above v^2/8 = {Q_R_MAX:.4g} J/kg (projectile heavier than target)")


try:
    _check_config()
except config_checks.ConfigError as _err:
    _stop(_err)


def fmt(value, digits=6):
    """The one string form of a number used in paths *and* passed to the stages."""
    return f"{float(value):.{digits}g}".replace("e+", "e")


def first_guess(target_type, R_t):
    """First-guess Q*_RD (J/kg) of a target type at radius R_t (m)."""
    spec = target_type_spec(target_type)
    guess, rho = spec["first_guess"], spec["density"]
    law = guess["law"]
    try:
        if law == "ls2012":
            q = scaling_laws.ls2012_qstar_for_target(R_t, rho, rho, SPEED, ANGLE)
            if not math.isfinite(q):
                q = Q_R_MAX / 4.0
        elif law.startswith("ba99_"):
            q = float(scaling_laws.qstar_d_benz_asphaug_table(R_t, law[len("ba99_"):]))
        else:
            q = float(guess["Q_R"])
    except (ValueError, ArithmeticError) as err:
        _config_error(f"first_guess.{target_type}.law", law,
                      f"cannot be evaluated at R_t = {R_t} m, impact.speed = {SPEED} m/s ({err})")
    q *= float(guess.get("factor", 1.0))
    if not (math.isfinite(q) and q > 0.0):
        _config_error(f"first_guess.{target_type}", dict(guess),
                      f"gives Q*_RD = {q} J/kg at R_t = {R_t} m; expected a finite number > 0")
    return q


def first_pass_energies(target_type, R_t):
    """Energies spread evenly in log Q_R over span_dex around the first guess, below v^2/8."""
    n, span = int(config["energies"]["n"]), float(config["energies"]["span_dex"])
    centre = math.log10(first_guess(target_type, R_t))
    offsets = [0.0] if n == 1 else [span * (i / (n - 1) - 0.5) for i in range(n)]
    energies = [min(10.0 ** (centre + d), 0.999 * Q_R_MAX) for d in offsets]
    return sorted(set(fmt(q, DIGITS) for q in energies), key=float)


RUN = "runs/{target_type}/Rt{R_t}/N{n_target}/QR{Q_R}"
wildcard_constraints:
    target_type="[A-Za-z][A-Za-z0-9_]*",
    R_t="[0-9.eE-]+",
    n_target="[0-9]+",
    Q_R="[0-9.eE-]+",


def run_dir(point):
    return RUN.format(**point)


def first_pass_points():
    points = []
    for target_type in config["target_types"]:
        for R_t in config["radii"]:
            for n_target in config["resolutions"]:
                for Q_R in first_pass_energies(target_type, R_t):
                    points.append(dict(target_type=target_type, R_t=fmt(R_t), n_target=str(n_target),
                                       Q_R=Q_R))
    for extra in config.get("extra_energies", []):
        for n_target in extra.get("resolutions") or config["resolutions"]:
            for Q_R in extra["Q_R"]:
                points.append(dict(target_type=extra["target_type"], R_t=fmt(extra["R_t"]),
                                   n_target=str(n_target), Q_R=fmt(Q_R, DIGITS)))
    unique = {run_dir(p): p for p in points}
    return [unique[k] for k in sorted(unique)]


def refined_points(pass1_json):
    """Points proposed by the first-pass aggregation (its next_energies), at every resolution."""
    with open(pass1_json) as f:
        pass1 = json.load(f)
    points = []
    for target_type in config["target_types"]:
        for result in pass1.get(target_type, []):
            for Q_R in result["next_energies"]["Q_R"]:
                for n_target in config["resolutions"]:
                    points.append(dict(target_type=target_type, R_t=fmt(result["R_t"]),
                                       n_target=str(n_target), Q_R=fmt(Q_R, DIGITS)))
    return points


def stage_files(points, *names):
    return [f"{run_dir(p)}/{name}" for p in points for name in names]


RUN_FILES = ("point.json", "sph/summary.json", "handoff/handoff.json", "reacc/remnant.json")


def sph_set_items(point):
    """The --set values of one sph run: (config key it comes from, scene key, value text)."""
    t = point["target_type"]
    spec = target_type_spec(t)
    base_key = f"custom_target_types.{t}" if t in config.get("custom_target_types", {}) \
        else "target_types"
    items = [("radii", "impact.target_radius", point["R_t"]),
             (f"energies / first_guess.{t} / extra_energies (Q_R)", "impact.Q_R", point["Q_R"]),
             ("impact.speed", "impact.speed", fmt(SPEED)),
             ("impact.angle_deg", "impact.angle_deg", fmt(ANGLE)),
             (f"{base_key}.base" if base_key != "target_types" else "target_types",
              "impact.target_type", spec["base"]),
             ("resolutions", "impact.n_target", point["n_target"])]
    if spec["library"]:
        items.append((f"{base_key}.library", "materials.target.library", spec["library"]))
    for name, value in sorted(spec["overrides"].items()):
        items.append((f"{base_key}.overrides.{name}", f"materials.target.overrides.{name}",
                      _scalar(value)))
    for key, value in sorted(config["sph"]["set"].items()):
        items.append((f"sph.set.{key}", key, _scalar(value)))
    return items


def sph_sets(wildcards):
    """The --set arguments of one sph run, shell-quoted."""
    point = dict(target_type=wildcards.target_type, R_t=wildcards.R_t, Q_R=wildcards.Q_R,
                 n_target=wildcards.n_target)
    return " ".join("--set " + shlex.quote(f"{k}={v}") for _, k, v in sph_set_items(point))


def _scalar(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def point_record(wildcards):
    """point.json: what this run is, so that every run directory explains itself."""
    spec = target_type_spec(wildcards.target_type)
    return shlex.quote(json.dumps({
        "units": "SI", "target_type": wildcards.target_type, "base_type": spec["base"],
        "library": spec["library"], "overrides": spec["overrides"], "density": spec["density"],
        "R_t": float(wildcards.R_t), "Q_R_requested": float(wildcards.Q_R),
        "n_target": int(wildcards.n_target), "speed": SPEED, "angle_deg": ANGLE,
    }, sort_keys=True))


def resource(rule_name, key, default, scale_with_attempt=False):
    """Resource of a stage rule: config resources.<rule>, per-resolution overrides, retries.

    runtime and mem_mb grow with the attempt number, so a retry (--retries) asks for more.
    """
    def get(wildcards, attempt=1):
        spec = config.get("resources", {}).get(rule_name, {})
        value = spec.get(key, default)
        for entry in spec.get("by_resolution", []):
            if str(entry["n_target"]) == str(getattr(wildcards, "n_target", "")) and key in entry:
                value = entry[key]
        return value * attempt if scale_with_attempt else value
    return get


def _check_runs():
    """The stage arguments, and the sph scene with the --set values of the first-pass runs:
    for each (target type, radius, resolution) its highest energy (the projectile is largest
    there), and for each target type its lowest energy (~20 ms per scene load)."""
    from handoff.cli import build_parser as handoff_parser
    from reaccumulation.cli import build_parser as reaccumulate_parser

    config_checks.check_stage_args("handoff.args", config["handoff"]["args"], handoff_parser,
                                   ["final.h5", "-o", "handoff"])
    config_checks.check_stage_args("reaccumulate.args", config["reaccumulate"]["args"],
                                   reaccumulate_parser, ["handoff", "-o", "reacc"])
    highest, lowest = {}, {}
    for point in first_pass_points():
        key = (point["target_type"], point["R_t"], point["n_target"])
        if key not in highest or float(point["Q_R"]) > float(highest[key]["Q_R"]):
            highest[key] = point
        t = point["target_type"]
        if t not in lowest or float(point["Q_R"]) < float(lowest[t]["Q_R"]):
            lowest[t] = point
    points = {run_dir(p): p for p in [*highest.values(), *lowest.values()]}
    config_checks.check_scene(config["sph"]["scene"],
                              [(name, sph_set_items(p)) for name, p in sorted(points.items())])


if not getattr(workflow, "remote_exec", False):
    try:
        _check_runs()
    except config_checks.ConfigError as _err:
        _stop(_err)
