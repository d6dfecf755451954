"""Explain one pixel: every number the renderer computed on the way to its colour.

:func:`explain` runs the renderer's own stages (transform, rasterize, the shading functions,
the lighting equation, the framebuffer's clamp and gamma) and records what they produce at one
pixel. Nothing is re-derived here: the explanation calls the same functions the kernels call, so
the colour it reports is the rendered pixel, bit for bit (the tests check this).

Pixel coordinates are image coordinates: ``x`` is the column (0 = left) and ``y`` the row
(0 = **top**), as in ``frame.color[y, x]``. The rasterizer's window row is ``H − 1 − y``.
"""

from __future__ import annotations

import numpy as np

from raster_edu.gi import ambient as ao_term
from raster_edu.raster import clipping
from raster_edu.raster.clipping import classify
from raster_edu.raster.edges import HALF, SUBPIXEL, edge_bias, edge_value, triangle_setup, window_coordinates
from raster_edu.raster.rasterize import Fragments, resolve, visible_surfaces
from raster_edu.render import apply_overrides, framebuffer, scene_lighting, transform_mesh
from raster_edu.scene.schema import Scene, load_scene
from raster_edu.scene.validation import as_int
from raster_edu.shade import views
from raster_edu.shade.lighting import (
    AREA_SAMPLE,
    L_COLOR,
    L_CONE,
    L_SHADOW,
    L_SOURCE,
    L_TYPE,
    M_COLOR,
    OUT_NORMALS,
    SPOT,
    axis_dot,
    light_sample,
    light_shadow,
    light_terms,
    shade,
)
from raster_edu.shade.reflection import dot, halfway, reflect
from raster_edu.shade.shading import centroid_and_normal, interpolated_point, view_vector
from raster_edu.shade.textures import is_textured, level_of_detail, modulated, pixel_uv, textured_material
from raster_edu.teaching.explain_format import PixelReport, format_explanation
from raster_edu.teaching.explain_ray import explain_ray, weigh_ambient
from raster_edu.teaching.explain_volumes import light_passes_at

OUTPUT_WORDS = {
    "color": "ambient + diffuse + specular, clamped to [0, 1]",
    "ambient": "the ambient term alone",
    "diffuse": "the diffuse term alone",
    "specular": "the specular term alone",
    "normals": "the normal as a colour, (N + 1)/2",
}
WHERE_SHADED = {
    "flat": "once per face, at its centroid, with the geometric face normal",
    "gouraud": "at the three vertices; the pixel blends their clamped colours",
    "phong": "at the pixel, with interpolated position and renormalised normal",
}


class Explanation(PixelReport):
    """What the renderer did at one pixel; ``str()`` of it is the report, :meth:`to_json` the data.

    Attributes
    ----------
    data : nested dict of plain numbers and lists (``json.dumps``-able); ``data["color"]`` is the
        final pixel value, as in ``frame.color[y, x]``
    """

    def __str__(self) -> str:
        return format_explanation(self.data)


