"""Reader for the pipeline's snapshot schema (HDF5, plain h5py).

This module reads the *file format* described in the project design, not anything from
the ``sph`` package, so a snapshot written by another code with the same schema works.

Schema (all SI): root attributes ``time`` (s), ``dim``, ``units`` (``"SI"``), ``scene``
(YAML text), ``code_version``; group ``particles`` with one dataset per field (``id``,
``position``, ``velocity``, ``mass``, ``density``, ``specific_internal_energy``,
``pressure``, ``smoothing_length``, ``material_id`` and optionally ``damage``,
``distention``, ``deviatoric_stress``, ``sound_speed``); group ``materials`` with one
subgroup per material (attributes ``material_id``, ``name`` and parameters such as
``vaporisation_energy`` and ``rho0``). Absent optional fields take their defaults
(damage 0, distention 1, stress 0).

Every array read is checked (:func:`check_particle_fields`): the right shape, finite, and
mass, density and smoothing length > 0; the first bad particle is named by index and id.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import h5py
import numpy as np

from .errors import InputError

REQUIRED_FIELDS = ("id", "position", "velocity", "mass", "density",
                   "specific_internal_energy", "pressure", "smoothing_length", "material_id")


#: Fields that must be > 0 (besides finite): a sphere radius (3 m / (4 pi rho))^(1/3)
#: needs m, rho > 0, the fragment linking length needs h > 0.
POSITIVE_FIELDS = ("mass", "density", "smoothing_length")


class SnapshotError(InputError):
    """The file is not a valid snapshot for the handoff (names the key and the problem)."""


@dataclasses.dataclass
class Material:
    material_id: int
    name: str
    parameters: dict

    @property
    def vaporisation_energy(self) -> float:
        """Specific energy above which a particle counts as vapour (J/kg); 0 = never."""
        return float(self.parameters.get("vaporisation_energy", 0.0))


@dataclasses.dataclass
class Snapshot:
    """A 3D particle state, all arrays in SI units."""
    path: str
    time: float
    dim: int
    code_version: str
    scene: str
    id: np.ndarray                      # (N,) int64
    position: np.ndarray                # (N, 3) m
    velocity: np.ndarray                # (N, 3) m/s
    mass: np.ndarray                    # (N,) kg
    density: np.ndarray                 # (N,) kg/m^3
    specific_internal_energy: np.ndarray  # (N,) J/kg
    smoothing_length: np.ndarray        # (N,) m
    material_id: np.ndarray             # (N,) int
    damage: np.ndarray                  # (N,) 0..1
    distention: np.ndarray              # (N,) >= 1
    materials: list[Material]
    fields_present: tuple[str, ...]

    @property
    def n(self) -> int:
        return int(self.mass.size)


def _attr_str(value) -> str:
    if isinstance(value, bytes):
        return value.decode()
    return str(value)


def _open(path):
    try:
        return h5py.File(path, "r")
    except FileNotFoundError:
        raise SnapshotError(f"{path}: no such file") from None
    except OSError as err:
        raise SnapshotError(f"{path}: cannot be read as HDF5 ({err})") from None


def _read_fields(path, g):
    """Every dataset of ``particles`` (but the stress), each checked for its row count."""
    if not isinstance(g["mass"], h5py.Dataset) or g["mass"].ndim != 1:
        raise SnapshotError(f"{path}: particles/mass is not a one-dimensional dataset")
    n = g["mass"].shape[0]
    data = {}
    for k in g.keys():
        if k == "deviatoric_stress":
            continue                 # not needed by the handoff
        if not isinstance(g[k], h5py.Dataset):
            raise SnapshotError(f"{path}: particles/{k} is a group, expected a dataset")
        arr = np.asarray(g[k][()])
        if arr.ndim == 0 or arr.shape[0] != n:
            raise SnapshotError(f"{path}: particles/{k} has shape {arr.shape}, expected "
                                f"{n} rows (length of particles/mass)")
        if arr.dtype.kind not in "biuf":
            raise SnapshotError(f"{path}: particles/{k} has dtype {arr.dtype}, expected numbers")
        data[k] = arr
    for k in ("position", "velocity"):
        if data[k].shape != (n, 3):
            raise SnapshotError(f"{path}: particles/{k} has shape {data[k].shape}, "
                                f"expected ({n}, 3)")
    for k, arr in data.items():
        if k not in ("position", "velocity") and arr.ndim != 1:
            raise SnapshotError(f"{path}: particles/{k} has shape {arr.shape}, expected ({n},)")
    return data


def check_particle_fields(path, data):
    """:class:`SnapshotError` naming the first particle (index and id) whose value in any
    field is not finite, or not > 0 in :data:`POSITIVE_FIELDS`; ids must be unique."""
    ids = data["id"]
    if ids.dtype.kind == "f" and not (np.isfinite(ids).all() and (ids == np.round(ids)).all()):
        k = int(np.flatnonzero(~np.isfinite(ids) | (ids != np.round(ids)))[0])
        raise SnapshotError(f"{path}: particles/id of particle {k} = {ids[k]!r}: expected an "
                            "integer")
    ids = ids.astype(np.int64)
    for name in sorted(data):
        arr = data[name]
        flat = arr.reshape(arr.shape[0], -1)
        bad = ~np.isfinite(flat).all(axis=1) if arr.dtype.kind == "f" else \
            np.zeros(arr.shape[0], dtype=bool)
        positive = name in POSITIVE_FIELDS
        if positive:
            bad |= ~(flat > 0).all(axis=1)
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            raise SnapshotError(
                f"{path}: particles/{name} of particle {k} (id {int(ids[k])}) = "
                f"{arr[k].tolist()}: expected finite{' and > 0' if positive else ''} "
                f"({int(bad.sum())} bad particle(s) in all)")
    uniq, first, counts = np.unique(ids, return_index=True, return_counts=True)
    if uniq.size != ids.size:
        dup = uniq[counts > 1][0]
        where = np.flatnonzero(ids == dup)[:2].tolist()
        raise SnapshotError(f"{path}: particles/id values are not unique: id {int(dup)} at "
                            f"particles {where[0]} and {where[1]}")


def _read_materials(path, f):
    materials = []
    if "materials" in f:
        for name, sub in f["materials"].items():
            params = {k: (v.item() if hasattr(v, "item") and np.ndim(v) == 0 else v)
                      for k, v in sub.attrs.items()}
            mid = int(params.get("material_id", len(materials)))
            e_vap = params.get("vaporisation_energy", 0.0)
            try:
                e_vap = float(e_vap)
            except (TypeError, ValueError):
                e_vap = float("nan")
            if not (np.isfinite(e_vap) and e_vap >= 0.0):
                raise SnapshotError(f"{path}: materials/{name} attribute vaporisation_energy "
                                    f"= {params.get('vaporisation_energy')!r}: expected a "
                                    "finite number >= 0 (J/kg; 0 = never)")
            materials.append(Material(mid, _attr_str(params.get("name", name)), params))
    materials.sort(key=lambda m: m.material_id)
    return materials


def read_snapshot(path: str | Path) -> Snapshot:
    """Read and validate a snapshot; raise :class:`SnapshotError` naming what is wrong."""
    path = str(path)
    try:
        return _read_snapshot(path)
    except (OSError, KeyError) as err:      # a damaged file: h5py fails inside a read
        raise SnapshotError(f"{path}: cannot be read ({err})") from None


def _read_snapshot(path: str) -> Snapshot:
    with _open(path) as f:
        for key in ("time", "dim"):
            if key not in f.attrs:
                raise SnapshotError(f"{path}: root attribute '{key}' missing")
        dim = int(f.attrs["dim"])
        if dim != 3:
            raise SnapshotError(
                f"{path}: root attribute 'dim' = {dim}; the handoff to REBOUND needs a 3D "
                "snapshot (dim = 3)")
        t = float(f.attrs["time"])
        if not np.isfinite(t):
            raise SnapshotError(f"{path}: root attribute 'time' = {t!r}: expected finite")
        units = _attr_str(f.attrs.get("units", "SI"))
        if units != "SI":
            raise SnapshotError(f"{path}: root attribute 'units' = {units!r}, expected 'SI'")
        if "particles" not in f:
            raise SnapshotError(f"{path}: group 'particles' missing")
        g = f["particles"]
        missing = [k for k in REQUIRED_FIELDS if k not in g]
        if missing:
            raise SnapshotError(f"{path}: particles/{missing[0]} missing "
                                f"(required fields: {', '.join(REQUIRED_FIELDS)})")
        data = _read_fields(path, g)
        n = data["mass"].shape[0]
        check_particle_fields(path, data)
        materials = _read_materials(path, f)
        snap = Snapshot(
            path=path, time=t, dim=dim,
            code_version=_attr_str(f.attrs.get("code_version", "unknown")),
            scene=_attr_str(f.attrs.get("scene", "")),
            id=data["id"].astype(np.int64), position=data["position"].astype(np.float64),
            velocity=data["velocity"].astype(np.float64),
            mass=data["mass"].astype(np.float64), density=data["density"].astype(np.float64),
            specific_internal_energy=data["specific_internal_energy"].astype(np.float64),
            smoothing_length=data["smoothing_length"].astype(np.float64),
            material_id=data["material_id"].astype(np.int64),
            damage=(data["damage"].astype(np.float64) if "damage" in data
                    else np.zeros(n)),
            distention=(data["distention"].astype(np.float64) if "distention" in data
                        else np.ones(n)),
            materials=materials, fields_present=tuple(sorted(data.keys())))
    if materials and (snap.material_id.min() < 0
                      or snap.material_id.max() >= len(materials)):
        k = int(np.flatnonzero((snap.material_id < 0)
                               | (snap.material_id >= len(materials)))[0])
        raise SnapshotError(f"{path}: particles/material_id of particle {k} (id "
                            f"{int(snap.id[k])}) = {int(snap.material_id[k])}: out of range "
                            f"0..{len(materials) - 1}")
    return snap
