"""Neighbour search: a sorted cell list, O(N), parallel, gather form, optional Verlet skin.

Particles are split into levels by smoothing length (level L holds h in [2^L, 2^(L+1))
times the smallest h), and each level gets its own grid of cubic cells of side
``CELL_FRACTION * SUPPORT * mean(h in the level)`` (twice that on a level whose particles
would occupy fewer than ``SPARSE_OCCUPANCY`` of the cells of its bounding box: a debris
cloud, where the search would otherwise pay for many empty rows), so a few particles with
large h (a hot blast centre, expanding ejecta) do not coarsen the grid of everybody else.
Each occupied cell is identified by an integer key with x running fastest, and the particles
are sorted by (level, key). The particles of one cell share their candidates: for each
row of cells (iy', iz') within reach of the cell's bounding box, trimmed in x to the sphere of reach,
the row is one contiguous run of keys. On a compact level its ends are read from a dense
key -> first-cell table; on a sparse level (dispersed debris) they are found by binary
search among the cells of that row, located by a row -> first-cell table, or, where even
the rows are too many for a table, among all the level's occupied cells; memory stays
O(N), not O(volume).

Pairs interact when ``r_ij < SUPPORT * h_ij`` with the symmetric ``h_ij = (h_i + h_j)/2``
(Hernquist & Katz 1989), so the neighbour relation is symmetric and the pairwise forces
built on it conserve linear momentum to round-off. With a skin s the lists hold the pairs
with ``r_ij < (1 + s) SUPPORT h_ij`` and are reused until a particle's displacement plus
its growth of h exceeds its skin, and only the lists of those particles when they are few
(:class:`NeighbourList`); the SPH loops filter by distance.

Each particle's list is written by that particle's own parallel iteration only (gather).
The lists are stored one after another in one array (compressed rows): particle i's row
starts at ``neighbour_start[i]`` and holds up to ``neighbour_start[i + 1] -
neighbour_start[i] - 1`` entries, plus one spare slot the branch-free candidate test writes
to once the row is full. Each full build sizes every row to its own list plus headroom for
the repairs (:data:`ROW_HEADROOM`, :data:`ROW_SLACK`), so the lists take memory in
proportion to the pairs, not to the largest list: in the 1e6-particle Fig. 4 collision a
few hot particles with ~800 candidates had made every one of the 1e6 fixed-width rows
985 slots wide, 3.9 GB for lists of 75 entries on average (benchmarks/memory/README.md,
session 17). A particle with more candidates than its row holds is searched again in a
wider row, up to a hard limit that is reported as neighbour overflow.

Positions are always stored with three components (unused ones are zero), so the loops are
the same for 1, 2 and 3 dimensions.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from sph.kernels import SUPPORT


#: Default Verlet skin, a fraction of h (scene key ``smoothing.neighbour_skin``): lists are
#: reused while no particle has moved or grown by more than this; 0.1 was the fastest of the
#: skins measured in benchmarks/core (the lists grow as (1 + skin)^dim).
DEFAULT_NEIGHBOUR_SKIN = 0.1
#: Default hard limit on the pairs inside a particle's support (``smoothing.max_neighbours``).
DEFAULT_MAX_NEIGHBOURS = 2048


class NeighbourOverflow(RuntimeError):
    """A particle has more neighbours than the hard limit allows."""

    def __init__(self, particle: int, count: int, limit: int):
        self.particle, self.count, self.limit = particle, count, limit
        super().__init__(
            f"neighbour overflow: particle {particle} has {count} neighbours, more than the "
            f"limit {limit} (smoothing lengths out of bounds?)")


MAX_LEVELS = 24
#: cell side as a fraction of the level's largest support: 1/2 lets each row of cells be
#: trimmed to the sphere of reach, so fewer candidates are tested than with 27 big cells
CELL_FRACTION = 0.5
#: a level gets a dense key -> cell table when its grid has at most this many cells per
#: occupied cell (a compact body: ~1-2; a debris cloud: far more, and it keeps the search)
DENSE_SPAN_FACTOR = 8
#: a level with fewer particles than this per cell of its bounding box gets cells of twice
#: the side (:func:`build_cells`)
SPARSE_OCCUPANCY = 0.25
#: a sparse level gets a row table (row of cells -> its first cell) when it has at most this
#: many rows of cells per occupied cell (8 bytes a row)
ROW_SPAN_FACTOR = 16
#: occupied cells handled by one parallel task (they share one scratch buffer of row runs)
CELLS_PER_TASK = 16


@njit(cache=True)
def _levels(smoothing_length):
    """Level of each particle: floor(log2(h / h_min)), so a level spans a factor 2 in h."""
    n = smoothing_length.shape[0]
    h_min = np.inf
    for i in range(n):
        if smoothing_length[i] < h_min:
            h_min = smoothing_length[i]
    level = np.zeros(n, dtype=np.int64)
    for i in range(n):
        ratio = smoothing_length[i] / h_min
        lv = 0
        while ratio >= 2.0 and lv < MAX_LEVELS - 1:
            ratio *= 0.5
            lv += 1
        level[i] = lv
    return level


@njit(cache=True)
def _sort_by_key(keys, level, n_levels, level_key_base):
    """The permutation that sorts the particles by (level, cell key), stable (ties keep
    the particle order). A level whose grid spans at most ``DENSE_SPAN_FACTOR`` cells per
    particle (a compact body) is sorted by counting, O(N + span); a sparse one (dispersed
    debris) by a radix sort of its keys (:func:`_radix_argsort`). Both are stable, so the order does not depend on
    the sort's pivots, and the counting sort avoids the O(N log N) comparison sort that
    dominated the repairs' cell builds."""
    n = keys.shape[0]
    level_start = np.zeros(n_levels + 1, dtype=np.int64)
    for i in range(n):
        level_start[level[i] + 1] += 1
    for lv in range(n_levels):
        level_start[lv + 1] += level_start[lv]
    by_level = np.empty(n, dtype=np.int64)
    fill = level_start[:n_levels].copy()
    for i in range(n):
        lv = level[i]
        by_level[fill[lv]] = i
        fill[lv] += 1
    order = np.empty(n, dtype=np.int64)
    for lv in range(n_levels):
        a = level_start[lv]
        b = level_start[lv + 1]
        m = b - a
        if m == 0:
            continue
        base = level_key_base[lv]
        span = level_key_base[lv + 1] - base
        if span <= DENSE_SPAN_FACTOR * m + 4096:
            start = np.zeros(span + 1, dtype=np.int64)
            for q in range(a, b):
                start[keys[by_level[q]] - base + 1] += 1
            for k in range(span):
                start[k + 1] += start[k]
            for q in range(a, b):
                i = by_level[q]
                k = keys[i] - base
                order[a + start[k]] = i
                start[k] += 1
        else:
            segment = by_level[a:b]
            local = _radix_argsort(keys[segment] - base, span)
            for q in range(m):
                order[a + q] = segment[local[q]]
    return order


