"""SPH particles -> N-body spheres: radii, vapour dropping, intact fragments.

Radius rule (default ``"particle_density"``): r = (3 m / (4 pi rho))^(1/3) with the
particle's own density, so the spheres' total volume equals the SPH volume sum(m / rho).
The alternative ``"material_density"`` uses the material's reference density ``rho0``
(uncompressed, porous matrix ignored), which gives a less compact body after strong
compression.

Vapour: a particle whose specific internal energy exceeds its material's
``vaporisation_energy`` (J/kg; 0 means never) is dropped and counted (the OpenSPH habit,
docs/references.md). Dropped mass and momentum are reported, never silently lost.

Intact fragments (optional): particles with damage below ``damage_threshold`` are linked
friends-of-friends style when |x_i - x_j| < link_factor * (h_i + h_j) / 2; each connected
group of at least ``min_fragment_particles`` becomes one body at the group's centre of
mass with its total mass and momentum, a volume-equivalent radius and its spin angular
momentum L = sum m (x - x_c) x (v - v_c) (recorded; the N-body spheres carry no spin, so
the reaccumulation stage keeps it in its own ledger).
"""
from __future__ import annotations

import dataclasses

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from .snapshot import Snapshot

RADIUS_RULES = ("particle_density", "material_density")


@dataclasses.dataclass
class Bodies:
    """The bodies handed to the N-body stage (SI) and the map back to SPH particles."""
    name: list                  # REBOUND particle names (str)
    mass: np.ndarray
    radius: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    spin: np.ndarray            # (n, 3) spin angular momentum, kg m^2/s
    n_particles: np.ndarray     # SPH particles in each body
    volume: np.ndarray          # SPH volume sum(m / rho) of each body, m^3
    particle_body: np.ndarray   # (N_sph,) body index of each SPH particle, -1 if dropped
    dropped: np.ndarray         # (N_sph,) bool: vaporised particles not handed over
    is_fragment: np.ndarray     # (n,) bool

    @property
    def n(self):
        return int(self.mass.size)


def particle_radius(snap: Snapshot, rule: str = "particle_density") -> np.ndarray:
    """Sphere radius (m) of every particle, r = (3 m / (4 pi rho))^(1/3)."""
    return np.cbrt(3.0 * snap.mass / (4.0 * np.pi * radius_density(snap, rule)))


def radius_density(snap: Snapshot, rule: str = "particle_density") -> np.ndarray:
    """The density (kg/m^3) the radius rule uses for each particle."""
    if rule not in RADIUS_RULES:
        raise ValueError(f"radius rule {rule!r} unknown; expected one of {RADIUS_RULES}")
    if rule == "particle_density":
        rho = snap.density
    else:
        if not snap.materials:
            raise ValueError("radius rule 'material_density' needs a materials group")
        rho0 = np.array([float(mat.parameters.get("rho0", np.nan)) for mat in snap.materials])
        rho = rho0[snap.material_id]
        if np.any(~np.isfinite(rho)) or np.any(rho <= 0):
            raise ValueError("radius rule 'material_density': a material lacks rho0 > 0")
    return rho


def vaporised(snap: Snapshot) -> np.ndarray:
    """Mask of particles above their material's vaporisation energy (never if 0)."""
    if not snap.materials:
        return np.zeros(snap.n, dtype=bool)
    e_vap = np.array([mat.vaporisation_energy for mat in snap.materials])[snap.material_id]
    return (e_vap > 0.0) & (snap.specific_internal_energy > e_vap)


