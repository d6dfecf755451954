"""Patches: the scene's surfaces cut into small triangles, each with one radiance.

Radiosity assumes every patch is Lambertian and uniformly lit, so a patch must be small next to
the changes of light across it. Each object's triangles are split four ways (at their edge
midpoints) the same number of times, so the edges an object's triangles share are split alike and
the patches of one object meet without cracks; the number of splits is chosen so that the whole
scene has about ``[radiosity] patches`` of them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from raster_edu.scene import meshes, transforms
from raster_edu.scene.schema import Scene


@dataclass(frozen=True)
class Patches:
    """The surfaces as patches, in world space.

    vertices : (v, 3) float64 corners; faces : (n, 3) int32 corners of each patch (CCW from its front)
    normals : (n, 3) unit normals (the side that emits and reflects); centroids : (n, 3); areas : (n,)
    reflectance : (n, 3) ``kd · color`` per RGB channel; emission : (n, 3) emitted radiance
    object_id : (n,) int32 the object each patch belongs to
    source_face : (n,) int32 the scene face it was cut from (an index into ``Scene.build_mesh().faces``)
    """

    vertices: np.ndarray
    faces: np.ndarray
    normals: np.ndarray
    centroids: np.ndarray
    areas: np.ndarray
    reflectance: np.ndarray
    emission: np.ndarray
    object_id: np.ndarray
    source_face: np.ndarray

    def __len__(self) -> int:
        return len(self.faces)


def subdivide(
    vertices: np.ndarray, faces: np.ndarray, levels: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each triangle split into ``4^levels`` by repeated midpoint subdivision; a shared edge's
    midpoint is made once, so neighbours stay connected. Returns ``(vertices, faces, parent)``,
    ``parent[k]`` the input triangle that face k was cut from."""
    parent = np.arange(len(faces))
    for _ in range(levels):
        parent = np.tile(parent, 4)  # the four corner groups below are stacked in input order
        edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
        unique, inverse = np.unique(edges, axis=0, return_inverse=True)
        midpoints = 0.5 * (vertices[unique[:, 0]] + vertices[unique[:, 1]])
        m = len(vertices) + inverse.reshape(3, -1)  # midpoint ids of edges 01, 12, 20 of each face
        a, b, c = faces.T
        faces = np.concatenate(
            [
                np.stack(corners, axis=1)
                for corners in ((a, m[0], m[2]), (m[0], b, m[1]), (m[2], m[1], c), (m[0], m[1], m[2]))
            ]
        )
        vertices = np.concatenate([vertices, midpoints])
    return vertices, faces.astype(np.int32), parent


def _levels(total_area: float, object_area: float, triangles: int, target: int) -> int:
    """Splits for one object so that its patches are about as large as ``total_area / target``."""
    wanted = total_area / target
    mean = object_area / triangles
    return max(0, int(np.ceil(np.log(max(mean / wanted, 1.0)) / np.log(4.0) - 0.5)))


def _triangle_areas(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)


def make_patches(scene: Scene) -> Patches:
    """The scene's surfaces as :class:`Patches` (a one-object scene is one object)."""
    count = len(scene.objects) or 1
    parts = [scene.object_mesh(i) if scene.objects else _placed_mesh(scene) for i in range(count)]
    materials = [obj["material"] for obj in scene.objects] or [scene.material]
    areas = [_triangle_areas(part.vertices, part.faces) for part in parts]
    total = float(sum(a.sum() for a in areas))
    if total <= 0.0:
        raise ValueError("objects: the surfaces have no area to cut into patches")
    target = scene.radiosity["patches"]
    vertices, faces, object_id, reflectance, emission, source = [], [], [], [], [], []
    offset = face_offset = 0
    for index, (part, area, material) in enumerate(zip(parts, areas, materials)):
        keep = area > 0.0  # a degenerate triangle has no area to exchange light through
        levels = _levels(total, float(area.sum()), max(int(keep.sum()), 1), target)
        v, f, parent = subdivide(part.vertices, part.faces[keep], levels)
        source.append(face_offset + np.nonzero(keep)[0][parent])
        face_offset += len(part.faces)
        vertices.append(v)
        faces.append(f + offset)
        offset += len(v)
        object_id.append(np.full(len(f), index, dtype=np.int32))
        rho = material["kd"] * np.asarray(material["color"], dtype=float)
        if np.any(rho >= 1.0):
            raise ValueError(
                f"{_material_field(scene, index)}: kd · color = {rho.round(4).tolist()} must stay below 1 "
                "in every channel (a surface cannot reflect more light than it receives)"
            )
        reflectance.append(np.tile(rho, (len(f), 1)))
        emission.append(np.tile(np.asarray(material["emission"], dtype=float), (len(f), 1)))
    vertices, faces = np.concatenate(vertices), np.concatenate(faces)
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    cross = np.cross(b - a, c - a)
    length = np.linalg.norm(cross, axis=1)
    return Patches(
        vertices=vertices,
        faces=faces,
        normals=cross / length[:, None],
        centroids=(a + b + c) / 3.0,
        areas=0.5 * length,
        reflectance=np.concatenate(reflectance),
        emission=np.concatenate(emission),
        object_id=np.concatenate(object_id),
        source_face=np.concatenate(source).astype(np.int32),
    )


def _placed_mesh(scene: Scene):
    """A one-object scene's mesh, with its model matrix applied."""
    mesh = scene.build_mesh()
    model = scene.model_matrix()
    return meshes.Mesh(transforms.transform_points(model, mesh.vertices)[:, :3], mesh.faces, mesh.normals)


def _material_field(scene: Scene, index: int) -> str:
    return f"objects[{index}].material" if scene.objects else "material"
