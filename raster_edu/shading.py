"""Shading modes: *where* the lighting equation is evaluated.

- ``lambert`` (alias ``flat``): once per face, at its centroid, with the face's own normal;
  every pixel of the face gets that one colour.
- ``gouraud``: at each vertex with the vertex normal; pixels interpolate the vertex *colours*.
- ``phong``: at each pixel, with the position and normal interpolated from the vertices and
  the normal renormalised (interpolating unit vectors shortens them).

All three call the same :func:`raster_edu.lighting.shade`; they differ only in its inputs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from raster_edu.lighting import shade
from raster_edu.rasterize import Fragments
from raster_edu.reflection import dot, normalize

SHADING_MODES = {"lambert": "lambert", "flat": "lambert", "gouraud": "gouraud", "phong": "phong"}


@dataclass(frozen=True)
class Lighting:
    """Everything the lighting equation needs besides the surface point.

    eye : (3,) camera position; view_dir : (3,) unit viewing direction
    orthographic : True makes the viewer infinitely far (V = −view_dir everywhere)
    material : packed material vector (:func:`raster_edu.lighting.pack_material`)
    model : reflection model id; ambient : (3,) I_a; lights : (k, L_WIDTH) packed lights
    shadows : the shadow maps' kernel tuple (:meth:`raster_edu.shadows.ShadowMaps.kernel_args`)
    output : what the kernels compute, an ``OUT_*`` id of :mod:`raster_edu.lighting`
    """

    eye: np.ndarray
    view_dir: np.ndarray
    orthographic: bool
    material: np.ndarray
    model: int
    ambient: np.ndarray
    lights: np.ndarray
    shadows: tuple
    output: int

    def kernel_args(self):
        return (
            self.eye,
            self.view_dir,
            self.orthographic,
            self.material,
            self.model,
            self.ambient,
            self.lights,
            self.shadows,
            self.output,
        )


@njit(cache=True)
def view_vector(p, eye, view_dir, orthographic):
    """Unit vector from surface point ``p`` towards the viewer."""
    if orthographic:
        return -view_dir
    return normalize(eye - p)


@njit(cache=True)
def centroid_and_normal(vertices, faces, f):
    """Centroid of face ``f`` and its unit geometric normal ``(b − a) × (c − a)``."""
    a, b, c = vertices[faces[f, 0]], vertices[faces[f, 1]], vertices[faces[f, 2]]
    return (a + b + c) / 3.0, normalize(np.cross(b - a, c - a))


@njit(cache=True)
def interpolated_point(vertices, normals, faces, f, bary):
    """Position and renormalised normal at barycentric ``bary`` of face ``f`` (the Phong inputs).

    Where the interpolated normal vanishes (opposite vertex normals), the face normal stands in.
    """
    a, b, c = faces[f, 0], faces[f, 1], faces[f, 2]
    p = bary[0] * vertices[a] + bary[1] * vertices[b] + bary[2] * vertices[c]
    n = normalize(bary[0] * normals[a] + bary[1] * normals[b] + bary[2] * normals[c])
    if dot(n, n) == 0.0:
        n = centroid_and_normal(vertices, faces, f)[1]
    return p, n


@njit(cache=True, parallel=True)
def shade_faces(
    face_needed,
    vertices,
    faces,
    eye,
    view_dir,
    orthographic,
    material,
    model,
    ambient,
    lights,
    shadows,
    output,
    out,
):
    """Flat shading: one colour per needed face, at the centroid with the face normal."""
    for f in prange(faces.shape[0]):
        if face_needed[f]:
            p, n = centroid_and_normal(vertices, faces, f)
            v = view_vector(p, eye, view_dir, orthographic)
            out[f] = shade(p, n, v, material, model, ambient, lights, shadows, output)


@njit(cache=True, parallel=True)
def shade_vertices(
    vertex_needed,
    vertices,
    normals,
    eye,
    view_dir,
    orthographic,
    material,
    model,
    ambient,
    lights,
    shadows,
    output,
    out,
):
    """Gouraud's first half: one colour per needed vertex, with the vertex normal."""
    for i in prange(vertices.shape[0]):
        if vertex_needed[i]:
            p = vertices[i]
            v = view_vector(p, eye, view_dir, orthographic)
            out[i] = shade(p, normals[i], v, material, model, ambient, lights, shadows, output)


@njit(cache=True, parallel=True)
def interpolate_vertex_colors(face_id, bary, faces, vertex_color, out):
    """Gouraud's second half: each pixel blends its face's three vertex colours."""
    for row in prange(face_id.shape[0]):
        for col in range(face_id.shape[1]):
            f = face_id[row, col]
            if f >= 0:
                w = bary[row, col]
                out[row, col] = (
                    w[0] * vertex_color[faces[f, 0]]
                    + w[1] * vertex_color[faces[f, 1]]
                    + w[2] * vertex_color[faces[f, 2]]
                )


@njit(cache=True, parallel=True)
def shade_pixels(
    face_id,
    bary,
    vertices,
    normals,
    faces,
    eye,
    view_dir,
    orthographic,
    material,
    model,
    ambient,
    lights,
    shadows,
    output,
    out,
):
    """Phong shading: the lighting equation at every covered pixel."""
    for row in prange(face_id.shape[0]):
        for col in range(face_id.shape[1]):
            f = face_id[row, col]
            if f >= 0:
                p, n = interpolated_point(vertices, normals, faces, f, bary[row, col])
                v = view_vector(p, eye, view_dir, orthographic)
                out[row, col] = shade(p, n, v, material, model, ambient, lights, shadows, output)


def shade_fragments(
    mode: str,
    fragments: Fragments,
    vertices_world: np.ndarray,
    normals_world: np.ndarray,
    faces: np.ndarray,
    lighting: Lighting,
) -> np.ndarray:
    """Colour every covered pixel in shading ``mode``; returns ``(H, W, 3) float64`` (0 elsewhere).

    Only faces and vertices that some pixel shows are lit (deferred shading): a million-triangle
    mesh costs no more to light than the pixels it covers.
    """
    face_id, bary = fragments.face_id, fragments.bary
    color = np.zeros(face_id.shape + (3,))
    visible_faces = np.zeros(len(faces), dtype=np.bool_)
    visible_faces[face_id[face_id >= 0]] = True
    if mode == "lambert":
        face_color = np.zeros((len(faces), 3))
        shade_faces(visible_faces, vertices_world, faces, *lighting.kernel_args(), face_color)
        covered = face_id >= 0
        color[covered] = face_color[face_id[covered]]
    elif mode == "gouraud":
        visible_vertices = np.zeros(len(vertices_world), dtype=np.bool_)
        visible_vertices[faces[visible_faces].ravel()] = True
        vertex_color = np.zeros((len(vertices_world), 3))
        shade_vertices(visible_vertices, vertices_world, normals_world, *lighting.kernel_args(), vertex_color)
        interpolate_vertex_colors(face_id, bary, faces, vertex_color, color)
    elif mode == "phong":
        shade_pixels(face_id, bary, vertices_world, normals_world, faces, *lighting.kernel_args(), color)
    else:
        raise ValueError(f"render.shading: {mode!r} is not one of {', '.join(SHADING_MODES)}")
    return color
