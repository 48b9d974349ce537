"""The particle container: fields stay one array each through updates and re-sorting."""
import numpy as np
import pytest

from sph.particles import Particles


def test_augmented_assignment_updates_the_field_and_survives_a_permute():
    """`p.velocity += dv` must change the field itself: an instance attribute shadowing it
    would keep the old order after `permute` (this broke momentum conservation by 7e-4 in
    the gravity cycles before __setattr__ routed field names to the fields)."""
    p = Particles(5)
    p.mass[:] = np.arange(1.0, 6.0)
    p.velocity += np.arange(15.0).reshape(5, 3)
    assert "velocity" not in p.__dict__
    order = np.array([4, 2, 0, 3, 1])
    before = (p.mass[:, None] * p.velocity).sum(0)
    expected = np.arange(15.0).reshape(5, 3)[order]
    p.permute(order)
    np.testing.assert_array_equal(p.velocity, expected)
    np.testing.assert_array_equal((p.mass[:, None] * p.velocity).sum(0), before)


def test_assigning_a_field_of_the_wrong_shape_is_refused():
    p = Particles(4)
    with pytest.raises(ValueError, match="velocity"):
        p.velocity = np.zeros((3, 3))
    p.label = "not a field"           # other attributes are ordinary
    assert p.label == "not a field" and "label" not in p.fields
