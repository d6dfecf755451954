"""The renderer before Numba: a plain numpy rasterizer and shader, slow and obvious.

It is the test oracle for the compiled kernels and a lesson in what they do. Each triangle is
clipped, snapped to the same 1/256-pixel grid, and its bounding box tested against the three
edge functions with the top-left rule, all as whole-array numpy operations. Shading evaluates the
lighting equation with numpy over all covered pixels at once. It supports what the core renderer
supports: the lambert, phong and blinn-phong models, ambient, directional and point lights, and
colour, specular and normal maps read with the nearest or bilinear filter (trilinear needs the
2×2 quad's derivatives, which it does not take; these three models have no roughness to map).

It shares only the scene and transform stage with the compiled renderer
(:func:`raster_edu.render.transform_mesh`), so a mistake in a kernel shows up as a difference.
"""

from __future__ import annotations

import numpy as np

from raster_edu.raster.clipping import GUARD
from raster_edu.render import Frame, apply_overrides, encode_gamma, face_tables, split_objects, transform_mesh
from raster_edu.scene.schema import load_scene
from raster_edu.scene.texture_images import MAP_KEYS, map_image
from raster_edu.scene.uvs import tangent_frames
from raster_edu.shade.lighting import MIN_FALLOFF, attenuation_coefficients

SUBPIXEL = 256
CLIP_PLANES = np.array(
    [[0, 0, 1, 1], [-1, 0, 0, GUARD], [1, 0, 0, GUARD], [0, -1, 0, GUARD], [0, 1, 0, GUARD]], dtype=float
)
VIEW_VOLUME = np.array(
    [[0, 0, 1, 1], [0, 0, -1, 1], [-1, 0, 0, 1], [1, 0, 0, 1], [0, -1, 0, 1], [0, 1, 0, 1]], dtype=float
)


