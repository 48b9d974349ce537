"""Synthetic particle states in the snapshot schema, for tests and benchmarks.

``write_snapshot`` writes any arrays in the schema the handoff reads (the same layout the
SPH stage writes), so tests never need the hydrocode. The generators give states with a
known answer: a cubic lattice filling a sphere (volume and mass exact), a Plummer sphere
in virial equilibrium (Aarseth, Henon & Wielen 1974, A&A 37, 183) and particles on escaping
orbits.
"""
from __future__ import annotations

import numpy as np
import h5py
import yaml

from .constants import G_SI

_FIELD_META = {
    "id": ("1", "unique particle identifier, stable across snapshots"),
    "position": ("m", "position"),
    "velocity": ("m/s", "velocity"),
    "mass": ("kg", "particle mass"),
    "density": ("kg/m^3", "mass density"),
    "specific_internal_energy": ("J/kg", "specific internal energy"),
    "pressure": ("Pa", "pressure"),
    "smoothing_length": ("m", "SPH smoothing length"),
    "material_id": ("1", "index into the materials group"),
    "damage": ("1", "scalar tensile damage, 0 intact to 1 fully damaged"),
    "distention": ("1", "distention alpha = rho_solid / rho >= 1"),
    "sound_speed": ("m/s", "sound speed"),
}

#: A basalt-like material; vaporisation at the Tillotson incipient vaporisation energy
#: E_iv = 4.72 MJ/kg and rho0 = 2700 kg/m^3 (Benz & Asphaug 1999; see docs/references.md).
BASALT = {"name": "basalt", "rho0": 2700.0, "vaporisation_energy": 4.72e6}


def write_snapshot(path, position, velocity, mass, density, *, ids=None,
                   specific_internal_energy=None, smoothing_length=None, material_id=None,
                   damage=None, distention=None, materials=None, time=0.0, dim=3,
                   scene=None, code_version="synthetic"):
    """Write arrays (SI) as a snapshot file; omitted optional fields are left out."""
    position = np.asarray(position, dtype=np.float64)
    n = position.shape[0]
    mass = np.broadcast_to(np.asarray(mass, dtype=np.float64), (n,)).copy()
    density = np.broadcast_to(np.asarray(density, dtype=np.float64), (n,)).copy()
    if smoothing_length is None:
        # 1.2 times the particle's own length scale (m / rho)^(1/3), a common SPH choice
        smoothing_length = 1.2 * np.cbrt(mass / density)
    fields = {
        "id": np.arange(n, dtype=np.int64) if ids is None else np.asarray(ids, np.int64),
        "position": position,
        "velocity": np.asarray(velocity, dtype=np.float64).reshape(n, position.shape[1]),
        "mass": mass,
        "density": density,
        "specific_internal_energy": np.broadcast_to(
            np.asarray(0.0 if specific_internal_energy is None else specific_internal_energy,
                       dtype=np.float64), (n,)).copy(),
        "pressure": np.zeros(n),
        "smoothing_length": np.broadcast_to(np.asarray(smoothing_length, np.float64),
                                            (n,)).copy(),
        "material_id": np.broadcast_to(np.asarray(0 if material_id is None else material_id,
                                                  np.int64), (n,)).copy(),
    }
    if damage is not None:
        fields["damage"] = np.broadcast_to(np.asarray(damage, np.float64), (n,)).copy()
    if distention is not None:
        fields["distention"] = np.broadcast_to(np.asarray(distention, np.float64), (n,)).copy()
    materials = [BASALT] if materials is None else materials
    with h5py.File(path, "w") as f:
        f.attrs["time"] = float(time)
        f.attrs["dim"] = int(dim)
        f.attrs["units"] = "SI"
        f.attrs["scene"] = yaml.safe_dump(scene or {"name": "synthetic", "dim": dim})
        f.attrs["code_version"] = code_version
        g = f.create_group("particles")
        for k, v in fields.items():
            d = g.create_dataset(k, data=v)
            d.attrs["units"], d.attrs["description"] = _FIELD_META[k]
        gm = f.create_group("materials")
        for i, mat in enumerate(materials):
            s = gm.create_group(f"{i:02d}_{mat['name']}")
            s.attrs["material_id"] = i
            for k, v in mat.items():
                s.attrs[k] = v
    return path


