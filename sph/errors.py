"""The errors a user can be shown, in one leaf module that imports nothing of the package.

Physics, generators and the configuration layer all raise :class:`SceneError` for invalid
input; keeping it here (and not in :mod:`sph.scene`) means a generator can raise it without
importing the scene loader that imports the generators (no import cycle).
"""
from __future__ import annotations


class SceneError(ValueError):
    """A scene is invalid; the message names the key, the value and what was expected."""


class InputFileError(ValueError):
    """A file the user gave (snapshot, checkpoint) cannot be read or is inconsistent; the
    message names the file and what is wrong with it."""


class RunDirectoryError(ValueError):
    """An output directory holds another run, or a resume does not match its run."""


#: exit status of every ``sph`` subcommand (README, "Exit status")
EXIT_OK = 0
EXIT_INVALID_INPUT = 2        # invalid scene, file or directory: nothing was computed
EXIT_NUMERICAL_TROUBLE = 3    # the run stopped on NaN, negative density, dt collapse, overflow
EXIT_INTERRUPTED = 130        # SIGINT (Ctrl-C): checkpoint and summary written, 128 + SIGINT
