"""Shadow volumes: the space a closed mesh hides from a light, as a closed mesh of its own.

A face is *lit* when its front side faces the light (``N · (light − centroid) > 0``, or
``N · −direction > 0`` for a directional light). On a closed mesh the *silhouette* is the set of
edges between a lit and an unlit face. The shadow volume of one light is bounded by

- the **near cap**: the unlit faces where they are (standing in the volume reversed, their
  front sides facing into the volume);
- the **far cap**: the same faces moved away from the light by :func:`extrusion_length`;
- the **walls**: each silhouette edge swept away from the light, a quad of two triangles.

So the volume is the region between the mesh's dark side and its copy pushed away from the
light: every point there has the mesh between it and the light. It is closed because the unlit
faces' boundary is exactly the silhouette, and it stays right with the light inside the mesh
(every face unlit, no silhouette: everything outside is in shadow). Taking the *unlit* faces as
the near cap (rather than the lit ones, the other textbook choice) puts the cap only where
``N · L ≤ 0``, so a lit surface never has a volume face lying on it.

The volume is extruded a finite distance, twice the diameter of the scene's bounding sphere
(every receiver lies in that sphere, so every shadow ray leaves it before the volume ends),
rather than to infinity with ``w = 0``: a point at infinity has ``w = 0`` under an orthographic
camera, which has no place on screen. The far cap can then lie beyond the camera's far plane;
the stencil pass clamps its depth instead of clipping it (:mod:`raster_edu.raster.stencil`).

Only **closed** parts cast volumes: a connected part of the mesh (faces joined by shared edges,
vertices welded by position) in which every edge is shared by exactly two faces that run it in
opposite directions. An open part — a floor plane, a sheet, the Utah teapot's body with the
lid's hole, its open spout — has no inside, so "between the mesh and the light" is not a closed
region; it receives shadows and casts none. Shadow maps have no such limit.
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.errors import SceneError
from raster_edu.raster.stencil import stencil_counts
from raster_edu.scene import budget
from raster_edu.scene.transforms import transform_points

EXTRUSION_DIAMETERS = 2.0  # the volume reaches this many bounding-sphere diameters past the caster


def weld(vertices: np.ndarray) -> np.ndarray:
    """``(n,) int64``: for each vertex, the first vertex at exactly the same position (copies made
    for normals or texture seams are one corner of the surface)."""
    _, first, inverse = np.unique(vertices + 0.0, axis=0, return_index=True, return_inverse=True)  # −0 is 0
    return first[inverse.ravel()]


def _directed_edges(corners: np.ndarray) -> np.ndarray:
    """``(3m, 2)``: the edges (0→1, 1→2, 2→0) of every face, face by face."""
    return corners[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)


def edge_partners(corners: np.ndarray) -> np.ndarray:
    """``(3m,) int64``: for each directed edge ``u → v`` of the welded faces (in
    :func:`_directed_edges` order), the index of the one edge ``v → u``, or −1 where there is
    none or the edge is not manifold (``u → v`` or ``v → u`` more than once)."""
    edges = _directed_edges(corners).astype(np.int64)
    n = int(corners.max(initial=0)) + 1
    key, reverse = edges[:, 0] * n + edges[:, 1], edges[:, 1] * n + edges[:, 0]
    order = np.argsort(key, kind="stable")
    sorted_key = key[order]
    unique_key, counts = np.unique(sorted_key, return_counts=True)
    once = counts[np.searchsorted(unique_key, key)] == 1
    slot = np.minimum(np.searchsorted(sorted_key, reverse), len(key) - 1)
    found = (sorted_key[slot] == reverse) & once
    found[found] &= once[order[slot[found]]]
    return np.where(found, order[slot], -1)


def closed_faces(vertices_world: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """``(m,) bool``: the faces that belong to a closed part of the mesh (see the module notes).

    Parts are the connected components of faces joined by matched edges, found by min-label
    propagation with pointer jumping; degenerate faces (two corners at one position) are in no
    part."""
    corners = weld(vertices_world)[faces]
    degenerate = (
        (corners[:, 0] == corners[:, 1]) | (corners[:, 1] == corners[:, 2]) | (corners[:, 2] == corners[:, 0])
    )
    # Corners of their own (past the last vertex) for degenerate faces: their edges match nothing.
    corners[degenerate] = len(vertices_world) + 3 * np.arange(degenerate.sum())[:, None] + np.arange(3)
    partner = edge_partners(corners)
    face_of_edge = np.repeat(np.arange(len(faces)), 3)
    matched = np.flatnonzero(partner >= 0)
    here, there = face_of_edge[matched], face_of_edge[partner[matched]]
    label = np.arange(len(faces))
    while True:
        new = label.copy()
        np.minimum.at(new, here, label[there])
        new = new[new]
        if np.array_equal(new, label):
            break
        label = new
    sealed = (partner >= 0).reshape(-1, 3).all(axis=1) & ~degenerate
    open_part = np.zeros(len(faces), dtype=bool)
    open_part[label[~sealed]] = True
    return ~open_part[label] & ~degenerate


def extrusion_length(radius: float) -> float:
    """How far a volume reaches past its caster: :data:`EXTRUSION_DIAMETERS` diameters of the
    scene's bounding sphere of radius ``radius``."""
    return EXTRUSION_DIAMETERS * 2.0 * max(float(radius), 1e-6)


def extruded(vertices_world: np.ndarray, light_position, light_direction, length: float) -> np.ndarray:
    """``(n, 3)``: every vertex pushed ``length`` away from the light along the light's ray
    through it (along ``light_direction`` when ``light_position`` is None: a directional light).
    A vertex on a point light stays where it is."""
    if light_position is None:
        return vertices_world + length * np.asarray(light_direction, dtype=float)
    away = vertices_world - np.asarray(light_position, dtype=float)
    distance = np.linalg.norm(away, axis=1, keepdims=True)
    return vertices_world + length * np.divide(away, distance, out=np.zeros_like(away), where=distance > 0)


