"""The errors a user can be shown, in one leaf module that imports nothing of the package.

Physics, generators and the configuration layer all raise :class:`SceneError` for invalid
input; keeping it here (and not in :mod:`sph.scene`) means a generator can raise it without
importing the scene loader that imports the generators (no import cycle).
"""
from __future__ import annotations


class SceneError(ValueError):
    """A scene is invalid; the message names the key, the value and what was expected."""
