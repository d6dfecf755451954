"""Where Numba keeps compiled kernels, so a new process starts without recompiling.

Numba's own cache (``cache=True``) is keyed by the source file of each kernel, so editing a
helper in another file (say, a reflection model that a shading kernel inlines) would leave the
old machine code in use. Here the cache folder is named after a hash of every source file that
kernels are compiled from: the pipeline's folders (``core``, ``scene``, ``raster``, ``shade``,
and any later pipeline folder listed in :data:`KERNEL_SOURCES`) and ``render.py``. An edit there
selects a fresh, empty folder and everything is rebuilt; an edit in the teaching layer, the
checks or the command line (which compile no kernels) keeps the cache.

Folders of other source versions that have not been used for :data:`PRUNE_AFTER_DAYS` days are
deleted, so the cache does not grow with every edit. Several checkouts may share one cache root,
which is why a folder is only pruned once nothing has used it for that long.

This must run before any kernel is defined, i.e. first thing in ``raster_edu/__init__.py``.
A user's own ``NUMBA_CACHE_DIR`` is left alone (only the hashed sub-folder is added).
"""

from __future__ import annotations

import hashlib
import os
import shutil
import time
from pathlib import Path

import numba

PACKAGE_DIR = Path(__file__).resolve().parent.parent
# Folders and files of the package that kernels are compiled from (or read constants from).
KERNEL_SOURCES = ("core", "scene", "raster", "shade", "raytrace", "gi", "render.py")
PRUNE_AFTER_DAYS = 7


def kernel_source_files(package_dir: Path = PACKAGE_DIR) -> list[Path]:
    """The ``.py`` files whose contents select the cache folder, in a fixed order."""
    files: list[Path] = []
    for name in KERNEL_SOURCES:
        path = package_dir / name
        if path.is_dir():
            files.extend(path.rglob("*.py"))
        elif path.is_file():
            files.append(path)
    return sorted(files)


def source_hash(package_dir: Path = PACKAGE_DIR) -> str:
    """A short hash over Numba's version and the names and contents of the kernel sources."""
    digest = hashlib.sha256(numba.__version__.encode())
    for path in kernel_source_files(package_dir):
        digest.update(str(path.relative_to(package_dir)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def cache_root() -> Path:
    """The parent folder of all raster_edu kernel caches."""
    base = os.environ.get("NUMBA_CACHE_DIR") or os.environ.get("XDG_CACHE_HOME")
    return Path(base) / "raster_edu" if base else Path.home() / ".cache" / "raster_edu"


def cache_folder() -> Path:
    """The kernel cache folder for the package's current sources."""
    return cache_root() / f"numba-{source_hash()}"


def prune(keep: Path, days: float = PRUNE_AFTER_DAYS) -> list[Path]:
    """Delete the other ``numba-*`` folders beside ``keep`` unused for ``days``; return them."""
    if not keep.parent.is_dir():
        return []
    cutoff = time.time() - days * 86400.0
    removed = []
    for folder in keep.parent.glob("numba-*"):
        try:
            if folder != keep and folder.is_dir() and folder.stat().st_mtime < cutoff:
                shutil.rmtree(folder, ignore_errors=True)
                removed.append(folder)
        except OSError:
            continue  # another process pruned it first, or it is not ours to delete
    return removed


def configure() -> Path:
    """Point Numba's cache at the folder for the current sources, prune old ones, return it."""
    folder = cache_folder()
    numba.config.CACHE_DIR = str(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        os.utime(folder)  # marks the folder as in use, for prune()
    except OSError:
        return folder  # a read-only home: Numba then compiles without caching
    prune(folder)
    return folder