def lattice_sphere(radius, spacing, center=(0.0, 0.0, 0.0)):
    """Points of a simple cubic lattice (spacing m) inside a sphere of ``radius`` m."""
    n = int(np.ceil(radius / spacing)) + 1
    g = (np.arange(-n, n + 1) + 0.5) * spacing
    x, y, z = np.meshgrid(g, g, g, indexing="ij")
    pts = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    pts = pts[np.einsum("ij,ij->i", pts, pts) <= radius * radius]
    return pts + np.asarray(center, dtype=np.float64)


def random_directions(n, rng):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1)[:, None]


def plummer(n, total_mass, scale_radius, rng, r_max_factor=10.0, G=G_SI):
    """Plummer sphere in virial equilibrium, centre of mass at rest at the origin.

    Radii from the cumulative mass M(r)/M = r^3/(r^2+a^2)^(3/2), truncated at
    ``r_max_factor`` a; speeds q v_esc(r) with q drawn from g(q) = q^2 (1-q^2)^(7/2) by
    rejection, v_esc(r) = sqrt(2 G M / a) (1 + r^2/a^2)^(-1/4) (Aarseth et al. 1974).
    Returns position (n, 3) m, velocity (n, 3) m/s, mass (n,) kg.
    """
    a = scale_radius
    radii = np.empty(0)
    while radii.size < n:
        x1 = rng.random(2 * n)
        r = a / np.sqrt(x1 ** (-2.0 / 3.0) - 1.0)
        radii = np.concatenate([radii, r[r < r_max_factor * a]])
    radii = radii[:n]
    q = np.empty(0)
    while q.size < n:
        x = rng.random(4 * n)
        y = 0.1 * rng.random(4 * n)         # max of g(q) is 0.092 < 0.1
        q = np.concatenate([q, x[y < x * x * (1.0 - x * x) ** 3.5]])
    q = q[:n]
    v_esc = np.sqrt(2.0 * G * total_mass / a) * (1.0 + (radii / a) ** 2) ** -0.25
    pos = radii[:, None] * random_directions(n, rng)
    vel = (q * v_esc)[:, None] * random_directions(n, rng)
    mass = np.full(n, total_mass / n)
    pos -= np.average(pos, axis=0, weights=mass)
    vel -= np.average(vel, axis=0, weights=mass)
    return pos, vel, mass


def debris_field(n_core, rng, core_radius=1.0e4, density=2700.0, n_ejecta=None,
                 n_fallback=None, core_speed_factor=0.3, ejecta_speed_factor=2.5,
                 fallback_speed_factor=0.6, G=G_SI):
    """A synthetic post-impact debris field with a known bound part.

    A lattice sphere of ``n_core``-ish particles (radius ``core_radius``, bulk density
    ``density``) with random velocities ``core_speed_factor`` v_esc, a shell of fallback
    particles moving out at ``fallback_speed_factor`` v_esc (bound) and a shell of ejecta at
    ``ejecta_speed_factor`` v_esc (unbound), v_esc = sqrt(2 G M_core / R) the core's surface
    escape speed. Returns dict of arrays (SI) and ``bound_mask`` for the bound particles.
    """
    spacing = core_radius * (4.0 * np.pi / (3.0 * n_core)) ** (1.0 / 3.0)
    core = lattice_sphere(core_radius, spacing)
    m = density * spacing ** 3
    m_core = m * core.shape[0]
    v_esc = np.sqrt(2.0 * G * m_core / core_radius)
    n_ejecta = core.shape[0] // 3 if n_ejecta is None else n_ejecta
    n_fallback = core.shape[0] // 10 if n_fallback is None else n_fallback
    v_core = core_speed_factor * v_esc * rng.normal(size=core.shape) / np.sqrt(3.0)

    def shell(k, speed):
        d = random_directions(k, rng)
        r = core_radius * (1.3 + 0.7 * rng.random(k))
        # outward speed chosen relative to the local escape speed at r
        v = speed * v_esc * np.sqrt(core_radius / r)
        return r[:, None] * d, v[:, None] * d

    x_fb, v_fb = shell(n_fallback, fallback_speed_factor)
    x_ej, v_ej = shell(n_ejecta, ejecta_speed_factor)
    pos = np.vstack([core, x_fb, x_ej])
    vel = np.vstack([v_core, v_fb, v_ej])
    n = pos.shape[0]
    bound = np.zeros(n, dtype=bool)
    bound[: core.shape[0] + n_fallback] = True
    return {"position": pos, "velocity": vel, "mass": np.full(n, m),
            "density": np.full(n, density), "bound_mask": bound, "v_esc": v_esc,
            "spacing": spacing, "n_core": core.shape[0]}
