"""sph: a Numba SPH hydrocode with solid-body physics for asteroid collisions (SI units).

Implements the method of Jutzi (2015, Planet. Space Sci.): Tillotson EOS, elastic-plastic
strength with pressure-dependent yield and friction, Grady-Kipp damage, P-alpha porosity
and self-gravity. See the README for the scene format and the snapshot schema.
"""
__version__ = "0.1.0"

import os as _os

# The parallel loops are Numba's; a BLAS thread pool beside them (OpenBLAS spins its idle
# threads after each call) halved the two-thread speed of a whole run when one np.dot per
# step was added (benchmarks/impact/README.md). Per-step code avoids BLAS calls, and
# BLAS gets one thread unless the user asked for more (set before NumPy loads BLAS; no
# effect if NumPy was imported first).
for _name in ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    _os.environ.setdefault(_name, "1")

from sph.numba_cache import configure as _configure_numba_cache

#: the folder of this source version's compiled kernels (see :mod:`sph.numba_cache`)
NUMBA_CACHE_FOLDER = _configure_numba_cache()
