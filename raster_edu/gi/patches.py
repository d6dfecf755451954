"""Patches: the scene's surfaces cut into small triangles, each with one radiance.

Radiosity assumes every patch is Lambertian and uniformly lit, so a patch must be small next to
the changes of light across it. Each object's triangles are cut by a grid of the same number of
steps, so the edges an object's triangles share are cut alike and the patches of one object meet
without cracks; the steps are chosen so that the whole scene has about ``[radiosity] patches``.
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


def subdivide(vertices: np.ndarray, faces: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each triangle cut into ``n²`` by a grid of ``n`` steps along its edges.

    The corners ``(a, b, c)`` become the points ``a + (i/n)(b − a) + (j/n)(c − a)``, i + j ≤ n.
    A point on an edge is made once for both triangles that share the edge (it is keyed by the
    edge's two corner indices and its step from the lower one), so neighbours cut with the same
    ``n`` stay connected, without cracks. Returns ``(vertices, faces, parent)``, ``parent[k]`` the
    input triangle that face k was cut from.
    """
    if n == 1:
        return vertices, faces.astype(np.int32), np.arange(len(faces))
    points = list(vertices)
    edge_points: dict = {}

    def on_edge(p: int, q: int, k: int) -> int:
        """Index of the point k steps from p towards q (0 < k < n)."""
        key = (p, q, k) if p < q else (q, p, n - k)
        if key not in edge_points:
            lo, hi, step = key
            edge_points[key] = len(points)
            points.append(vertices[lo] + (step / n) * (vertices[hi] - vertices[lo]))
        return edge_points[key]

    out_faces, parent = [], []
    for index, (a, b, c) in enumerate(faces):
        grid = {(0, 0): a, (n, 0): b, (0, n): c}
        for i in range(n + 1):
            for j in range(n + 1 - i):
                if (i, j) in grid:
                    continue
                if j == 0:
                    grid[i, j] = on_edge(a, b, i)
                elif i == 0:
                    grid[i, j] = on_edge(a, c, j)
                elif i + j == n:
                    grid[i, j] = on_edge(b, c, j)
                else:
                    grid[i, j] = len(points)
                    points.append(
                        vertices[a]
                        + (i / n) * (vertices[b] - vertices[a])
                        + (j / n) * (vertices[c] - vertices[a])
                    )
        for i in range(n):
            for j in range(n - i):
                out_faces.append((grid[i, j], grid[i + 1, j], grid[i, j + 1]))
                if i + j < n - 1:
                    out_faces.append((grid[i + 1, j], grid[i + 1, j + 1], grid[i, j + 1]))
        parent.extend([index] * (n * n))
    return np.array(points), np.array(out_faces, dtype=np.int32), np.array(parent)


def _steps(total_area: float, object_area: float, triangles: int, target: int) -> int:
    """Grid steps for one object so that its patches are about as large as ``total_area / target``."""
    wanted = total_area / target
    mean = object_area / triangles
    return max(1, int(round(np.sqrt(mean / wanted))))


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
        steps = _steps(total, float(area.sum()), max(int(keep.sum()), 1), target)
        v, f, parent = subdivide(part.vertices, part.faces[keep], steps)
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