def clip_triangle(corners_clip: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Sutherland–Hodgman against the near plane and guard band, then a fan.

    Returns a list of ``(clip (3, 4), weights (3, 3))`` triangles; weights are barycentric in the
    original triangle. A triangle wholly outside one plane of the view volume gives ``[]``.
    """
    if any(np.all(corners_clip @ plane < 0) for plane in VIEW_VOLUME):
        return []
    polygon = [(corners_clip[k], np.eye(3)[k]) for k in range(3)]
    for plane in CLIP_PLANES:
        polygon = _cut(polygon, plane)
        if not polygon:
            return []
    return [
        (
            np.array([polygon[0][0], polygon[k][0], polygon[k + 1][0]]),
            np.array([polygon[0][1], polygon[k][1], polygon[k + 1][1]]),
        )
        for k in range(1, len(polygon) - 1)
    ]


def _cut(polygon: list, plane: np.ndarray) -> list:
    """One Sutherland–Hodgman pass: the part of a polygon of ``(clip (4,), weights (3,))``
    corners on the kept side of ``plane``."""
    kept = []
    for (a, wa), (b, wb) in zip(polygon, polygon[1:] + polygon[:1]):
        da, db = a @ plane, b @ plane
        if da >= 0:
            kept.append((a, wa))
        if (da >= 0) != (db >= 0):
            # Interpolate from the inside corner, as the kernel does (watertight crossings).
            (p, wp, dp), (q, wq, dq) = ((a, wa, da), (b, wb, db)) if da >= 0 else ((b, wb, db), (a, wa, da))
            t = dp / (dp - dq)
            kept.append((p + t * (q - p), wp + t * (wq - wp)))
    return kept


def rasterize(vertices_clip, faces, width, height, interpolation="perspective", cull_backfaces=False):
    """``(face_id (H, W), depth (H, W), bary (H, W, 3))`` like the compiled ``rasterize``."""
    face_id = np.full((height, width), -1, dtype=np.int32)
    depth = np.ones((height, width))
    bary = np.zeros((height, width, 3))
    for f, corners in enumerate(faces):
        for clip, weights in clip_triangle(vertices_clip[corners]):
            _draw(f, clip, weights, width, height, interpolation, cull_backfaces, face_id, depth, bary)
    return face_id, depth, bary


def _draw(f, clip, weights, width, height, interpolation, cull_backfaces, face_id, depth, bary):
    w = clip[:, 3]
    ndc = clip[:, :3] / w[:, None]
    x = np.round((ndc[:, 0] + 1) * (width / 2) * SUBPIXEL).astype(np.int64)
    y = np.round((ndc[:, 1] + 1) * (height / 2) * SUBPIXEL).astype(np.int64)
    z = (ndc[:, 2] + 1) / 2
    area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0])
    if area == 0 or (area < 0 and cull_backfaces):
        return
    order = [0, 1, 2] if area > 0 else [0, 2, 1]  # counter-clockwise for the edge tests
    x, y, z, w, weights, area = x[order], y[order], z[order], w[order], weights[order], abs(area)
    half = SUBPIXEL // 2
    cols = np.arange(
        max(-(-(x.min() - half) // SUBPIXEL), 0), min((x.max() - half) // SUBPIXEL, width - 1) + 1
    )
    rows = np.arange(
        max(-(-(y.min() - half) // SUBPIXEL), 0), min((y.max() - half) // SUBPIXEL, height - 1) + 1
    )
    if not len(cols) or not len(rows):
        return
    px, py = np.meshgrid(cols * SUBPIXEL + half, rows * SUBPIXEL + half)
    edges = []
    for a, b in ((1, 2), (2, 0), (0, 1)):
        value = (x[b] - x[a]) * (py - y[a]) - (y[b] - y[a]) * (px - x[a])
        dx, dy = x[b] - x[a], y[b] - y[a]
        top_left = dy < 0 or (dy == 0 and dx < 0)
        edges.append((value, value >= 0 if top_left else value > 0))
    inside = edges[0][1] & edges[1][1] & edges[2][1]
    lam = np.stack([e[0] for e in edges], axis=-1) / area
    frag_z = np.maximum(lam @ z, 0.0)  # clamped like the kernel's depth test
    window_rows = rows[:, None].repeat(len(cols), 1)
    image_rows = height - 1 - window_rows
    image_cols = np.broadcast_to(cols, inside.shape)
    # Triangles are drawn one at a time, so a vectorised test within one triangle is safe.
    passed = inside & (frag_z < depth[image_rows, image_cols]) & (frag_z <= 1.0)
    r, c = image_rows[passed], image_cols[passed]
    weights_screen = lam[passed]
    if interpolation == "perspective":
        weights_screen = weights_screen / w
        weights_screen /= weights_screen.sum(axis=1, keepdims=True)
    depth[r, c] = frag_z[passed]
    face_id[r, c] = f
    bary[r, c] = weights_screen @ weights


def _unit(v):
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.divide(v, length, out=np.zeros_like(v), where=length > 0)


def lighting(points, normals, scene, mat: dict, model: str, color=None, specular_color=None) -> np.ndarray:
    """The lighting equation at ``(k, 3)`` points with ``(k, 3)`` unit normals, clamped, for
    one validated material ``mat`` and reflection model ``model``; ``color`` and
    ``specular_color`` ``(k, 3)``, if given, replace the material's C and S point by point
    (textured by the colour and specular maps)."""
    cam = scene.camera
    color = np.array(mat["color"]) if color is None else color
    specular_color = np.array(mat["specular_color"]) if specular_color is None else specular_color
    eye, target = np.array(cam["eye"]), np.array(cam["target"])
    if cam["projection"] == "orthographic":
        v = np.broadcast_to(_unit(eye - target), points.shape)
    else:
        v = _unit(eye - points)
    total = np.zeros_like(points)
    for light in scene.lights:
        radiance = np.array(light["color"]) * light["intensity"]
        if light["type"] == "ambient":
            total += mat["ka"] * radiance * color
            continue
        if light["type"] == "directional":
            l = np.broadcast_to(-_unit(np.array(light["direction"])), points.shape)
            att = np.ones(len(points))
        else:
            to_light = np.array(light["position"]) - points
            d = np.linalg.norm(to_light, axis=1)
            l = _unit(to_light)  # zero at the light itself, which has no direction there
            c, lin, quad = attenuation_coefficients(light["attenuation"])
            att = 1 / np.maximum(c + lin * d + quad * d * d, MIN_FALLOFF)
        n_dot_l = np.sum(normals * l, axis=1)
        if model == "phong":
            r = 2 * n_dot_l[:, None] * normals - l
            spec = np.maximum(np.sum(r * v, axis=1), 0) ** mat["shininess"]
        elif model == "blinn-phong":
            spec = np.maximum(np.sum(normals * _unit(l + v), axis=1), 0) ** mat["shininess"]
        else:
            spec = np.zeros(len(points))
        spec = np.where(n_dot_l > 0, spec, 0.0)
        total += (att[:, None] * radiance) * (
            mat["kd"] * color * np.maximum(n_dot_l, 0)[:, None] + mat["ks"] * specular_color * spec[:, None]
        )
    return np.clip(total, 0, 1)


def object_lighting(points, normals, owner, scene, color=None, specular_color=None) -> np.ndarray:
    """:func:`lighting` at ``(k, 3)`` points of objects ``owner`` ((k,) int), each object's points
    with its own material and model (and ``(k, 3)`` per-point C and S, if given)."""
    lit = np.zeros_like(points)
    for index, (material, model) in enumerate(scene.object_materials()):
        mine = owner == index
        c = None if color is None else color[mine]
        s = None if specular_color is None else specular_color[mine]
        lit[mine] = lighting(points[mine], normals[mine], scene, material, model, c, s)
    return lit


def naive_sample(image: np.ndarray, uv: np.ndarray, filter_name: str, wrap: str) -> np.ndarray:
    """``(k, 3)``: an ``(H, W, 3)`` image (row 0 at the top) at ``(k, 2)`` texture coordinates,
    ``nearest`` (the texel whose square holds the point) or ``bilinear`` (the four nearest texel
    centres weighted by nearness), indices wrapped by ``repeat`` (mod the size) or clamped."""
    texels = np.asarray(image, dtype=float)[::-1]  # row 0 at v = 0
    height, width = texels.shape[:2]

    def fetch(i, j):
        if wrap == "repeat":
            return texels[j % height, i % width]
        return texels[np.clip(j, 0, height - 1), np.clip(i, 0, width - 1)]

    u, v = uv[:, 0], uv[:, 1]
    if filter_name == "nearest":
        return fetch(np.floor(u * width).astype(np.int64), np.floor(v * height).astype(np.int64))
    x, y = u * width - 0.5, v * height - 0.5
    i, j = np.floor(x).astype(np.int64), np.floor(y).astype(np.int64)
    a, b = (x - i)[:, None], (y - j)[:, None]
    return (
        (1 - a) * (1 - b) * fetch(i, j)
        + a * (1 - b) * fetch(i + 1, j)
        + (1 - a) * b * fetch(i, j + 1)
        + a * b * fetch(i + 1, j + 1)
    )


def naive_normal_map(normals, tangents, texels) -> np.ndarray:
    """``(k, 3)`` normals bent by normal-map ``texels`` (colours ``(n + 1)/2``): x along the
    interpolated tangent made perpendicular to the normal, y along ``w · N × T``, z along N; the
    normal unchanged where that frame degenerates. ``tangents`` (k, 4): interpolated T and the
    face's handedness w."""
    t = tangents[:, :3] - np.sum(normals * tangents[:, :3], axis=1, keepdims=True) * normals
    t = _unit(t)
    b = tangents[:, 3:4] * np.cross(normals, t)
    x, y, z = (2 * texels - 1).T
    mapped = _unit(x[:, None] * t + y[:, None] * b + z[:, None] * normals)
    fine = (np.linalg.norm(t, axis=1) > 0) & (np.linalg.norm(mapped, axis=1) > 0)
    return np.where(fine[:, None], mapped, normals)


def _maps_at(scene, geometry, faces, w, owner) -> dict:
    """Each map at the pixels showing ``faces`` ((k,) source faces, weights ``w`` (k, 3, 1), of
    objects ``owner``): ``{key: (k, 3) texels}``, 1 where an object has no such map (the normal
    map's entry is None if no object has one), and the interpolated tangent frames."""
    uv = np.sum(w * geometry.uvs[faces], axis=1)
    found = {key: np.ones((len(faces), 3)) for key in MAP_KEYS}
    found["normal_map"] = None
    for index, (material, _) in enumerate(scene.object_materials()):
        section = f"objects[{index}].material" if scene.objects else "material"
        mine = owner == index
        for key in MAP_KEYS:
            if key not in material:
                continue
            image = map_image(material[key], scene.base_dir, f"{section}.{key}", srgb=key == "color_map")
            texels = naive_sample(
                image, uv[mine], material.get("texture_filter"), material.get("texture_wrap", "repeat")
            )
            if found[key] is None:
                found[key] = np.full((len(faces), 3), 0.5)
                found[key][:, 2] = 1.0  # the flat normal (0, 0, 1)
            found[key][mine] = texels
    if found["normal_map"] is not None:
        frames = tangent_frames(geometry.vertices_world, geometry.faces, geometry.normals_world, geometry.uvs)
        found["tangents"] = np.concatenate(
            [np.sum(w * frames[faces][..., :3], axis=1), frames[faces][:, 0, 3:4]], axis=1
        )
    return found


def _unsupported(scene) -> str | None:
    """The first feature of ``scene`` that this reference does not implement, or None."""
    for index, light in enumerate(scene.lights):
        if light["type"] not in ("ambient", "directional", "point"):
            return f"lights[{index}].type: {light['type']!r}"
    for key, plain in (("shadows", False), ("output", "color"), ("tone_mapping", "none")):
        if scene.render[key] != plain:
            return f"render.{key}: {scene.render[key]!r}"
    for index, (material, _) in enumerate(scene.object_materials()):
        if (
            any(key in material for key in MAP_KEYS)
            and material.get("texture_filter", "trilinear") == "trilinear"
        ):
            section = f"objects[{index}].material" if scene.objects else "material"
            return f"{section}.texture_filter: 'trilinear' (mipmaps need the 2x2 quad's derivatives)"
    return None


def render(scene, **overrides) -> Frame:
    """Render like :func:`raster_edu.render`, with numpy only (for the supported features)."""
    scene = apply_overrides(load_scene(scene), overrides)
    unsupported = _unsupported(scene)
    if unsupported:
        raise ValueError(
            f"{unsupported}: the numpy reference has ambient, directional and point lights only, "
            "and nearest or bilinear texture maps, without shadows, other views or tone mapping"
        )
    for index, (_, model) in enumerate(scene.object_materials()):
        if model not in ("lambert", "phong", "blinn-phong"):
            field = f"objects[{index}].material.model" if scene.objects else "render.model"
            raise ValueError(
                f"{field}: the numpy reference supports lambert, phong and blinn-phong, not {model!r}"
            )
    geometry = transform_mesh(scene)
    width, height = scene.size
    face_id, depth, bary = rasterize(
        geometry.vertices_clip,
        geometry.faces,
        width,
        height,
        scene.render["interpolation"],
        scene.render["cull_backfaces"],
    )
    covered = face_id >= 0
    corners = geometry.faces[face_id[covered]]  # (k, 3) vertex indices
    owner = scene.face_objects()  # (F,) each face's object
    w = bary[covered][:, :, None]
    mode = scene.render["shading"]
    color = np.zeros((height, width, 3))
    shown = face_id[covered]
    maps = _maps_at(scene, geometry, shown, w, owner[shown])
    if mode == "flat":
        tri = geometry.vertices_world[geometry.faces]
        centroid = tri.mean(axis=1)
        normal = _unit(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]))
        color[covered] = object_lighting(centroid, normal, owner, scene)[shown] * maps["color_map"]
    elif mode == "gouraud":
        vertex_owner = np.zeros(len(geometry.vertices_world), dtype=int)
        vertex_owner[geometry.faces] = owner[:, None]  # objects share no vertex
        vertex_color = object_lighting(geometry.vertices_world, geometry.normals_world, vertex_owner, scene)
        color[covered] = np.sum(w * vertex_color[corners], axis=1) * maps["color_map"]
    else:
        points = np.sum(w * geometry.vertices_world[corners], axis=1)
        normals = _unit(np.sum(w * geometry.normals_world[corners], axis=1))
        if maps["normal_map"] is not None:
            normals = naive_normal_map(normals, maps["tangents"], maps["normal_map"])
        base = np.array([material["color"] for material, _ in scene.object_materials()])[owner[shown]]
        specular = np.array([material["specular_color"] for material, _ in scene.object_materials()])
        color[covered] = object_lighting(
            points,
            normals,
            owner[shown],
            scene,
            base * maps["color_map"],
            specular[owner[shown]] * maps["specular_map"],
        )
    color[~covered] = scene.image["background"]
    color = encode_gamma(np.clip(color, 0, 1), scene.render["gamma"])
    frame = Frame(color.astype(np.float32), depth.astype(np.float32), face_id)
    return split_objects(frame, *face_tables(scene))


