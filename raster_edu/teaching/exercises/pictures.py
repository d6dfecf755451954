"""What the checker draws: the student's function plugged into the renderer's own data, beside
the library's answer on the same data.

Coverage exercises decide the pixels of a square split along its diagonal (8 of its 64 centres lie
exactly on the shared edge: the ties of the top-left rule) and are compared with the rasterizer's
own face ids. Shading exercises evaluate the function at every pixel of a sphere, with the
normals the renderer interpolated there (``output="normals"``) under a directional light; the
rest draw a small image of their quantity. Every picture returns ``(student, reference, exact)``:
two arrays of one shape, and whether they must agree pixel for pixel (coverage) or to a tolerance.
"""

from __future__ import annotations

import numpy as np

from raster_edu.raster.edges import SUBPIXEL, edge_bias, edge_value, window_coordinates
from raster_edu.render import render, transform_mesh
from raster_edu.scene.schema import load_scene

COVERAGE = ("edge-function", "top-left")  # graded on their pictures too: 0 differing pixels
SPLIT_SQUARE = {
    "image": {"width": 8, "height": 8},
    "camera": {"projection": "orthographic"},
    "mesh": {"primitive": "plane"},
}
SPHERE = {
    "image": {"width": 96, "height": 96},
    "camera": {"projection": "orthographic", "height": 2.2},
    "mesh": {"primitive": "icosphere", "subdivisions": 4},
    "render": {"shading": "phong"},
}
LIGHT = np.array([0.5, 0.6, 0.62]) / np.linalg.norm([0.5, 0.6, 0.62])
VIEWER = np.array([0.0, 0.0, 1.0])  # the orthographic camera looks down −z
HALF = (LIGHT + VIEWER) / np.linalg.norm(LIGHT + VIEWER)  # plain numpy: no kernel compiles at import


def coverage(edge, is_top_left) -> np.ndarray:
    """``(H, W)`` face id of every pixel of :data:`SPLIT_SQUARE`, decided with ``edge`` and
    ``is_top_left`` (−1 where no face covers the centre)."""
    scene = load_scene(SPLIT_SQUARE)
    width, height = scene.size
    geometry = transform_mesh(scene)
    x, y, _, _ = window_coordinates(geometry.vertices_clip, width, height)
    x, y = x / SUBPIXEL, y / SUBPIXEL  # multiples of 1/256: every product below is exact
    ids = np.full((height, width), -1)
    for row in range(height):
        for col in range(width):
            px, py = col + 0.5, height - row - 0.5  # window y runs up from the bottom row
            for face_id, face in enumerate(geometry.faces):
                corners = [
                    (x[face[k]], y[face[k]], x[face[(k + 1) % 3]], y[face[(k + 1) % 3]]) for k in range(3)
                ]
                values = [edge(*c, px, py) for c in corners]
                if all(v > 0 or (v == 0 and is_top_left(*c)) for v, c in zip(values, corners)):
                    ids[row, col] = face_id
    return ids


def _sphere_normals() -> tuple[np.ndarray, np.ndarray]:
    """The renderer's interpolated unit normals ``(H, W, 3)`` of :data:`SPHERE` and its coverage."""
    frame = render(SPHERE, output="normals")
    normals = 2.0 * frame.color.astype(float) - 1.0
    length = np.linalg.norm(normals, axis=-1, keepdims=True)
    return normals / np.where(length > 0, length, 1.0), frame.face_id >= 0


def picture(name: str, student, reference) -> tuple[np.ndarray, np.ndarray, bool]:
    """``(student's image, reference image, exact)`` for exercise ``name``: ``student`` and
    ``reference`` are the student's function and the library's."""
    if name == "edge-function":
        return coverage(student, lambda *e: edge_bias(*e) == 0), render(SPLIT_SQUARE).face_id, True
    if name == "top-left":
        return coverage(edge_value, student), render(SPLIT_SQUARE).face_id, True
    draw = DRAWINGS.get(name)
    if draw is None:
        raise ValueError(f"exercise check --figure: exercise {name!r} has no picture")
    return draw(student), draw(reference), False


