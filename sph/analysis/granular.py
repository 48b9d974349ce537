"""Measurements on granular deposits: run-out length and height profile (cliff collapse).

Front of the deposit (``front_position``): the tip of the continuous deposit, as Lajeunesse
et al. (2005) measure it. Particles closer than ``link`` (1.5 particle spacings) are
connected; the front is the largest x in the largest connected cluster (the deposit), so
grains thrown ahead, alone or in small groups, do not count, plus half a particle spacing:
a particle stands for a cell of width dx, so the initial column (last particle centre at
L_0 - dx/2) measures exactly L_0 and the run-out of an unmoved column is 0.

``thickness_front`` is the alternative the experiments could also have used: the largest x
where the deposit (particle volume per unit floor length, in bins of two spacings) is at
least ``min_thickness`` thick. benchmarks/cliff/ compares both.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sparse

from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from sph.yaml_loader import load_yaml

FRONT_LINK = 1.5   # particle spacings: neighbours closer than this belong to one deposit


def _column(attrs):
    scene = load_yaml(attrs["scene"])
    params = scene["initial_conditions"]["parameters"]
    height = params["height"]
    return height, height / params["aspect_ratio"], height / params["n_height"]


def deposit_mask(particles, spacing, link: float = FRONT_LINK):
    """Boolean mask of the largest cluster of particles linked within ``link * spacing``."""
    pos = particles.position[:, : (3 if particles.position.shape[1] == 3 else 2)]
    n = pos.shape[0]
    if n == 1:
        return np.ones(1, dtype=bool)
    pairs = cKDTree(pos).query_pairs(link * spacing, output_type="ndarray")
    graph = sparse.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, labels = connected_components(graph, directed=False)
    return labels == np.argmax(np.bincount(labels))


def front_position(particles, spacing, link: float = FRONT_LINK):
    """x of the deposit's tip: farthest particle of the largest cluster + spacing/2 (m)."""
    mask = deposit_mask(particles, spacing, link)
    return float(particles.position[mask, 0].max() + 0.5 * spacing)


def thickness_front(particles, spacing, min_thickness, dim: int = 2, width: float | None = None):
    """Largest x (bin edge) where the deposit is at least ``min_thickness`` thick (m).

    Thickness = sum of particle volumes ``spacing**dim`` in a bin of width 2 spacings,
    divided by the bin's floor area (its width, times the channel ``width`` in 3D).
    """
    x = particles.position[:, 0]
    bin_width = 2.0 * spacing
    edges = np.arange(0.0, x.max() + 2 * bin_width, bin_width)
    idx = np.clip(np.digitize(x, edges) - 1, 0, len(edges) - 1)
    volume = np.bincount(idx, minlength=len(edges)) * spacing**dim
    area = bin_width * (width if dim == 3 else 1.0)
    ok = np.nonzero(volume / area >= min_thickness)[0]
    return float(edges[ok.max()] + bin_width) if len(ok) else 0.0


def runout(particles, attrs) -> float:
    """(L_inf - L_0) / L_0 of a cliff-collapse snapshot (front: :func:`front_position`)."""
    height, length, spacing = _column(attrs)
    return (front_position(particles, spacing) - length) / length


def height_profile(particles, attrs, bins: int = 60):
    """(x / L_0, h / H_0): the top of the deposit in bins of x (for Figure 1 style plots)."""
    height, length, spacing = _column(attrs)
    x = particles.position[:, 0]
    y = particles.position[:, 1]
    edges = np.linspace(0.0, x.max() + spacing, bins + 1)
    idx = np.clip(np.digitize(x, edges) - 1, 0, bins - 1)
    top = np.zeros(bins)
    np.maximum.at(top, idx, y + 0.5 * spacing)
    centres = 0.5 * (edges[1:] + edges[:-1])
    return centres / length, top / height