#: bits per digit of the radix sort (2048 buckets: the counts stay in L1)
RADIX_BITS = 11


@njit(cache=True)
def _radix_argsort(values, bound):
    """Stable argsort of non-negative integers below ``bound``: least-significant-digit
    radix sort, ceil(log2(bound) / RADIX_BITS) counting passes of O(len + 2^RADIX_BITS)."""
    m = values.shape[0]
    order = np.arange(m)
    scratch = np.empty(m, dtype=np.int64)
    buckets = 1 << RADIX_BITS
    mask = buckets - 1
    shift = 0
    while (bound - 1) >> shift > 0 or shift == 0:
        start = np.zeros(buckets + 1, dtype=np.int64)
        for q in range(m):
            start[((values[order[q]] >> shift) & mask) + 1] += 1
        for k in range(buckets):
            start[k + 1] += start[k]
        for q in range(m):
            i = order[q]
            d = (values[i] >> shift) & mask
            scratch[start[d]] = i
            start[d] += 1
        order, scratch = scratch, order
        shift += RADIX_BITS
    return order


@njit(cache=True)
def build_cells(position, smoothing_length, dim):
    """Per-level sorted cell lists, flattened.

    Returns (order, cell_key, cell_start, level_cell_offset, level_size, level_hmax,
    level_extent, lo, level_key_base, level_dense_offset, dense_first_cell,
    level_row_offset, row_first_cell) where for level L the occupied cells are
    ``cell_key[level_cell_offset[L]:level_cell_offset[L+1]]`` and cell c holds the
    particles ``order[cell_start[c]:cell_start[c+1]]``. ``order`` sorts all particles by
    (level, cell) and serves the spatial re-sorting of the particle arrays. The last four
    are the lookup tables of :func:`_first_cell_at_or_after` (offset -1: the level has
    none of that kind).
    """
    n = position.shape[0]
    level = _levels(smoothing_length)
    n_levels = 0
    for i in range(n):
        if level[i] + 1 > n_levels:
            n_levels = level[i] + 1
    lo = np.zeros(3)
    for d in range(3):
        lo[d] = position[0, d] if n > 0 else 0.0
    for i in range(n):
        for d in range(dim):
            if position[i, d] < lo[d]:
                lo[d] = position[i, d]
    level_hmax = np.zeros(n_levels)
    level_hsum = np.zeros(n_levels)
    level_count = np.zeros(n_levels)
    box_lo = np.full((n_levels, 3), np.inf)      # each level's bounding box (see below)
    box_hi = np.full((n_levels, 3), -np.inf)
    for i in range(n):
        lv = level[i]
        if smoothing_length[i] > level_hmax[lv]:
            level_hmax[lv] = smoothing_length[i]
        level_hsum[lv] += smoothing_length[i]
        level_count[lv] += 1.0
        for d in range(dim):
            box_lo[lv, d] = min(box_lo[lv, d], position[i, d])
            box_hi[lv, d] = max(box_hi[lv, d], position[i, d])
    # Cells are sized by the level's mean h, not its largest: the search reaches
    # reach_i + reach_max(level) whatever the cell size, so this is only a matter of cost,
    # and a few large-h particles (a body's surface, where h is ~1.3-2x the interior's)
    # would otherwise make every cell up to 8x larger in volume.
    # A level whose particles would fill few of its cells (a debris cloud) gets cells twice
    # as large: there most rows of cells hold nothing, and the search pays per row.
    level_size = np.empty(n_levels)
    for lv in range(n_levels):
        h_cell = level_hsum[lv] / level_count[lv] if level_count[lv] > 0 else level_hmax[lv]
        level_size[lv] = CELL_FRACTION * SUPPORT * h_cell * 1.000001
        if not level_size[lv] > 0.0:
            level_size[lv] = 1.0
        cells_in_box = 1.0
        for d in range(dim):
            cells_in_box *= max(box_hi[lv, d] - box_lo[lv, d], 0.0) / level_size[lv] + 1.0
        if level_count[lv] < SPARSE_OCCUPANCY * cells_in_box:
            level_size[lv] *= 2.0
    # the cell coordinates are computed twice (for the extents, then for the keys) rather
    # than stored: an (N, 3) integer array is 24 bytes per particle at the build's peak
    level_extent = np.ones((n_levels, 3), dtype=np.int64)
    for i in range(n):
        lv = level[i]
        for d in range(dim):
            c = np.int64((position[i, d] - lo[d]) / level_size[lv])
            if c + 1 > level_extent[lv, d]:
                level_extent[lv, d] = c + 1
    # sort key: level first, then the cell key of that level (x fastest)
    keys = np.empty(n, dtype=np.int64)
    level_key_base = np.zeros(n_levels + 1, dtype=np.int64)
    for lv in range(n_levels):
        span = level_extent[lv, 0] * level_extent[lv, 1] * level_extent[lv, 2]
        level_key_base[lv + 1] = level_key_base[lv] + span
    for i in range(n):
        lv = level[i]
        e = level_extent[lv]
        cx = np.int64((position[i, 0] - lo[0]) / level_size[lv])
        cy = np.int64((position[i, 1] - lo[1]) / level_size[lv]) if dim >= 2 else 0
        cz = np.int64((position[i, 2] - lo[2]) / level_size[lv]) if dim >= 3 else 0
        keys[i] = level_key_base[lv] + (cz * e[1] + cy) * e[0] + cx
    order = _sort_by_key(keys, level, n_levels, level_key_base)
    n_cells = 0
    for p in range(n):
        if p == 0 or keys[order[p]] != keys[order[p - 1]]:
            n_cells += 1
    cell_key = np.empty(n_cells, dtype=np.int64)
    cell_start = np.empty(n_cells + 1, dtype=np.int64)
    level_cell_offset = np.zeros(n_levels + 1, dtype=np.int64)
    c = 0
    for p in range(n):
        i = order[p]
        k = keys[i]
        if p == 0 or k != keys[order[p - 1]]:
            cell_key[c] = k
            cell_start[c] = p
            c += 1
            level_cell_offset[level[i] + 1] = c
    cell_start[n_cells] = n
    for lv in range(1, n_levels + 1):
        if level_cell_offset[lv] < level_cell_offset[lv - 1]:
            level_cell_offset[lv] = level_cell_offset[lv - 1]
    # Dense lookup (key -> first occupied cell at or after it) for every level whose grid is
    # not much larger than its particle count: a row of cells is then found with two array
    # reads instead of two binary searches. Sparse levels (dispersed debris) keep the
    # binary search, so memory stays O(N).
    level_dense_offset = np.full(n_levels, -1, dtype=np.int64)
    dense_total = 0
    for lv in range(n_levels):
        span = level_key_base[lv + 1] - level_key_base[lv]
        occupied = level_cell_offset[lv + 1] - level_cell_offset[lv]
        if occupied > 0 and span <= DENSE_SPAN_FACTOR * occupied + 4096:
            level_dense_offset[lv] = dense_total
            dense_total += span + 1
    dense_first_cell = np.empty(dense_total, dtype=np.int64)
    for lv in range(n_levels):
        off = level_dense_offset[lv]
        if off < 0:
            continue
        span = level_key_base[lv + 1] - level_key_base[lv]
        base = level_key_base[lv]
        c = level_cell_offset[lv]
        c_end = level_cell_offset[lv + 1]
        for k in range(span + 1):
            while c < c_end and cell_key[c] < base + k:
                c += 1
            dense_first_cell[off + k] = c
    # Row lookup (row of cells (iy, iz) -> its first occupied cell) for the sparse levels
    # whose number of rows is not much larger than their occupied cells (a debris cloud:
    # its grid is mostly empty in 3D, far less so in 2D): a row's ends are then found by a
    # binary search among the few cells of that row, not among all the level's cells.
    level_row_offset = np.full(n_levels, -1, dtype=np.int64)
    row_total = 0
    for lv in range(n_levels):
        if level_dense_offset[lv] >= 0:
            continue
        rows = level_extent[lv, 1] * level_extent[lv, 2]
        occupied = level_cell_offset[lv + 1] - level_cell_offset[lv]
        if occupied > 0 and rows <= ROW_SPAN_FACTOR * occupied + 4096:
            level_row_offset[lv] = row_total
            row_total += rows + 2       # + the end of the last row, twice (see the lookup)
    row_first_cell = np.empty(row_total, dtype=np.int64)
    for lv in range(n_levels):
        off = level_row_offset[lv]
        if off < 0:
            continue
        rows = level_extent[lv, 1] * level_extent[lv, 2]
        ex = level_extent[lv, 0]
        base = level_key_base[lv]
        c = level_cell_offset[lv]
        c_end = level_cell_offset[lv + 1]
        for r in range(rows + 2):
            while c < c_end and cell_key[c] < base + r * ex:
                c += 1
            row_first_cell[off + r] = c
    return (order, cell_key, cell_start, level_cell_offset, level_size, level_hmax,
            level_extent, lo, level_key_base, level_dense_offset, dense_first_cell,
            level_row_offset, row_first_cell)


