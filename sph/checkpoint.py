"""Checkpoints: the full integrator state, written atomically, restored bit for bit.

``checkpoint.npz`` holds every particle field, every registered array (rates, half-step
values), the neighbour lists in use with every particle's list record (so a resumed run
sums the same neighbours in the same order), each process's own state, and a JSON ``meta`` record: time, step, dt, the
limiter counts, the run's fingerprint (:func:`sph.run_directory.scene_fingerprint`) and
whatever the run loop adds (snapshot index, initial conserved quantities, settling state,
wall time so far). Resuming from it continues the run exactly as if it had not stopped
(tests/test_restart.py). It is written to a temporary name and renamed, so a kill during the
write leaves the previous checkpoint intact.
"""
from __future__ import annotations

import json
import os
import zipfile

import numpy as np

from sph import __version__
from sph.errors import InputFileError

CHECKPOINT_NAME = "checkpoint.npz"


def save_checkpoint(sim, path: str, extra: dict) -> None:
    data = {f"particle/{k}": v for k, v in sim.particles.fields.items()}
    data.update({f"array/{k}": v for k, v in sim.arrays.items()})
    data["neighbour_order"] = sim.neighbours.order
    for k, v in sim.neighbours.checkpoint_state().items():
        data[f"neighbours/{k}"] = v
    for proc in _stateful(sim):
        if hasattr(proc, "checkpoint_state"):
            for k, v in proc.checkpoint_state(sim).items():
                data[f"process/{type(proc).__name__}/{k}"] = v
    meta = {"time": sim.time, "step": sim.step_count, "dt": sim.dt, "limiter": sim.limiter,
            "limiter_particle": sim.limiter_particle,
            "limiter_counts": dict(sim.limiter_counts),
            "pair_interactions": sim.pair_interactions, "code_version": __version__, **extra}
    data["meta"] = np.array(json.dumps(meta))
    tmp = path + ".tmp.npz"
    _write_npz(tmp, data)
    os.replace(tmp, path)


def _write_npz(path: str, data: dict) -> None:
    """``np.savez`` (an uncompressed zip of ``.npy`` members, read by ``np.load``) without
    its copies: a contiguous array is written from its own buffer (``np.savez`` copies it
    through 16 MiB chunks), and a value with a ``blocks()`` method
    (:class:`sph.neighbours.PackedLists`) block by block under its ``shape`` and
    ``dtype``, never whole in memory."""
    fmt = np.lib.format
    with zipfile.ZipFile(path, "w", zipfile.ZIP_STORED, allowZip64=True) as archive:
        for key, value in data.items():
            with archive.open(key + ".npy", "w", force_zip64=True) as member:
                if hasattr(value, "blocks"):
                    fmt.write_array_header_2_0(member, {
                        "descr": fmt.dtype_to_descr(np.dtype(value.dtype)),
                        "fortran_order": False, "shape": tuple(value.shape)})
                    for block in value.blocks():
                        member.write(block)
                    continue
                array = np.asanyarray(value)
                if array.ndim and array.flags.c_contiguous and not array.dtype.hasobject:
                    fmt.write_array_header_2_0(member, fmt.header_data_from_array_1_0(array))
                    member.write(array)
                else:
                    fmt.write_array(member, array, allow_pickle=False)


def _stateful(sim) -> list:
    """The processes, and the individual-time-step integrator if on, whose own state
    (counters) a checkpoint keeps."""
    stepper = getattr(sim, "stepper", None)
    return list(sim.processes) + ([stepper] if stepper is not None else [])


def read_checkpoint_meta(path: str) -> dict:
    """The ``meta`` record of a checkpoint (InputFileError if unreadable)."""
    with _open(path) as f:
        return _meta(f, path)


def load_checkpoint(sim, path: str) -> dict:
    """Restore ``sim`` from ``path``; returns the meta record."""
    with _open(path) as f:
        meta = _meta(f, path)
        try:
            _restore(sim, f)
        except (KeyError, ValueError, OSError, zipfile.BadZipFile) as exc:
            raise InputFileError(f"checkpoint {path}: incomplete or corrupted ({exc}); "
                                 f"start the run again with --overwrite") from None
    sim._refresh_aliases()
    sim.time = meta["time"]
    sim.step_count = meta["step"]
    sim.dt = meta["dt"]
    sim.limiter = meta["limiter"]
    sim.limiter_particle = meta["limiter_particle"]
    sim.limiter_counts.update(meta["limiter_counts"])
    sim.pair_interactions = meta["pair_interactions"]
    return meta


def _open(path):
    if not os.path.exists(path):
        raise InputFileError(f"checkpoint {path}: no such file (the run wrote none; start it "
                             f"again with --overwrite)")
    try:
        return np.load(path, allow_pickle=False)
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        raise InputFileError(f"checkpoint {path}: not a readable checkpoint ({exc}); start "
                             f"the run again with --overwrite") from None


def _meta(f, path):
    try:
        return json.loads(str(f["meta"]))
    except (KeyError, ValueError, OSError, zipfile.BadZipFile) as exc:
        raise InputFileError(f"checkpoint {path}: no readable meta record ({exc})") from None


def _restore(sim, f):
    n = sim.particles.n
    for key in f.files:
        if key.startswith("particle/"):
            value = f[key].copy()
            if value.shape[0] != n:
                raise ValueError(f"{key} has {value.shape[0]} rows, the scene {n} particles")
            sim.particles.fields[key[9:]] = value
        elif key.startswith("array/"):
            sim.arrays[key[6:]] = f[key].copy()
    # each read of an npz member is a fresh array: no copies needed
    sim.neighbours.restore_state({k[11:]: f[k] for k in f.files
                                  if k.startswith("neighbours/")}, sim.dim)
    sim.neighbours.order = f["neighbour_order"].copy()
    for proc in _stateful(sim):
        prefix = f"process/{type(proc).__name__}/"
        state = {k[len(prefix):]: f[k].copy() for k in f.files if k.startswith(prefix)}
        if state and hasattr(proc, "restore_state"):
            proc.restore_state(sim, state)
