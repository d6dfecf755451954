"""Shading modes: *where* the lighting equation is evaluated.

- ``lambert`` (alias ``flat``): once per face, at its centroid, with the face's own normal;
  every pixel of the face gets that one colour.
- ``gouraud``: at each vertex with the vertex normal; pixels interpolate the vertex *colours*.
- ``phong``: at each pixel, with the position and normal interpolated from the vertices and
  the normal renormalised (interpolating unit vectors shortens them).

All three evaluate the same lighting (:func:`raster_edu.shade.lighting.shade_with_scratch`) in one
kernel, :func:`shade_rows`; they differ only in its inputs: face centroids, vertices, or the
point interpolated at each pixel.

Each point is lit with its own object's material and reflection model: ``face_material`` gives
every face its row of the :class:`raster_edu.shade.lighting.Materials` table (its object's
index), so one image can show several materials and models side by side. A vertex takes the
material of the faces it belongs to (the objects of a scene share no vertex).

Texture maps (:mod:`raster_edu.shade.textures`) are looked up per pixel in every mode, at the
pixel's perspective-correct UV (affine under ``render.interpolation = "affine"``). Phong
multiplies ``C`` by the colour map and ``S`` by the specular map before lighting the pixel, and
lights it with the normal-mapped normal. Flat and Gouraud light their centroids or vertices
with the untextured material and multiply the resulting colour by the colour map at each pixel
(fixed-function OpenGL's ``GL_MODULATE``: the specular highlight is tinted too, as there without
``GL_SEPARATE_SPECULAR_COLOR``); they have no per-pixel normal to bend, so normal and specular
maps change only Phong shading.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from raster_edu.core.vec import cross, dot, normalize, subtract
from raster_edu.core.workers import helper, kernel, run_chunks
from raster_edu.raster.rasterize import Visibility, pixel_position, source_weights
from raster_edu.scene.choices import SHADING_MODES
from raster_edu.shade.lighting import OUT_NORMALS, Materials, shade_with_scratch
from raster_edu.shade.shadows import ShadowLookup
from raster_edu.shade.textures import SurfaceTextures, is_textured, modulated, textured_material, untextured

ROW_CHUNK = 32  # image rows per unit of parallel work (each call of a kernel costs ~20 µs)
ITEM_CHUNK = 8192  # faces or vertices per unit of parallel work
SCRATCH_ROW = 16  # doubles per row of a chunk's scratch (see _scratch)


class Lighting(NamedTuple):
    """Everything the lighting equation needs besides the surface point.

    eye : (3,) camera position; view_dir : (3,) unit viewing direction
    orthographic : True makes the viewer infinitely far (V = −view_dir everywhere)
    materials : one packed material and model per object
        (:func:`raster_edu.shade.lighting.pack_materials`)
    ambient : (3,) I_a; lights : (k, L_WIDTH) packed lights
    shadows : the shadow maps' lookup record (:meth:`raster_edu.shade.shadows.ShadowMaps.kernel_args`)
    output : what the kernels compute, an ``OUT_*`` id of :mod:`raster_edu.shade.lighting`
    textures : the objects' texture maps, the mesh's UVs and tangents
        (:class:`raster_edu.shade.textures.SurfaceTextures`)
    """

    eye: np.ndarray
    view_dir: np.ndarray
    orthographic: bool
    materials: Materials
    ambient: np.ndarray
    lights: np.ndarray
    shadows: ShadowLookup
    output: int
    textures: SurfaceTextures


@helper(inline=True)
def view_vector(p, eye, view_dir, orthographic):
    """Unit vector (3-tuple) from surface point ``p`` towards the viewer."""
    if orthographic:
        return (-view_dir[0], -view_dir[1], -view_dir[2])
    return normalize(subtract(eye, p))


@helper
def centroid_and_normal(vertices, faces, f):
    """Centroid of face ``f`` and its unit geometric normal ``(b − a) × (c − a)`` (3-tuples)."""
    a, b, c = vertices[faces[f, 0]], vertices[faces[f, 1]], vertices[faces[f, 2]]
    centroid = ((a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0, (a[2] + b[2] + c[2]) / 3.0)
    return centroid, normalize(cross(subtract(b, a), subtract(c, a)))


@helper(inline=True)
def _blend(values, a, b, c, bary):
    """``bary[0]·values[a] + bary[1]·values[b] + bary[2]·values[c]`` for rows of 3, as a 3-tuple."""
    return (
        bary[0] * values[a, 0] + bary[1] * values[b, 0] + bary[2] * values[c, 0],
        bary[0] * values[a, 1] + bary[1] * values[b, 1] + bary[2] * values[c, 1],
        bary[0] * values[a, 2] + bary[1] * values[b, 2] + bary[2] * values[c, 2],
    )


@helper(inline=True)
def face_blend(values, faces, f, bary):
    """Rows of 3 at the corners of face ``f`` blended with barycentric ``bary`` (a 3-tuple):
    Gouraud's per-pixel colour from its vertex colours."""
    return _blend(values, faces[f, 0], faces[f, 1], faces[f, 2], bary)


