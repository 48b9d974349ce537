"""HDF5 snapshots: self-describing, SI, readable with plain h5py (schema in the README).

Root attributes: ``time`` (s), ``dim``, ``units`` ("SI"), ``scene`` (the resolved scene as
YAML), ``code_version``, ``step``. Group ``particles``: one dataset per field, each with
``units`` and ``description`` attributes; vectors are (N, dim) and the deviatoric stress
(N, dim, dim). Group ``materials``: one subgroup per material, named by the material and
carrying ``material_id``, the model names and every parameter (SI) as attributes, plus
``sources`` (JSON) with the citations.

A snapshot is also an input: :func:`read_snapshot` returns particles that a scene can
start from (``initial_conditions: path.h5``). Fields absent from a file take the schema's
defaults (damage 0, distention 1, stress 0); a reader rejects files that lack a required
field with a message naming it.
"""
from __future__ import annotations

import json
import os

import h5py
import numpy as np

from sph import __version__
from sph.errors import InputFileError
from sph.materials import MODEL_TABLES, PARAMETER_NAMES, PARAMETERS
from sph.particles import FIELDS, OPTIONAL_FIELDS, Particles

REQUIRED_ON_READ = ("position", "velocity", "mass", "density", "specific_internal_energy",
                    "smoothing_length")


def write_snapshot(path: str, particles: Particles, time: float, dim: int, scene_yaml: str,
                   materials=None, step: int = 0, extra_attrs: dict | None = None) -> None:
    """Write one snapshot atomically (to ``path.tmp``, then rename)."""
    tmp = path + ".tmp"
    with h5py.File(tmp, "w") as f:
        f.attrs["time"] = float(time)
        f.attrs["time_units"] = "s"
        f.attrs["dim"] = int(dim)
        f.attrs["units"] = "SI"
        f.attrs["scene"] = scene_yaml
        f.attrs["code_version"] = __version__
        f.attrs["step"] = int(step)
        for key, value in (extra_attrs or {}).items():
            f.attrs[key] = value
        group = f.create_group("particles")
        table = dict(FIELDS)
        table.update(OPTIONAL_FIELDS)
        for name, data in particles.fields.items():
            if name not in table:
                continue
            shape, _, units, description = table[name]
            if len(shape) == 1:
                data = data[:, :dim]
            elif len(shape) == 2:
                data = data[:, :dim, :dim]
            dset = group.create_dataset(name, data=data)
            dset.attrs["units"] = units
            dset.attrs["description"] = description
        if materials is not None:
            mgroup = f.create_group("materials")
            for m, record in enumerate(materials.records):
                sub = mgroup.create_group(record["name"])
                sub.attrs["material_id"] = m
                sub.attrs["name"] = record["name"]
                if "library" in record:
                    sub.attrs["library"] = record["library"]
                for key in MODEL_TABLES:
                    sub.attrs[key] = record.get(key, "none" if key != "eos" else "ideal_gas")
                for slot, (pname, unit, _) in enumerate(PARAMETERS):
                    sub.attrs[pname] = float(materials.params[m, slot])
                sub.attrs["units"] = json.dumps({p: u for p, u, _ in PARAMETERS})
                sub.attrs["sources"] = json.dumps(record.get("source", {}))
    os.replace(tmp, path)


def read_snapshot(path: str, check_values: bool = True) -> tuple[Particles, dict]:
    """Read a snapshot; returns (particles, root attributes + ``materials`` records).

    Everything that can be wrong with a file a user hands over raises
    :class:`~sph.errors.InputFileError` naming the file: missing, not HDF5 (text, empty,
    truncated, corrupted), no ``particles`` group, a required dataset missing, datasets of
    different lengths, zero particles, and (``check_values``) a non-finite or non-positive
    value where the schema needs a finite or positive one.
    """
    if not os.path.exists(path):
        raise InputFileError(f"snapshot {path}: no such file")
    try:
        with h5py.File(path, "r") as f:
            attrs, arrays, records = _read_groups(f, path)
    except InputFileError:
        raise
    except (OSError, KeyError, ValueError, TypeError) as exc:
        # h5py raises OSError for text, empty, truncated and corrupted files
        raise InputFileError(f"snapshot {path}: not a readable HDF5 snapshot ({exc})") from None
    attrs["materials"] = records
    _check_arrays(path, arrays, check_values)
    n = arrays["mass"].shape[0]
    known = {k: v for k, v in arrays.items() if k in FIELDS or k in OPTIONAL_FIELDS}
    if "id" not in known:
        known["id"] = np.arange(n)
    if "material_id" not in known:
        known["material_id"] = np.zeros(n, dtype=np.int64)
    particles = Particles.from_arrays(**known)
    return particles, attrs


def _read_groups(f, path):
    attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
    if "particles" not in f:
        raise InputFileError(f"snapshot {path}: no 'particles' group; not a snapshot of "
                             f"this schema (README, 'Snapshot schema')")
    group = f["particles"]
    for name in REQUIRED_ON_READ:
        if name not in group:
            raise InputFileError(f"snapshot {path}: required dataset particles/{name} is "
                                 f"missing")
    arrays = {name: group[name][()] for name in group}
    position = arrays["position"]
    if position.ndim != 2 or not 1 <= position.shape[1] <= 3:
        raise InputFileError(f"snapshot {path}: particles/position has shape "
                             f"{position.shape}; expected (N, dim) with dim 1, 2 or 3")
    dim = int(attrs.get("dim", position.shape[1]))
    if dim not in (1, 2, 3):
        raise InputFileError(f"snapshot {path}: root attribute dim = {dim}; expected 1, 2 or 3")
    attrs["dim"] = dim
    records = []
    if "materials" in f:
        subs = sorted(f["materials"].values(), key=lambda g: int(g.attrs["material_id"]))
        for sub in subs:
            rec = {"name": str(sub.attrs["name"])}
            for key in MODEL_TABLES:
                if key in sub.attrs:
                    rec[key] = str(sub.attrs[key])
            for pname in PARAMETER_NAMES:
                if pname in sub.attrs:
                    rec[pname] = float(sub.attrs[pname])
            if "sources" in sub.attrs:
                rec["source"] = json.loads(sub.attrs["sources"])
            records.append(rec)
    return attrs, arrays, records


#: datasets that must be finite and > 0 in a readable state, and those that must be finite
_POSITIVE = ("mass", "density", "smoothing_length")
_FINITE = ("position", "velocity", "specific_internal_energy", "pressure")


def _check_arrays(path, arrays, check_values):
    n = arrays["mass"].shape[0] if arrays["mass"].ndim else 0
    if n == 0:
        raise InputFileError(f"snapshot {path}: holds zero particles")
    for name, data in arrays.items():
        if data.ndim == 0 or data.shape[0] != n:
            raise InputFileError(f"snapshot {path}: particles/{name} has "
                                 f"{data.shape[0] if data.ndim else 0} rows, particles/mass {n}")
    if not check_values:
        return
    ids = arrays.get("id", np.arange(n))
    for name in _POSITIVE + _FINITE:
        if name not in arrays:
            continue
        data = np.asarray(arrays[name], dtype=float).reshape(n, -1)
        bad = ~np.isfinite(data).all(axis=1)
        what = "not finite"
        if name in _POSITIVE and not bad.any():
            bad = ~(data > 0.0).all(axis=1)
            what = "not > 0"
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise InputFileError(f"snapshot {path}: particles/{name} is {what} for "
                                 f"{int(bad.sum())} particle(s), first index {i} (id "
                                 f"{int(ids[i])}): {data[i].tolist()}")
