"""YAML as a user means it: numbers in YAML 1.2 syntax (``2e-1``, ``1.0e9``, ``1e+9``).

PyYAML implements YAML 1.1, where a float needs a dot and a signed exponent: ``2e-1`` and
``1.0e9`` are read as *strings*, while ``--set x=2e-1`` (and every other tool a user knows)
means a number. This loader adds the float pattern of the YAML 1.2 core schema (YAML 1.2.2
spec, sec. 10.3.2) to PyYAML's safe loader, so every file the project reads -- scenes,
``--set`` values, workflow configs -- reads numbers alike. Everything else is PyYAML's safe
loader unchanged (no object construction).
"""
from __future__ import annotations

import re

import yaml

#: YAML 1.2 core-schema float, plus 1.1's forms PyYAML already knows (.inf, .nan, 1_000.0)
_FLOAT_1_2 = re.compile(r"""^(?:
    [-+]?(?:\.[0-9]+|[0-9][0-9_]*(?:\.[0-9_]*)?)(?:[eE][-+]?[0-9]+)?
  | [-+]?\.(?:inf|Inf|INF)
  | \.(?:nan|NaN|NAN)
)$""", re.X)


class NumberSafeLoader(yaml.SafeLoader):
    """PyYAML's SafeLoader with YAML 1.2 floats."""


# the resolver table is a class attribute shared with SafeLoader: copy before adding
NumberSafeLoader.yaml_implicit_resolvers = {
    k: list(v) for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()}
for _first in list("-+.0123456789"):
    NumberSafeLoader.yaml_implicit_resolvers.setdefault(_first, [])
    # integers keep priority (their resolver is tried first for digit-only text)
    NumberSafeLoader.yaml_implicit_resolvers[_first].append(("tag:yaml.org,2002:float", _FLOAT_1_2))


def load_yaml(stream):
    """``yaml.safe_load`` with YAML 1.2 number syntax."""
    return yaml.load(stream, Loader=NumberSafeLoader)
