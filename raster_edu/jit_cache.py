"""Where Numba keeps compiled kernels, so a new process starts without recompiling.

Numba's own cache (``cache=True``) is keyed by the source file of each kernel, so editing a
helper in another file (say, a reflection model that a shading kernel inlines) would leave the
old machine code in use. Here the cache folder is named after a hash of *every* source file of
the package: any edit anywhere selects a fresh, empty folder and everything is rebuilt.

This must run before any kernel is defined, i.e. first thing in ``raster_edu/__init__.py``.
A user's own ``NUMBA_CACHE_DIR`` is left alone (only the hashed sub-folder is added).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numba

PACKAGE_DIR = Path(__file__).resolve().parent


def source_hash() -> str:
    """A short hash over the names and contents of all ``.py`` files in the package."""
    digest = hashlib.sha256(numba.__version__.encode())
    for path in sorted(PACKAGE_DIR.rglob("*.py")):
        digest.update(str(path.relative_to(PACKAGE_DIR)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def cache_root() -> Path:
    """The parent folder of all raster_edu kernel caches."""
    base = os.environ.get("NUMBA_CACHE_DIR") or os.environ.get("XDG_CACHE_HOME")
    return Path(base) / "raster_edu" if base else Path.home() / ".cache" / "raster_edu"


def cache_folder() -> Path:
    """The kernel cache folder for the package's current sources."""
    return cache_root() / f"numba-{source_hash()}"


def configure() -> Path:
    """Point Numba's cache at the folder for the current sources and return it."""
    folder = cache_folder()
    numba.config.CACHE_DIR = str(folder)
    return folder
