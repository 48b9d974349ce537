"""Neighbour gather: the pair loops run in two stages, so that their arithmetic vectorises.

A gather-form pair loop reads each neighbour's fields through its index,
``position[neighbours[start_i + k], 0]``. LLVM does not vectorise such a loop on the CPUs this
code runs on (the indirect loads would need gather instructions its cost model rejects,
and the support test is a branch), so every pair was evaluated with scalar arithmetic,
square root and divisions included (checked in the generated assembly: ``vsqrtsd``, no
``vsqrtpd``).

Each pass therefore handles particle ``i`` in two stages:

1. **gather**: copy the fields the pass needs of i's candidates into a contiguous
   scratch block ``nbr[field, k]`` (one row a field, one column a candidate);
2. **evaluate**: one loop over ``k`` with no indirect access and no branch. A candidate
   beyond the support ``r_ij < SUPPORT h_ij`` (the skin of a reused list) needs no test:
   both kernels and their gradients are exactly zero there (``max(..., 0)`` pieces,
   :mod:`sph.kernels`), so it adds nothing; the test survives only as a select in the
   pair count and the signal speed. The loop is a straight sequence of vector
   instructions with reductions into scalars (the fast-math flags of
   :data:`sph.kernels.PAIR_LOOP_FASTMATH` allow their reassociation).

The scratch block is allocated once per parallel task of :data:`PARTICLES_PER_TASK`
particles, as wide as the task's longest list (:func:`task_width`), and reused for each
of them; every task writes only its own particles' rows
of the outputs, so the loops stay race-free gathers. The sums are those of the one-stage
loop in another order (round-off only), and they do not depend on the thread count.
Measured on the issue-24 basalt impact at 1e4 particles (mid-contact state, one thread):
the solid density pass 2.9x and the force pass 1.7x faster than the one-stage loops
(``benchmarks/core/pair_loops.json``; the whole collision in
``benchmarks/impact/README.md``).
"""
from __future__ import annotations

from numba import njit

#: particles handled by one parallel task (they share one scratch block)
PARTICLES_PER_TASK = 64

# rows of the scratch block shared by every pass: the neighbour's kinematics
X, Y, Z, VX, VY, VZ, H, MASS = range(8)
#: rows filled by :func:`gather_kinematics`
N_KINEMATIC = 8


@njit(cache=True, inline="always")
def n_tasks(n_active):
    """Parallel tasks of :data:`PARTICLES_PER_TASK` particles for ``n_active`` particles."""
    return (n_active + PARTICLES_PER_TASK - 1) // PARTICLES_PER_TASK


@njit(cache=True, inline="always")
def task_width(active, first, end, neighbour_count):
    """Columns of the scratch block of the task holding ``active[first:end]``: its
    longest list (rows are sized to their lists, so no common width exists)."""
    width = 1
    for a in range(first, end):
        width = max(width, neighbour_count[active[a]])
    return width


@njit(cache=True, inline="always")
def task_particles(task, n_active):
    """(first, end): the positions in the active list of task ``task``'s particles."""
    first = task * PARTICLES_PER_TASK
    return first, min(first + PARTICLES_PER_TASK, n_active)


@njit(cache=True, inline="always")
def gather_kinematics(nbr, neighbours, base, count, position, velocity, smoothing_length,
                      mass):
    """Rows X..MASS of ``nbr`` for the ``count`` candidates ``neighbours[base:][:count]``
    (one particle's row of the compressed lists, :mod:`sph.neighbours`)."""
    for k in range(count):
        j = neighbours[base + k]
        nbr[X, k] = position[j, 0]
        nbr[Y, k] = position[j, 1]
        nbr[Z, k] = position[j, 2]
        nbr[VX, k] = velocity[j, 0]
        nbr[VY, k] = velocity[j, 1]
        nbr[VZ, k] = velocity[j, 2]
        nbr[H, k] = smoothing_length[j]
        nbr[MASS, k] = mass[j]
