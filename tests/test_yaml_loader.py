"""YAML 1.2 numbers in every file the project reads (sph.yaml_loader).

Reference: the YAML 1.2.2 core schema (sec. 10.3.2): ``2e-1``, ``1.0e9`` and ``1e+9`` are
floats; PyYAML (YAML 1.1) reads the first two as strings. Exact comparisons: the parse is
a decimal-to-binary conversion, the same Python's float() does.
"""
import math

import pytest
import yaml

from sph.scene import load_scene
from sph.yaml_loader import load_yaml


@pytest.mark.parametrize("text, value", [
    ("2e-1", 0.2), ("1.0e9", 1.0e9), ("1e+9", 1.0e9), ("-3.5E2", -350.0), (".5", 0.5),
    ("1.5", 1.5), ("-.inf", -math.inf)])
def test_yaml_1_2_floats_are_numbers(text, value):
    assert yaml.safe_load(text) in (text, value)     # PyYAML 1.1 may give the string
    assert load_yaml(text) == value and isinstance(load_yaml(text), float)


@pytest.mark.parametrize("text, value", [("3", 3), ("0x10", 16), ("abc", "abc"), ("1e", "1e"),
                                         ("e5", "e5"), ("true", True), ("null", None)])
def test_everything_else_as_pyyaml(text, value):
    assert load_yaml(text) == value and type(load_yaml(text)) is type(value)


def test_scene_file_reads_exponent_without_dot(tmp_path):
    scene = tmp_path / "tube.yaml"
    scene.write_text("name: tube\ndim: 1\nmaterials:\n  gas: {eos: ideal_gas, gamma: 1.4}\n"
                     "initial_conditions:\n  generator: shock_tube\n"
                     "  parameters: {left: {density: 1.0, pressure: 1.0}, "
                     "right: {density: 0.125, pressure: 0.1}, n_left: 40}\n"
                     "stop: {t_end: 2e-1}\n")
    assert load_scene(str(scene))["stop"]["t_end"] == 0.2
