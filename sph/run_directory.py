"""A run directory belongs to one run: claim it, recognise it, resume only its own run.

``sph run SCENE -o DIR`` writes ``DIR/run.json`` first: the scene's name and the
*fingerprint* of its resolved physics (SHA-256 of the resolved scene without its ``stop`` and
``output`` sections, which a resume may change: ``--resume DIR --set stop.t_end=...``
continues the same physics further). Then

* a new or empty ``DIR`` is used;
* a ``DIR`` that holds a run (``run.json``, ``scene.yaml``, ``summary.json``, a checkpoint or
  snapshots) is refused, unless ``--overwrite`` is given, which empties it first -- stale
  snapshots, ``handoff/`` and ``reacc/`` of another run never mix with the new ones;
* a non-empty ``DIR`` that holds no run is always refused (``--overwrite`` does not delete
  files that are not a run's);
* ``--resume DIR`` needs the run's ``scene.yaml`` and ``checkpoint.npz``, and the checkpoint's
  fingerprint must be that of the scene (a checkpoint of another run in the same directory
  is refused); ``sph run OTHER --resume DIR`` is refused unless OTHER resolves to the same
  physics.
"""
from __future__ import annotations

import hashlib
import json
import os
import shutil

from sph import __version__
from sph.errors import RunDirectoryError

RUN_RECORD = "run.json"
#: files and folders whose presence marks a directory as a run's
RUN_MARKERS = ("run.json", "scene.yaml", "summary.json", "checkpoint.npz", "final.h5",
               "diagnostics.csv", "last_good.h5", "snapshot_0000.h5")
#: scene sections that do not change the physics (a resume may change them)
NON_PHYSICS_KEYS = ("stop", "output", "description")


def scene_fingerprint(scene: dict) -> str:
    """SHA-256 (16 hex digits) of the resolved scene's physics."""
    physics = {k: v for k, v in scene.items() if k not in NON_PHYSICS_KEYS}
    text = json.dumps(physics, sort_keys=True, default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def holds_run(outdir: str) -> bool:
    return os.path.isdir(outdir) and any(
        os.path.exists(os.path.join(outdir, m)) for m in RUN_MARKERS)


def claim(outdir: str, scene: dict, overwrite: bool) -> None:
    """Make ``outdir`` this run's (refuse or, with ``overwrite``, empty a previous run's)."""
    if os.path.exists(outdir) and not os.path.isdir(outdir):
        raise RunDirectoryError(f"output {outdir}: exists and is not a directory")
    if os.path.isdir(outdir) and os.listdir(outdir):
        if not holds_run(outdir):
            raise RunDirectoryError(f"output directory {outdir} is not empty and holds no "
                                    f"run; choose a new or empty directory")
        if not overwrite:
            other = _recorded_scene_name(outdir)
            raise RunDirectoryError(f"output directory {outdir} holds a run "
                                    f"({'scene ' + repr(other) if other else 'an earlier run'})"
                                    f"; give --overwrite to replace it, --resume {outdir} to "
                                    f"continue it, or another -o")
        _empty(outdir)
    os.makedirs(outdir, exist_ok=True)
    record = {"scene": scene["name"], "fingerprint": scene_fingerprint(scene),
              "code_version": __version__}
    with open(os.path.join(outdir, RUN_RECORD), "w") as f:
        json.dump(record, f, indent=2)


def check_resume(outdir: str, scene: dict, requested_scene: dict | None = None) -> None:
    """Refuse a resume whose directory, checkpoint or requested scene do not match."""
    from sph.checkpoint import CHECKPOINT_NAME, read_checkpoint_meta

    fingerprint = scene_fingerprint(scene)
    if requested_scene is not None and scene_fingerprint(requested_scene) != fingerprint:
        raise RunDirectoryError(f"--resume {outdir}: the directory holds a run of scene "
                                f"{scene['name']!r}, not of {requested_scene['name']!r} "
                                f"(their physics differ); give only --resume {outdir}")
    meta = read_checkpoint_meta(os.path.join(outdir, CHECKPOINT_NAME))
    recorded = meta.get("fingerprint")
    if recorded is not None and recorded != fingerprint:
        raise RunDirectoryError(f"--resume {outdir}: {CHECKPOINT_NAME} belongs to another run "
                                f"(fingerprint {recorded}, the directory's scene.yaml "
                                f"{fingerprint}); --set may change only stop.* and output.*")


def _recorded_scene_name(outdir: str) -> str | None:
    try:
        with open(os.path.join(outdir, RUN_RECORD)) as f:
            return json.load(f).get("scene")
    except (OSError, ValueError):
        return None


def _empty(outdir: str) -> None:
    for entry in os.listdir(outdir):
        path = os.path.join(outdir, entry)
        if os.path.isdir(path) and not os.path.islink(path):
            shutil.rmtree(path)
        else:
            os.remove(path)
