"""Lithostatic initial state (sph.setup.hydrostatic).

References: the closed form P(r) = 2/3 pi G rho^2 (R^2 - r^2) of an incompressible
self-gravitating sphere (docs/references.md); mass continuity and the free-surface
condition P(R) = 0 for a compressible (linear) EOS, and its incompressible limit.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import simpson

from sph.setup.bodies import sphere_particles
from sph.setup.hydrostatic import (GRAVITATIONAL_CONSTANT as G, assign_lithostatic,
                             lithostatic_profile, uniform_density_pressure)

RADIUS = 1.0e5      # m: a 100 km target (Jutzi 2015 section 3.2)
DENSITY = 1300.0    # kg/m^3: the Q* study targets of Jutzi 2015


def test_uniform_density_matches_closed_form():
    """Relative error < 1e-6 at every radius below R (measured 4e-13: the adaptive DOP853
    integration runs at rtol 1e-11), P(R) = 0 within 1e-12 P_c, M = 4/3 pi R^3 rho to
    rounding."""
    profile = lithostatic_profile(RADIUS, density=DENSITY, n_r=500)
    exact = uniform_density_pressure(profile.r, RADIUS, DENSITY)
    inside = profile.r < RADIUS
    np.testing.assert_allclose(profile.pressure[inside], exact[inside], rtol=1e-6)
    assert abs(profile.pressure[-1]) < 1e-12 * profile.central_pressure
    assert profile.total_mass == pytest.approx(4 / 3 * math.pi * RADIUS**3 * DENSITY, rel=1e-12)
    assert profile.central_pressure == pytest.approx(
        2 / 3 * math.pi * G * DENSITY**2 * RADIUS**2, rel=1e-9)
    # same body specified by its mass
    by_mass = lithostatic_profile(RADIUS, total_mass=profile.total_mass, n_r=500)
    assert by_mass.central_pressure == pytest.approx(profile.central_pressure, rel=1e-12)
    # gravity is G m / r^2 = 4/3 pi G rho r
    np.testing.assert_allclose(profile.gravity[1:],
                               4 / 3 * math.pi * G * DENSITY * profile.r[1:], rtol=1e-9)


def _linear_eos(bulk_modulus):
    """P = K (rho / rho_0 - 1): a linear (small-strain) EOS, zero pressure at rho_0."""
    return lambda rho: bulk_modulus * (rho / DENSITY - 1.0)


def test_compressible_linear_eos_mass_and_surface():
    """K = 3 P_c(uniform): the centre is compressed by ~58 %. Checks: P(R) = 0 within 1e-12
    P_c (measured 3e-16); the integrated m(R) equals an independent Simpson quadrature of
    4 pi r^2 rho(r) within 1e-9 (measured 4e-13); the pressure obeys dP/dr = -rho G m / r^2
    (finite differences, within 1e-5 relative in the interior: measured 9e-7, the error of
    the 2nd-order difference); P_c does not depend on the output grid (measured: identical)."""
    central_uniform = 2 / 3 * math.pi * G * DENSITY**2 * RADIUS**2
    eos = _linear_eos(3.0 * central_uniform)
    profile = lithostatic_profile(RADIUS, pressure_of_density=eos,
                                  zero_pressure_density=DENSITY, n_r=1000)
    assert abs(profile.pressure[-1]) < 1e-12 * profile.central_pressure
    quadrature = simpson(4 * math.pi * profile.r**2 * profile.density, x=profile.r)
    assert profile.total_mass == pytest.approx(quadrature, rel=1e-9)
    # the EOS is satisfied and the body is compressed, more at the centre
    np.testing.assert_allclose(eos(profile.density), profile.pressure,
                               atol=1e-9 * profile.central_pressure)
    assert profile.density[0] > 1.5 * DENSITY
    assert np.all(np.diff(profile.density) < 0.0)
    assert profile.central_pressure > central_uniform
    # hydrostatic balance, checked independently by central differences
    r, p, m, rho = profile.r, profile.pressure, profile.enclosed_mass, profile.density
    slope = (p[2:] - p[:-2]) / (r[2:] - r[:-2])
    balance = -rho[1:-1] * G * m[1:-1] / r[1:-1] ** 2
    interior = slice(10, -10)
    np.testing.assert_allclose(slope[interior], balance[interior], rtol=1e-5)
    coarse = lithostatic_profile(RADIUS, pressure_of_density=eos,
                                 zero_pressure_density=DENSITY, n_r=200)
    assert coarse.central_pressure == pytest.approx(profile.central_pressure, rel=1e-9)


def test_stiff_eos_tends_to_uniform_density():
    """K = 1e6 P_c: compression ~1e-6, so P_c is within 1e-5 of the closed form (measured
    1.2e-6: the first-order correction is of relative size P_c / K)."""
    central_uniform = 2 / 3 * math.pi * G * DENSITY**2 * RADIUS**2
    profile = lithostatic_profile(RADIUS, pressure_of_density=_linear_eos(1e6 * central_uniform),
                                  zero_pressure_density=DENSITY, n_r=200)
    assert profile.central_pressure == pytest.approx(central_uniform, rel=1e-5)


def test_assign_to_particles():
    """Particles get P(r) and rho(r) of the profile by radius (linear interpolation on
    n_r = 2000 intervals: error < (dr/R)^2 P_c ~ 3e-7 P_c for the quadratic profile)."""
    position, _ = sphere_particles(RADIUS, 2000, dim=3, seed=0)
    profile = lithostatic_profile(RADIUS, density=DENSITY)
    density, pressure = assign_lithostatic(position, profile)
    r = np.linalg.norm(position, axis=1)
    exact = uniform_density_pressure(r, RADIUS, DENSITY)
    np.testing.assert_allclose(pressure, exact, atol=1e-6 * profile.central_pressure)
    np.testing.assert_allclose(density, DENSITY, rtol=1e-15)
    # beyond the surface: zero pressure
    _, outside = assign_lithostatic(np.array([[2 * RADIUS, 0.0, 0.0]]), profile)
    assert outside[0] == 0.0


def test_argument_validation():
    with pytest.raises(ValueError, match="exactly one"):
        lithostatic_profile(RADIUS)
    with pytest.raises(ValueError, match="zero_pressure_density"):
        lithostatic_profile(RADIUS, pressure_of_density=_linear_eos(1e9))
    with pytest.raises(ValueError, match="mass follows"):
        lithostatic_profile(RADIUS, pressure_of_density=_linear_eos(1e9), density=DENSITY,
                            zero_pressure_density=DENSITY)
