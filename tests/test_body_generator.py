"""Spherical body generator (sph.setup.bodies): volume, count, spacing, uniformity, centre.

Reference: the body's volume (4/3 pi R^3 or pi R^2) and its uniform density; tolerances
are stated per test from measurements at the sizes used here.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from sph.setup.bodies import body_volume, particle_spacing, sphere_particles

RADIUS = 250.0  # m
CASES = [(3, "shells", 6000), (3, "hcp", 6000), (2, "shells", 3000), (2, "hcp", 3000)]


@pytest.mark.parametrize("dim, method, n_target", CASES)
def test_volume_count_spacing_centre(dim, method, n_target):
    position, volume = sphere_particles(RADIUS, n_target, dim=dim, method=method, seed=4)
    n = position.shape[0]
    assert position.shape == (n, dim) and volume.shape == (n,)
    # volumes sum to the body's volume to rounding
    assert volume.sum() == pytest.approx(body_volume(RADIUS, dim), rel=1e-13)
    # shells: N == n_target exactly (largest-remainder rounding); hcp: within 1 %
    if method == "shells":
        assert n == n_target
    else:
        assert abs(n - n_target) <= 0.01 * n_target
    spacing = particle_spacing(RADIUS, n, dim)
    nearest, _ = cKDTree(position).query(position, k=2)
    # shells: closest pair 0.74 (3D) / 0.86 (2D) of the mean spacing, at the Fibonacci
    # poles; hcp: nearest-neighbour distance 1.12 (3D) / 1.07 (2D) spacings
    assert nearest[:, 1].min() > 0.7 * spacing
    # centre of mass at the origin (shells: measured < 1e-4 spacings; hcp recentred)
    assert np.abs(position.mean(axis=0)).max() < 0.01 * spacing
    # nothing outside the body
    assert np.linalg.norm(position, axis=1).max() <= RADIUS * (1 + 1e-12)


def _shell_edges(position):
    """Radial bin edges on the shell boundaries (multiples of dr = R / n_shells)."""
    r = np.linalg.norm(position, axis=1)
    n_shells = np.unique(np.round(r / RADIUS, 9)).size
    return RADIUS * np.arange(n_shells + 1) / n_shells


@pytest.mark.parametrize("dim", [2, 3])
def test_shells_radial_density_uniform(dim):
    """Shell-binned number density within 3 % of the mean in every shell-aligned bin of two
    shells (measured max 0.2 % in 3D, 1.4 % in 2D, from rounding N_k to integers; the
    innermost bin, a handful of particles, is left out)."""
    position, volume = sphere_particles(RADIUS, 6000 if dim == 3 else 3000, dim=dim, seed=1)
    edges = _shell_edges(position)[::2]
    r = np.linalg.norm(position, axis=1)
    counts, _ = np.histogram(r, edges)
    bin_volume = np.diff(edges**dim) / RADIUS**dim * body_volume(RADIUS, dim)
    density = counts / bin_volume / (position.shape[0] / body_volume(RADIUS, dim))
    assert np.abs(density[1:] - 1.0).max() < 0.03
    # particle volumes differ between shells only by the rounding of N_k (measured
    # spread 14 % in 3D, 6.5 % in 2D, largest near the centre)
    assert np.ptp(volume) / volume.mean() < 0.2


@pytest.mark.parametrize("dim", [2, 3])
def test_hcp_radial_density_uniform(dim):
    """Lattice: number density in bins 3 spacings wide within 10 % of the mean away from
    the surface bin and the innermost bin (measured max 2.3 % in 3D, 6.6 % in 2D): the
    lattice is uniform but the count in a thin shell fluctuates with how it cuts the
    lattice planes."""
    position, _ = sphere_particles(RADIUS, 6000 if dim == 3 else 3000, dim=dim, method="hcp")
    spacing = particle_spacing(RADIUS, position.shape[0], dim)
    edges = np.arange(0.0, RADIUS - 1.5 * spacing, 3.0 * spacing)
    r = np.linalg.norm(position, axis=1)
    counts, _ = np.histogram(r, edges)
    bin_volume = np.diff(edges**dim) / RADIUS**dim * body_volume(RADIUS, dim)
    density = counts / bin_volume / (position.shape[0] / body_volume(RADIUS, dim))
    assert np.abs(density[1:] - 1.0).max() < 0.10


def test_shells_isotropic_and_clean_surface():
    """Shells: outer particles at R - dr/2 (a smooth surface); the second-moment tensor is
    isotropic within 1e-3 (measured 6e-5: no preferred axis)."""
    position, volume = sphere_particles(RADIUS, 6000, dim=3, seed=2)
    r = np.linalg.norm(position, axis=1)
    edges = _shell_edges(position)
    dr = edges[1]
    assert r.max() == pytest.approx(RADIUS - 0.5 * dr, rel=1e-12)
    inertia = (volume[:, None, None] * position[:, :, None] * position[:, None, :]).sum(0)
    eigen = np.linalg.eigvalsh(inertia)
    assert (eigen.max() - eigen.min()) / eigen.mean() < 1e-3


def test_reproducible_and_validated():
    a, _ = sphere_particles(RADIUS, 500, seed=9)
    b, _ = sphere_particles(RADIUS, 500, seed=9)
    np.testing.assert_array_equal(a, b)
    with pytest.raises(ValueError, match="method"):
        sphere_particles(RADIUS, 500, method="cubic")
    with pytest.raises(ValueError, match="dim"):
        sphere_particles(RADIUS, 500, dim=1)