def explain(scene, x: int, y: int, **overrides) -> Explanation:
    """Trace pixel column ``x``, row ``y`` (row 0 = top) through the pipeline.

    ``overrides`` are those of :func:`raster_edu.render` (``shading="gouraud"``, ``width=64``).

    Parameters
    ----------
    scene : Scene, dict, str or os.PathLike
        The scene (as for :func:`raster_edu.render`).
    x, y : int
        The pixel: column ``x`` from the left, row ``y`` from the top, as in ``frame.color[y, x]``.
    **overrides
        Render overrides for this trace.

    Returns
    -------
    Explanation
        The covering triangle, its edge functions and barycentrics, each light's vectors, dot
        products and terms, and the final colour, equal to ``render(scene).color[y, x]``.
        With ``render.antialiasing`` on, the pixel centre is traced as a plain render draws it
        (anti-aliasing averages several such evaluations: :mod:`raster_edu.shade.antialiasing`).
    """
    scene = apply_overrides(load_scene(scene), {**overrides, "antialiasing": "none"})
    width, height = scene.size
    col = as_int(x, "pixel.x", 0, width - 1)
    row = as_int(y, "pixel.y", 0, height - 1)
    if scene.render["method"] == "raytrace":
        return explain_ray(scene, col, row)
    geometry = transform_mesh(scene)
    visibility = visible_surfaces(
        geometry.vertices_clip,
        geometry.faces,
        width,
        height,
        rasterizer=scene.render["rasterizer"],
        interpolation=scene.render["interpolation"],
        cull_backfaces=scene.render["cull_backfaces"],
    )
    fragments = resolve(visibility)
    face = int(fragments.face_id[row, col])  # in the merged mesh of every object
    data: dict = {
        "pixel": {
            "x": col,
            "y": row,
            "window_row": height - 1 - row,
            "centre": [col + 0.5, height - row - 0.5],
        },
        "shading": scene.render["shading"],
        "model": scene.render["model"],
        "face": face if face >= 0 else None,
    }
    if face >= 0:
        data.update(which_object(scene, geometry, face))
    output = scene.render["output"]
    data["output"] = output
    if output == "depth" or (output == "face_id" and face >= 0):
        # Read straight off the rasterizer's record: no lighting, no background, no gamma.
        data["color"] = np.float32(views.buffer_image(output, fragments)[row, col]).tolist()
        return Explanation(_plain(data))
    data["framebuffer"] = _framebuffer_steps(scene)
    data["kernel_returns"] = OUTPUT_WORDS.get(output, "this light's share, clamped below at 0")
    if output == "color" and scene.render["tone_mapping"] != "none":
        data["kernel_returns"] = "ambient + diffuse + specular, clamped below at 0 (tone mapping follows)"
    elif output == "color" and ao_term.kernel_output(scene.render) != views.kernel_output(scene.render):
        data["kernel_returns"] = "ambient + diffuse + specular, clamped below at 0 (then AO weighs ambient)"
    if face < 0:
        data["background"] = scene.image["background"]
        data["color"] = _final(np.zeros(3), -1, scene)
        return Explanation(_plain(data))
    data["corners"] = geometry.faces[face].tolist()
    data["depth"] = float(fragments.depth[row, col])
    data["coverage"] = coverage(geometry, face, col, row, scene)
    bary = fragments.bary[row, col]
    data["barycentric_used"] = bary
    data["where_shaded"] = WHERE_SHADED[scene.render["shading"]]
    pixel = (visibility, int(visibility.buffer.clipped_tri_id[row, col]), col, height - 1 - row)
    lighting = scene_lighting(scene, geometry)
    linear = _shade_pixel(scene, geometry, face, bary, data, pixel, lighting)
    if scene.render["shadows"] == "volume" and output != "normals":  # light by light, masked
        linear = light_passes_at(
            scene,
            geometry,
            fragments.depth,
            col,
            row,
            data,
            lambda lighting: _shade_pixel(scene, geometry, face, bary, {}, pixel, lighting),
        )
    if ao_term.weighs_ambient(scene.render):  # the pixel's own ambient term, as the kernels light it
        ambient = _shade_pixel(scene, geometry, face, bary, {}, pixel, ao_term.ambient_only(lighting))
        linear = weigh_ambient(scene, ambient, col, row, linear, data)
    data["color"] = _final(linear, face, scene)
    return Explanation(_plain(data))


