"""Linear stability limit of the KDK leapfrog for SPH sound waves on a lattice (cubic spline, 3D).

Linearising summation-density SPH with the symmetric pressure force about a uniform lattice
at rest (P ~ 0, a cold solid: the P grad(grad W) term vanishes) gives for a plane wave
exp(i k.x) the displacement equation

    d^2 X / dt^2 = -c^2 V^2 G (G . X),   G(k) = sum_j sin(k . x_j) grad W(x_j),

V = m / rho the particle volume, the sum over the lattice neighbours x_j of a particle at the
origin. The longitudinal mode has omega(k) = c V |G(k)|; the leapfrog (KDK) is stable for
omega dt < 2 for every k, i.e. dt < 2 / max_k omega. With our signal speed c_i + c_j = 2c at
rest, dt = C h / (2c), so the Courant number of the limit is C = 4 c / (h max omega).

Prints the limit for a simple cubic and an fcc lattice of unit volume per particle at
eta = h / dx = 1.2 and 1.3. The artificial viscosity (an explicit damping term) and shocks
lower the practical limit; this is the bound for smooth, small-amplitude waves.

    python benchmarks/timestep/linear_stability.py
"""
from __future__ import annotations

import itertools
import math

import numpy as np


def cubic_spline_dwdr(r, h):
    """dW/dr of the 3D cubic spline (support 2h, sigma = 1 / pi)."""
    q = r / h
    sigma = 1.0 / (math.pi * h ** 3)
    inner = (-3.0 * q + 2.25 * q * q) / h
    outer = -0.75 * (2.0 - q) ** 2 / h
    return sigma * np.where(q < 1.0, inner, np.where(q < 2.0, outer, 0.0))


def lattice(kind: str, reach: int = 4) -> np.ndarray:
    """Neighbour offsets (unit volume per particle), origin excluded."""
    cells = np.array(list(itertools.product(range(-reach, reach + 1), repeat=3)), float)
    if kind == "cubic":
        points = cells
    else:   # fcc: 4 particles per cube of side 4^(1/3)
        a = 4.0 ** (1.0 / 3.0)
        basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
        points = ((cells[:, None, :] + basis[None, :, :]) * a).reshape(-1, 3)
    return points[np.linalg.norm(points, axis=1) > 1e-9]


def max_frequency(points: np.ndarray, h: float, samples: int = 25) -> float:
    """max_k V |G(k)| (units of c / dx, dx = 1, V = 1) over a grid of the Brillouin cube."""
    r = np.linalg.norm(points, axis=1)
    inside = r < 2.0 * h
    points, r = points[inside], r[inside]
    grad = (cubic_spline_dwdr(r, h) / r)[:, None] * points
    ks = np.linspace(0.0, 2.0 * math.pi, samples)
    best = 0.0
    for k in itertools.product(ks, ks, ks):
        g = (np.sin(points @ np.array(k))[:, None] * grad).sum(axis=0)
        best = max(best, float(np.linalg.norm(g)))
    return best


def main() -> int:
    for kind in ("cubic", "fcc"):
        for eta in (1.2, 1.3):
            omega_h = max_frequency(lattice(kind), eta) * eta
            print(f"{kind:5s} eta = {eta}: omega_max = {omega_h:.3f} c / h; KDK stable for "
                  f"dt < {2.0 / omega_h:.2f} h / c = Courant {4.0 / omega_h:.2f} with "
                  f"v_sig = c_i + c_j")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
