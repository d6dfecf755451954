"""Analytic shapes: ``[mesh] shape = "sphere"`` or ``"plane"``.

The ray tracer (:mod:`raster_edu.raytrace`) intersects them exactly; the rasterizer, which only
draws triangles, draws them tessellated (:func:`tessellate`).

- ``sphere``: centred on the object's origin, ``radius`` (default 1).
- ``plane``: through the object's origin with unit ``normal`` (default +y); a square of side
  ``size`` around the origin, or infinite without ``size`` (the rasterizer then draws a square
  of side :data:`INFINITE_PLANE_SIZE`).

The object's placement (``translate``, ``rotate_deg``, ``scale``) applies as to any mesh; a
shape takes one scale factor (three different ones would make a sphere an ellipsoid).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from raster_edu.core.errors import SceneError
from raster_edu.scene import meshes
from raster_edu.scene.choices import SHAPES
from raster_edu.scene.validation import as_choice, as_direction, as_number

SHAPE_KEYS = {"sphere": ("radius",), "plane": ("normal", "size")}
SPHERE_SUBDIVISIONS = 5  # the rasterizer's sphere: 20 480 triangles
INFINITE_PLANE_SIZE = 1000.0


def validate_shape(table: Mapping) -> dict:
    """The shape's own keys, checked: ``{"shape", "radius"}`` or ``{"shape", "normal"[, "size"]}``."""
    shape = as_choice(table["shape"], SHAPES, "mesh.shape")
    checked: dict = {"shape": shape}
    scale = table.get("scale", 1.0)
    if isinstance(scale, (list, tuple)) and len({abs(float(x)) for x in scale}) > 1:
        raise SceneError(f"mesh.scale: {scale!r} would stretch the {shape}; a shape takes one factor")
    if shape == "sphere":
        checked["radius"] = as_number(table.get("radius", 1.0), "mesh.radius", 0.0, exclusive_minimum=True)
    else:
        checked["normal"] = as_direction(table.get("normal", [0.0, 1.0, 0.0]), "mesh.normal").tolist()
        if "size" in table:
            checked["size"] = as_number(table["size"], "mesh.size", 0.0, exclusive_minimum=True)
    return checked


def plane_axes(normal) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(normal, u, v)``: the unit normal and two unit axes in the plane, ``u × v = normal``
    (``u`` is the world axis least aligned with the normal, made perpendicular to it)."""
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    helper = np.eye(3)[int(np.argmin(np.abs(n)))]
    u = helper - np.dot(helper, n) * n
    u /= np.linalg.norm(u)
    return n, u, np.cross(n, u)


def tessellate(spec: Mapping) -> meshes.Mesh:
    """The triangles the rasterizer draws for a validated shape (object space)."""
    if spec["shape"] == "sphere":
        return meshes.icosphere(SPHERE_SUBDIVISIONS, spec["radius"])
    square = meshes.plane(spec.get("size", INFINITE_PLANE_SIZE))  # in z = 0, facing +z
    n, u, v = plane_axes(spec["normal"])
    to_plane = np.stack([u, v, n], axis=1)  # x → u, y → v, z → n
    return meshes.make_mesh(
        square.vertices @ to_plane.T,
        square.faces,
        square.normals @ to_plane.T,
        uvs=lambda _vertices, _faces: square.uvs,  # turning the square moves no texture coordinate
    )