@njit(cache=True)
def _lower_bound(sorted_array, lo, hi, value):
    while lo < hi:
        mid = (lo + hi) >> 1
        if sorted_array[mid] < value:
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(cache=True, inline="always")
def _first_cell_at_or_after(key, local_key, lv, c_begin, c_end, cell_key, level_dense_offset,
                            dense_first_cell, level_row_offset, row_first_cell, ex):
    """Index of the first occupied cell of level ``lv`` with a key >= ``key`` (``local_key``
    = key - the level's base), searched in [c_begin, c_end): a table read on a dense level,
    a binary search among one row's cells on a level with a row table, else among all."""
    off = level_dense_offset[lv]
    if off >= 0:
        return dense_first_cell[off + local_key]
    off = level_row_offset[lv]
    if off >= 0:
        r = off + local_key // ex
        return _lower_bound(cell_key, max(row_first_cell[r], c_begin), row_first_cell[r + 1],
                            key)
    return _lower_bound(cell_key, c_begin, c_end, key)


@njit(cache=True, parallel=True)
def _fill_neighbours(position, smoothing_length, dim, order, cell_key, cell_start,
                     level_cell_offset, level_size, level_hmax, level_extent, lo,
                     level_key_base, level_dense_offset, dense_first_cell,
                     level_row_offset, row_first_cell, reach_factor,
                     neighbours, neighbour_start, neighbour_count, wanted):
    """Loop over occupied cells in parallel (CELLS_PER_TASK cells a task); the particles of
    one cell share their candidate rows (found once per cell from the cell's bounding box),
    and the candidates are read from a copy of (x, y, z, reach) in cell order, so the inner
    loop streams memory. A pair is listed when r_ij < reach_factor * (h_i + h_j) (the
    support, times 1 + skin for lists that are reused over several steps). ``wanted``: an
    empty array fills every list; else a flag per particle, and only the flagged particles'
    lists are filled (cells without one are skipped: the grid repair)."""
    n = position.shape[0]
    n_levels = level_size.shape[0]
    n_cells = cell_key.shape[0]
    xyzh = np.empty((n, 4))
    for p in prange(n):
        j = order[p]
        xyzh[p, 0] = position[j, 0]
        xyzh[p, 1] = position[j, 1]
        xyzh[p, 2] = position[j, 2]
        # pre-multiplied: the pair test is r^2 < (reach_i + reach_j)^2
        xyzh[p, 3] = reach_factor * smoothing_length[j]
    everybody = wanted.shape[0] == 0
    n_tasks = (n_cells + CELLS_PER_TASK - 1) // CELLS_PER_TASK
    for task in prange(n_tasks):
        max_runs = 64
        runs = np.empty((max_runs, 2), dtype=np.int64)
        for c in range(task * CELLS_PER_TASK, min((task + 1) * CELLS_PER_TASK, n_cells)):
            p_begin = cell_start[c]
            p_end = cell_start[c + 1]
            if not everybody:
                needed = False
                for p in range(p_begin, p_end):
                    needed |= wanted[order[p]]
                if not needed:
                    continue
            # the box of the particles whose lists are filled: in a repair often a single
            # particle of the cell, whose sphere of reach then selects fewer rows
            bx0 = np.inf
            by0 = np.inf
            bz0 = np.inf
            bx1 = -np.inf
            by1 = -np.inf
            bz1 = -np.inf
            reach_cell = 0.0
            for p in range(p_begin, p_end):
                if not everybody and not wanted[order[p]]:
                    continue
                bx0 = min(bx0, xyzh[p, 0])
                bx1 = max(bx1, xyzh[p, 0])
                by0 = min(by0, xyzh[p, 1])
                by1 = max(by1, xyzh[p, 1])
                bz0 = min(bz0, xyzh[p, 2])
                bz1 = max(bz1, xyzh[p, 2])
                reach_cell = max(reach_cell, xyzh[p, 3])
            # candidate runs of particles: (start, end) in cell order
            n_runs = 0
            for lv in range(n_levels):
                c_begin = level_cell_offset[lv]
                c_end = level_cell_offset[lv + 1]
                if c_begin == c_end:
                    continue
                size = level_size[lv]
                reach = reach_cell + reach_factor * level_hmax[lv]
                ex = level_extent[lv, 0]
                ey = level_extent[lv, 1]
                ez = level_extent[lv, 2]
                x0 = max(np.int64(np.floor((bx0 - reach - lo[0]) / size)), 0)
                x1 = min(np.int64(np.floor((bx1 + reach - lo[0]) / size)), ex - 1)
                if x0 > x1:
                    continue
                y0 = 0
                y1 = 0
                z0 = 0
                z1 = 0
                if dim >= 2:
                    y0 = max(np.int64(np.floor((by0 - reach - lo[1]) / size)), 0)
                    y1 = min(np.int64(np.floor((by1 + reach - lo[1]) / size)), ey - 1)
                if dim >= 3:
                    z0 = max(np.int64(np.floor((bz0 - reach - lo[2]) / size)), 0)
                    z1 = min(np.int64(np.floor((bz1 + reach - lo[2]) / size)), ez - 1)
                base = level_key_base[lv]
                reach2 = reach * reach
                for iz in range(z0, z1 + 1):
                    # distance in z between the cell's box and this slab of cells
                    dz_gap = 0.0
                    if dim >= 3:
                        z_lo = lo[2] + iz * size
                        z_hi = z_lo + size
                        if z_lo > bz1:
                            dz_gap = z_lo - bz1
                        elif z_hi < bz0:
                            dz_gap = bz0 - z_hi
                    for iy in range(y0, y1 + 1):
                        dy_gap = 0.0
                        if dim >= 2:
                            y_lo = lo[1] + iy * size
                            y_hi = y_lo + size
                            if y_lo > by1:
                                dy_gap = y_lo - by1
                            elif y_hi < by0:
                                dy_gap = by0 - y_hi
                        rest = reach2 - dy_gap * dy_gap - dz_gap * dz_gap
                        if rest < 0.0:
                            continue
                        half_chord = np.sqrt(rest)
                        xa = max(np.int64(np.floor((bx0 - half_chord - lo[0]) / size)), x0)
                        xb = min(np.int64(np.floor((bx1 + half_chord - lo[0]) / size)), x1)
                        if xa > xb:
                            continue
                        row = (iz * ey + iy) * ex
                        c_lo = _first_cell_at_or_after(base + row + xa, row + xa, lv, c_begin,
                                                       c_end, cell_key, level_dense_offset,
                                                       dense_first_cell, level_row_offset,
                                                       row_first_cell, ex)
                        c_hi = _first_cell_at_or_after(base + row + xb + 1, row + xb + 1, lv,
                                                       c_lo, c_end, cell_key,
                                                       level_dense_offset, dense_first_cell,
                                                       level_row_offset, row_first_cell, ex)
                        if c_lo >= c_hi:
                            continue
                        if n_runs == max_runs:
                            grown = np.empty((2 * max_runs, 2), dtype=np.int64)
                            grown[:max_runs] = runs
                            runs = grown
                            max_runs *= 2
                        # consecutive rows often touch: merge their runs
                        if n_runs > 0 and runs[n_runs - 1, 1] == cell_start[c_lo]:
                            runs[n_runs - 1, 1] = cell_start[c_hi]
                        else:
                            runs[n_runs, 0] = cell_start[c_lo]
                            runs[n_runs, 1] = cell_start[c_hi]
                            n_runs += 1
            for p in range(p_begin, p_end):
                i = order[p]
                if not everybody and not wanted[i]:
                    continue
                xi = xyzh[p, 0]
                yi = xyzh[p, 1]
                zi = xyzh[p, 2]
                reach_i = xyzh[p, 3]
                # the row's last slot is a spare: once the row is full, the candidates still
                # to be tested are written there, never over a neighbour (the caller then
                # gives the particle a wider row)
                base = neighbour_start[i]
                last = neighbour_start[i + 1] - base - 1
                count = 0
                for r in range(n_runs):
                    for q in range(runs[r, 0], runs[r, 1]):
                        dx = xi - xyzh[q, 0]
                        dyy = yi - xyzh[q, 1]
                        dzz = zi - xyzh[q, 2]
                        r2 = dx * dx + dyy * dyy + dzz * dzz
                        reach_ij = reach_i + xyzh[q, 3]
                        # branch-free: write every candidate to the next free slot and
                        # advance only for a neighbour (about half the candidates are,
                        # at random, which a branch would mispredict)
                        neighbours[base + min(count, last)] = order[q]
                        count += (r2 < reach_ij * reach_ij) & (q != p)
                neighbour_count[i] = count