def coverage(geometry, face: int, col: int, row: int, scene: Scene) -> dict:
    """Edge functions, the top-left decision and both kinds of barycentrics for one face.

    The numbers are the rasterizer's: fixed-point window corners from ``project_to_window``, the
    counter-clockwise order from ``triangle_setup``, ``edge_value`` and ``edge_bias``. A face that
    crosses the near plane or the guard band was cut up before rasterizing; its pieces have other
    corners, so only the fact is reported.
    """
    width, height = scene.size
    corners = geometry.faces[face]
    vertices_clip = np.ascontiguousarray(geometry.vertices_clip[corners])
    local = np.array([[0, 1, 2]], dtype=np.int32)
    if classify(vertices_clip, local)[0] != clipping.DRAW:
        return {
            "clipped": True,
            "note": "the face was cut by the near plane or guard band before rasterizing",
        }
    x, y, z, inv_w = window_coordinates(vertices_clip, width, height)
    x0, y0, x1, y1, x2, y2, area2, swapped = triangle_setup(x, y, local[0], scene.render["cull_backfaces"])
    px, py = col * SUBPIXEL + HALF, (height - 1 - row) * SUBPIXEL + HALF
    ccw = [(x0, y0), (x1, y1), (x2, y2)]
    # Corner k of the counter-clockwise order is original corner order[k].
    order = [0, 2, 1] if swapped else [0, 1, 2]
    edges = []
    for k in range(3):
        (xa, ya), (xb, yb) = ccw[(k + 1) % 3], ccw[(k + 2) % 3]
        value = int(edge_value(xa, ya, xb, yb, px, py))
        bias = int(edge_bias(xa, ya, xb, yb))
        edges.append(
            {
                "opposite_corner": order[k],
                "from": [xa / SUBPIXEL, ya / SUBPIXEL],
                "to": [xb / SUBPIXEL, yb / SUBPIXEL],
                "value": value,
                "top_or_left": bias == 0,
                "passes": value + bias >= 0,
            }
        )
    affine = np.zeros(3)
    for k in range(3):
        affine[order[k]] = edges[k]["value"] / area2 if area2 else 0.0
    perspective = affine * inv_w
    perspective = perspective / perspective.sum() if perspective.sum() else perspective
    return {
        "clipped": False,
        "window_corners": np.stack([x, y], axis=1) / SUBPIXEL,
        "window_depth": z,
        "w": 1.0 / inv_w,
        "back_face": bool(swapped),
        "area2_fixed_point": int(area2),
        "edges": edges,
        "on_an_edge": any(e["value"] == 0 for e in edges),
        "inside": all(e["passes"] for e in edges) and area2 != 0,
        "barycentric_affine": affine,
        "barycentric_perspective": perspective,
    }


def which_object(scene: Scene, geometry, face: int) -> dict:
    """Which object face ``face`` of the merged mesh belongs to, and its index within it (what
    ``Frame.object_id`` and ``Frame.face_id`` hold): ``face``, ``object`` (index, name,
    ``mesh_face``) and the object's reflection ``model``."""
    index = int(geometry.face_material[face])
    first = int(np.searchsorted(geometry.face_material, index))  # objects' faces are merged in order
    return {
        "face": face - first,
        "model": scene.object_materials()[index][1],
        "object": {"index": index, "name": scene.object_label(index), "mesh_face": face},
    }


def _texture_lookup(lighting, m: int, face: int, bary: np.ndarray, pixel: tuple) -> dict:
    """The pixel's texture coordinates, their 2×2-quad derivatives and the colour map's level of
    detail, as the shading kernels compute them (:mod:`raster_edu.shade.textures`)."""
    visibility, t, col, window_row = pixel
    u, v, *derivatives = pixel_uv(visibility, lighting.textures.uvs, t, face, col, window_row, tuple(bary))
    table = lighting.textures.table
    found = {"uv": [u, v], "d(u,v)/dx": derivatives[0:2], "d(u,v)/dy": derivatives[2:4]}
    if table.maps[m, 0] >= 0:
        first = table.textures[table.maps[m, 0], 0]
        found["color_map_lambda"] = level_of_detail(*table.levels[first, 1:3], *derivatives)
    return found


