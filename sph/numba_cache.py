"""Where Numba keeps the compiled kernels of this package: one folder per source version.

Numba's on-disk cache (``cache=True``) checks only the timestamp of the file that holds a
compiled function. A kernel that inlines or calls functions of *other* modules (every pair
loop calls the kernels, the EOS, the yield model) is not recompiled when only those change:
it silently runs the old code. (Seen in practice: an edit of ``yield_strength.py`` left the
cached ``solid.return_to_yield_surface`` unchanged until the cache was deleted.)

So the cache folder is named after a fingerprint of all of the package's sources: any edit
anywhere in ``sph`` gives a fresh folder and a full, consistent recompile, and an unchanged
package finds its kernels again. The folder is ``$NUMBA_CACHE_DIR/sph-<fingerprint>`` when
the user set ``NUMBA_CACHE_DIR``, else ``sph/__pycache__/numba-<fingerprint>`` (or
``~/.cache/sph-numba/<fingerprint>`` when the package folder is read-only). Folders of
older versions are left in place (a few MB each); deleting them is always safe.

This must run before the first ``@njit(cache=True)`` of the package is decorated, which is
why :mod:`sph` calls :func:`configure` in its ``__init__``.
"""
from __future__ import annotations

import hashlib
import os
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent


def source_fingerprint(package_dir: Path = PACKAGE_DIR) -> str:
    """SHA-1 (16 hex digits) over the relative path and bytes of every .py file."""
    digest = hashlib.sha1()
    for path in sorted(package_dir.rglob("*.py")):
        digest.update(path.relative_to(package_dir).as_posix().encode())
        digest.update(b"\0")
        digest.update(path.read_bytes())
        digest.update(b"\0")
    return digest.hexdigest()[:16]


def cache_dir(fingerprint: str) -> str:
    base = os.environ.get("NUMBA_CACHE_DIR")
    if base:
        return os.path.join(base, f"sph-{fingerprint}")
    pycache = PACKAGE_DIR / "__pycache__"
    if os.access(PACKAGE_DIR, os.W_OK) and (not pycache.exists() or os.access(pycache, os.W_OK)):
        return str(pycache / f"numba-{fingerprint}")
    return os.path.join(os.path.expanduser("~"), ".cache", "sph-numba", fingerprint)


def configure() -> str:
    """Point Numba's cache at this source version's folder; returns the folder."""
    import numba

    folder = cache_dir(source_fingerprint())
    numba.config.CACHE_DIR = folder
    return folder