#: Largest fraction of the particles whose lists are *repaired* when they leave their skin
#: (:meth:`NeighbourList.update`); more than that and every list is rebuilt. A repair costs
#: the cell sort of all N records plus the lists of the repaired particles and of their
#: neighbours, a full build the sort plus all N lists: a compact region of a quarter of the
#: particles repairs in 0.75 of a build (benchmarks/core/bench_repair.py, repair.json).
MAX_REPAIRED_FRACTION = 0.25
#: A full build comes once the lists hold this fraction more entries than right after the
#: last one: particles that moved away stay in the lists that are not searched again (the
#: lists are supersets), and every pair loop pays for them. A build resets the count, so
#: lists that grew because the matter was compressed are not rebuilt again and again.
MAX_LIST_GROWTH = 0.1
#: Each full build gives particle i a row of ``ROW_HEADROOM * count_i + ROW_SLACK``
#: entries: room for the particles that repairs append before the next build (a repair
#: that would overflow a row first widens the rows it needs, with the same headroom:
#: :meth:`NeighbourList._widen_rows`).
ROW_HEADROOM = 1.25
ROW_SLACK = 8
#: ``wanted`` argument of :func:`_fill_neighbours` that fills every list (a full build)
EVERY_LIST = np.zeros(0, dtype=np.bool_)
#: ``skip`` argument of :func:`_copy_rows` that copies every list
NO_ROW = EVERY_LIST