def _shade_pixel(
    scene: Scene, geometry, face: int, bary: np.ndarray, data: dict, pixel: tuple, lighting=None
):
    """The linear value the shading mode produced at this pixel (before the framebuffer), lit
    with the material of the face's object (``face`` counts the merged mesh's faces) and its
    texture maps; ``pixel`` is ``(visibility, clipped triangle id, column, window row)``;
    ``lighting`` the scene's unless given (one light pass under shadow volumes)."""
    lighting = scene_lighting(scene, geometry) if lighting is None else lighting
    mode = scene.render["shading"]
    vertices, normals, faces = geometry.vertices_world, geometry.normals_world, geometry.faces
    m = int(geometry.face_material[face])
    textured = bool(is_textured(lighting.textures.table, m))
    if textured:
        data["texture"] = _texture_lookup(lighting, m, face, bary, pixel)
    if mode in ("flat", "gouraud"):
        linear = _shade_vertices(scene, geometry, face, bary, data, lighting, m)
        if textured and lighting.output != OUT_NORMALS:  # the colour map multiplies (GL_MODULATE)
            linear = np.array(
                modulated(lighting.textures, *pixel[:2], face, m, *pixel[2:], tuple(bary), tuple(linear))
            )
            data["modulated_by_color_map"] = linear
        return linear
    p, n = interpolated_point(vertices, normals, faces, face, bary)
    material_row = None
    if textured:
        material_row = np.empty(lighting.materials.packed.shape[1])
        visibility, t, col, window_row = pixel
        n = textured_material(
            lighting.textures,
            visibility,
            t,
            face,
            m,
            lighting.materials.model[m],
            col,
            window_row,
            tuple(bary),
            lighting.materials.packed[m],
            n,
            material_row,
        )
        data["texture"]["textured_C"] = material_row[M_COLOR : M_COLOR + 3]
        data["texture"]["mapped_normal"] = n
    data["points"] = [evaluate_point("interpolated pixel", p, n, lighting, scene, m, material_row)]
    return np.asarray(data["points"][0]["shaded"])


def _shade_vertices(
    scene: Scene, geometry, face: int, bary: np.ndarray, data: dict, lighting, m: int
) -> np.ndarray:
    """Flat shading's centroid or Gouraud's blend of the vertex colours at this pixel."""
    vertices, normals, faces = geometry.vertices_world, geometry.normals_world, geometry.faces
    if scene.render["shading"] == "flat":
        p, n = centroid_and_normal(vertices, faces, face)
        data["points"] = [evaluate_point("face centroid", p, n, lighting, scene, m)]
        return np.asarray(data["points"][0]["shaded"])
    points = [evaluate_point(f"vertex {i}", vertices[i], normals[i], lighting, scene, m) for i in faces[face]]
    data["points"] = points
    c = [np.asarray(point["shaded"]) for point in points]
    # The same blend, in the same order, as shading.interpolate_vertex_colors.
    blended = bary[0] * c[0] + bary[1] * c[1] + bary[2] * c[2]
    data["interpolated_color"] = blended
    return blended


def evaluate_point(
    label: str, p: np.ndarray, n: np.ndarray, lighting, scene: Scene, material: int = 0, packed_row=None
) -> dict:
    """The lighting equation at one surface point, light by light, with its terms and sum, in
    row ``material`` of ``lighting.materials`` (the point's object; ``packed_row``, if given, is
    that row with its texture maps applied).

    ``shaded`` is what the kernels return there for the scene's output: the sum clamped to
    [0, 1] for ``color``, clamped below only when tone mapping follows, one term for a term view.
    """
    v = view_vector(p, lighting.eye, lighting.view_dir, lighting.orthographic)
    packed, model = lighting.materials.packed[material], int(lighting.materials.model[material])
    if packed_row is not None:
        packed = packed_row
    per_light = []
    no_ambient = np.zeros(3)
    terms = np.empty((3, 3))
    sources = lighting.lights[:, L_SOURCE].astype(int)
    for index, light_row in enumerate(lighting.lights):
        l, distance, att, spot, diffuse, specular = light_sample(light_row, p, n, v, packed, model)
        one_light = lighting.lights[index : index + 1]
        light_terms(p, n, v, packed, model, no_ambient, one_light, lighting.shadows, terms)
        source = int(sources[index])  # an area light gives one row per sample
        r = reflect(l, n)
        h = halfway(l, v)
        entry = {
            "light": f"{scene.lights[source]['type']} light #{source}",
            "source": source,
            "radiance": light_row[L_COLOR : L_COLOR + 3],
            "L": l,
            "distance": float(distance) if np.isfinite(distance) else "infinite",
            "R": r,
            "H": h,
            "N.L": dot(n, l),
            "R.V": dot(r, v),
            "N.H": dot(n, h),
            "attenuation": att,
            "spot": spot,
            **_emission(light_row, l, scene.lights[source], index - int(np.argmax(sources == source))),
            "shadow": light_shadow(light_row, p, n, l, lighting.shadows),
            "shadow_test": _shadow_test(light_row, p, n, l, lighting.shadows),
            "diffuse_factor": diffuse,
            "specular_factor": specular,
            "diffuse_term": terms[1].copy(),
            "specular_term": terms[2].copy(),
        }
        per_light.append(entry)
    light_terms(p, n, v, packed, model, lighting.ambient, lighting.lights, lighting.shadows, terms)
    shaded = shade(
        p,
        n,
        v,
        packed,
        model,
        lighting.ambient,
        lighting.lights,
        lighting.shadows,
        lighting.output,
    )
    return {
        "at": label,
        "position": p,
        "normal": n,
        "V": v,
        "lights": per_light,
        "ambient_term": terms[0].copy(),
        "diffuse_sum": terms[1].copy(),
        "specular_sum": terms[2].copy(),
        "sum": terms.sum(axis=0),
        "shaded": shaded,
    }


