"""The Utah teapot, tessellated from Martin Newell's 32 bicubic Bézier patches (public domain)."""

from __future__ import annotations

from functools import lru_cache
from importlib import resources

import numpy as np

from raster_edu.scene.meshes import Mesh, _grid_faces, area_weighted_normals, make_mesh
from raster_edu.scene.uvs import corner_uvs
from raster_edu.scene.validation import as_int


@lru_cache(maxsize=1)
def bezier_patches() -> np.ndarray:
    """The control points as a ``(32, 4, 4, 3) float64`` array (z up, as in the data file)."""
    text = resources.files("raster_edu").joinpath("scene/data/utah_teapot.txt").read_text()
    rows = [line.split() for line in text.splitlines() if line.strip() and not line.startswith("#")]
    patch_count = int(rows[0][0])
    patches = np.array(rows[1 : 1 + patch_count], dtype=np.int64) - 1
    point_count = int(rows[1 + patch_count][0])
    points = np.array(rows[2 + patch_count : 2 + patch_count + point_count], dtype=np.float64)
    return points[patches].reshape(patch_count, 4, 4, 3)


def _bernstein(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Cubic Bernstein basis ``(k, 4)`` at parameters ``t`` and its derivative."""
    s = 1.0 - t
    basis = np.stack([s**3, 3 * t * s**2, 3 * t**2 * s, t**3], axis=1)
    derivative = np.stack([-3 * s**2, 3 * s**2 - 6 * t * s, 6 * t * s - 3 * t**2, 3 * t**2], axis=1)
    return basis, derivative


def teapot(subdivisions: int = 8) -> Mesh:
    """The teapot with ``subdivisions × subdivisions`` quads per patch (``2 · 32 · s²`` triangles).

    The result is turned to y-up, centred on the origin and scaled so its widest extent is 2.
    Normals are the analytic ``∂B/∂v × ∂B/∂u``; at the degenerate patch corners (lid top, base
    centre), where that cross product vanishes, the area-weighted normal of the welded mesh is used.
    Each patch's own parameters are its texture coordinates: the whole texture once per patch.
    """
    n = as_int(subdivisions, "mesh.subdivisions", 1, 128)
    basis, derivative = _bernstein(np.linspace(0.0, 1.0, n + 1))
    patches = bezier_patches()
    points = np.einsum("ui,vj,pijc->puvc", basis, basis, patches)
    d_du = np.einsum("ui,vj,pijc->puvc", derivative, basis, patches)
    d_dv = np.einsum("ui,vj,pijc->puvc", basis, derivative, patches)
    normals = np.cross(d_dv, d_du)
    vertices = points.reshape(-1, 3)
    normals = normals.reshape(-1, 3)
    per_patch = (n + 1) ** 2
    grid = _grid_faces(n, n, wrap_columns=False)
    faces = (grid[None, :, :] + per_patch * np.arange(len(patches))[:, None, None]).reshape(-1, 3)

    lengths = np.linalg.norm(normals, axis=1)
    degenerate = lengths < 1e-9 * np.max(lengths)
    normals[~degenerate] /= lengths[~degenerate, None]
    welded, inverse = np.unique(np.round(vertices, 9), axis=0, return_inverse=True)
    inverse = inverse.ravel()
    smooth = area_weighted_normals(welded, inverse[faces])
    normals[degenerate] = smooth[inverse[degenerate]]

    # Orient each triangle counter-clockwise about its outward normal.
    a, b, c = (vertices[faces[:, i]] for i in range(3))
    outward = normals[faces].sum(axis=1)
    flip = np.einsum("ij,ij->i", np.cross(b - a, c - a), outward) < 0
    faces[flip] = faces[flip][:, ::-1]

    steps = np.arange(n + 1) / n
    patch_u, patch_v = np.meshgrid(steps, steps, indexing="ij")  # vertex r·(n + 1) + c of a patch
    # (v, u): the order in which the texture is upright and not mirrored on the body.
    vertex_uv = np.tile(np.stack([patch_v.ravel(), patch_u.ravel()], axis=1), (len(patches), 1))

    z_up_to_y_up = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
    vertices = vertices @ z_up_to_y_up.T
    normals = normals @ z_up_to_y_up.T
    low, high = vertices.min(axis=0), vertices.max(axis=0)
    vertices = (vertices - (low + high) / 2) * (2.0 / np.max(high - low))
    return make_mesh(vertices, faces, normals, uvs=lambda _, faces: corner_uvs(vertex_uv, faces))