# Naive twins of the compiled stages, one per kernel stage: slow, obvious numpy, each the oracle
# of one test in tests/test_reference_stages.py.


def naive_clip_faces(vertices_clip: np.ndarray, faces: np.ndarray, face_ids) -> tuple:
    """Twin of :func:`raster_edu.raster.clipping.clip_faces` (near plane and guard band):
    ``(vertices (k, 4), weights (k, 3), source (k // 3,))``, face by face with
    :func:`clip_triangle`'s polygon clipping (no view-volume rejection: the compiled routine
    cuts every face it is given)."""
    vertices, weights, source = [], [], []
    for f in face_ids:
        polygon = [(vertices_clip[faces[f, k]], np.eye(3)[k]) for k in range(3)]
        for plane in CLIP_PLANES:
            polygon = _cut(polygon, plane)
        for k in range(1, len(polygon) - 1):
            for corner in (0, k, k + 1):
                vertices.append(polygon[corner][0])
                weights.append(polygon[corner][1])
            source.append(f)
    return (
        np.array(vertices).reshape(-1, 4),
        np.array(weights).reshape(-1, 3),
        np.array(source, dtype=np.int32),
    )


def naive_triangle_setup(x_fixed, y_fixed, tri_corners, width: int, height: int, cull_backfaces: bool):
    """Twin of :func:`raster_edu.raster.setup.setup_triangles` for corners with w > 0:
    ``(corners (t, 3) counter-clockwise, area2 (t,), box (t, 4))`` with area2 = 0 where the
    triangle draws nothing."""
    x, y = np.asarray(x_fixed)[tri_corners], np.asarray(y_fixed)[tri_corners]
    area2 = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0])
    clockwise = area2 < 0
    corners = np.where(clockwise[:, None], tri_corners[:, [0, 2, 1]], tri_corners)
    area2 = np.where(clockwise & cull_backfaces, 0, np.abs(area2))
    half = SUBPIXEL // 2
    box = np.column_stack(
        [
            np.maximum(-((half - x.min(axis=1)) // SUBPIXEL), 0),
            np.minimum((x.max(axis=1) - half) // SUBPIXEL, width - 1),
            np.maximum(-((half - y.min(axis=1)) // SUBPIXEL), 0),
            np.minimum((y.max(axis=1) - half) // SUBPIXEL, height - 1),
        ]
    )
    empty = (box[:, 0] > box[:, 1]) | (box[:, 2] > box[:, 3])
    return corners, np.where(empty, 0, area2), box


def naive_bins(area2: np.ndarray, box: np.ndarray, height: int, band: int) -> list[list[int]]:
    """Twin of :func:`raster_edu.raster.binning.bin_triangles`: for every band of ``band`` window
    rows, the triangles (in order) that draw something and whose box reaches into it."""
    bands = -(-height // band)
    return [
        [t for t in range(len(area2)) if area2[t] and box[t, 2] < (b + 1) * band and box[t, 3] >= b * band]
        for b in range(bands)
    ]


def naive_sample_coverage(window, corners, area2, offsets, width: int, height: int) -> np.ndarray:
    """Twin of :func:`raster_edu.raster.coverage.sample_coverage`: ``(S, H, W)`` the triangle each
    sample keeps (−1: none), every triangle tested at every sample of every pixel in mesh order.

    ``window`` : :class:`raster_edu.raster.edges.WindowVertices`; ``corners`` (t, 3)
    counter-clockwise and ``area2`` (t,) from triangle setup (0: not drawn); ``offsets`` (S, 2)
    fixed-point sample offsets from the pixel centre, y up."""
    x_fixed, y_fixed, z_window = (np.asarray(a) for a in window[:3])
    rows, cols = np.mgrid[0:height, 0:width]
    depth = np.ones((len(offsets), height, width))
    kept = np.full((len(offsets), height, width), -1)
    for s, (dx, dy) in enumerate(np.asarray(offsets)):
        px = cols * SUBPIXEL + SUBPIXEL // 2 + dx
        py = (height - 1 - rows) * SUBPIXEL + SUBPIXEL // 2 + dy
        for t in np.flatnonzero(area2):
            c = corners[t]
            x, y, z = x_fixed[c], y_fixed[c], z_window[c]
            inside = np.ones((height, width), dtype=bool)
            w = []
            for a, b in ((1, 2), (2, 0), (0, 1)):
                e = (x[b] - x[a]) * (py - y[a]) - (y[b] - y[a]) * (px - x[a])
                top_left = y[b] < y[a] or (y[b] == y[a] and x[b] < x[a])
                inside &= e >= (0 if top_left else 1)
                w.append(e)
            z_here = np.maximum(z[0] + (w[1] * (z[1] - z[0]) + w[2] * (z[2] - z[0])) * (1.0 / area2[t]), 0.0)
            nearer = inside & (z_here < depth[s]) & (z_here <= 1.0)
            depth[s][nearer], kept[s][nearer] = z_here[nearer], t
    return kept


def naive_resolve(clipped_tri_id, corners, swapped, x_fixed, y_fixed, inv_w, perspective: bool = True):
    """Twin of :func:`raster_edu.raster.rasterize.resolve` for unclipped triangles: ``(H, W, 3)``
    barycentric weights of each pixel's source face (0 where nothing was drawn), from the edge
    functions of the pixel's triangle at the pixel centre."""
    height, width = clipped_tri_id.shape
    bary = np.zeros((height, width, 3))
    rows, cols = np.nonzero(clipped_tri_id >= 0)
    t = clipped_tri_id[rows, cols]
    px = cols * SUBPIXEL + SUBPIXEL // 2
    py = (height - 1 - rows) * SUBPIXEL + SUBPIXEL // 2
    c = corners[t]
    x, y = np.asarray(x_fixed)[c], np.asarray(y_fixed)[c]
    weights = np.stack(
        [
            (x[:, b] - x[:, a]) * (py - y[:, a]) - (y[:, b] - y[:, a]) * (px - x[:, a])
            for a, b in ((1, 2), (2, 0), (0, 1))
        ],
        axis=1,
    ).astype(float)
    if perspective:
        weights *= np.asarray(inv_w)[c]
    weights /= weights.sum(axis=1, keepdims=True)
    weights = np.where(swapped[t][:, None], weights[:, [0, 2, 1]], weights)  # back to the face's order
    bary[rows, cols] = weights
    return bary


def naive_map_visibility(shadows, m: int, p, tan_theta: float) -> float:
    """Twin of :func:`raster_edu.shade.shadows.map_visibility`: the fraction of the PCF block
    of shadow map ``m`` (a :class:`raster_edu.shade.shadows.ShadowLookup`) that sees point ``p``."""
    p = np.asarray(p, dtype=float)
    size = shadows.distance.shape[1]
    clip = shadows.clip_from_world[m] @ np.append(p, 1.0)
    if clip[3] <= 0:
        return 1.0
    window = np.clip((clip[:2] / clip[3] + 1) * 0.5 * size, -1.0, size + 1.0)
    col, row = int(np.floor(window[0])), size - 1 - int(np.floor(window[1]))
    if shadows.radial[m]:
        d = np.linalg.norm(p - shadows.centre[m])
    else:
        d = shadows.axis_row[m] @ np.append(p, 1.0)
    constant, slope, radius = shadows.settings
    bias = constant + slope * (shadows.texel[m, 0] + shadows.texel[m, 1] * d) * tan_theta
    offsets = np.arange(-int(radius), int(radius) + 1)
    rows = np.clip(row + offsets, 0, size - 1)
    cols = np.clip(col + offsets, 0, size - 1)
    block = shadows.distance[m][np.ix_(rows, cols)]
    return float(np.mean(d - bias <= block))
