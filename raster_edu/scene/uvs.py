"""Texture coordinates per face corner, and the tangent frames a normal map needs.

UVs are stored per *corner*, ``(m, 3, 2) float64`` (face ``f``'s corner ``k`` at ``uvs[f, k]``),
as an OBJ file stores them: a vertex on a texture seam (the sphere's date line, a cube's edges)
has a different UV in each face around it, with no vertex split. ``(0, 0)`` is the bottom-left of
the image and ``v`` points up the image (OpenGL's and OBJ's convention).

Every mesh has UVs (:func:`raster_edu.scene.meshes.make_mesh`): a mesh file's own (trimesh keeps
them as ``visual.uv``), each primitive's natural parametrisation (the teapot's Bézier patch
parameters, latitude and longitude on a sphere, the plane's x and y, a tube's length and angle),
or, for a mesh with none, a planar projection onto its two widest axes (:func:`planar_uvs`).
All but a file's are computed when ``mesh.uvs`` is first read, by a textured material.
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.errors import SceneError


def corner_uvs(vertex_uv: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """``(m, 3, 2)`` corner UVs from one ``(n, 2)`` UV per vertex."""
    return np.asarray(vertex_uv, dtype=np.float64)[faces]


def unwrap(uvs: np.ndarray, axis: int, in_place: bool = False) -> np.ndarray:
    """Corner UVs of a periodic coordinate (period 1) made continuous within each face (in a
    copy, or in ``uvs`` itself if ``in_place``: a million faces' UVs are 60 MB).

    A face that crosses the seam has corners near 1 and near 0 (0.97, 0.98, 0.01); without this
    it would show the whole texture squeezed backwards in one face. The corners more than half
    a period below the face's largest get + 1 (0.97, 0.98, 1.01), and repeat wrapping finds the
    right texels."""
    if not in_place:
        uvs = uvs.copy()
    coordinate = uvs[..., axis]
    coordinate += coordinate < coordinate.max(axis=1, keepdims=True) - 0.5
    return uvs


def spherical_uvs(vertices: np.ndarray, faces: np.ndarray, up: int = 1) -> np.ndarray:
    """Longitude and latitude about the y axis (``up = 1``): ``u = ½ + atan2(x, z)/2π`` (0.5 at
    +z, growing towards +x), ``v = ½ + asin(y/r)/π`` (0 at the south pole, 1 at the north); about
    the z axis (``up = 2``, trimesh's spheres), ``u = ½ + atan2(y, x)/2π``, ``v`` from ``z``.

    A pole has every longitude; each face takes for its pole corner the mean ``u`` of its other
    two corners, so the triangles around a pole each show their own slice of the texture."""
    across, towards = (0, 2) if up == 1 else (1, 0)
    r = np.linalg.norm(vertices, axis=1)
    r = np.where(r > 0, r, 1.0)
    u = 0.5 + np.arctan2(vertices[:, across], vertices[:, towards]) / (2 * np.pi)
    v = 0.5 + np.arcsin(np.clip(vertices[:, up] / r, -1.0, 1.0)) / np.pi
    uvs = unwrap(corner_uvs(np.stack([u, v], axis=1), faces), axis=0, in_place=True)
    at_pole = (np.hypot(vertices[:, across], vertices[:, towards]) < 1e-9 * r)[faces]
    touching = np.flatnonzero(at_pole.any(axis=1))  # the few faces around the poles
    at_pole, u_corners = at_pole[touching], uvs[touching, :, 0]
    others = np.where(at_pole, 0.0, u_corners).sum(axis=1) / np.maximum((~at_pole).sum(axis=1), 1)
    uvs[touching, :, 0] = np.where(at_pole, others[:, None], u_corners)
    return uvs


def planar_uvs(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """UVs for a mesh that has none: the vertices projected onto the two axes along which the
    mesh's bounding box is widest, scaled so the wider one spans [0, 1] (no stretching)."""
    low, high = vertices.min(axis=0), vertices.max(axis=0)
    extent = high - low
    first, second = sorted(np.argsort(extent)[-2:])
    side = max(extent.max(), 1e-300)
    vertex_uv = (vertices[:, [first, second]] - low[[first, second]]) / side
    return corner_uvs(vertex_uv, faces)


def box_uvs(vertices: np.ndarray, faces: np.ndarray, size: float) -> np.ndarray:
    """Each face of an axis-aligned cube of side ``size`` shows the whole texture upright: seen
    from outside, ``u`` runs to the right and ``v`` up (up is +y on the four sides, −z on the top
    and +z on the bottom), so no face is mirrored."""
    normals = np.cross(
        vertices[faces[:, 1]] - vertices[faces[:, 0]], vertices[faces[:, 2]] - vertices[faces[:, 0]]
    )
    axis = np.argmax(np.abs(normals), axis=1)
    sign = np.sign(normals[np.arange(len(faces)), axis])
    up = np.where((axis == 1)[:, None], [0.0, 0.0, -1.0] * sign[:, None], [0.0, 1.0, 0.0])
    outward = np.eye(3)[axis] * sign[:, None]
    right = np.cross(up, outward)
    corners = vertices[faces]  # (m, 3, 3)
    u = np.einsum("fkc,fc->fk", corners, right) / size + 0.5
    v = np.einsum("fkc,fc->fk", corners, up) / size + 0.5
    return np.stack([u, v], axis=-1)


def check_uvs(uvs, face_count: int, field: str) -> np.ndarray:
    """``(m, 3, 2) float64`` corner UVs, finite, one set per face, or a SceneError naming ``field``."""
    try:
        uvs = np.array(uvs, dtype=np.float64)
    except (TypeError, ValueError):
        raise SceneError(f"{field}: not an array of numbers") from None
    if uvs.shape != (face_count, 3, 2):
        raise SceneError(
            f"{field}: shape {uvs.shape} must be ({face_count}, 3, 2), one (u, v) per face corner"
        )
    if not np.all(np.isfinite(uvs)):
        raise SceneError(f"{field}: contains NaN or infinite values")
    return uvs


def tangent_frames(
    vertices: np.ndarray, faces: np.ndarray, normals: np.ndarray, uvs: np.ndarray
) -> np.ndarray:
    """``(m, 3, 4)``: at every face corner a unit tangent ``T`` (along +u, perpendicular to the
    vertex normal) and the handedness ``w = ±1``, so that the bitangent is ``B = w · N × T``.

    MikkTSpace-style, in three steps:

    1. per face, the directions in which ``u`` and ``v`` grow: with edges ``e1 = p1 − p0``,
       ``e2 = p2 − p0`` and their UV steps ``(Δu1, Δv1)``, ``(Δu2, Δv2)``, solving
       ``e1 = Δu1·T + Δv1·B`` and ``e2 = Δu2·T + Δv2·B`` gives
       ``T = (Δv2·e1 − Δv1·e2)/r``, ``B = (Δu1·e2 − Δu2·e1)/r``, ``r = Δu1·Δv2 − Δu2·Δv1``
       (a face with ``r = 0``, no UV area, adds nothing);
    2. per vertex, the faces' unit ``T`` and ``B`` summed, each weighted by the angle of the face
       at that corner. Corners are one vertex only where they share the vertex, its UV and the
       sign of ``r``: across a UV seam or a mirrored half (the teapot's patches are mirrored
       copies) the frames are not averaged;
    3. Gram-Schmidt: ``T`` made perpendicular to the vertex normal and unit, and
       ``w = sign((N × T) · B)``. Where no face gave a tangent, any unit vector perpendicular
       to ``N`` stands in.

    Unlike MikkTSpace itself, no vertex is split: the frames are stored per corner.
    """
    corners = vertices[faces]  # (m, 3, 3)
    e1, e2 = corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
    du1, dv1 = (uvs[:, 1] - uvs[:, 0]).T
    du2, dv2 = (uvs[:, 2] - uvs[:, 0]).T
    r = du1 * dv2 - du2 * dv1
    inverse = np.divide(1.0, r, out=np.zeros_like(r), where=r != 0)
    face_t = _unit((dv2[:, None] * e1 - dv1[:, None] * e2) * inverse[:, None])
    face_b = _unit((du1[:, None] * e2 - du2[:, None] * e1) * inverse[:, None])
    angles = _corner_angles(corners)  # (m, 3)

    keys = np.concatenate(
        [faces.reshape(-1, 1).astype(np.float64), uvs.reshape(-1, 2), np.repeat(np.sign(r), 3)[:, None]],
        axis=1,
    )
    _, group = np.unique(keys, axis=0, return_inverse=True)
    group = group.ravel()
    summed_t = np.zeros((group.max() + 1, 3))
    summed_b = np.zeros_like(summed_t)
    np.add.at(summed_t, group, (angles[..., None] * face_t[:, None, :]).reshape(-1, 3))
    np.add.at(summed_b, group, (angles[..., None] * face_b[:, None, :]).reshape(-1, 3))

    n = normals[faces].reshape(-1, 3)
    t = summed_t[group]
    t = _unit(t - n * np.einsum("ij,ij->i", t, n)[:, None])
    missing = ~np.any(t, axis=1)
    if np.any(missing):
        t[missing] = _any_perpendicular(n[missing])
    handedness = np.where(np.einsum("ij,ij->i", np.cross(n, t), summed_b[group]) < 0, -1.0, 1.0)
    return np.concatenate([t, handedness[:, None]], axis=1).reshape(len(faces), 3, 4)


def _unit(v: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.divide(v, length, out=np.zeros_like(v), where=length > 0)


def _corner_angles(corners: np.ndarray) -> np.ndarray:
    """``(m, 3)`` the angle of each triangle at each of its corners."""
    angles = np.empty(corners.shape[:2])
    for k in range(3):
        a = _unit(corners[:, (k + 1) % 3] - corners[:, k])
        b = _unit(corners[:, (k + 2) % 3] - corners[:, k])
        angles[:, k] = np.arccos(np.clip(np.einsum("ij,ij->i", a, b), -1.0, 1.0))
    return angles


def _any_perpendicular(n: np.ndarray) -> np.ndarray:
    """A unit vector perpendicular to each row of ``n`` (from the axis least aligned with it)."""
    helper = np.eye(3)[np.argmin(np.abs(n), axis=1)]
    return _unit(helper - n * np.einsum("ij,ij->i", helper, n)[:, None])