@njit(cache=True, parallel=True)
def _skin_violations(position, smoothing_length, position_at_build, reach_at_build,
                     half_support, violates):
    """Flag (``violates[i] = True``) every particle with
    ``SUPPORT/2 h_i + |x_i - x_i,rec| > reach_i`` and return how many there are; reach_i
    and x_i,rec are the particle's record from the build (or repair) of its list.

    While no particle violates, every pair inside the support now,
    ``r_ij < SUPPORT/2 (h_i + h_j)``, was closer than ``reach_i + reach_j`` at the records
    (triangle inequality), so it is in both lists.
    """
    n = position.shape[0]
    bad = 0
    for i in prange(n):
        dx = position[i, 0] - position_at_build[i, 0]
        dy = position[i, 1] - position_at_build[i, 1]
        dz = position[i, 2] - position_at_build[i, 2]
        moved = math.sqrt(dx * dx + dy * dy + dz * dz)
        v = half_support * smoothing_length[i] + moved > reach_at_build[i]
        violates[i] = v
        bad += v
    return bad


@njit(cache=True)
def _incoming(repaired, is_repaired, neighbours, neighbour_start, neighbour_count):
    """For every particle j that the new list of a repaired particle i holds and that was
    not repaired itself: the repaired i's, as a compressed table (``start[j]`` to
    ``start[j + 1]`` in ``source``), in the order of ``repaired``. Serial: it sorts pairs by
    their other particle, O(repaired x neighbours)."""
    n = is_repaired.shape[0]
    start = np.zeros(n + 1, dtype=np.int64)
    for k in range(repaired.shape[0]):
        b = repaired[k]
        for m in range(neighbour_count[b]):
            j = neighbours[neighbour_start[b] + m]
            if not is_repaired[j]:
                start[j + 1] += 1
    for j in range(n):
        start[j + 1] += start[j]
    source = np.empty(start[n], dtype=np.int32)
    filled = start[:n].copy()
    for k in range(repaired.shape[0]):
        b = repaired[k]
        for m in range(neighbour_count[b]):
            j = neighbours[neighbour_start[b] + m]
            if not is_repaired[j]:
                source[filled[j]] = b
                filled[j] += 1
    return start, source


@njit(cache=True, parallel=True)
def _insert_incoming(start, source, neighbours, neighbour_start, neighbour_count):
    """Append to each list the repaired particles that now reach it and it does not hold
    yet (gather: iteration j writes only j's list); the number of lists that would exceed
    their row (then the caller widens the rows and appends again)."""
    n = neighbour_count.shape[0]
    full = 0
    for j in prange(n):
        if start[j] == start[j + 1]:
            continue
        count = neighbour_count[j]
        base = neighbour_start[j]
        capacity = neighbour_start[j + 1] - base - 1
        over = 0
        for s in range(start[j], start[j + 1]):
            b = source[s]
            # count the matches over the whole list: measured 1.4-1.8x faster than breaking
            # at the first (benchmarks/impact/README.md, session 16)
            held = 0
            for m in range(count):
                held += neighbours[base + m] == b
            if held:
                continue
            if count < capacity:
                neighbours[base + count] = b
                count += 1
            else:
                over = 1
        neighbour_count[j] = count
        full += over
    return full


