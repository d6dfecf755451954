"""Triangle meshes: the :class:`Mesh` record, its checks, and the primitives (files are read by
:mod:`raster_edu.scene.mesh_files`).

A mesh is four arrays: ``vertices (n, 3) float64``, ``faces (m, 3) int32`` (counter-clockwise
seen from outside), ``normals (n, 3) float64`` (unit vertex normals) and ``uvs (m, 3, 2) float64``
(texture coordinates per face corner, :mod:`raster_edu.scene.uvs`).

The UVs are computed when first read, not when the mesh is built: only a textured material reads
them, and at a million faces they and their temporaries are the largest arrays of the load (60 MB
kept, twice that while they are computed). A mesh file's own UVs are checked at load all the same.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from raster_edu.core.errors import SceneError
from raster_edu.scene import uvs as texture_coordinates
from raster_edu.scene.validation import MAX_MAGNITUDE, as_int, as_number, check_mesh_size

# Corner UVs, or the function that computes them on its first call (see :func:`lazy_uvs`).
UVSource = np.ndarray | Callable[[], np.ndarray] | None


@dataclass(frozen=True)
class Mesh:
    """A triangle mesh in object space.

    Attributes
    ----------
    vertices : (n, 3) float64
    faces : (m, 3) int32, indices into ``vertices``, counter-clockwise seen from the outside
    normals : (n, 3) float64, unit vertex normals (zero where a vertex has no defined normal)
    uv_source : the (m, 3, 2) float64 texture coordinates of each face's corners, or a function
        (:func:`lazy_uvs`) that computes them once, when :attr:`uvs` is first read (``None`` only
        for a mesh built without :func:`make_mesh` that no texture reads)
    """

    vertices: np.ndarray
    faces: np.ndarray
    normals: np.ndarray
    uv_source: UVSource = None

    @property
    def uvs(self) -> np.ndarray | None:
        """``(m, 3, 2) float64`` corner UVs (computed on first use, then kept)."""
        return uvs_of(self.uv_source)

    @property
    def face_normals(self) -> np.ndarray:
        """``(m, 3)`` unit geometric normals (zero for zero-area faces)."""
        return _normalize_rows(_face_cross(self.vertices, self.faces))


def uvs_of(source: UVSource) -> np.ndarray | None:
    """The corner UVs a :data:`UVSource` holds or computes."""
    return source() if callable(source) else source


def lazy_uvs(compute: Callable[[], np.ndarray]) -> Callable[[], np.ndarray]:
    """A function that calls ``compute()`` the first time it is called and from then on returns
    that same array, made read-only (every reader of the mesh shares it)."""

    @functools.cache
    def computed() -> np.ndarray:
        uvs = compute()
        uvs.setflags(write=False)
        return uvs

    return computed


def make_mesh(vertices, faces, normals=None, field: str = "mesh", uvs=None) -> Mesh:
    """Validate arrays and build a :class:`Mesh`.

    ``uvs`` are ``(m, 3, 2)`` corner texture coordinates (checked here), or a function
    ``uvs(vertices, faces)`` of the checked arrays that computes them (a primitive's
    parametrisation), run when they are first read (:func:`lazy_uvs`); without them the mesh is
    projected onto its two widest axes (:func:`raster_edu.scene.uvs.planar_uvs`, also when first
    read). Missing normals become
    area-weighted ones; so do given normals of zero length, which have no
    direction to shade with. Where even the area-weighted normal is zero (the faces around a
    vertex cancel, as the two faces of a double-sided sheet do), see :func:`split_unshaded_corners`.
    """
    vertices = _number_array(vertices, f"{field}.vertices")
    if vertices.ndim != 2 or vertices.shape[1] != 3 or len(vertices) == 0:
        raise SceneError(f"{field}.vertices: shape {vertices.shape} must be (n, 3) with n >= 1")
    if not np.all(np.isfinite(vertices)):
        raise SceneError(f"{field}.vertices: contains NaN or infinite coordinates")
    if np.any(np.abs(vertices) > MAX_MAGNITUDE):
        raise SceneError(f"{field}.vertices: coordinates must be within ±{MAX_MAGNITUDE:g}")
    try:
        faces_raw = np.array(faces)
    except (TypeError, ValueError):
        raise SceneError(f"{field}.faces: not an array of indices") from None
    if faces_raw.dtype.kind not in "iuf" and faces_raw.size:
        raise SceneError(f"{field}.faces: indices must be whole numbers")
    if faces_raw.size == 0:
        faces_raw = faces_raw.reshape(0, 3)
    if faces_raw.ndim != 2 or faces_raw.shape[1] != 3:
        raise SceneError(f"{field}.faces: shape {faces_raw.shape} must be (m, 3)")
    if faces_raw.dtype.kind not in "iu" and faces_raw.size:
        if faces_raw.dtype.kind != "f" or np.any(faces_raw != np.round(faces_raw)):
            raise SceneError(f"{field}.faces: indices must be whole numbers")
        # From 2^(mantissa bits + 1) on a float cannot hold every whole number (float16 stores
        # 2049 as 2048), so such an index may already be another vertex's.
        exact = 2.0 ** (np.finfo(faces_raw.dtype).nmant + 1)
        if np.max(np.abs(faces_raw)) >= exact:
            raise SceneError(
                f"{field}.faces: {faces_raw.dtype} indices from {exact:.0f} up are not exact "
                f"(found {np.max(faces_raw):.0f}); give the indices as integers"
            )
    faces = faces_raw.astype(np.int64)
    if faces.size and (faces.min() < 0 or faces.max() >= len(vertices)):
        raise SceneError(
            f"{field}.faces: index out of range (found {faces.min()}..{faces.max()}, "
            f"{len(vertices)} vertices)"
        )
    check_mesh_size(len(vertices), len(faces), field)
    faces = faces.astype(np.int32)
    if normals is None:
        normals = area_weighted_normals(vertices, faces)
    else:
        normals = _number_array(normals, f"{field}.normals")
        if normals.shape != vertices.shape:
            raise SceneError(f"{field}.normals: shape {normals.shape} must match vertices {vertices.shape}")
        if not np.all(np.isfinite(normals)):
            raise SceneError(f"{field}.normals: contains NaN or infinite values")
        # Scale by the largest component first, so tiny or huge normals do not under/overflow.
        largest = np.max(np.abs(normals), axis=1, keepdims=True)
        normals = _normalize_rows(np.divide(normals, largest, out=np.zeros_like(normals), where=largest > 0))
        missing = ~np.any(normals, axis=1)
        if np.any(missing):
            normals[missing] = area_weighted_normals(vertices, faces)[missing]
    if uvs is None:
        uvs = texture_coordinates.planar_uvs
    if callable(uvs):
        # The arrays before split_unshaded_corners, whose faces index the vertices a primitive
        # gave (without a split, which primitives never need, they are the mesh's own).
        uvs = lazy_uvs(functools.partial(uvs, vertices, faces))
    else:
        uvs = texture_coordinates.check_uvs(uvs, len(faces), f"{field}.uvs")
    return Mesh(*split_unshaded_corners(vertices, faces, normals), uvs)


def split_unshaded_corners(
    vertices: np.ndarray, faces: np.ndarray, normals: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The rule for a vertex with no normal: each face that uses it gets its own copy of the
    vertex, whose normal is that face's normal.

    A vertex's area-weighted normal is zero when the faces around it cancel: the two faces of a
    double-sided sheet (the same triangle twice, in opposite windings) point in opposite
    directions. Every shading mode then reads the face normal at such a corner, so flat,
    Gouraud and Phong shading, the OpenGL and the numpy twins all light the sheet the same way:
    each side as the face it is. Meshes without such vertices are returned unchanged.

    vertices, normals : (n, 3) float64; faces : (m, 3) int32
    Returns ``(vertices (n + k, 3), faces (m, 3), normals (n + k, 3))``, ``k`` the number of
    corners that referred to a vertex with a zero normal (the old vertex stays, unused).
    """
    unshaded = ~np.any(normals, axis=1)
    corners = unshaded[faces] if len(faces) else np.zeros((0, 3), dtype=bool)
    if not np.any(corners):
        return vertices, faces, normals
    face_of_corner = np.nonzero(corners)[0]
    face_normals = _normalize_rows(_face_cross(vertices, faces[face_of_corner]))
    faces = faces.copy()
    new_ids = np.arange(len(vertices), len(vertices) + len(face_of_corner))
    copied = vertices[faces[corners]]
    faces[corners] = new_ids
    return np.concatenate([vertices, copied]), faces, np.concatenate([normals, face_normals])