def find_fragments(position, smoothing_length, damage, damage_threshold=0.5,
                   link_factor=1.0, min_particles=2):
    """Label intact fragments: connected groups of undamaged particles.

    Returns an int array (-1 = not in a fragment) with fragments numbered 0, 1, ... by
    decreasing particle count.
    """
    n = position.shape[0]
    labels = -np.ones(n, dtype=np.int64)
    intact = np.flatnonzero(damage < damage_threshold)
    if intact.size < min_particles:
        return labels
    h = smoothing_length[intact]
    tree = cKDTree(position[intact])
    pairs = tree.query_pairs(r=link_factor * float(h.max()), output_type="ndarray")
    if pairs.size:
        d = np.linalg.norm(position[intact][pairs[:, 0]] - position[intact][pairs[:, 1]],
                           axis=1)
        keep = d < link_factor * 0.5 * (h[pairs[:, 0]] + h[pairs[:, 1]])
        pairs = pairs[keep]
    k = intact.size
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(k, k)) \
        if len(pairs) else coo_matrix((k, k))
    ncomp, comp = connected_components(graph, directed=False)
    counts = np.bincount(comp, minlength=ncomp)
    big = np.flatnonzero(counts >= min_particles)
    order = big[np.argsort(-counts[big], kind="stable")]
    relabel = -np.ones(ncomp, dtype=np.int64)
    relabel[order] = np.arange(order.size)
    labels[intact] = relabel[comp]
    return labels


def build_bodies(snap: Snapshot, radius_rule="particle_density", drop_vapour=True,
                 fragments=False, damage_threshold=0.5, link_factor=1.0,
                 min_fragment_particles=2) -> Bodies:
    n = snap.n
    radius = particle_radius(snap, radius_rule)
    dropped = vaporised(snap) if drop_vapour else np.zeros(n, dtype=bool)
    keep = np.flatnonzero(~dropped)
    labels = -np.ones(n, dtype=np.int64)
    if fragments:
        sub = find_fragments(snap.position[keep], snap.smoothing_length[keep],
                             snap.damage[keep], damage_threshold, link_factor,
                             min_fragment_particles)
        labels[keep] = sub
    n_frag = int(labels.max()) + 1 if labels.size else 0
    singles = keep[labels[keep] < 0]
    n_bodies = n_frag + singles.size
    volume_p = snap.mass / radius_density(snap, radius_rule)   # SPH volume m / rho
    mass = np.empty(n_bodies)
    rad = np.empty(n_bodies)
    pos = np.empty((n_bodies, 3))
    vel = np.empty((n_bodies, 3))
    spin = np.zeros((n_bodies, 3))
    npart = np.ones(n_bodies, dtype=np.int64)
    vol = np.empty(n_bodies)
    particle_body = -np.ones(n, dtype=np.int64)
    names = []
    if n_frag:
        in_frag = np.flatnonzero(labels >= 0)
        lab = labels[in_frag]
        m = snap.mass[in_frag]
        mass[:n_frag] = np.bincount(lab, weights=m, minlength=n_frag)
        for c in range(3):
            pos[:n_frag, c] = np.bincount(lab, weights=m * snap.position[in_frag, c],
                                          minlength=n_frag) / mass[:n_frag]
            vel[:n_frag, c] = np.bincount(lab, weights=m * snap.velocity[in_frag, c],
                                          minlength=n_frag) / mass[:n_frag]
        dx = snap.position[in_frag] - pos[lab]
        dv = snap.velocity[in_frag] - vel[lab]
        lm = m[:, None] * np.cross(dx, dv)
        for c in range(3):
            spin[:n_frag, c] = np.bincount(lab, weights=lm[:, c], minlength=n_frag)
        npart[:n_frag] = np.bincount(lab, minlength=n_frag)
        vol[:n_frag] = np.bincount(lab, weights=volume_p[in_frag], minlength=n_frag)
        rad[:n_frag] = np.cbrt(3.0 * vol[:n_frag] / (4.0 * np.pi))
        particle_body[in_frag] = lab
        names += [f"frag{k}" for k in range(n_frag)]
    s = slice(n_frag, n_bodies)
    mass[s] = snap.mass[singles]
    rad[s] = radius[singles]
    pos[s] = snap.position[singles]
    vel[s] = snap.velocity[singles]
    vol[s] = volume_p[singles]
    particle_body[singles] = np.arange(n_frag, n_bodies)
    names += [str(int(i)) for i in snap.id[singles]]
    is_frag = np.zeros(n_bodies, dtype=bool)
    is_frag[:n_frag] = True
    return Bodies(names, mass, rad, pos, vel, spin, npart, vol, particle_body, dropped,
                  is_frag)
