"""The errors ``reaccumulate`` shows a user (a leaf module: imports nothing of the package).

- :class:`InputError` (exit status 2): the handoff directory, a resume state or a setting is
  invalid; raised before anything is computed, the message names the file and the key.
- :class:`NumericalError` (exit status 3): the run itself went wrong (a non-finite position
  or velocity); the message names the body and the model time.
"""
from __future__ import annotations


class InputError(ValueError):
    """Invalid input: one line naming the file (or option), the key and the problem."""


class NumericalError(RuntimeError):
    """Numerical trouble during the run: one line naming the body and the time."""