class NeighbourList:
    """Neighbour lists in compressed rows, with an optional skin (a Verlet list).

    ``row(i)``, i.e. ``neighbours[neighbour_start[i]:][:neighbour_count[i]]``, are the
    indices of the particles j != i with
    ``r_ij < (1 + skin) SUPPORT h_ij`` at the last build: a superset of the pairs inside
    the support, which the SPH loops filter by distance. :meth:`update` keeps the lists
    while no particle has moved, or grown its h, by more than the skin allows
    (:func:`_skin_violations`), so a list is reused over many steps of a slow flow; with
    ``skin = 0`` it is rebuilt every step.

    When only some particles (at most :data:`MAX_REPAIRED_FRACTION` of them) have left
    their skin -- the usual case: an impactor, a shocked region, a free surface, a spalling
    layer -- their lists are *repaired* instead of rebuilding all N: each gets a new record
    (position, reach) and a new list, searched on a cell grid of every particle's record;
    the search is a gather pass (:func:`_fill_neighbours` with its ``wanted`` flags),
    parallel, each iteration writing only its own particle's list. Since the pair test is
    symmetric, the other lists that must now hold a repaired particle are exactly those its
    new list names (the halo): it is appended to each of them that lacks it
    (:func:`_incoming`, :func:`_insert_incoming`, again a gather over the halo's lists)
    instead of searching the halo's lists afresh, which cost three times the moved
    particles' own search (benchmarks/impact/README.md, "Session 15"). Invariant kept by
    builds and repairs: if
    ``|x_i,rec - x_j,rec| < reach_i + reach_j`` then j is in i's list and i in j's, once
    (a list not searched again may keep a particle that has since moved away: the lists
    are supersets, which the SPH loops filter by distance). Reordering the particles
    (spatial re-sorting) invalidates the lists (:meth:`invalidate`).
    """

    def __init__(self, n: int, max_neighbours: int = DEFAULT_MAX_NEIGHBOURS,
                 skin: float = 0.0):   # a bare list has no skin; scenes get DEFAULT_NEIGHBOUR_SKIN
        if skin < 0.0:
            raise ValueError(f"neighbour skin must be >= 0, got {skin}")
        self.max_neighbours = int(max_neighbours)
        self.skin = float(skin)
        self._empty_rows(n)
        self.order = np.arange(n)
        self.builds = 0
        self.repairs = 0
        self.widenings = 0           # repairs that had to widen rows
        self._valid = False
        self._dim = 3                    # of the last build; repairs search in it too
        self._position_at_build = np.empty((0, 3))
        self._reach_at_build = np.empty(0)
        self._violates = np.zeros(0, dtype=np.bool_)
        self._entries_at_build = 0

    def _empty_rows(self, n: int) -> None:
        """Rows with no entries for n particles (before a first build, which lays the rows
        out for its lists)."""
        self.neighbours, self.neighbour_start = counting_rows(n)
        self.neighbour_count = np.zeros(n, dtype=np.int64)

    def row(self, i: int) -> np.ndarray:
        """Particle i's list (a view)."""
        start = int(self.neighbour_start[i])
        return self.neighbours[start:start + int(self.neighbour_count[i])]

    @property
    def slots(self) -> int:
        """Entries the rows can hold in all (spare slots included): the lists' memory is
        4 bytes each."""
        return int(self.neighbours.shape[0])

    def invalidate(self) -> None:
        """Force a rebuild at the next :meth:`update` (particle indices changed)."""
        self._valid = False

    def update(self, position: np.ndarray, smoothing_length: np.ndarray, dim: int) -> bool:
        """Repair or rebuild the lists if the skin no longer covers the motion; True if
        any list changed."""
        n = position.shape[0]
        if self._valid and self.skin > 0.0 and self._position_at_build.shape[0] == n:
            if self._violates.shape[0] != n:
                self._violates = np.zeros(n, dtype=np.bool_)
            bad = _skin_violations(position, smoothing_length, self._position_at_build,
                                   self._reach_at_build, 0.5 * SUPPORT, self._violates)
            if bad == 0:
                return False
            entries = int(self.neighbour_count.sum())
            grown = entries > (1.0 + MAX_LIST_GROWTH) * self._entries_at_build
            if bad <= MAX_REPAIRED_FRACTION * n and not grown:
                which = np.flatnonzero(self._violates)
                if self._repair(which, position[which], smoothing_length[which]):
                    return True
        self.build(position, smoothing_length, dim)
        return True

    def _repair(self, which: np.ndarray, position: np.ndarray, smoothing_length: np.ndarray
                ) -> bool:
        """New records and lists for the particles ``which``, appended to the lists of
        their halo (class docstring). A list that outgrows its row gets a wider one
        (:meth:`_widen_rows`, an O(N) copy, instead of the full build a fixed width
        needed); False only if a list exceeds the hard limit (the caller's full build
        then reports the overflow)."""
        which = np.ascontiguousarray(which, dtype=np.int64)
        self._position_at_build[which] = position
        self._reach_at_build[which] = 0.5 * SUPPORT * (1.0 + self.skin) * smoothing_length
        records, reach = self._position_at_build, self._reach_at_build
        # the cell list of the records, with each record's reach in place of h and a reach
        # factor of 1: its pair test is then exactly |x_i,rec - x_j,rec| < reach_i + reach_j
        cells = build_cells(records, reach, self._dim)
        is_repaired = np.zeros(reach.shape[0], dtype=np.bool_)
        is_repaired[which] = True
        _fill_neighbours(records, reach, self._dim, *cells, 1.0, self.neighbours,
                         self.neighbour_start, self.neighbour_count, is_repaired)
        truncated = np.zeros(reach.shape[0], dtype=np.bool_)
        truncated[which] = (self.neighbour_count[which]
                            > row_capacity(self.neighbour_start)[which])
        if truncated.any():
            if int(self.neighbour_count[which].max()) > self._hard_limit():
                self._valid = False
                return False
            # the truncated lists are searched again in their wider rows
            self._widen_rows(self.neighbour_count, truncated)
            _fill_neighbours(records, reach, self._dim, *cells, 1.0, self.neighbours,
                             self.neighbour_start, self.neighbour_count, truncated)
        # the pair test is symmetric, so the lists that must now hold a repaired particle
        # are exactly those its new list names: append it there (where not held already)
        # instead of searching those lists afresh, which cost three times the repair itself
        # (the halo is ~3x the repaired set; benchmarks/impact/README.md, session 15)
        start, source = _incoming(which, is_repaired, self.neighbours, self.neighbour_start,
                                  self.neighbour_count)
        if _insert_incoming(start, source, self.neighbours, self.neighbour_start,
                            self.neighbour_count):
            # rows wide enough for all their incoming particles; appending again is
            # idempotent (the ones appended already are held and skipped)
            self._widen_rows(self.neighbour_count + np.diff(start), NO_ROW)
            if _insert_incoming(start, source, self.neighbours, self.neighbour_start,
                                self.neighbour_count):
                self._valid = False
                return False
        # the records' cell order serves the next spatial re-sort as well as a build's would
        self.order = cells[0]
        self.repairs += 1
        return True

    def _hard_limit(self) -> int:
        # the hard limit is on neighbours inside the support; a list with a skin may hold
        # up to (1 + skin)^3 times as many candidates
        return int(self.max_neighbours * (1.0 + self.skin) ** 3)

    def _widen_rows(self, needed: np.ndarray, skip: np.ndarray) -> None:
        """Give every row room for ``needed`` entries with the headroom of a build (rows
        already wider keep their width) and move the lists there, except those flagged
        ``skip`` (truncated lists, to be searched again)."""
        capacity = np.maximum(row_capacity(self.neighbour_start), sized_rows(needed))
        self._lay_out_rows(row_layout(capacity), skip)
        self.widenings += 1

    def _lay_out_rows(self, new_start: np.ndarray, skip: np.ndarray) -> None:
        """Move the lists into rows starting at ``new_start``, inside the same array,
        except those flagged ``skip`` (their rows are left to be filled).

        The array is grown or shrunk in place (``ndarray.resize``: ``realloc``, which the
        C library serves for large blocks by remapping pages, not by copying them) and
        the rows are moved by :func:`_move_rows`, so the lists are held once, not twice.
        Where NumPy refuses the in-place resize (another reference to the array exists)
        the lists are copied into a new array instead."""
        size = int(new_start[-1])
        if size > self.neighbours.shape[0]:
            try:
                self.neighbours.resize(size, refcheck=True)
            except ValueError:
                new = np.empty(size, dtype=np.int32)
                _copy_rows(self.neighbours, self.neighbour_start, self.neighbour_count, new,
                           new_start, skip)
                self.neighbours, self.neighbour_start = new, new_start
                return
        _move_rows(self.neighbours, self.neighbour_start, self.neighbour_count, new_start,
                   skip)
        self.neighbour_start = new_start
        if size < self.neighbours.shape[0]:
            try:
                self.neighbours.resize(size, refcheck=True)
            except ValueError:
                pass        # the unused tail stays allocated until the next layout

    def build(self, position: np.ndarray, smoothing_length: np.ndarray, dim: int) -> None:
        """Every list afresh, each then given a row sized to it (:func:`sized_rows`).

        The lists are filled into the rows in place (a list longer than its row is only
        counted there), the rows are laid out anew for the counts inside the same array
        (:meth:`_lay_out_rows`), and the lists that did not fit are searched again in their
        new rows. So a build holds one set of rows at a time; copying the lists into a new
        array held two (at 1e6 particles ~350 bytes per particle more at the first step,
        benchmarks/memory/README.md, session 18). The first build starts from rows of no
        entries, so it counts every list first and then fills them."""
        n = position.shape[0]
        if self.neighbour_count.shape[0] != n:
            self._empty_rows(n)
        self._dim = int(dim)
        cells = build_cells(position, smoothing_length, dim)
        self.order = cells[0]
        reach_factor = 0.5 * SUPPORT * (1.0 + self.skin)
        limit = self._hard_limit()
        _fill_neighbours(position, smoothing_length, dim, *cells, reach_factor,
                         self.neighbours, self.neighbour_start, self.neighbour_count,
                         EVERY_LIST)
        count = self.neighbour_count
        if n and int(count.max()) > limit:
            worst = int(np.argmax(count))
            raise NeighbourOverflow(worst, int(count[worst]), limit)
        # every row sized to its own list plus the repairs' headroom (grown or shrunk):
        # the lists that fitted are moved, those that did not are searched again
        truncated = count > row_capacity(self.neighbour_start)
        self._lay_out_rows(row_layout(sized_rows(count)), truncated)
        if truncated.any():
            _fill_neighbours(position, smoothing_length, dim, *cells, reach_factor,
                             self.neighbours, self.neighbour_start, self.neighbour_count,
                             truncated)
        self.builds += 1
        if self.skin > 0.0:
            self._position_at_build = position.copy()
            self._reach_at_build = reach_factor * smoothing_length
            self._entries_at_build = int(self.neighbour_count.sum())
            self._valid = True

    def checkpoint_state(self) -> dict:
        """What a restart needs to go on with exactly the lists in use: the lists themselves
        (packed, ``count`` entries each) and every particle's record, so a resumed run sums
        the same neighbours in the same order as the uninterrupted one, bit for bit.
        The packed lists are a :class:`PackedLists`, which the checkpoint writes a block of
        rows at a time (a packed copy of all of them would be ~300 bytes per particle more
        at every checkpoint)."""
        if not (self._valid and self.skin > 0.0):
            return {}
        return {"lists": PackedLists(self.neighbours, self.neighbour_start,
                                     self.neighbour_count),
                "count": self.neighbour_count,
                "start": self.neighbour_start,
                "record_position": self._position_at_build,
                "record_reach": self._reach_at_build,
                "entries_at_build": np.array(self._entries_at_build, dtype=np.int64)}

    def restore_state(self, state: dict, dim: int) -> None:
        if "lists" not in state:
            # no lists saved (no skin), or a checkpoint of an older version (which replayed
            # its repairs): the next update builds them afresh
            self.invalidate()
            return
        count = np.array(state["count"], dtype=np.int64)
        if "start" in state:
            self.neighbour_start = np.array(state["start"], dtype=np.int64)
        else:
            # a checkpoint of the fixed-width lists (before session 17), whose one width
            # may be many times the lists: rows sized to them as a build would size them
            self.neighbour_start = row_layout(sized_rows(count))
        self.neighbours = np.empty(int(self.neighbour_start[-1]), dtype=np.int32)
        self.neighbour_count = count
        _unpack_lists(np.asarray(state["lists"]), count, self.neighbours, self.neighbour_start)
        # copies: repairs update the records in place
        self._position_at_build = np.array(state["record_position"], dtype=np.float64)
        self._reach_at_build = np.array(state["record_reach"], dtype=np.float64)
        self._entries_at_build = int(state["entries_at_build"])
        self._dim = int(dim)
        self._valid = True


