"""A path-traced reference: the rendering equation solved by Monte Carlo, on the ray tracer's
world and the rasterizer's reflection models.

The radiance leaving a point towards the eye is its emission plus the light arriving from every
direction, weighted by the BRDF and the cosine (Kajiya 1986):

    L(x → v) = E(x) + ∫ f(l, v) L(← l) (N·l) dω_l

Each sample of a pixel follows one path from the eye:

- at every surface it meets, **next-event estimation** adds the light of one point chosen on the
  emissive triangles (by power, a shadow ray to check it is seen) and, as the rasterizer does,
  of every ``[[lights]]`` entry with a shadow ray (:func:`raster_edu.raytrace.tracer.local_color`
  without its ambient term, which a path tracer has no need of);
- the path then continues in a **cosine-weighted** direction about the normal (pdf ``N·l/π``), so
  the weight it carries on is ``f·(N·l)/pdf = (kd·C·diffuse + ks·S·specular) / (N·l)`` with the
  model's two factors (:func:`raster_edu.shade.reflection.reflection_factors`);
- emission found by such a bounce counts only where next-event estimation cannot find it (the
  first hit, and analytic shapes that glow), so no light is counted twice;
- after three bounces **Russian roulette** ends a path with probability ``1 − q`` (``q`` its
  largest weight, at most 0.95) and divides the survivors by ``q``: unbiased, and short.

Random numbers are a fixed hash of the pixel, the sample and the dimension (:func:`random_unit`),
so an image is the same on every run and for any thread count. The numbers of two dimensions
must not be related: a direction is drawn from a *pair* ``(u1, u2)``, and pairs that fall on a
few lines of the unit square instead of filling it sample only a few curves of the hemisphere —
a bias no number of samples removes. Each integer therefore passes through the whole SplitMix64
finaliser (Steele, Lea & Flood 2014; Vigna's ``splitmix64`` constants) in turn, so a change of
one in any of them changes every output bit. Alongside the mean, each pixel's standard error
``s/√n`` is returned: the reference's own error bar. Mirror and glass weights
(``reflectivity``, ``transparency``) are not followed here (the Whitted tracer does them).
Texture maps are looked up at every hit as the Whitted tracer looks them up (the base level:
:mod:`raster_edu.raytrace.texturing`).
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.progress import progress_bar
from raster_edu.core.scalars import larger, smaller
from raster_edu.core.workers import helper, kernel, run_chunks
from raster_edu.raster.rasterize import Fragments
from raster_edu.raytrace.bvh import traversal_stack
from raster_edu.raytrace.rays import camera_ray, nearest_hit, surface, window_depth
from raster_edu.raytrace.texturing import hit_material, traced_textures
from raster_edu.raytrace.trace import SCRATCH_ROW
from raster_edu.raytrace.tracer import local_color
from raster_edu.raytrace.world import build_world, material_sections, scene_objects
from raster_edu.scene.schema import Scene
from raster_edu.shade.lighting import M_COLOR, M_KD, M_KS, M_PARAMS, M_SPECULAR, OUT_RADIANCE, pack_lights
from raster_edu.shade.reflection import cross, dot, normalize, reflection_factors

ROW_CHUNK = 2  # image rows per unit of parallel work (a pixel costs hundreds of paths)
ROULETTE_AFTER = 3  # bounces before Russian roulette may end a path
MAX_BOUNCES = 64  # a path this long carries nothing a float can hold


GOLDEN = np.uint64(0x9E3779B97F4A7C15)


@helper(inline=True)
def _finalise(x):
    """SplitMix64's output function: a bijection of 64-bit integers that mixes every bit."""
    x = (x ^ (x >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    x = (x ^ (x >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return x ^ (x >> np.uint64(31))


@helper(inline=True)
def random_unit(a, b, c):
    """A number in [0, 1) from three non-negative integers, every pair of dimensions independent."""
    x = _finalise(np.uint64(a) * GOLDEN + GOLDEN)
    x = _finalise(x + np.uint64(b) * GOLDEN + GOLDEN)
    x = _finalise(x + np.uint64(c) * GOLDEN + GOLDEN)
    return np.float64(x >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@helper
def cosine_direction(n, u1, u2):
    """A direction about unit ``n`` with density ``(N·l)/π`` (Malley's method: a uniform point
    on the unit disc, lifted onto the hemisphere)."""
    r, phi = np.sqrt(u1), 2.0 * np.pi * u2
    x, y = r * np.cos(phi), r * np.sin(phi)
    z = np.sqrt(larger(0.0, 1.0 - u1))
    helper_axis = (1.0, 0.0, 0.0) if abs(n[0]) < 0.9 else (0.0, 1.0, 0.0)
    t = normalize(cross(helper_axis, n))
    b = cross(n, t)
    return (x * t[0] + y * b[0] + z * n[0], x * t[1] + y * b[1] + z * n[1], x * t[2] + y * b[2] + z * n[2])


@helper
def brdf_cosine(model, material, n, l, v):
    """``π · f(l, v) · max(N·l, 0)`` per channel: the model's two factors weighted by
    ``kd·C`` and ``ks·S`` (what the lighting equation multiplies a light's intensity by)."""
    diffuse, specular = reflection_factors(model, n, l, v, material[M_PARAMS:])
    kd, ks = material[M_KD] * diffuse, material[M_KS] * specular
    return (
        kd * material[M_COLOR] + ks * material[M_SPECULAR],
        kd * material[M_COLOR + 1] + ks * material[M_SPECULAR + 1],
        kd * material[M_COLOR + 2] + ks * material[M_SPECULAR + 2],
    )


@helper
def emitter_sample(world, emitters, u0, u1, u2, p, stack):
    """Next-event estimation towards the emissive triangles: ``(l, radiance, pdf_solid_angle)``
    of one point chosen by power, or a zero pdf when it is hidden or faces away."""
    faces_of, cdf, emission = emitters
    if faces_of.shape[0] == 0:
        return (0.0, 0.0, 1.0), (0.0, 0.0, 0.0), 0.0
    k = smaller(np.searchsorted(cdf, u0 * cdf[-1], side="right"), faces_of.shape[0] - 1)
    chosen = cdf[k] - (cdf[k - 1] if k > 0 else 0.0)
    face = faces_of[k]
    vertices, faces, face_material, offset = world[5], world[7], world[8], world[15]
    a, b, c = vertices[faces[face, 0]], vertices[faces[face, 1]], vertices[faces[face, 2]]
    if u1 + u2 > 1.0:  # fold the unit square onto the triangle: a uniform point on it
        u1, u2 = 1.0 - u1, 1.0 - u2
    q = (
        a[0] + u1 * (b[0] - a[0]) + u2 * (c[0] - a[0]),
        a[1] + u1 * (b[1] - a[1]) + u2 * (c[1] - a[1]),
        a[2] + u1 * (b[2] - a[2]) + u2 * (c[2] - a[2]),
    )
    e1 = (b[0] - a[0], b[1] - a[1], b[2] - a[2])
    e2 = (c[0] - a[0], c[1] - a[1], c[2] - a[2])
    front = cross(e1, e2)
    area2 = np.sqrt(dot(front, front))
    to = (q[0] - p[0], q[1] - p[1], q[2] - p[2])
    distance2 = dot(to, to)
    distance = np.sqrt(distance2)
    l = (to[0] / distance, to[1] / distance, to[2] / distance)
    cos_light = -dot(front, l) / area2  # emission leaves the front (counter-clockwise) side only
    if cos_light <= 0.0 or area2 == 0.0:
        return l, (0.0, 0.0, 0.0), 0.0
    blocker = nearest_hit(world, p, l, 0.0, distance - 2.0 * offset, stack)[0]
    if blocker >= 0:
        return l, (0.0, 0.0, 0.0), 0.0
    row = face_material[face]
    pdf_area = (chosen / cdf[-1]) / (0.5 * area2)
    return l, (emission[row, 0], emission[row, 1], emission[row, 2]), pdf_area * distance2 / cos_light


@helper
def trace_path(world, lighting, emitters, textures, o, d, length, seed, flat, scratch):
    """The radiance one path from the eye brings back, and its first hit ``(rgb, face, t, u, v)``.

    ``textures``: the world's texture maps, looked up at every hit as the Whitted tracer does
    (base level, :mod:`raster_edu.raytrace.texturing`), or ``None`` for a world without maps
    (then no texture code is compiled). ``scratch = (terms, bvh stack, textured material row)``.
    """
    terms, stack, textured_row = scratch
    materials, offset, emission = world[12], world[15], emitters[2]
    n_triangles = world[7].shape[0]
    weight = (1.0, 1.0, 1.0)
    total = (0.0, 0.0, 0.0)
    first = (-1, length, 0.0, 0.0)
    t_max = length
    for bounce in range(MAX_BOUNCES):
        face, t, u, v = nearest_hit(world, o, d, 0.0, t_max, stack)
        if bounce == 0:
            first = (face, t, u, v)
        if face < 0:
            break
        p, n, n_geometric, row = surface(world, face, o, d, t, u, v, flat)
        material, model = materials[row], world[16][row]
        if textures is not None:  # decided when compiling, as in the Whitted tracer
            material, n = hit_material(textures, materials, face, u, v, row, model, n, flat, textured_row)
        front = dot(d, n_geometric) < 0.0
        if front and (bounce == 0 or face >= n_triangles):  # found by this path, not by NEE
            total = (
                total[0] + weight[0] * emission[row, 0],
                total[1] + weight[1] * emission[row, 1],
                total[2] + weight[2] * emission[row, 2],
            )
        # Every surface reflects on both sides: turn the normals towards the incoming path.
        if not front:
            n_geometric = (-n_geometric[0], -n_geometric[1], -n_geometric[2])
        if dot(n, n_geometric) < 0.0:
            n = (-n[0], -n[1], -n[2])
        view = (-d[0], -d[1], -d[2])
        lift = (
            p[0] + offset * n_geometric[0],
            p[1] + offset * n_geometric[1],
            p[2] + offset * n_geometric[2],
        )
        # the [[lights]], with shadow rays, as the Whitted tracer lights a hit (no ambient)
        direct = local_color(world, lighting, lift, n, n_geometric, view, material, model, terms, stack)
        h = 4 * bounce
        u0, u1, u2 = random_unit(seed, h, 1), random_unit(seed, h, 2), random_unit(seed, h, 3)
        l, radiance, pdf = emitter_sample(world, emitters, u0, u1, u2, lift, stack)
        if pdf > 0.0 and dot(l, n_geometric) > 0.0:
            f = brdf_cosine(model, material, n, l, view)
            direct = (
                direct[0] + f[0] * radiance[0] / (np.pi * pdf),
                direct[1] + f[1] * radiance[1] / (np.pi * pdf),
                direct[2] + f[2] * radiance[2] / (np.pi * pdf),
            )
        total = (
            total[0] + weight[0] * direct[0],
            total[1] + weight[1] * direct[1],
            total[2] + weight[2] * direct[2],
        )
        # carry on: a cosine-weighted bounce about the shading normal
        d = cosine_direction(n, random_unit(seed, h + 1, 4), random_unit(seed, h + 1, 5))
        cos_out = dot(d, n)
        if cos_out <= 0.0 or dot(d, n_geometric) <= 0.0:
            break
        f = brdf_cosine(model, material, n, d, view)
        weight = (weight[0] * f[0] / cos_out, weight[1] * f[1] / cos_out, weight[2] * f[2] / cos_out)
        if bounce >= ROULETTE_AFTER:
            keep = smaller(larger(larger(weight[0], weight[1]), weight[2]), 0.95)
            if random_unit(seed, h + 2, 6) >= keep:
                break
            weight = (weight[0] / keep, weight[1] / keep, weight[2] / keep)
        o, t_max = lift, np.inf
    return total, first[0], first[1], first[2], first[3]


@kernel
def path_rows(start, stop, row0, camera, world, lighting, emitters, textures, k, flat, out, scratch):
    """Image rows ``[row0 + start, row0 + stop)``: each pixel's mean radiance over ``k × k``
    stratified paths, its squared standard error, and the centre ray's depth, face and
    barycentrics (scratch slot ``start // ROW_CHUNK``)."""
    clip_from_world, world_from_clip, width, height = camera
    mean, error2, depth, face_id, bary = out
    slot = start // ROW_CHUNK
    own = (scratch[0][slot], scratch[1][slot], scratch[2][slot])
    stack = own[1]
    n = k * k
    for row in range(row0 + start, row0 + stop):
        window_row = height - 1 - row
        for col in range(width):
            pixel = row * width + col
            s1 = (0.0, 0.0, 0.0)
            s2 = (0.0, 0.0, 0.0)
            for sample in range(n):
                seed = pixel * n + sample
                jx = (sample % k + random_unit(seed, 0, 7)) / k
                jy = (sample // k + random_unit(seed, 0, 8)) / k
                o, d, length = camera_ray(
                    world_from_clip, 2.0 * (col + jx) / width - 1.0, 2.0 * (window_row + jy) / height - 1.0
                )
                rgb = trace_path(world, lighting, emitters, textures, o, d, length, seed, flat, own)[0]
                s1 = (s1[0] + rgb[0], s1[1] + rgb[1], s1[2] + rgb[2])
                s2 = (s2[0] + rgb[0] * rgb[0], s2[1] + rgb[1] * rgb[1], s2[2] + rgb[2] * rgb[2])
            for c in range(3):
                m = s1[c] / n
                mean[row, col, c] = m
                # the sample variance over n, the squared error of the mean (0 for one sample)
                error2[row, col, c] = larger(s2[c] / n - m * m, 0.0) / larger(n - 1, 1)
            o, d, length = camera_ray(
                world_from_clip, 2.0 * (col + 0.5) / width - 1.0, 2.0 * (window_row + 0.5) / height - 1.0
            )
            face, t, u, v = nearest_hit(world, o, d, 0.0, length, stack)
            face_id[row, col] = face
            if face < 0:
                depth[row, col] = 1.0
            else:
                depth[row, col] = window_depth(
                    clip_from_world, (o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2])
                )
                bary[row, col, 0], bary[row, col, 1], bary[row, col, 2] = 1.0 - u - v, u, v


def _emitters(world, objects) -> tuple:
    """``(faces, power cdf, emission per material row)`` of the emissive triangles."""
    emission = np.array([material["emission"] for obj in objects for material in obj.materials], dtype=float)
    emission = emission.reshape(-1, 3)
    faces = world.faces
    if len(faces) == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(1), emission
    v = world.vertices
    areas = 0.5 * np.linalg.norm(
        np.cross(v[faces[:, 1]] - v[faces[:, 0]], v[faces[:, 2]] - v[faces[:, 0]]), axis=1
    )
    power = areas * emission[world.face_material].sum(axis=1)
    glowing = np.nonzero(power > 0.0)[0]
    if len(glowing) == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(1), emission
    return glowing.astype(np.int64), np.cumsum(power[glowing]), emission


def path_trace(scene: Scene, progress: bool = True) -> tuple[np.ndarray, np.ndarray, Fragments]:
    """``(radiance (H, W, 3), standard error (H, W, 3), Fragments)`` of the scene, path-traced
    with ``[render] samples`` paths per pixel (a k × k stratified grid)."""
    objects = scene_objects(scene)
    world = build_world(objects, scene.render["model"])
    textures = traced_textures(objects, world, scene.base_dir, material_sections(scene, len(objects)))
    _, lights = pack_lights(scene.lights)
    lighting = (np.zeros(3), lights, OUT_RADIANCE, True)
    emitters = _emitters(world, objects)
    width, height = scene.size
    clip_from_world = scene.projection_matrix() @ scene.view_matrix()
    camera = (clip_from_world, np.linalg.inv(clip_from_world), width, height)
    k = int(round(np.sqrt(scene.render["samples"])))
    out = (
        np.zeros((height, width, 3)),
        np.zeros((height, width, 3)),
        np.ones((height, width)),
        np.full((height, width), -1, dtype=np.int32),
        np.zeros((height, width, 3)),
    )
    band = 8 * ROW_CHUNK  # rows between progress-bar updates
    chunks = -(-band // ROW_CHUNK)
    scratch = (
        np.zeros((chunks, 3, SCRATCH_ROW)),
        traversal_stack(world.bvh, chunks),
        np.zeros((chunks, world.materials.shape[1])),  # a textured hit's material
    )
    flat = scene.render["shading"] == "flat"  # flat: the face normal; else the interpolated one
    args = (camera, world.kernel_args(), lighting, emitters, textures, k, flat, out, scratch)
    for row0 in progress_bar(
        range(0, height, band), desc="path tracing", unit="band", disable=not progress, leave=False
    ):
        run_chunks(path_rows, min(band, height - row0), ROW_CHUNK, row0, *args)
    mean, error2, depth, face_id, bary = out
    return mean, np.sqrt(error2), Fragments(face_id, depth, bary)
