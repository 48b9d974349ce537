"""The errors ``handoff`` shows a user (a leaf module: imports nothing of the package).

- :class:`InputError` (exit status 2): the snapshot or an option is invalid; raised before
  anything is computed or written, the message names the file, the dataset and the first
  bad particle (index and id), or the option.
- :class:`NumericalError` (exit status 3): the handoff's own numbers came out non-finite.
"""
from __future__ import annotations


class InputError(ValueError):
    """Invalid input: one line naming the file (or option), the key and the problem."""


class NumericalError(RuntimeError):
    """The handoff produced a non-finite number from finite input."""