def _emission(light_row: np.ndarray, l, light: dict, sample: int) -> dict:
    """What the spot factor is made of: a spot's angle off its axis and its cone, or an area
    sample's place in the grid and its emission cosine."""
    kind = int(light_row[L_TYPE])
    if kind == SPOT:
        cos_angle = min(max(-axis_dot(light_row, l), -1.0), 1.0)
        return {
            "angle_from_axis_deg": float(np.degrees(np.arccos(cos_angle))),
            "inner_deg": light["inner_deg"],
            "outer_deg": light["outer_deg"],
            "cone_cos": light_row[L_CONE : L_CONE + 2],
        }
    if kind == AREA_SAMPLE:
        return {"sample": sample, "samples": light["samples"], "emission_cos": -axis_dot(light_row, l)}
    return {}


def _shadow_test(light_row: np.ndarray, p, n, l, shadows) -> str:
    """The shadow factor in words: no map, lit, in shadow, or the PCF fraction."""
    if light_row[L_SHADOW] < 0:
        return "no shadow map (render.shadows is off)"
    if dot(n, l) <= 0.0:
        return "not looked up: the surface faces away from the light (N.L <= 0)"
    factor = light_shadow(light_row, p, n, l, shadows)
    if factor == 1.0:
        return "lit: nothing nearer the light in its shadow map"
    if factor == 0.0:
        return "in shadow: the shadow map holds a nearer surface"
    return f"partly lit: {factor:.3f} of the PCF block sees the point (soft edge)"


def _final(linear: np.ndarray, face: int, scene: Scene) -> list:
    """The pixel as the framebuffer finishes it: :func:`raster_edu.render.framebuffer` itself,
    run on a one-pixel frame (tone mapping, background where ``face`` is −1, clamp, gamma)."""
    one_pixel = Fragments(np.full((1, 1), face, dtype=np.int32), np.ones((1, 1)), np.zeros((1, 1, 3)))
    color = np.asarray(linear, dtype=np.float64).reshape(1, 1, 3)
    return framebuffer(color, one_pixel, scene).color[0, 0].tolist()


def _framebuffer_steps(scene: Scene) -> str:
    """The framebuffer's steps for this scene, in words (for the report)."""
    if scene.render["output"] in views.DATA_OUTPUTS:
        return "data: shown as it is"
    gamma = scene.render["gamma"]
    steps = ["Reinhard c/(1 + c)"] if scene.render["tone_mapping"] == "reinhard" else []
    steps.append("clamped to [0, 1]")
    steps.append("linear" if gamma == 1.0 else f"gamma {gamma}")
    return ", then ".join(steps)


def _plain(value):
    """numpy values to plain Python, recursively, for JSON."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value
