"""Particle distributions for spherical bodies: a disk (2D) or a ball (3D) of radius R.

Two methods, both returning positions and per-particle volumes whose sum is exactly the
body's volume (``4/3 pi R^3``, or ``pi R^2`` in 2D), so that ``mass = density * volume``
gives the body's mass exactly:

``"shells"`` (default; recommended)
    Concentric shells (3D) or rings (2D) of equal radial spacing ``dr = R / n_shells``;
    shell ``k = 1 .. n_shells`` sits at the mid radius ``r_k = (k - 1/2) dr`` and stands for
    the volume ``V_k`` between ``(k-1) dr`` and ``k dr``. It receives
    ``N_k ~ n_target V_k / V`` points (largest-remainder rounding, so ``sum N_k = n_target``
    exactly), spread near-uniformly over the shell: a spherical Fibonacci lattice
    (Gonzalez 2010, Math. Geosci. 42, 49; golden-angle spiral, equal-area latitude bands)
    turned by an independent uniformly random rotation per shell (Shoemake 1992 unit
    quaternions), or in 2D equally spaced angles with a random phase. Every particle of
    shell ``k`` has volume ``V_k / N_k`` (the volumes differ between shells only by the
    rounding of ``N_k``: spread 14 % in 3D at N = 6000, mostly in the inner shells).
    Spacing within a shell equals the radial one to within about ``1/(2 n_shells)``
    relative; the closest pair is 0.72-0.76 (3D) or 0.86 (2D) mean spacings apart (near the
    Fibonacci poles). The outer shell lies at ``R - dr/2``, which
    gives a clean surface, and there is no preferred lattice direction (isotropic beyond
    the particle scale). The same construction is the basis of SPH "stretched shell"
    initial conditions (e.g. Reinhardt & Stadel 2017, MNRAS 467, 4252, who place
    equal-area points on shells).

``"hcp"``
    A hexagonal-close-packed lattice (3D, ABAB stacking) or a hexagonal (triangular) lattice
    (2D) with nearest-neighbour distance ``a``, cut to ``|x| <= R``. Every particle has the
    volume ``V / N``. ``a`` is adjusted (a few fixed-point iterations) so that ``N`` is close
    to ``n_target`` (measured within 1 % for ``n_target >= 1000``, 0.1 % above 3000). The lattice is
    *anisotropic* at the lattice scale (preferred planes and directions: sound speeds and
    fracture patterns can show the lattice axes) and its surface is stepped.

The mean particle spacing is ``(V / N)^(1/dim)`` (:func:`particle_spacing`). Positions
are centred on the origin (the hcp lattice is shifted by its centre-of-mass offset, a
small fraction of ``a``). Units: SI (m, m^3 or m^2 in 2D).
"""
from __future__ import annotations

import math

import numpy as np

METHODS = ("shells", "hcp")

_GOLDEN_ANGLE = math.pi * (3.0 - math.sqrt(5.0))


def body_volume(radius: float, dim: int) -> float:
    """Volume of the ball (3D, m^3) or area of the disk (2D, m^2)."""
    if dim == 3:
        return 4.0 / 3.0 * math.pi * radius**3
    if dim == 2:
        return math.pi * radius**2
    raise ValueError(f"body_generator: dim must be 2 or 3, got {dim}")


def particle_spacing(radius: float, n_particles: int, dim: int = 3) -> float:
    """Mean particle spacing ``(V / N)^(1/dim)`` in m."""
    return (body_volume(radius, dim) / n_particles) ** (1.0 / dim)


def sphere_particles(radius: float, n_target: int, dim: int = 3, method: str = "shells",
                     seed: int = 0):
    """Particles filling a ball (dim=3) or disk (dim=2) of ``radius`` m.

    Returns ``(positions (N, dim) m, particle_volume (N,) m^dim)``, with
    ``particle_volume.sum() == body_volume(radius, dim)`` to rounding. ``"shells"`` gives
    ``N == n_target`` exactly; ``"hcp"`` gives N within about 1 % of it.
    """
    if method not in METHODS:
        raise ValueError(f"body_generator: method must be one of {METHODS}, got {method!r}")
    if dim not in (2, 3):
        raise ValueError(f"body_generator: dim must be 2 or 3, got {dim}")
    if not radius > 0.0:
        raise ValueError(f"body_generator: radius must be > 0, got {radius}")
    n_target = int(n_target)
    if n_target < 1:
        raise ValueError(f"body_generator: n_target must be >= 1, got {n_target}")
    rng = np.random.default_rng(seed)
    if method == "shells":
        return _shells(radius, n_target, dim, rng)
    return _hcp(radius, n_target, dim)


# --- shells -------------------------------------------------------------------------------

def _largest_remainder(shares, total):
    """Integers proportional to ``shares`` summing to ``total``, each >= 1."""
    exact = shares / shares.sum() * total
    counts = np.maximum(np.floor(exact).astype(np.int64), 1)
    deficit = total - counts.sum()
    if deficit > 0:
        counts[np.argsort(counts - exact)[:deficit]] += 1
    while deficit < 0:  # only when forcing >= 1 overshot: take from the fullest shells
        k = int(np.argmax(counts - exact))
        counts[k] -= 1
        deficit += 1
    return counts


