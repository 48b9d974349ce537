"""Kernel normalisation and gradients in 1, 2 and 3D (analytic: integral of W = 1)."""
import math

import numpy as np
import pytest

from sph.kernels import (CUBIC_SPLINE, WENDLAND_C2, kernel_derivatives, kernel_fused_values,
                         kernel_values)


def _shell_measure(r, dim):
    return {1: 2.0 * np.ones_like(r), 2: 2.0 * math.pi * r, 3: 4.0 * math.pi * r**2}[dim]


@pytest.mark.parametrize("kernel", [CUBIC_SPLINE, WENDLAND_C2])
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_normalisation(kernel, dim):
    # radial quadrature with 200k midpoints over the support 2h: error ~1e-10, tolerance 1e-8
    h = 0.37
    edges = np.linspace(0.0, 2.0 * h, 200_001)
    r = 0.5 * (edges[1:] + edges[:-1])
    w = kernel_values(kernel, dim, r, h)
    integral = np.sum(w * _shell_measure(r, dim)) * (edges[1] - edges[0])
    assert integral == pytest.approx(1.0, abs=1e-8)


@pytest.mark.parametrize("kernel", [CUBIC_SPLINE, WENDLAND_C2])
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_derivative_matches_finite_difference(kernel, dim):
    # central differences with step 1e-6 h: truncation error ~1e-12 relative; tolerance 1e-6
    h = 1.3
    r = np.linspace(0.01, 2.0 * h - 0.01, 400)
    eps = 1e-6 * h
    fd = (kernel_values(kernel, dim, r + eps, h) - kernel_values(kernel, dim, r - eps, h)) / (2 * eps)
    dw = kernel_derivatives(kernel, dim, r, h)
    scale = np.max(np.abs(dw))
    assert np.max(np.abs(fd - dw)) < 1e-6 * scale


@pytest.mark.parametrize("kernel", [CUBIC_SPLINE, WENDLAND_C2])
def test_compact_support_and_monotone(kernel):
    r = np.linspace(0, 3, 301)
    w = kernel_values(kernel, 3, r, 1.0)
    assert np.all(w[r >= 2.0] == 0.0)
    assert np.all(np.diff(w[r < 2.0]) <= 0.0)
    assert np.all(kernel_derivatives(kernel, 3, r, 1.0) <= 0.0)


@pytest.mark.parametrize("kernel", [CUBIC_SPLINE, WENDLAND_C2])
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_fused_hot_loop_forms_match_reference(kernel, dim):
    # the force and density loops use W and F = (dW/dr)/r computed from 1/h; they must equal
    # kernel_value and kernel_derivative / r to round-off (tolerance 1e-13 of the scale), be
    # zero outside the support, and F must stay finite at r = 0 with the analytic limit
    h = 0.83
    r = np.linspace(1e-6, 2.5 * h, 1001)
    w, f, f_alone = kernel_fused_values(kernel, dim, r, h)
    w_ref = kernel_values(kernel, dim, r, h)
    f_ref = kernel_derivatives(kernel, dim, r, h) / r
    assert np.max(np.abs(w - w_ref)) < 1e-13 * np.max(np.abs(w_ref))
    assert np.max(np.abs(f - f_ref)) < 1e-13 * np.max(np.abs(f_ref))
    assert np.array_equal(f, f_alone)
    assert np.all(w[r >= 2 * h] == 0.0) and np.all(f[r >= 2 * h] == 0.0)
    _, f0, _ = kernel_fused_values(kernel, dim, np.zeros(1), h)
    assert np.isfinite(f0[0]) and f0[0] < 0.0
    assert f0[0] == pytest.approx(f_ref[0], rel=1e-4)