def read_only(mesh: Mesh) -> Mesh:
    """``mesh`` with its arrays made read-only (in place; returned for chaining).

    Cached meshes are shared by every later render of the same primitive or file; a caller that
    changed ``vertices`` in place would change all of those images. UVs that a function
    computes on first use are made read-only then, by :func:`lazy_uvs`."""
    for array in (mesh.vertices, mesh.faces, mesh.normals, mesh.uv_source):
        if isinstance(array, np.ndarray):
            array.setflags(write=False)
    return mesh


def _number_array(values, field: str) -> np.ndarray:
    """``values`` as a float64 array; booleans and strings are not numbers."""
    try:
        array = np.array(values, dtype=np.float64)
        kind = np.asarray(values).dtype.kind
    except (TypeError, ValueError):
        raise SceneError(f"{field}: not an array of numbers") from None
    if kind not in "iuf":
        raise SceneError(f"{field}: not an array of numbers")
    return array


def _face_cross(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    a, b, c = (vertices[faces[:, i]] for i in range(3))
    return np.cross(b - a, c - a)


def _normalize_rows(v: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(v, axis=1, keepdims=True)
    return np.divide(v, length, out=np.zeros_like(v), where=length > 0)


def area_weighted_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Vertex normals as the sum of adjacent face normals weighted by face area.

    The cross product of two edges is twice the face's area times its unit normal, so summing
    raw cross products weights each face by its area without a separate multiply.
    """
    summed = np.zeros_like(vertices)
    cross = _face_cross(vertices, faces)
    for corner in range(3):
        np.add.at(summed, faces[:, corner], cross)
    return _normalize_rows(summed)


# ---------------------------------------------------------------------------------------------
# Primitives


# The regular icosahedron: its 12 corners are the cyclic permutations of (0, ±1, ±φ).
_PHI = (1.0 + 5.0**0.5) / 2.0
_ICOSAHEDRON_VERTICES = np.array(
    [
        [-1, _PHI, 0], [1, _PHI, 0], [-1, -_PHI, 0], [1, -_PHI, 0],
        [0, -1, _PHI], [0, 1, _PHI], [0, -1, -_PHI], [0, 1, -_PHI],
        [_PHI, 0, -1], [_PHI, 0, 1], [-_PHI, 0, -1], [-_PHI, 0, 1],
    ]
)  # fmt: skip
_ICOSAHEDRON_FACES = np.array(
    [
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
        [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
        [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
        [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ]
)  # fmt: skip


def icosphere(subdivisions: int = 3, radius: float = 1.0) -> Mesh:
    """A subdivided icosahedron: ``20 · 4^subdivisions`` triangles, normals exactly radial.

    Each step cuts every triangle into four at its edge midpoints and pushes the new vertices
    out onto the sphere. An edge shared by two triangles gets one midpoint vertex (found by
    sorting the edges), so the mesh stays closed. Built here rather than with trimesh: at
    subdivision 8 (1.3 M triangles) this is several times faster and needs far less memory.
    """
    subdivisions = as_int(subdivisions, "mesh.subdivisions", 0, 9)
    radius = as_number(radius, "mesh.radius", 0.0, exclusive_minimum=True)
    vertices = _normalize_rows(_ICOSAHEDRON_VERTICES.astype(np.float64))
    faces = _ICOSAHEDRON_FACES.astype(np.int64)
    for _ in range(subdivisions):
        vertices, faces = _split_in_four(vertices, faces)
    vertices, faces = _in_first_use_order(vertices, faces)
    if radius == 1.0:  # the UVs can read the mesh's own vertices: no unit copy is kept for them
        return make_mesh(vertices, faces, vertices, uvs=texture_coordinates.spherical_uvs)

    def unit_sphere_uvs(_, faces):  # those of the unit sphere, bit for bit, at any radius
        return texture_coordinates.spherical_uvs(vertices, faces)

    return make_mesh(vertices * radius, faces, vertices, uvs=unit_sphere_uvs)


def _in_first_use_order(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The same mesh with its vertices renumbered in the order the faces first use them.

    Subdivision appends each step's midpoints after all the older vertices, so the corners of
    one small triangle lie far apart in memory. Every stage after the transforms reads faces'
    corners (binning, rasterizing, shading): renumbered, neighbouring faces (which subdivision
    lists together) find their corners close together, which makes a million-triangle render
    about a tenth faster. The image does not change: only the numbering does.
    """
    used = faces.ravel()
    first_use = np.full(len(vertices), len(used))  # a vertex no face uses goes last
    ids, first = np.unique(used, return_index=True)
    first_use[ids] = first
    old_of_new = np.argsort(first_use, kind="stable")
    new_of_old = np.empty_like(old_of_new)
    new_of_old[old_of_new] = np.arange(len(vertices))
    return vertices[old_of_new], new_of_old[faces]


def _split_in_four(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One subdivision step of a closed mesh on the unit sphere (counter-clockwise kept)."""
    edges = np.sort(faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    keys = edges[:, 0] * len(vertices) + edges[:, 1]
    _, first, midpoint_of = np.unique(keys, return_index=True, return_inverse=True)
    a, b = edges[first, 0], edges[first, 1]
    midpoints = _normalize_rows(vertices[a] + vertices[b])
    m = (midpoint_of.reshape(-1, 3) + len(vertices)).astype(np.int64)
    ab, bc, ca = m[:, 0], m[:, 1], m[:, 2]
    x, y, z = faces[:, 0], faces[:, 1], faces[:, 2]
    new_faces = np.stack([x, ab, ca, ab, y, bc, ca, bc, z, ab, bc, ca], axis=1).reshape(-1, 3)
    return np.concatenate([vertices, midpoints]), new_faces


def uv_sphere(rows: int = 32, columns: int = 64, radius: float = 1.0) -> Mesh:
    """A latitude/longitude sphere with ``rows`` bands and ``columns`` segments."""
    rows = as_int(rows, "mesh.rows", 3, 4096)
    columns = as_int(columns, "mesh.columns", 3, 4096)
    check_mesh_size(rows * columns, 2 * rows * columns)
    radius = as_number(radius, "mesh.radius", 0.0, exclusive_minimum=True)
    import trimesh

    sphere = trimesh.creation.uv_sphere(radius=radius, count=[rows, columns])
    uvs = functools.partial(texture_coordinates.spherical_uvs, up=2)  # trimesh's sphere is z-up
    return make_mesh(sphere.vertices, sphere.faces, sphere.vertices / radius, uvs=uvs)


def cube(size: float = 2.0) -> Mesh:
    """An axis-aligned cube centred on the origin, with separate vertices per face (sharp edges)."""
    size = as_number(size, "mesh.size", 0.0, exclusive_minimum=True)
    import trimesh

    box = trimesh.creation.box(extents=(size, size, size))
    vertices = box.vertices[box.faces].reshape(-1, 3)
    faces = np.arange(len(vertices)).reshape(-1, 3)
    normals = np.repeat(box.face_normals, 3, axis=0)
    return make_mesh(vertices, faces, normals, uvs=functools.partial(texture_coordinates.box_uvs, size=size))


def plane(size: float = 2.0, subdivisions: int = 1) -> Mesh:
    """A square in the z = 0 plane facing +z, cut into ``subdivisions²`` quads (two triangles each);
    ``u`` runs along +x and ``v`` along +y, from 0 to 1 across the square."""
    size = as_number(size, "mesh.size", 0.0, exclusive_minimum=True)
    n = as_int(subdivisions, "mesh.subdivisions", 1, 2048)
    check_mesh_size((n + 1) ** 2, 2 * n * n)
    ticks = np.linspace(-size / 2, size / 2, n + 1)
    x, y = np.meshgrid(ticks, ticks)
    vertices = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    faces = _grid_faces(n, n, wrap_columns=False)

    def uvs(vertices, faces):
        return texture_coordinates.corner_uvs(vertices[:, :2] / size + 0.5, faces)

    return make_mesh(vertices, faces, np.tile([0.0, 0.0, 1.0], (len(vertices), 1)), uvs=uvs)


def _grid_faces(rows: int, columns: int, wrap_columns: bool) -> np.ndarray:
    """Two counter-clockwise triangles per cell of a ``(rows+1) × (columns[+1])`` vertex grid."""
    stride = columns if wrap_columns else columns + 1
    r, c = np.meshgrid(np.arange(rows), np.arange(columns), indexing="ij")
    a = r * stride + c
    b = r * stride + (c + 1) % stride if wrap_columns else a + 1
    d, e = a + stride, b + stride
    quads = np.stack([a, b, e, a, e, d], axis=-1).reshape(-1, 3)
    return quads


def tube(centre_line: np.ndarray, radius: float, sides: int) -> Mesh:
    """A closed-loop tube of ``radius`` around the ``(k, 3)`` points of ``centre_line``.

    Each ring is built in the curve's rotation-minimising frame (parallel transport), so the
    surface does not twist. Transport around a closed loop need not return to the starting frame;
    that leftover angle is spread evenly over the rings, so the last ring meets the first.
    ``u`` runs once along the loop and ``v`` once around the tube (both wrap, see
    :func:`raster_edu.scene.uvs.unwrap`).
    """
    k = len(centre_line)
    tangents = np.roll(centre_line, -1, axis=0) - np.roll(centre_line, 1, axis=0)
    tangents /= np.linalg.norm(tangents, axis=1, keepdims=True)
    seed = np.array([0.0, 0.0, 1.0]) if abs(tangents[0, 2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    normal = np.cross(tangents[0], seed)
    normals = np.empty((k + 1, 3))
    for i in range(k + 1):
        t = tangents[i % k]
        normal = normal - t * (normal @ t)
        normal /= np.linalg.norm(normal)
        normals[i] = normal
    t0 = tangents[0]
    leftover = np.arctan2(np.cross(normals[0], normals[k]) @ t0, normals[0] @ normals[k])
    twist = -leftover * np.arange(k) / k
    binormals = np.cross(tangents, normals[:k])
    frames = np.empty((k, 2, 3))
    frames[:, 0] = np.cos(twist)[:, None] * normals[:k] + np.sin(twist)[:, None] * binormals
    frames[:, 1] = np.cross(tangents, frames[:, 0])
    angles = np.linspace(0.0, 2.0 * np.pi, sides, endpoint=False)
    ring = (
        np.cos(angles)[None, :, None] * frames[:, None, 0]
        + np.sin(angles)[None, :, None] * frames[:, None, 1]
    )
    vertices = (centre_line[:, None, :] + radius * ring).reshape(-1, 3)
    faces = _grid_faces(k, sides, wrap_columns=True) % (k * sides)

    def uvs(_, faces):
        ring_of, side_of = np.divmod(np.arange(k * sides), sides)
        uvs = texture_coordinates.corner_uvs(np.stack([ring_of / k, 1.0 - side_of / sides], axis=1), faces)
        texture_coordinates.unwrap(uvs, axis=0, in_place=True)
        return texture_coordinates.unwrap(uvs, axis=1, in_place=True)

    return make_mesh(vertices, faces, ring.reshape(-1, 3), uvs=uvs)


def torus_knot(p: int = 2, q: int = 3, segments: int = 256, sides: int = 24, radius: float = 0.15) -> Mesh:
    """A (p, q) torus knot tube: the curve winds p times around the axis and q times through the hole."""
    p = as_int(p, "mesh.p", 1, 64)
    q = as_int(q, "mesh.q", 1, 64)
    segments = as_int(segments, "mesh.segments", 8, 100_000)
    sides = as_int(sides, "mesh.sides", 3, 1024)
    radius = as_number(radius, "mesh.radius", 0.0, exclusive_minimum=True)
    check_mesh_size(segments * sides, 2 * segments * sides)
    t = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
    r = 0.6 + 0.3 * np.cos(q * t)
    curve = np.stack([r * np.cos(p * t), r * np.sin(p * t), 0.3 * np.sin(q * t)], axis=1)
    return tube(curve, radius, sides)


def hose(segments: int = 128, sides: int = 24, radius: float = 0.2) -> Mesh:
    """A bent garden hose: a closed tube whose centre line swings up and down as it loops.

    The tightest bend of the centre line has a radius of about 0.3, so any ``radius`` below that
    gives a tube that does not fold through itself.
    """
    segments = as_int(segments, "mesh.segments", 8, 100_000)
    sides = as_int(sides, "mesh.sides", 3, 1024)
    radius = as_number(radius, "mesh.radius", 0.0, exclusive_minimum=True)
    check_mesh_size(segments * sides, 2 * segments * sides)
    t = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
    curve = np.stack([np.cos(t) * (0.8 + 0.08 * np.cos(3 * t)), 0.3 * np.sin(2 * t), np.sin(t) * 0.8], axis=1)
    return tube(curve, radius, sides)


def triangle(vertices, faces=None, normals=None) -> Mesh:
    """An inline mesh: given vertices and faces (default: one triangle over the first three)."""
    if faces is None:
        faces = [[0, 1, 2]]
    return make_mesh(vertices, faces, normals, field="mesh")