class PackedLists:
    """The lists one after another (``neighbour_count[i]`` entries for particle i) without
    a copy of all of them: :meth:`blocks` packs a block of rows at a time, for a writer
    that streams them (:func:`sph.checkpoint.save_checkpoint`); ``np.asarray`` packs all."""

    #: rows packed per block: ~2.4 MB of entries at ~75 per row (a writer holds two)
    ROWS_PER_BLOCK = 1 << 13

    def __init__(self, neighbours, neighbour_start, neighbour_count):
        self._lists = (neighbours, neighbour_start, neighbour_count)
        self.shape = (int(neighbour_count.sum()),)
        self.dtype = neighbours.dtype

    def blocks(self):
        neighbours, start, count = self._lists
        for a in range(0, count.shape[0], self.ROWS_PER_BLOCK):
            b = min(a + self.ROWS_PER_BLOCK, count.shape[0])
            yield _pack_lists(neighbours, start[a:b], count[a:b])

    def __array__(self, dtype=None, copy=None):
        packed = _pack_lists(*self._lists)
        return packed if dtype is None else packed.astype(dtype)


@njit(cache=True)
def _pack_lists(neighbours, neighbour_start, neighbour_count):
    """The lists' entries one after another (``neighbour_count[i]`` for particle i)."""
    out = np.empty(neighbour_count.sum(), dtype=np.int32)
    k = 0
    for i in range(neighbour_count.shape[0]):
        base = neighbour_start[i]
        for m in range(neighbour_count[i]):
            out[k] = neighbours[base + m]
            k += 1
    return out