def lit_faces(vertices_world: np.ndarray, faces: np.ndarray, light_position, light_direction) -> np.ndarray:
    """``(m,) bool``: faces whose front side faces the light (the geometric normal, exactly as
    :func:`raster_edu.shade.shading.centroid_and_normal` orders the corners)."""
    a, b, c = (vertices_world[faces[:, k]] for k in range(3))
    normal = np.cross(b - a, c - a)
    if light_position is None:
        to_light = -np.asarray(light_direction, dtype=float)[None, :]
    else:
        to_light = np.asarray(light_position, dtype=float) - (a + b + c) / 3.0
    return np.einsum("ij,ij->i", normal, to_light) > 0.0


def silhouette(
    vertices_world: np.ndarray,
    faces: np.ndarray,
    casting: np.ndarray,
    light_position,
    light_direction,
    partner=None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(unlit (m,) bool, u (e,), v (e,))``: the casting faces that face away from the light,
    and the silhouette edges ``u → v`` (vertex indices), each as its unlit face runs it: the edges
    of unlit faces whose neighbour across the edge is lit. ``partner`` is the welded faces'
    :func:`edge_partners` (the same for every light: worked out here if not given)."""
    unlit = casting & ~lit_faces(vertices_world, faces, light_position, light_direction)
    if partner is None:
        partner = edge_partners(weld(vertices_world)[faces])
    face_of_edge = np.repeat(np.arange(len(faces)), 3)
    edges = _directed_edges(faces)
    on_silhouette = unlit[face_of_edge] & (partner >= 0)
    on_silhouette[on_silhouette] &= ~unlit[face_of_edge[partner[on_silhouette]]]
    return unlit, edges[on_silhouette, 0], edges[on_silhouette, 1]


def shadow_volume(
    vertices_world: np.ndarray,
    faces: np.ndarray,
    casting: np.ndarray,
    light_position,
    light_direction,
    length: float,
    partner=None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One light's shadow volume of the faces marked ``casting`` (a closed part's faces).

    Returns ``(vertices, faces, signs)``: ``(2n, 3)`` world points, the mesh's vertices then the
    same vertices extruded (:func:`extruded`); ``(q, 3) int32`` triangles indexing them, the near
    cap, then the far cap, then the walls (two triangles per silhouette edge); ``(q,) int8`` −1
    for the near cap (its faces stand in the volume reversed: they are the scene's own
    triangles, kept in their winding so that they rasterize exactly as the scene did) and +1
    for the rest. ``partner``: see :func:`silhouette`.
    """
    n = len(vertices_world)
    unlit, u, v = silhouette(vertices_world, faces, casting, light_position, light_direction, partner)
    walls = np.concatenate([np.stack([u, v, v + n], axis=1), np.stack([u, v + n, u + n], axis=1)])
    cap = faces[unlit]
    volume_faces = np.concatenate([cap, cap + n, walls]).astype(np.int32)
    signs = np.ones(len(volume_faces), dtype=np.int8)
    signs[: len(cap)] = -1
    points = np.concatenate(
        [vertices_world, extruded(vertices_world, light_position, light_direction, length)]
    )
    return points, volume_faces, signs


def volume_counts(
    vertices_world: np.ndarray,
    vertices_clip: np.ndarray,
    faces: np.ndarray,
    casting: np.ndarray,
    light_position,
    light_direction,
    clip_from_world: np.ndarray,
    depth: np.ndarray,
    length: float,
    counting: str = "zfail",
    partner=None,
) -> np.ndarray:
    """``(H, W) int32``: the stencil count of one light's shadow volume against the depth buffer
    ``depth`` (:func:`raster_edu.raster.stencil.stencil_counts`); 0 where the surface is lit.

    ``vertices_clip`` are the scene's own clip coordinates of ``vertices_world``: the near cap
    reuses them, so that it rasterizes to the scene's depths bit for bit. The extruded vertices
    are projected by ``clip_from_world`` and rounded to float32 like the scene's. ``partner``:
    see :func:`silhouette`.
    """
    points, volume_faces, signs = shadow_volume(
        vertices_world, faces, casting, light_position, light_direction, length, partner
    )
    far = (
        transform_points(clip_from_world, points[len(vertices_world) :]).astype(np.float32).astype(np.float64)
    )
    volume_clip = np.concatenate([vertices_clip, far])
    check_volume_work(volume_clip, volume_faces, depth.shape)
    return stencil_counts(volume_clip, volume_faces, signs, depth, counting)


def check_volume_work(volume_clip: np.ndarray, volume_faces: np.ndarray, shape: tuple) -> None:
    """Refuse a volume whose triangles would make more pixel tests than the rasterizer is given
    (:data:`raster_edu.scene.budget.MAX_PIXEL_TESTS`): walls reach far past the caster, so a
    caster of many silhouette edges near the camera can cover the screen thousands of times."""
    height, width = shape
    if len(volume_faces) * width * height <= budget.MAX_PIXEL_TESTS:
        return
    work = budget.raster_work(volume_clip, volume_faces, width, height)
    if work > budget.MAX_PIXEL_TESTS:
        raise SceneError(
            f"render.shadows: a light's shadow volume of {len(volume_faces):,} triangles covers {work:.2g} "
            f"pixels at {width}x{height}, more than the {budget.MAX_PIXEL_TESTS:.0e} the rasterizer is "
            "given; use 'map', fewer casters or a smaller image"
        )