@helper(inline=True)
def interpolated_point(vertices, normals, faces, f, bary):
    """Position and renormalised normal at barycentric ``bary`` of face ``f`` (the Phong inputs).

    Where the interpolated normal vanishes (opposite vertex normals), the face normal stands in.
    """
    a, b, c = faces[f, 0], faces[f, 1], faces[f, 2]
    p = _blend(vertices, a, b, c, bary)
    n = normalize(_blend(normals, a, b, c, bary))
    if dot(n, n) == 0.0:
        n = centroid_and_normal(vertices, faces, f)[1]
    return p, n


# The kernels below each handle the items [start, stop) of a split made by
# raster_edu.core.workers.run_chunks: faces, vertices, or image rows. They are compiled without
# reference counting (see raster_edu.core.workers), so they allocate nothing: the lighting
# kernel takes ``scratch``, one array per chunk for light_terms (see _scratch).


@kernel
def face_frames(start, stop, face_ids, vertices, faces, out_points, out_normals):
    """Flat shading's inputs: centroid and unit geometric normal of faces ``face_ids[start:stop]``."""
    for k in range(start, stop):
        p, n = centroid_and_normal(vertices, faces, face_ids[k])
        out_points[k, 0], out_points[k, 1], out_points[k, 2] = p
        out_normals[k, 0], out_normals[k, 1], out_normals[k, 2] = n


