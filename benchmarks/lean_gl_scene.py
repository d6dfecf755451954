"""The benchmark scene of the lean OpenGL yardstick, for both renderers.

A unit icosphere (20 480 / 327 680 / 1 310 720 triangles) seen from (0, 0, 3) with a 45° field of
view, one point light at (2, 2, 3), Blinn-Phong with ka 0.1, kd 0.7, ks 0.5, shininess 32, an
ambient light of intensity 1, black background, no attenuation, no gamma, no culling.
The conventions of the three modes (copied from the course's shared yardstick):

- flat: one colour per triangle, lit at the face centroid with the geometric face normal;
- gouraud: lit per vertex with the vertex normal, colour interpolated perspective-correctly;
- phong: world position and normal interpolated perspective-correctly, normal renormalised,
  lit per pixel.

Vertex normals are the analytic sphere normals (the normalised positions), so both renderers
light the same normals.
"""

from __future__ import annotations

import functools
import tempfile
from pathlib import Path

import numpy as np

TRIANGLE_COUNTS = {"20k": 5, "320k": 7, "1.3M": 8}  # label -> icosphere subdivisions
EYE, TARGET, UP = (0.0, 0.0, 3.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)
FOV_Y, NEAR, FAR = 45.0, 0.1, 100.0
LIGHT_POSITION, LIGHT_COLOR = (2.0, 2.0, 3.0), (1.0, 1.0, 1.0)
BASE_COLOR, KA, KD, KS, SHININESS, AMBIENT = (0.8, 0.3, 0.2), 0.1, 0.7, 0.5, 32.0, 1.0
RASTER_EDU_MODE = {"flat": "flat", "gouraud": "gouraud", "phong": "phong"}


@functools.lru_cache(maxsize=4)
def icosphere(subdivisions: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(vertices (n, 3) float32, faces (m, 3) int32, normals (n, 3) float32)`` of a unit icosphere."""
    import trimesh

    mesh = trimesh.creation.icosphere(subdivisions=subdivisions, radius=1.0)
    vertices = np.ascontiguousarray(mesh.vertices, dtype=np.float64)
    normals = vertices / np.linalg.norm(vertices, axis=1, keepdims=True)
    faces = np.ascontiguousarray(mesh.faces, dtype=np.int32)
    return vertices.astype(np.float32), faces, normals.astype(np.float32)


@functools.lru_cache(maxsize=4)
def mesh_file(label: str) -> str:
    """A binary PLY of the icosphere with its normals, in a temporary folder (as the shared
    yardstick hands the mesh to raster_edu: a file, which scenes cache once loaded)."""
    import trimesh

    vertices, faces, normals = icosphere(TRIANGLE_COUNTS[label])
    mesh = trimesh.Trimesh(vertices, faces, vertex_normals=normals, process=False)
    path = Path(tempfile.mkdtemp(prefix="raster-edu-bench-")) / f"icosphere-{label}.ply"
    path.write_bytes(trimesh.exchange.ply.export_ply(mesh, encoding="binary", vertex_normal=True))
    return str(path)


def raster_edu_scene(label: str, mode: str, size: int, mesh: dict | None = None, **camera) -> dict:
    """The scene as a raster_edu scene dict; ``camera`` may move the eye or change fov_y. ``mesh``
    replaces the ``[mesh]`` table (the PLY file of :func:`mesh_file`, written only when used)."""
    return {
        "image": {"width": size, "height": size, "background": [0.0, 0.0, 0.0]},
        "camera": {
            "eye": list(camera.get("eye", EYE)),
            "target": list(TARGET),
            "up": list(UP),
            "projection": "perspective",
            "fov_y": camera.get("fov_y", FOV_Y),
            "near": NEAR,
            "far": FAR,
        },
        "mesh": mesh if mesh is not None else {"file": mesh_file(label)},
        "material": {
            "color": list(BASE_COLOR),
            "specular_color": [1.0, 1.0, 1.0],
            "ka": KA,
            "kd": KD,
            "ks": KS,
            "shininess": SHININESS,
        },
        "lights": [
            {"type": "ambient", "color": [1.0, 1.0, 1.0], "intensity": AMBIENT},
            {"type": "point", "position": list(LIGHT_POSITION), "color": list(LIGHT_COLOR), "intensity": 1.0},
        ],
        "render": {"shading": RASTER_EDU_MODE[mode], "model": "blinn-phong"},
    }
