"""Hydrostatic (lithostatic) initial state of a self-gravitating sphere.

A body at rest in its own gravity with no deviatoric stress satisfies (hydrostatic
equilibrium and mass continuity in spherical symmetry)

    dP/dr = -rho(r) G m(r) / r^2,        dm/dr = 4 pi r^2 rho(r),             (1), (2)

with ``rho = rho(P)`` from the equation of state at fixed specific internal energy and
the boundary conditions ``m(0) = 0``, ``P(R) = 0`` (free surface). *Lithostatic* means the
stress tensor is isotropic, ``sigma_ab = -P delta_ab``: the deviatoric stress ``S_ab`` of
every particle starts at zero, so the initial state is in equilibrium whatever the yield
model; only the pressure (and through it the pressure-dependent strength, Jutzi 2015
eqs. 3 and 5) varies with depth.

For an incompressible body of uniform density (1)-(2) give the closed form

    P(r) = 2/3 pi G rho^2 (R^2 - r^2),                                          (3)

which is the test of the integrator (:func:`uniform_density_pressure`).

Method. ``rho(P)`` is obtained by inverting a Python callable ``pressure_of_density(rho)``
(monotonically increasing above the zero-pressure density): secant steps from the last
root, with a Brent's-method fallback. Equations
(1)-(2) are integrated outward from the regular series at the centre with an adaptive
eighth-order Dormand-Prince scheme (scipy ``DOP853``) and sampled on a uniform radial grid
of ``n_r`` intervals. The unknown central pressure is found by shooting: Brent's method
on ``P_c`` so that ``P(R) = 0`` (tolerance 1e-15 of ``P_c``). For a uniform
(incompressible) density the shooting is exact after one linear step.

Units: SI (m, kg, Pa, kg/m^3).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from sph.constants import GRAVITATIONAL_CONSTANT


@dataclass(frozen=True)
class LithostaticProfile:
    """Radial profile of a body in hydrostatic equilibrium, on ``n_r + 1`` grid radii.

    ``r`` m (0 .. R), ``density`` kg/m^3, ``pressure`` Pa, ``enclosed_mass`` kg,
    ``gravity`` m/s^2 (magnitude ``G m / r^2``). ``total_mass = enclosed_mass[-1]``,
    ``central_pressure = pressure[0]``. Deviatoric stress is zero (lithostatic).
    """

    r: np.ndarray
    density: np.ndarray
    pressure: np.ndarray
    enclosed_mass: np.ndarray
    gravity: np.ndarray
    radius: float
    G: float

    @property
    def total_mass(self) -> float:
        return float(self.enclosed_mass[-1])

    @property
    def central_pressure(self) -> float:
        return float(self.pressure[0])


def uniform_density_pressure(r, radius, density, G=GRAVITATIONAL_CONSTANT):
    """Closed form (3): ``P = 2/3 pi G rho^2 (R^2 - r^2)`` in Pa (incompressible sphere)."""
    r = np.asarray(r, dtype=np.float64)
    return 2.0 / 3.0 * math.pi * G * density**2 * (radius**2 - r**2)


class _DensityOfPressure:
    """``rho(P)`` by inverting ``pressure_of_density``.

    The integrator asks for neighbouring pressures, so a secant iteration seeded with the
    last root usually converges in 2-4 calls; if it does not (or leaves the physical
    branch) a bracket is widened geometrically around the seed and Brent's method is used.
    """

    def __init__(self, pressure_of_density, zero_pressure_density):
        self.pressure_of_density = pressure_of_density
        self.last_density = zero_pressure_density
        self.rho_zero = zero_pressure_density

    def _residual(self, rho, pressure):
        return float(self.pressure_of_density(rho)) - pressure

    def __call__(self, pressure):
        scale = max(abs(pressure), 1e-300)
        x0 = self.last_density
        f0 = self._residual(x0, pressure)
        if f0 == 0.0:
            return x0
        x1 = x0 * (1.0 + 1e-7)
        f1 = self._residual(x1, pressure)
        for _ in range(30):
            if f1 == f0:
                break
            x2 = x1 - f1 * (x1 - x0) / (f1 - f0)
            if not x2 > 0.0:
                break
            x0, f0 = x1, f1
            x1 = x2
            f1 = self._residual(x1, pressure)
            if abs(x1 - x0) <= 1e-15 * x1 or abs(f1) <= 1e-15 * scale:
                self.last_density = x1
                return x1
        root = self._bracketed(pressure)
        self.last_density = root
        return root

    def _bracketed(self, pressure):
        f = lambda rho: self._residual(rho, pressure)  # noqa: E731
        lo = hi = self.last_density
        f_lo = f_hi = f(lo)
        if f_lo == 0.0:
            return lo
        step = 1.0 + 1e-3
        for _ in range(200):
            if f_hi < 0.0:
                lo, f_lo = hi, f_hi
                hi *= step
                f_hi = f(hi)
                if f_hi >= 0.0:
                    break
            else:
                hi, f_hi = lo, f_lo
                lo /= step
                f_lo = f(lo)
                if f_lo <= 0.0:
                    break
            step *= step
        else:
            raise ValueError(f"hydrostatic: no density found for pressure {pressure:.6e} Pa; "
                             "is pressure_of_density increasing?")
        if f_lo == 0.0:
            return lo
        if f_hi == 0.0:
            return hi
        return brentq(f, lo, hi, xtol=1e-15 * hi, rtol=1e-15, maxiter=200)


def _integrate_outward(central_pressure, radius, density_of_pressure, G, n_r, rtol):
    """Integrate (1)-(2) from the centre to R; returns r (n_r + 1 points), P, m there.

    (1) is singular in form at r = 0 (m / r^2 with m ~ r^3): a fixed-step scheme started
    at r = 0 loses its order there (measured: RK4 became second order). So the solution
    starts from the regular series at r_0 = 1e-4 R, ``m = 4/3 pi rho_c r^3``,
    ``P = P_c - 2/3 pi G rho_c^2 r^2`` (relative error O((r_0/R)^2 rho'/rho) < 1e-8 of the
    pressure drop across r_0, itself 1e-8 of P_c), and continues with the adaptive 8th-order
    Dormand-Prince method (DOP853) at relative tolerance ``rtol``.
    """
    r = np.linspace(0.0, radius, n_r + 1)
    rho_c = density_of_pressure(central_pressure)
    r_start = 1e-4 * radius
    p_start = central_pressure - 2.0 / 3.0 * math.pi * G * rho_c**2 * r_start**2
    m_start = 4.0 / 3.0 * math.pi * rho_c * r_start**3
    mass_scale = 4.0 / 3.0 * math.pi * rho_c * radius**3

    def rhs(radius_k, state):
        rho = density_of_pressure(state[0])
        return (-rho * G * state[1] / radius_k**2, 4.0 * math.pi * radius_k**2 * rho)

    solution = solve_ivp(rhs, (r_start, radius), (p_start, m_start), method="DOP853",
                         t_eval=r[1:], rtol=rtol,
                         atol=(rtol * 1e-3 * abs(central_pressure) + 1e-300,
                               rtol * 1e-3 * mass_scale))
    if not solution.success:
        raise RuntimeError(f"hydrostatic: integration failed: {solution.message}")
    pressure = np.empty(n_r + 1)
    mass = np.empty(n_r + 1)
    pressure[0] = central_pressure
    mass[0] = 0.0
    pressure[1:] = solution.y[0]
    mass[1:] = solution.y[1]
    return r, pressure, mass


def lithostatic_profile(radius, *, density=None, total_mass=None, pressure_of_density=None,
                        zero_pressure_density=None, G=GRAVITATIONAL_CONSTANT, n_r=2000,
                        rtol=1e-11):
    """Hydrostatic profile of a sphere of ``radius`` m: solve (1)-(2) with P(R) = 0.

    Uniform density (incompressible): give ``density`` (kg/m^3) or ``total_mass`` (kg).
    Compressible: give ``pressure_of_density`` (callable, Pa from kg/m^3, at the body's
    fixed specific internal energy) and ``zero_pressure_density`` (kg/m^3, the density at
    the free surface, where ``pressure_of_density`` is zero; it seeds the inversion). The
    total mass then follows from R and the EOS. ``n_r`` radial intervals of the output
    grid (the integration itself is adaptive, relative tolerance ``rtol``).
    """
    if not radius > 0.0:
        raise ValueError(f"hydrostatic: radius must be > 0, got {radius}")
    if n_r < 2:
        raise ValueError(f"hydrostatic: n_r must be >= 2, got {n_r}")
    if pressure_of_density is None:
        if (density is None) == (total_mass is None):
            raise ValueError("hydrostatic: for a uniform-density body give exactly one of "
                             "density or total_mass")
        if density is None:
            density = total_mass / (4.0 / 3.0 * math.pi * radius**3)
        if not density > 0.0:
            raise ValueError(f"hydrostatic: density must be > 0, got {density}")
        rho_constant = float(density)
        density_of_pressure = lambda p: rho_constant  # noqa: E731
        guess = float(uniform_density_pressure(0.0, radius, rho_constant, G))
    else:
        if density is not None or total_mass is not None:
            raise ValueError("hydrostatic: with pressure_of_density the mass follows from the "
                             "radius and the EOS; give zero_pressure_density, not density or "
                             "total_mass")
        if zero_pressure_density is None or not zero_pressure_density > 0.0:
            raise ValueError("hydrostatic: pressure_of_density needs zero_pressure_density > 0 "
                             "(the density where the pressure vanishes)")
        density_of_pressure = _DensityOfPressure(pressure_of_density,
                                                 float(zero_pressure_density))
        rho_zero = density_of_pressure(0.0)
        guess = float(uniform_density_pressure(0.0, radius, rho_zero, G))

    def surface_pressure(central_pressure):
        return _integrate_outward(central_pressure, radius, density_of_pressure, G, n_r,
                                  rtol)[1][-1]

    # P(R) increases with P_c. For a uniform body P(R) = P_c - guess exactly; for a
    # compressible one the body is denser than rho(0) so P_c > guess: widen upward.
    lo, f_lo = guess, surface_pressure(guess)
    if f_lo == 0.0:
        central = lo
    else:
        hi, f_hi = lo, f_lo
        factor = 2.0
        for _ in range(60):
            if (f_lo < 0.0) == (f_hi < 0.0):
                if f_hi < 0.0:
                    lo, f_lo = hi, f_hi
                    hi = hi * factor
                    f_hi = surface_pressure(hi)
                else:
                    hi, f_hi = lo, f_lo
                    lo = lo / factor
                    f_lo = surface_pressure(lo)
            else:
                break
        else:
            raise ValueError("hydrostatic: no central pressure gives P(R) = 0 (the body may "
                             "be too massive for this EOS)")
        if f_hi == 0.0:
            central = hi
        elif f_lo == 0.0:
            central = lo
        else:
            # P(R) is linear in P_c for uniform density: the secant (regula falsi) start of
            # Brent's method then lands on the root in one step
            central = brentq(surface_pressure, lo, hi, xtol=1e-15 * hi, rtol=1e-15)
    r, pressure, mass = _integrate_outward(central, radius, density_of_pressure, G, n_r,
                                          rtol)
    rho = np.array([density_of_pressure(p) for p in pressure])
    gravity = np.zeros_like(r)
    gravity[1:] = G * mass[1:] / r[1:] ** 2
    return LithostaticProfile(r=r, density=rho, pressure=pressure, enclosed_mass=mass,
                              gravity=gravity, radius=float(radius), G=float(G))


def assign_lithostatic(positions, profile: LithostaticProfile, centre=None):
    """Per-particle ``(density kg/m^3, pressure Pa)`` by linear interpolation in radius.

    ``positions`` (N, dim) m, about ``centre`` (default origin). Particles at or beyond R
    get the surface density and exactly P = 0. Set the deviatoric stress of every particle to zero
    (lithostatic); masses consistent with the profile are ``density * particle_volume``.
    """
    positions = np.asarray(positions, dtype=np.float64)
    if positions.ndim != 2:
        raise ValueError(f"hydrostatic: positions must be (N, dim), got {positions.shape}")
    if centre is not None:
        positions = positions - np.asarray(centre, dtype=np.float64)
    radius_of_particle = np.sqrt(np.einsum("ij,ij->i", positions, positions))
    density = np.interp(radius_of_particle, profile.r, profile.density)
    pressure = np.interp(radius_of_particle, profile.r, profile.pressure)
    # the free surface: exactly zero there and beyond (the profile's P(R) is ~1e-16 P_c)
    pressure[radius_of_particle >= profile.radius] = 0.0
    return density, pressure
