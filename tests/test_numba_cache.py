"""The compiled-kernel cache is keyed by the sources of the whole package.

Numba alone would keep a cached kernel after an edit of a module it merely calls (it checks
only the timestamp of the kernel's own file); sph.numba_cache names the cache folder after a
fingerprint of every source file, so any edit starts a fresh, consistent cache.
"""
import shutil

import numba

import sph
from sph.numba_cache import PACKAGE_DIR, cache_dir, source_fingerprint


def test_fingerprint_follows_any_source_edit(tmp_path):
    copy = tmp_path / "sph"
    shutil.copytree(PACKAGE_DIR, copy, ignore=shutil.ignore_patterns("__pycache__"))
    before = source_fingerprint(copy)
    assert before == source_fingerprint(PACKAGE_DIR)          # content, not location
    target = copy / "strength" / "yield_strength.py"          # a module only called by kernels,
    #                                                           one sub-package down
    target.write_text(target.read_text() + "\n# edited\n")
    assert source_fingerprint(copy) != before


def test_numba_uses_the_versioned_folder(monkeypatch, tmp_path):
    fp = source_fingerprint()
    assert numba.config.CACHE_DIR == sph.NUMBA_CACHE_FOLDER
    assert fp in sph.NUMBA_CACHE_FOLDER
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    assert cache_dir(fp) == str(tmp_path / f"sph-{fp}")