def _sphere(value):
    """A drawing: ``value(fn, n)`` at every covered pixel of :data:`SPHERE`."""

    def draw(fn) -> np.ndarray:
        normals, covered = _sphere_normals()
        image = np.zeros(covered.shape)
        for row, col in zip(*np.nonzero(covered)):
            image[row, col] = value(fn, normals[row, col])
        return image

    return draw


def _phong_from_reflect(fn, n) -> float:
    if n @ LIGHT <= 0:
        return 0.0
    return max(float(np.dot(np.asarray(fn(LIGHT, n), dtype=float), VIEWER)), 0.0) ** 16


def _triangle_weights(fn) -> np.ndarray:
    """An RGB triangle: each pixel inside coloured by its three weights."""
    size = 48
    corners = (4.0, 4.0, 44.0, 10.0, 16.0, 44.0)
    image = np.zeros((size, size, 3))
    for row in range(size):
        for col in range(size):
            weights = np.asarray(fn(*corners, col + 0.5, size - row - 0.5), dtype=float)
            if np.all(weights >= 0):
                image[row, col] = weights
    return image


# A floor seen at a slant: its far corners have 8× the w of the near ones; (x, y, w, u, v).
FLOOR = np.array([[0, 0, 1, 0, 0], [48, 0, 1, 1, 0], [34, 40, 8, 1, 1], [14, 40, 8, 0, 1]], dtype=float)


def _checker_floor(fn) -> np.ndarray:
    """The floor textured with a checkerboard in (u, v) interpolated by ``fn``."""
    size = 48
    image = np.zeros((size, size))
    for row in range(size):
        for col in range(size):
            px, py = col + 0.5, size - row - 0.5
            for a, b, c in (FLOOR[[0, 1, 2]], FLOOR[[0, 2, 3]]):
                area = edge_value(a[0], a[1], b[0], b[1], c[0], c[1])
                weights = (
                    edge_value(b[0], b[1], c[0], c[1], px, py) / area,
                    edge_value(c[0], c[1], a[0], a[1], px, py) / area,
                    edge_value(a[0], a[1], b[0], b[1], px, py) / area,
                )
                if min(weights) >= 0:
                    u = float(fn(*weights, a[2], b[2], c[2], a[3], b[3], c[3]))
                    v = float(fn(*weights, a[2], b[2], c[2], a[4], b[4], c[4]))
                    image[row, col] = 0.1 + 0.8 * ((int(np.floor(u * 6)) + int(np.floor(v * 6))) % 2)
    return image


def _depth_curve(fn) -> np.ndarray:
    """Window depth against distance (near 0.1, far 100), on a log scale of distance."""
    return np.array([float(fn(d, 0.1, 100.0)) for d in np.geomspace(0.1, 100.0, 200)])


def _near_crossings(fn) -> np.ndarray:
    """The x of the near-plane crossing of 200 edges from one kept corner to outside corners
    swept round a circle (their w varies too, so a t computed from z alone misses)."""
    inside = [0.2, 0.1, 0.5, 1.0]
    angles = np.linspace(0.0, 2 * np.pi, 200)
    return np.array(
        [
            float(fn(inside, [np.cos(a), np.sin(a), -2.0 - 0.5 * np.sin(a), 0.6 + 0.3 * np.cos(a)])[0])
            for a in angles
        ]
    )


# What the axes of the curve pictures mean (x, y).
CURVE_AXES = {
    "near-clip": (
        "edge, its outside corner swept round a circle",
        "x of the near-plane crossing (clip space)",
    ),
    "window-depth": ("distance from the eye, 0.1 to 100 on a log scale", "window depth"),
}

DRAWINGS = {
    "blinn-phong": _sphere(lambda fn, n: float(fn(n, LIGHT, VIEWER, 32.0))),
    "reflect": _sphere(_phong_from_reflect),
    # Fresnel at the viewing angle (f0 = 0.04, glass or plastic): the rim of every surface brightens.
    "schlick": _sphere(lambda fn, n: float(fn(float(n @ VIEWER), 0.04))),
    # The distribution at each pixel's N·H, roughness 0.3: the shape of a GGX highlight.
    "ggx": _sphere(lambda fn, n: float(fn(float(n @ HALF), 0.3))),
    "barycentric": _triangle_weights,
    "perspective-correct": _checker_floor,
    "window-depth": _depth_curve,
    "near-clip": _near_crossings,
}
