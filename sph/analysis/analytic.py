"""Analytic reference solutions used by tests and benchmarks.

* Exact Riemann solution of the ideal-gas shock tube (Toro 2009, "Riemann Solvers and
  Numerical Methods for Fluid Dynamics", ch. 4: pressure function and star-region iteration).
* Sedov-Taylor shock radius R(t) = xi_0 (E t^2 / rho)^(1/5) (Sedov 1959); xi_0 = 1.152 for
  gamma = 5/3 and 1.033 for gamma = 1.4 in 3D.
"""
from __future__ import annotations

import math

import numpy as np

SEDOV_XI0_3D = {5.0 / 3.0: 1.152, 1.4: 1.033}


def sedov_shock_radius(energy: float, density: float, t: float, gamma: float) -> float:
    xi0 = None
    for g, value in SEDOV_XI0_3D.items():
        if abs(g - gamma) < 1e-6:
            xi0 = value
    if xi0 is None:
        raise ValueError(f"no tabulated xi_0 for gamma = {gamma}")
    return xi0 * (energy * t * t / density) ** 0.2


def _pressure_function(p, rho_k, p_k, c_k, gamma):
    """Toro eq. 4.6-4.7: f_K(p) and its derivative."""
    if p > p_k:   # shock
        a_k = 2.0 / ((gamma + 1.0) * rho_k)
        b_k = (gamma - 1.0) / (gamma + 1.0) * p_k
        sq = math.sqrt(a_k / (p + b_k))
        return (p - p_k) * sq, sq * (1.0 - 0.5 * (p - p_k) / (b_k + p))
    # rarefaction
    ratio = p / p_k
    f = 2.0 * c_k / (gamma - 1.0) * (ratio ** ((gamma - 1.0) / (2.0 * gamma)) - 1.0)
    df = 1.0 / (rho_k * c_k) * ratio ** (-(gamma + 1.0) / (2.0 * gamma))
    return f, df


def riemann_exact(x, t, left, right, gamma, x0=0.0):
    """Exact (density, velocity, pressure) at positions x and time t > 0.

    left/right: (density, velocity, pressure).
    """
    rho_l, u_l, p_l = left
    rho_r, u_r, p_r = right
    c_l = math.sqrt(gamma * p_l / rho_l)
    c_r = math.sqrt(gamma * p_r / rho_r)
    p = 0.5 * (p_l + p_r)
    for _ in range(100):
        f_l, df_l = _pressure_function(p, rho_l, p_l, c_l, gamma)
        f_r, df_r = _pressure_function(p, rho_r, p_r, c_r, gamma)
        delta = (f_l + f_r + u_r - u_l) / (df_l + df_r)
        p_new = max(p - delta, 1e-12 * p)
        if abs(p_new - p) < 1e-14 * p:
            p = p_new
            break
        p = p_new
    f_l, _ = _pressure_function(p, rho_l, p_l, c_l, gamma)
    f_r, _ = _pressure_function(p, rho_r, p_r, c_r, gamma)
    u_star = 0.5 * (u_l + u_r) + 0.5 * (f_r - f_l)
    g = gamma
    gm = (g - 1.0) / (g + 1.0)
    s = (np.asarray(x, dtype=float) - x0) / t
    rho = np.empty_like(s)
    u = np.empty_like(s)
    pr = np.empty_like(s)
    # left side structures
    if p > p_l:
        rho_star_l = rho_l * ((p / p_l + gm) / (gm * p / p_l + 1.0))
        s_l = u_l - c_l * math.sqrt((g + 1) / (2 * g) * p / p_l + (g - 1) / (2 * g))
    else:
        rho_star_l = rho_l * (p / p_l) ** (1.0 / g)
        c_star_l = c_l * (p / p_l) ** ((g - 1) / (2 * g))
        s_hl, s_tl = u_l - c_l, u_star - c_star_l
    if p > p_r:
        rho_star_r = rho_r * ((p / p_r + gm) / (gm * p / p_r + 1.0))
        s_r = u_r + c_r * math.sqrt((g + 1) / (2 * g) * p / p_r + (g - 1) / (2 * g))
    else:
        rho_star_r = rho_r * (p / p_r) ** (1.0 / g)
        c_star_r = c_r * (p / p_r) ** ((g - 1) / (2 * g))
        s_hr, s_tr = u_r + c_r, u_star + c_star_r
    for k, sk in enumerate(s):
        if sk <= u_star:
            if p > p_l:
                if sk < s_l:
                    rho[k], u[k], pr[k] = rho_l, u_l, p_l
                else:
                    rho[k], u[k], pr[k] = rho_star_l, u_star, p
            else:
                if sk < s_hl:
                    rho[k], u[k], pr[k] = rho_l, u_l, p_l
                elif sk > s_tl:
                    rho[k], u[k], pr[k] = rho_star_l, u_star, p
                else:
                    uu = 2.0 / (g + 1) * (c_l + (g - 1) / 2 * u_l + sk)
                    cc = 2.0 / (g + 1) * (c_l + (g - 1) / 2 * (u_l - sk))
                    rho[k] = rho_l * (cc / c_l) ** (2 / (g - 1))
                    u[k] = uu
                    pr[k] = p_l * (cc / c_l) ** (2 * g / (g - 1))
        else:
            if p > p_r:
                if sk > s_r:
                    rho[k], u[k], pr[k] = rho_r, u_r, p_r
                else:
                    rho[k], u[k], pr[k] = rho_star_r, u_star, p
            else:
                if sk > s_hr:
                    rho[k], u[k], pr[k] = rho_r, u_r, p_r
                elif sk < s_tr:
                    rho[k], u[k], pr[k] = rho_star_r, u_star, p
                else:
                    uu = 2.0 / (g + 1) * (-c_r + (g - 1) / 2 * u_r + sk)
                    cc = 2.0 / (g + 1) * (c_r - (g - 1) / 2 * (u_r - sk))
                    rho[k] = rho_r * (cc / c_r) ** (2 / (g - 1))
                    u[k] = uu
                    pr[k] = p_r * (cc / c_r) ** (2 * g / (g - 1))
    return rho, u, pr


def sod_l1_density_error(snapshot_path: str, x_range=(-0.5, 0.5)) -> float:
    """L1 norm of (rho_SPH - rho_exact) over particles in x_range, per unit length."""
    from sph.io.snapshot import read_snapshot
    particles, attrs = read_snapshot(snapshot_path)
    from sph.yaml_loader import load_yaml
    scene = load_yaml(attrs["scene"])
    params = scene["initial_conditions"]["parameters"]
    gamma = scene["materials"]["gas"]["gamma"]
    x = particles.position[:, 0]
    sel = (x > x_range[0]) & (x < x_range[1])
    left = (params["left"]["density"], params["left"].get("velocity", 0.0), params["left"]["pressure"])
    right = (params["right"]["density"], params["right"].get("velocity", 0.0), params["right"]["pressure"])
    rho_exact, _, _ = riemann_exact(x[sel], float(attrs["time"]), left, right, gamma,
                                    params.get("x_interface", 0.0))
    # particle-weighted L1: sum |d rho| dx with dx = m / rho as the particle's length
    dx = particles.mass[sel] / particles.density[sel]
    return float(np.sum(np.abs(particles.density[sel] - rho_exact) * dx)
                 / (x_range[1] - x_range[0]))