@njit(cache=True)
def _unpack_lists(packed, neighbour_count, neighbours, neighbour_start):
    k = 0
    for i in range(neighbour_count.shape[0]):
        base = neighbour_start[i]
        for m in range(neighbour_count[i]):
            neighbours[base + m] = packed[k]
            k += 1


def row_layout(capacity: np.ndarray) -> np.ndarray:
    """``neighbour_start`` of rows holding ``capacity[i]`` entries each, plus the spare
    slot of :func:`_fill_neighbours`."""
    start = np.zeros(capacity.shape[0] + 1, dtype=np.int64)
    np.cumsum(capacity + 1, out=start[1:])
    return start


def sized_rows(count: np.ndarray) -> np.ndarray:
    """The row capacity a build gives lists of ``count`` entries: ``ROW_HEADROOM * count
    + ROW_SLACK``."""
    return (count * ROW_HEADROOM).astype(np.int64) + ROW_SLACK


def row_capacity(neighbour_start: np.ndarray) -> np.ndarray:
    """Entries each row can hold (its spare slot excluded)."""
    return np.diff(neighbour_start) - 1


@njit(cache=True, parallel=True)
def _copy_rows(neighbours, neighbour_start, neighbour_count, new, new_start, skip):
    """Copy each list into its row of the new layout, except the rows flagged ``skip``
    (lists that did not fit their old row and are searched again; an empty ``skip``
    copies all)."""
    copy_all = skip.shape[0] == 0
    for i in prange(neighbour_count.shape[0]):
        if not copy_all and skip[i]:
            continue
        a = neighbour_start[i]
        b = new_start[i]
        for m in range(neighbour_count[i]):
            new[b + m] = neighbours[a + m]


def counting_rows(n: int) -> tuple:
    """(neighbours, neighbour_start) of rows with no entry but the spare slot: a
    :func:`_fill_neighbours` pass into them writes every candidate to that slot and only
    counts the neighbours (the first pass of :meth:`NeighbourList.build`)."""
    return np.empty(n, dtype=np.int32), np.arange(n + 1, dtype=np.int64)


@njit(cache=True)
def _move_rows(neighbours, old_start, neighbour_count, new_start, skip):
    """Move each list from its old row to its new one inside the same array (long enough
    for both layouts), except the rows flagged ``skip`` (an empty ``skip`` moves all).

    Rows moving down are moved first, from the first to the last, then the rows moving
    up, from the last to the first (inside a row in the same direction as the move). No
    list is overwritten before it has moved: a row's new place ends before the old place
    of every later row when it moves down, and begins after the old place of every
    earlier row when it moves up, and both layouts are disjoint sequences of rows, each
    at least as long as its list. Serial: the order is what makes it safe."""
    n = neighbour_count.shape[0]
    move_all = skip.shape[0] == 0
    for i in range(n):
        if (move_all or not skip[i]) and new_start[i] < old_start[i]:
            a = old_start[i]
            b = new_start[i]
            for m in range(neighbour_count[i]):
                neighbours[b + m] = neighbours[a + m]
    for i in range(n - 1, -1, -1):
        if (move_all or not skip[i]) and new_start[i] > old_start[i]:
            a = old_start[i]
            b = new_start[i]
            for m in range(neighbour_count[i] - 1, -1, -1):
                neighbours[b + m] = neighbours[a + m]


@njit(cache=True, parallel=True)
def brute_force_neighbour_count(position, smoothing_length):
    """O(N^2) reference: number of j != i with r_ij < 2 h_ij (for tests)."""
    n = position.shape[0]
    out = np.zeros(n, dtype=np.int64)
    for i in prange(n):
        c = 0
        for j in range(n):
            if j == i:
                continue
            r2 = 0.0
            for d in range(3):
                diff = position[i, d] - position[j, d]
                r2 += diff * diff
            reach = 0.5 * SUPPORT * (smoothing_length[i] + smoothing_length[j])
            if r2 < reach * reach:
                c += 1
        out[i] = c
    return out