def fibonacci_sphere(n: int) -> np.ndarray:
    """``n`` near-uniform unit vectors: golden-angle spiral on equal-area bands (Gonzalez 2010)."""
    j = np.arange(n, dtype=np.float64)
    z = 1.0 - (2.0 * j + 1.0) / n
    rho = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    phi = _GOLDEN_ANGLE * j
    return np.column_stack((rho * np.cos(phi), rho * np.sin(phi), z))


def random_rotation(rng) -> np.ndarray:
    """Uniformly random 3x3 rotation matrix from a uniform unit quaternion (Shoemake 1992)."""
    u1, u2, u3 = rng.random(3)
    a = math.sqrt(1.0 - u1)
    b = math.sqrt(u1)
    w, x, y, z = (a * math.sin(2 * math.pi * u2), a * math.cos(2 * math.pi * u2),
                  b * math.sin(2 * math.pi * u3), b * math.cos(2 * math.pi * u3))
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def _shells(radius, n_target, dim, rng):
    volume = body_volume(radius, dim)
    spacing = (volume / n_target) ** (1.0 / dim)
    n_shells = max(1, int(round(radius / spacing)))
    dr = radius / n_shells
    edges = dr * np.arange(n_shells + 1)
    shell_volume = np.diff(edges**dim) * (volume / radius**dim)
    counts = _largest_remainder(shell_volume, n_target)
    mid = 0.5 * (edges[:-1] + edges[1:])
    positions = []
    volumes = []
    for k in range(n_shells):
        count = int(counts[k])
        if dim == 3:
            if count == 1:
                points = np.zeros((1, 3))  # a lone innermost particle sits at the centre
            else:
                points = mid[k] * (fibonacci_sphere(count) @ random_rotation(rng).T)
        else:
            if count == 1:
                points = np.zeros((1, 2))
            else:
                angle = 2.0 * math.pi * (np.arange(count) + rng.random()) / count
                points = mid[k] * np.column_stack((np.cos(angle), np.sin(angle)))
        positions.append(points)
        volumes.append(np.full(count, shell_volume[k] / count))
    positions = np.concatenate(positions)
    particle_volume = np.concatenate(volumes)
    # make the sum exact to rounding (the per-shell split is exact up to one ulp)
    particle_volume *= volume / particle_volume.sum()
    return positions, particle_volume


# --- hexagonal lattices -------------------------------------------------------------------

def _hcp_lattice(a, radius, dim):
    """Lattice points with nearest-neighbour distance ``a`` inside ``|x| <= radius``."""
    if dim == 2:
        # triangular lattice: rows a sqrt(3)/2 apart, every other row shifted by a/2
        row = a * math.sqrt(3.0) / 2.0
        n_rows = int(radius / row) + 2
        n_cols = int(radius / a) + 2
        j, i = np.meshgrid(np.arange(-n_rows, n_rows + 1), np.arange(-n_cols, n_cols + 1),
                           indexing="ij")
        x = a * (i + 0.5 * (j % 2))
        y = row * j
        points = np.column_stack((x.ravel(), y.ravel()))
    else:
        # hcp: triangular layers c = a sqrt(2/3) apart, ABAB stacking (B shifted by the
        # centre of a triangle, (a/2, a sqrt(3)/6))
        row = a * math.sqrt(3.0) / 2.0
        layer = a * math.sqrt(2.0 / 3.0)
        n_rows = int(radius / row) + 2
        n_cols = int(radius / a) + 2
        n_layers = int(radius / layer) + 2
        k, j, i = np.meshgrid(np.arange(-n_layers, n_layers + 1),
                              np.arange(-n_rows, n_rows + 1),
                              np.arange(-n_cols, n_cols + 1), indexing="ij")
        odd = k % 2
        x = a * (i + 0.5 * (j % 2)) + odd * 0.5 * a
        y = row * j + odd * a * math.sqrt(3.0) / 6.0
        z = layer * k
        points = np.column_stack((x.ravel(), y.ravel(), z.ravel()))
    keep = np.einsum("ij,ij->i", points, points) <= radius * radius
    return points[keep]


def _hcp(radius, n_target, dim):
    volume = body_volume(radius, dim)
    # volume per lattice site: a^3/sqrt(2) (hcp) or a^2 sqrt(3)/2 (triangular)
    site_volume_per_a = 1.0 / math.sqrt(2.0) if dim == 3 else math.sqrt(3.0) / 2.0
    a = (volume / n_target / site_volume_per_a) ** (1.0 / dim)
    best = None
    for _ in range(8):
        points = _hcp_lattice(a, radius, dim)
        n = points.shape[0]
        if best is None or abs(n - n_target) < abs(best.shape[0] - n_target):
            best = points
        if n == n_target:
            break
        a *= (n / n_target) ** (1.0 / dim)
    points = best - best.mean(axis=0)
    return points, np.full(points.shape[0], volume / points.shape[0])