@kernel
def shade_rows(
    start,
    stop,
    per_pixel,
    visibility,
    points,
    normals,
    faces,
    material_of,
    lighting,
    out,
    scratch,
    material_scratch,
    chunk,
):
    """The lighting equation for rows ``[start, stop)`` of ``out``, an ``(rows, columns, 3)`` array.

    - ``per_pixel`` (Phong): ``out`` is the image. At a pixel of the visibility buffer that
      shows a triangle (or an entry of a list of fragments, at the pixel it names:
      :func:`raster_edu.raster.rasterize.pixel_position`), the weights of its source face are
      resolved (``source_weights``) and
      the surface point and normal interpolated from the face's corners (rows of ``faces``
      index ``points`` and ``normals``, the mesh's vertices); other pixels get 0. The point
      takes the material row ``material_of[f]`` of its source face ``f``; where that material
      has texture maps, a copy of it in ``material_scratch`` gets the maps' colours and the
      normal map bends the normal (:func:`raster_edu.shade.textures.textured_material`).
    - otherwise (flat shading, Gouraud): ``out`` has one column and row ``i`` is the point
      ``points[i]`` with unit normal ``normals[i]`` (face centroids with face normals, or the
      mesh's vertices) and material row ``material_of[i]``; ``visibility`` and ``faces`` are
      not read.

    One kernel for all three modes: the lighting code is inlined into the kernel that calls it,
    and compiling it into a second kernel took a tenth of the first compile. ``scratch`` has
    one slot per ``chunk`` rows (see :func:`_scratch`), and so has ``material_scratch``.
    """
    terms = scratch[start // chunk]
    textured_row = material_scratch[start // chunk]
    packed, model = lighting.materials.packed, lighting.materials.model
    clipped_tri_id = visibility.buffer.clipped_tri_id
    for row in range(start, stop):
        for col in range(out.shape[1]):
            if per_pixel:
                t = clipped_tri_id[row, col]
                if t < 0:
                    out[row, col, 0], out[row, col, 1], out[row, col, 2] = 0.0, 0.0, 0.0
                    continue
                x, window_row = pixel_position(visibility, row, col)
                w = source_weights(
                    visibility.triangles, visibility.window, visibility.perspective, t, x, window_row
                )
                f = visibility.triangles.source[t]
                p, n = interpolated_point(points, normals, faces, f, w)
                m = material_of[f]
                material = packed[m]
                if is_textured(lighting.textures.table, m):
                    n = textured_material(
                        lighting.textures,
                        visibility,
                        t,
                        f,
                        m,
                        model[m],
                        x,
                        window_row,
                        w,
                        packed[m],
                        n,
                        textured_row,
                    )
                    material = textured_row
            else:
                # Tuples either way: one compiled version of the lighting code.
                p = (points[row, 0], points[row, 1], points[row, 2])
                n = (normals[row, 0], normals[row, 1], normals[row, 2])
                m = material_of[row]
                material = packed[m]
            v = view_vector(p, lighting.eye, lighting.view_dir, lighting.orthographic)
            out[row, col, 0], out[row, col, 1], out[row, col, 2] = shade_with_scratch(
                p,
                n,
                v,
                material,
                model[m],
                lighting.ambient,
                lighting.lights,
                lighting.shadows,
                lighting.output,
                terms,
            )


@kernel
def fill_face_colors(start, stop, visibility, face_color, material_of, textures, out):
    """Flat shading's second half: each pixel takes its face's colour (times its colour map,
    ``textures`` a :class:`raster_edu.shade.textures.SurfaceTextures`; see :func:`shade_fragments`)."""
    clipped_tri_id = visibility.buffer.clipped_tri_id
    for row in range(start, stop):
        for col in range(out.shape[1]):
            t = clipped_tri_id[row, col]
            if t >= 0:
                f = visibility.triangles.source[t]
                color = (face_color[f, 0], face_color[f, 1], face_color[f, 2])
                m = material_of[f]
                if textures.table.maps[m, 0] >= 0:
                    x, window_row = pixel_position(visibility, row, col)
                    w = source_weights(
                        visibility.triangles, visibility.window, visibility.perspective, t, x, window_row
                    )
                    color = modulated(textures, visibility, t, f, m, x, window_row, w, color)
                out[row, col, 0], out[row, col, 1], out[row, col, 2] = color
            else:
                out[row, col, 0], out[row, col, 1], out[row, col, 2] = 0.0, 0.0, 0.0


@kernel
def interpolate_vertex_colors(start, stop, visibility, faces, vertex_color, material_of, textures, out):
    """Gouraud's second half: each pixel blends its face's three vertex colours (and multiplies
    the blend by its colour map, see :func:`shade_fragments`)."""
    clipped_tri_id = visibility.buffer.clipped_tri_id
    for row in range(start, stop):
        for col in range(out.shape[1]):
            t = clipped_tri_id[row, col]
            if t >= 0:
                x, window_row = pixel_position(visibility, row, col)
                w = source_weights(
                    visibility.triangles, visibility.window, visibility.perspective, t, x, window_row
                )
                f = visibility.triangles.source[t]
                color = face_blend(vertex_color, faces, f, w)
                color = modulated(textures, visibility, t, f, material_of[f], x, window_row, w, color)
                out[row, col, 0], out[row, col, 1], out[row, col, 2] = color
            else:
                out[row, col, 0], out[row, col, 1], out[row, col, 2] = 0.0, 0.0, 0.0


@kernel
def mark_visible_faces(start, stop, visibility, out_visible):
    """``out_visible[f] = True`` for every source face some pixel of rows ``[start, stop)`` shows
    (several chunks may write True to one face: the same value, whoever writes it)."""
    clipped_tri_id = visibility.buffer.clipped_tri_id
    for row in range(start, stop):
        for col in range(clipped_tri_id.shape[1]):
            t = clipped_tri_id[row, col]
            if t >= 0:
                out_visible[visibility.triangles.source[t]] = True


@kernel
def mark_face_vertices(start, stop, shown, faces, face_material, out_visible, out_material):
    """For faces ``[start, stop)`` that ``shown`` marks: their vertices are visible
    (``out_visible``) and take their material row (``out_material``; the objects of a scene share
    no vertex, so every face of a vertex names the same row, whichever chunk writes it)."""
    for f in range(start, stop):
        if shown[f]:
            for corner in range(3):
                v = faces[f, corner]
                out_visible[v] = True
                out_material[v] = face_material[f]


def _scratch(count: int, chunk: int) -> np.ndarray:
    """One light_terms scratch per chunk of ``count`` items (chunks never share one).

    light_terms uses a (3, 3) corner of each; the rows are SCRATCH_ROW long so that two chunks'
    scratch never share a 64-byte cache line. Neighbouring chunks run on different threads, and
    both write their scratch at every pixel: in one line, each write would take the line away
    from the other core (false sharing), which made Phong shading on two threads slower than
    on one."""
    return np.empty((max(1, -(-count // chunk)), 3, SCRATCH_ROW))


def _material_scratch(count: int, chunk: int, row_length: int) -> np.ndarray:
    """One textured copy of a material row per chunk, each padded to whole cache lines (see
    :func:`_scratch`)."""
    return np.empty((max(1, -(-count // chunk)), -(-row_length // 8) * 8 + 8))


def _shade_rows(per_pixel, visibility, points, normals, faces, material_of, lighting, out, chunk) -> None:
    """Run :func:`shade_rows` over the rows of ``out``, ``chunk`` rows per unit of work."""
    scratch = _scratch(len(out), chunk)
    material_scratch = _material_scratch(len(out), chunk, lighting.materials.packed.shape[1])
    run_chunks(
        shade_rows,
        len(out),
        chunk,
        per_pixel,
        visibility,
        points,
        normals,
        faces,
        material_of,
        lighting,
        out,
        scratch,
        material_scratch,
        chunk,
    )


def _shade_points(
    points, normals, material_of, visibility: Visibility, faces, lighting: Lighting
) -> np.ndarray:
    """``(k, 3)`` colours of the lighting equation at ``(k, 3)`` points with unit normals, point
    ``i`` in material row ``material_of[i]``."""
    colors = np.empty((len(points), 3))
    points, normals = np.ascontiguousarray(points), np.ascontiguousarray(normals)
    out = colors.reshape(-1, 1, 3)
    _shade_rows(False, visibility, points, normals, faces, material_of, lighting, out, ITEM_CHUNK)
    return colors


def visible_faces(visibilities, face_count: int) -> np.ndarray:
    """``(face_count,) bool``: which source faces some pixel of any of ``visibilities`` (a
    sequence of :class:`Visibility` of one mesh) shows."""
    out = np.zeros(face_count, dtype=np.bool_)
    for visibility in visibilities:
        height = len(visibility.buffer.clipped_tri_id)
        run_chunks(mark_visible_faces, height, ROW_CHUNK, visibility, out)
    return out


def shade_fragments(
    mode: str,
    visibility: Visibility,
    vertices_world: np.ndarray,
    normals_world: np.ndarray,
    faces: np.ndarray,
    face_material: np.ndarray,
    lighting: Lighting,
) -> np.ndarray:
    """Colour every pixel that shows a triangle in shading ``mode``; returns ``(H, W, 3) float64``
    (0 elsewhere). Face ``f`` is lit with row ``face_material[f]`` ((F,) int32) of
    ``lighting.materials``.

    Only faces and vertices that some pixel shows are lit, and each pixel is resolved once
    (deferred shading): a million-triangle mesh costs no more to light than the pixels it covers.
    The colour stays float64, the dtype of the per-point colours of flat and Gouraud shading: a
    float32 image would compile the lighting kernel a second time (1.6 s of the first compile)
    to save ~2 ms a frame.
    """
    arrays = (vertices_world, normals_world, faces, face_material)
    return shade_fragment_sets(mode, (visibility,), *arrays, lighting)[0]


def shade_fragment_sets(
    mode: str,
    visibilities,
    vertices_world: np.ndarray,
    normals_world: np.ndarray,
    faces: np.ndarray,
    face_material: np.ndarray,
    lighting: Lighting,
) -> list[np.ndarray]:
    """:func:`shade_fragments` of each of ``visibilities`` (a sequence of :class:`Visibility` of one
    mesh), with each face (flat) or vertex (Gouraud) that any of them shows lit once: MSAA's
    main fragments and its list of edge fragments show mostly the same faces."""
    if mode not in ("flat", "gouraud", "phong"):  # the scene's names, resolved (lambert is flat)
        raise ValueError(f"render.shading: {mode!r} is not one of {', '.join(SHADING_MODES)}")
    images = [np.empty((*visibility.buffer.clipped_tri_id.shape, 3)) for visibility in visibilities]
    if mode == "phong":
        args = (vertices_world, normals_world, faces, face_material, lighting)
        for visibility, color in zip(visibilities, images):
            _shade_rows(True, visibility, *args, color, ROW_CHUNK)
        return images
    shown = visible_faces(visibilities, len(faces))
    # The colour map multiplies the lit colour; a view of the normals shows them as they are.
    textures = lighting.textures
    if lighting.output == OUT_NORMALS:
        textures = untextured(len(lighting.materials.model))
    if mode == "flat":
        ids = np.flatnonzero(shown).astype(np.int32)
        points, normals = np.empty((len(ids), 3)), np.empty((len(ids), 3))
        run_chunks(face_frames, len(ids), ITEM_CHUNK, ids, vertices_world, faces, points, normals)
        face_color = np.zeros((len(faces), 3))
        face_color[ids] = _shade_points(points, normals, face_material[ids], visibilities[0], faces, lighting)
        for visibility, color in zip(visibilities, images):
            args = (visibility, face_color, face_material, textures, color)
            run_chunks(fill_face_colors, len(color), ROW_CHUNK, *args)
        return images
    visible_vertices = np.zeros(len(vertices_world), dtype=np.bool_)
    vertex_material = np.zeros(len(vertices_world), dtype=np.int32)
    args = (shown, faces, face_material, visible_vertices, vertex_material)
    run_chunks(mark_face_vertices, len(faces), ITEM_CHUNK * 8, *args)
    ids = np.flatnonzero(visible_vertices)
    # np.take, not fancy indexing: a third of the time on rows of a (n, 3) array.
    points, normals = np.take(vertices_world, ids, axis=0), np.take(normals_world, ids, axis=0)
    vertex_color = np.zeros((len(vertices_world), 3))
    vertex_color[ids] = _shade_points(
        points, normals, np.take(vertex_material, ids), visibilities[0], faces, lighting
    )
    for visibility, color in zip(visibilities, images):
        args = (visibility, faces, vertex_color, face_material, textures, color)
        run_chunks(interpolate_vertex_colors, len(color), ROW_CHUNK, *args)
    return images
