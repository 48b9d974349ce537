"""sph: a Numba SPH hydrocode with solid-body physics for asteroid collisions (SI units).

Implements the method of Jutzi (2015, Planet. Space Sci.): Tillotson EOS, elastic-plastic
strength with pressure-dependent yield and friction, Grady-Kipp damage, P-alpha porosity
and self-gravity. See the README for the scene format and the snapshot schema.
"""
__version__ = "0.1.0"

from sph.numba_cache import configure as _configure_numba_cache

#: the folder of this source version's compiled kernels (see :mod:`sph.numba_cache`)
NUMBA_CACHE_FOLDER = _configure_numba_cache()
