"""Mesh files, read with trimesh: every way a file can hang, exhaust memory or be read wrongly
is refused first, naming ``mesh.file``.

Before trimesh sees the file: only a regular file is opened (a FIFO would block), archives are
refused (their unpacked size is unknown until unpacked), and the file's size is held against the
memory budget (:mod:`raster_edu.scene.budget`). Files the mesh names (glTF buffers and images, an
OBJ's ``mtllib``) are opened only if they are regular files too. After it: an OBJ face index 0
(OBJ counts from 1) and a PLY holding fewer faces or vertices than its header declares are
errors, not a mesh trimesh made the best of.
"""

from __future__ import annotations

import os
import re

import numpy as np

from raster_edu.core.errors import SceneError
from raster_edu.scene.budget import check_mesh_file
from raster_edu.scene.meshes import Mesh, make_mesh
from raster_edu.scene.validation import check_regular_file

ARCHIVES = ("zip", "bz2", "tar.bz2", "tar.gz")  # trimesh would unpack them: a 1 MB zip can hold 3 GB


def load_mesh(path: str | os.PathLike) -> Mesh:
    """Read any mesh file trimesh understands (OBJ, PLY, STL, OFF, GLB, glTF, ...).

    Normals come from the file when it stores one per vertex, otherwise they are area-weighted;
    texture coordinates likewise, otherwise a planar projection (:mod:`raster_edu.scene.uvs`).
    The checks before and after trimesh are those of this module's docstring.
    """
    import trimesh  # imported on first use: it takes most of a second

    path = os.fspath(path)
    check_regular_file(path, "mesh.file")
    name = os.path.basename(path).lower()
    ext = next((a for a in ARCHIVES if name.endswith("." + a)), os.path.splitext(name)[1].lstrip("."))
    if ext in ARCHIVES:
        raise SceneError(f"mesh.file: {path!r} is an archive ({ext}); unpack it and name the mesh inside")
    if ext not in trimesh.available_formats():
        raise SceneError(f"mesh.file: {path!r} has an extension trimesh cannot read ({ext or 'none'})")
    check_mesh_file(path, os.path.getsize(path))
    with open(path, "rb") as handle:
        data = handle.read()
    if ext == "obj":
        _check_obj_indices(data, path)
    try:
        loaded = trimesh.load(
            trimesh.util.wrap_as_stream(data),
            file_type=ext,
            resolver=_regular_file_resolver(trimesh, path),
            force="mesh",
            process=False,
        )
    except Exception as error:  # trimesh raises many kinds for malformed files
        raise SceneError(f"mesh.file: {path!r} could not be read as {ext.upper()}: {error}") from None
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise SceneError(f"mesh.file: {path!r} holds no triangles")
    if ext == "ply":
        _check_ply_counts(data, path, len(loaded.vertices), len(loaded.faces))
    return make_mesh(
        loaded.vertices,
        loaded.faces,
        _file_normals(path, ext, len(loaded.vertices)),
        field="mesh.file",
        uvs=_file_uvs(loaded),
    )


def _file_uvs(loaded) -> np.ndarray | None:
    """``(m, 3, 2)`` corner UVs from the file's texture coordinates (trimesh keeps one per vertex
    as ``visual.uv``, splitting vertices where an OBJ gives one position several), or ``None``."""
    uv = getattr(loaded.visual, "uv", None)
    if uv is None or np.shape(uv) != (len(loaded.vertices), 2):
        return None
    return np.asarray(uv, dtype=np.float64)[np.asarray(loaded.faces)]


def _regular_file_resolver(trimesh, path: str):
    """trimesh's resolver for the files a mesh names, refusing any that is not a regular file."""

    class RegularFiles(trimesh.resolvers.FilePathResolver):
        def absolute(self, name: str):
            found = super().absolute(name)
            if found.exists() and not found.is_file():
                raise ValueError(f"{name!r} is not a regular file (a FIFO, folder or device is never opened)")
            return found

    return RegularFiles(path)


# An OBJ face line with an index of exactly 0 (vertex, texture or normal: "0", "0/1", "1/0/1").
_OBJ_ZERO_INDEX = re.compile(rb"^[ \t]*f[ \t][^\n]*?(?<=[ \t/])0+(?=[/ \t\r\n]|$)", re.MULTILINE)


def _check_obj_indices(data: bytes, path: str) -> None:
    """OBJ counts from 1 (negative indices count back from the end); an index 0 names nothing."""
    found = _OBJ_ZERO_INDEX.search(data)
    if found is not None:
        line = data.count(b"\n", 0, found.start()) + 1
        raise SceneError(f"mesh.file: {path!r} line {line}: face index 0 (OBJ indices start at 1)")


def _check_ply_counts(data: bytes, path: str, vertex_count: int, triangle_count: int) -> None:
    """A PLY header declares how many vertices and faces follow; a file holding fewer was cut."""
    header = data[: data.find(b"end_header")]
    declared = {m.group(1): int(m.group(2)) for m in re.finditer(rb"element[ \t]+(\w+)[ \t]+(\d+)", header)}
    vertices, faces = declared.get(b"vertex", vertex_count), declared.get(b"face", 0)
    # Polygons are cut into triangles, so a complete file has at least as many triangles as faces.
    if vertex_count != vertices or triangle_count < faces:
        raise SceneError(
            f"mesh.file: {path!r} declares {vertices} vertices and {faces} faces but holds "
            f"{vertex_count} and {triangle_count} triangles (a truncated file?)"
        )


def _file_normals(path: str, ext: str, vertex_count: int) -> np.ndarray | None:
    """Per-vertex normals stored in the file, if any.

    ``trimesh.load`` recomputes normals when it builds the mesh, so the format loader's own
    output is read for them; they are used only when they line up with the loaded vertices.
    """
    import trimesh

    loader = trimesh.exchange.load.mesh_loaders.get(ext)
    if loader is None or ext not in ("obj", "ply", "off"):
        return None
    try:
        with open(path, "rb") as handle:
            kwargs = loader(handle, file_type=ext)
    except Exception:
        return None
    geometries = list(kwargs.get("geometry", {}).values()) if "geometry" in kwargs else [kwargs]
    if len(geometries) != 1:
        return None
    normals = geometries[0].get("vertex_normals")
    if normals is None or np.shape(normals) != (vertex_count, 3):
        return None
    return np.asarray(normals, dtype=np.float64)
