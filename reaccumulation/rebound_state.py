"""Reading and editing a REBOUND simulation's particle state (a leaf module: numpy only).

Both the run (:mod:`reaccumulation.run`) and the report (:mod:`reaccumulation.remnant`) use
these helpers; keeping them here means neither imports the other.

Body ids: every particle carries the 1-based row of the handoff's ``bodies.h5`` in REBOUND's
``ap`` pointer field (see :func:`set_body_ids`).
"""
from __future__ import annotations

import ctypes

import numpy as np


def remove_particle(sim, index):
    """Remove particle ``index`` without keeping the order (REBOUND's C call, O(1))."""
    from rebound import clibrebound
    clibrebound.reb_simulation_remove_particle(ctypes.byref(sim), ctypes.c_int(int(index)),
                                               ctypes.c_int(0))


def particle_arrays(sim):
    """Mass (kg), radius (m), position (m) and velocity (m/s) of every particle, copied."""
    n = sim.N
    m = np.zeros(n)
    r = np.zeros(n)
    xyz = np.zeros((n, 3))
    vxyz = np.zeros((n, 3))
    sim.serialize_particle_data(m=m, r=r, xyz=xyz, vxvyvz=vxyz)
    return m, r, xyz, vxyz


def body_ids(sim):
    """Body ids (1-based rows of bodies.h5) of the particles, in index order."""
    ps = sim._particles
    return np.array([ps[i].ap or 0 for i in range(sim.N)], dtype=np.int64)


def set_body_ids(sim, ids):
    """Tag every particle with its body id, carried in REBOUND's ``ap`` pointer field.

    ``ap`` is copied with the particle whenever REBOUND reorders its array and is not
    touched otherwise (no ``free_particle_ap`` is set). It is not stored in REBOUND files
    (read back as NULL), so the ids travel in our own files, in particle order: row k of
    bodies.h5 for handoff.bin, ``state.npz`` for the archive. REBOUND names are not used:
    registering them costs O(N) each (O(N^2) in all) and REBOUND 5.2.2 was seen to return
    scrambled names from a file.
    """
    ps = sim._particles
    for i, u in enumerate(ids):
        ps[i].ap = int(u)


def spin_array(ids, spins):
    """(n, 3) spin angular momenta (kg m^2/s) of the bodies ``ids`` from the ledger
    ``spins`` (body id -> spin; absent = 0)."""
    out = np.zeros((len(ids), 3))
    for i, u in enumerate(ids):
        s = spins.get(int(u))
        if s is not None:
            out[i] = s
    return out
