"""Whitted ray tracing: the colour of a pixel is the colour its ray brings back.

At the first surface a ray meets, the colour is (Whitted 1980, in the form the course uses)

    c = (1 − kr − kt) · local + kr · trace(reflected)
        + kt · (F · trace(reflected) + (1 − F) · trace(refracted))

- ``local``: the lighting equation at the hit, by the rasterizer's own functions
  (:func:`raster_edu.shade.lighting.light_sample`, ``ambient_term``, ``add_light``,
  ``output_of_terms``), its ``shadow_l`` from a *shadow ray* towards each light (or area-light
  sample) instead of a shadow map: the product of the transparencies of what lies in between;
- ``kr`` (``reflectivity``) and ``kt`` (``transparency``): material keys;
- the reflected ray mirrors the incoming one about the normal; the refracted one bends by
  Snell's law; ``F`` is the Fresnel reflectance (exact, or Schlick's), 1 at total internal
  reflection (:mod:`raster_edu.raytrace.optics`);
- inside a transparent material the light fades as ``exp(−absorption · distance)`` (Beer-Lambert).

The recursion is a loop over a small stack of pending rays, each carrying the weight its
ancestors gave it (the formula is linear, so the weighted sum equals the recursion). Rays stop at
``max_depth`` bounces (a deeper ray would bring back black); a ray that leaves the scene brings
back the background colour.

Pixels: ``samples = k²`` rays through a k×k grid of cells in each pixel, each at a jittered
point of its cell (a fixed hash of the pixel and the cell: deterministic), averaged; one sample
is the pixel centre. ``depth``, ``face_id`` and the barycentrics come from the centre ray.
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.scalars import smaller
from raster_edu.core.workers import helper, kernel
from raster_edu.raytrace.optics import fresnel_weight, mirror, refract
from raster_edu.raytrace.packets import P_D, P_FACE, P_O, P_T, P_T_MAX, P_U, P_V, TILE, set_ray, trace_packet
from raster_edu.raytrace.rays import (
    camera_ray,
    nearer_shape,
    nearest_hit,
    surface,
    transmittance,
    window_depth,
)
from raster_edu.raytrace.texturing import hit_material
from raster_edu.raytrace.world import O_ABSORPTION, O_F0, O_IOR, O_REFLECTIVITY, O_TRANSPARENCY
from raster_edu.shade.lighting import add_light, ambient_term, light_sample, output_of_terms
from raster_edu.shade.reflection import dot

# Columns of a pending ray (a row of the ray stack).
R_ORIGIN, R_DIRECTION, R_WEIGHT = 0, 3, 6  # 3 values each
R_DEPTH, R_MEDIUM, R_PARENT, R_KIND = 9, 10, 11, 12
RAY_WIDTH = 13
PRIMARY, REFLECTED, REFRACTED = 0, 1, 2  # R_KIND
UNKNOWN = -2  # the face of a primary hit not found yet (trace_tree's ``first_hit``)

# Columns of the ray log that explain reads (one row per ray traced, see trace_tree).
G_PARENT, G_KIND, G_DEPTH, G_SAMPLE = 0, 1, 2, 3
G_ORIGIN, G_DIRECTION, G_WEIGHT = 4, 7, 10  # 3 values each
G_FACE, G_T = 13, 14
G_POINT, G_NORMAL = 15, 18  # 3 values each
G_TERMS = 21  # 9 values: ambient, diffuse, specular (RGB each)
G_LOCAL = 30  # 3 values: the local view (output_of_terms)
G_KR, G_KT, G_FRESNEL, G_N1, G_N2, G_COS_I, G_COS_T = 33, 34, 35, 36, 37, 38, 39
G_ADDED = 40  # 3 values: what this ray added to the pixel
LOG_WIDTH = 43


LOW32 = np.uint64(0xFFFFFFFF)
HALF = np.uint64(32)


@helper(inline=True)
def _add64(a, b):
    """``(a + b) mod 2**64`` of two uint64, summed in 32-bit halves: no step overflows, so the
    plain-Python run (``NUMBA_DISABLE_JIT=1``) gives the same bits without numpy's overflow
    warnings."""
    low = (a & LOW32) + (b & LOW32)
    high = ((a >> HALF) + (b >> HALF) + (low >> HALF)) & LOW32
    return (high << HALF) | (low & LOW32)


@helper(inline=True)
def _mul64(a, b):
    """``(a · b) mod 2**64`` of two uint64 from 32-bit halves (``a_lo·b_lo`` fits in 64 bits;
    of the cross terms only their low 32 bits reach the product)."""
    a_lo, a_hi, b_lo, b_hi = a & LOW32, a >> HALF, b & LOW32, b >> HALF
    low = a_lo * b_lo
    cross = ((a_hi * b_lo) & LOW32) + ((a_lo * b_hi) & LOW32) + (low >> HALF)
    return ((cross & LOW32) << HALF) | (low & LOW32)


@helper  # a call, not pasted into each caller: its 32-bit halves are long to compile
def unit_hash(a, b, c):
    """A number in [0, 1) from three integers (SplitMix64's mixer): the jitter of a sample, the
    same on every run (arithmetic modulo 2**64)."""
    x = _add64(
        _mul64(np.uint64(a), np.uint64(0x9E3779B97F4A7C15)),
        _mul64(np.uint64(b), np.uint64(0xBF58476D1CE4E5B9)),
    )
    x = _add64(x, np.uint64(c)) ^ (x >> np.uint64(31))
    x = _mul64(x, np.uint64(0x94D049BB133111EB))
    x = x ^ (x >> np.uint64(29))
    return np.float64(x >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@helper
def local_color(world, lighting, p, n, n_geometric, v, material, model, terms, stack):
    """The lighting equation at a hit (the ``output`` view of it) for the packed ``material`` of
    reflection model ``model``, with shadow rays if on.

    A shadow ray starts a hair off the surface (``offset``, on the light's side of the true
    surface) so that it does not hit the surface it starts on."""
    ambient, lights, output, shadows_on = lighting
    offset = world[15]
    ambient_term(material, ambient, terms)
    for i in range(lights.shape[0]):
        light = lights[i]
        l, distance, att, spot, diffuse, specular = light_sample(light, p, n, v, material, model)
        if att * spot == 0.0 or (diffuse == 0.0 and specular == 0.0):
            continue
        shadow = 1.0
        if shadows_on:
            side = offset if dot(n_geometric, l) >= 0.0 else -offset
            o = (p[0] + side * n_geometric[0], p[1] + side * n_geometric[1], p[2] + side * n_geometric[2])
            shadow = transmittance(world, o, l, distance - 2.0 * offset, stack)
        add_light(light, att * spot * shadow, diffuse, specular, material, terms)
    return output_of_terms(output, n, terms)


@helper(inline=True)
def _push(rays, top, o, d, w, depth, medium, parent, kind):
    for k in range(3):
        rays[top, R_ORIGIN + k], rays[top, R_DIRECTION + k], rays[top, R_WEIGHT + k] = o[k], d[k], w[k]
    rays[top, R_DEPTH], rays[top, R_MEDIUM], rays[top, R_PARENT], rays[top, R_KIND] = (
        depth,
        medium,
        parent,
        kind,
    )
    return top + 1


@helper
def trace_tree(world, lighting, options, textures, o, d, length, sample, scratch, first_hit):
    """The colour one primary ray brings back, and its first hit: ``(rgb, face, t, u, v)``.

    ``textures``: the world's maps (:func:`raster_edu.raytrace.texturing.traced_textures`; ``None``
    without any). ``scratch = (terms, bvh stack, ray stack, log, log count, material row)``; with
    a log of ≥ 1 rows every ray traced is written to it (:data:`LOG_WIDTH` columns, ``G_*``) for
    explain; the material row holds a textured hit's material.
    ``first_hit``: the primary ray's ``(face, t, u, v)`` if already found (by its tile's
    packet), face :data:`UNKNOWN` if it is still to be traced.
    """
    terms, stack, rays, log, logged, textured_row = scratch
    max_depth, fresnel, flat, whitted, background = options[1], options[2], options[3], options[4], options[5]
    optics, offset = world[13], world[15]
    top = _push(rays, 0, o, d, (1.0, 1.0, 1.0), 0, -1, -1, PRIMARY)
    color = (0.0, 0.0, 0.0)
    first = (-1, length, 0.0, 0.0)
    while top > 0:
        top -= 1
        o = (rays[top, 0], rays[top, 1], rays[top, 2])
        d = (rays[top, 3], rays[top, 4], rays[top, 5])
        w = (rays[top, 6], rays[top, 7], rays[top, 8])
        depth, medium = np.int64(rays[top, R_DEPTH]), np.int64(rays[top, R_MEDIUM])
        me = logged[0]
        if me < log.shape[0]:
            logged[0] += 1
            log[me, :] = 0.0
            log[me, G_PARENT], log[me, G_KIND], log[me, G_DEPTH] = (
                rays[top, R_PARENT],
                rays[top, R_KIND],
                depth,
            )
            log[me, G_SAMPLE] = sample
            for k in range(3):
                log[me, G_ORIGIN + k], log[me, G_DIRECTION + k], log[me, G_WEIGHT + k] = o[k], d[k], w[k]
        if depth == 0 and first_hit[0] != UNKNOWN:
            face, t, u, v = first_hit
        else:
            face, t, u, v = nearest_hit(world, o, d, 0.0, length if depth == 0 else np.inf, stack)
        if depth == 0:
            first = (face, t, u, v)
        if face < 0:
            added = (w[0] * background[0], w[1] * background[1], w[2] * background[2])
            if depth == 0:
                added = (0.0, 0.0, 0.0)  # the frame's background fills this pixel
            color = (color[0] + added[0], color[1] + added[1], color[2] + added[2])
            if me < log.shape[0]:
                log[me, G_FACE] = -1.0
                log[me, G_ADDED], log[me, G_ADDED + 1], log[me, G_ADDED + 2] = added
            continue
        p, n, n_geometric, row = surface(world, face, o, d, t, u, v, flat)
        if medium >= 0:  # Beer-Lambert on the way through the material the ray travelled in
            w = (
                w[0] * np.exp(-optics[medium, O_ABSORPTION] * t),
                w[1] * np.exp(-optics[medium, O_ABSORPTION + 1] * t),
                w[2] * np.exp(-optics[medium, O_ABSORPTION + 2] * t),
            )
        material, model = world[12][row], world[16][row]
        if textures is not None:  # decided when compiling: an untextured world has no texture code
            material, n = hit_material(textures, world[12], face, u, v, row, model, n, flat, textured_row)
        local = local_color(
            world, lighting, p, n, n_geometric, (-d[0], -d[1], -d[2]), material, model, terms, stack
        )
        kr, kt = (optics[row, O_REFLECTIVITY], optics[row, O_TRANSPARENCY]) if whitted else (0.0, 0.0)
        # Turn the normals to the side the ray comes from; a ray hitting the back of the true
        # surface is leaving the material.
        entering = dot(d, n_geometric) < 0.0
        facing = 1.0 if entering else -1.0
        ng = (facing * n_geometric[0], facing * n_geometric[1], facing * n_geometric[2])
        ns = n if dot(n, d) < 0.0 else (-n[0], -n[1], -n[2])
        n1, n2 = (1.0, optics[row, O_IOR]) if entering else (optics[row, O_IOR], 1.0)
        cos_i = -dot(d, ns)
        bent, cos_t, f = (0.0, 0.0, 0.0), -1.0, 0.0
        if kt > 0.0:
            bent, cos_t = refract(d, ns, n1 / n2)
            f = fresnel_weight(fresnel, cos_i, cos_t, n1 / n2, optics[row, O_F0])
        hit = (o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2])
        if depth < max_depth:
            w_refract = (w[0] * kt * (1.0 - f), w[1] * kt * (1.0 - f), w[2] * kt * (1.0 - f))
            if kt > 0.0 and cos_t >= 0.0 and f < 1.0:
                below = (hit[0] - offset * ng[0], hit[1] - offset * ng[1], hit[2] - offset * ng[2])
                top = _push(
                    rays, top, below, bent, w_refract, depth + 1, row if entering else -1, me, REFRACTED
                )
            share = kr + kt * f
            if share > 0.0:
                above = (hit[0] + offset * ng[0], hit[1] + offset * ng[1], hit[2] + offset * ng[2])
                w_reflect = (w[0] * share, w[1] * share, w[2] * share)
                top = _push(rays, top, above, mirror(d, ns), w_reflect, depth + 1, medium, me, REFLECTED)
        keep = 1.0 - kr - kt
        added = (w[0] * keep * local[0], w[1] * keep * local[1], w[2] * keep * local[2])
        color = (color[0] + added[0], color[1] + added[1], color[2] + added[2])
        if me < log.shape[0]:
            log[me, G_FACE], log[me, G_T] = face, t
            for k in range(3):
                log[me, G_POINT + k], log[me, G_NORMAL + k], log[me, G_LOCAL + k] = p[k], n[k], local[k]
                log[me, G_ADDED + k] = added[k]
                for term in range(3):
                    log[me, G_TERMS + 3 * term + k] = terms[term, k]
            log[me, G_KR], log[me, G_KT], log[me, G_FRESNEL] = kr, kt, f
            log[me, G_N1], log[me, G_N2], log[me, G_COS_I], log[me, G_COS_T] = n1, n2, cos_i, cos_t
    return color, first[0], first[1], first[2], first[3]


@helper
def primary_tile(world, world_from_clip, width, height, row, rows, col, cols, rays, stack):
    """The rays through the centres of image pixels ``[row, row + rows) × [col, col + cols)``
    (row 0 = top) into the packet ``rays``, pixel ``p`` of the block (row by row) in column
    ``p``, and their nearest triangle hits (:func:`raster_edu.raytrace.packets.trace_packet`)."""
    for p in range(rows * cols):
        window_row = height - 1 - (row + p // cols)  # window y points up, image row 0 is the top
        x_ndc = 2.0 * (col + p % cols + 0.5) / width - 1.0
        y_ndc = 2.0 * (window_row + 0.5) / height - 1.0
        o, d, length = camera_ray(world_from_clip, x_ndc, y_ndc)
        set_ray(rays, p, o, d, length)
    trace_packet(world[0], world[1], world[2], world[3], world[4], rays, rows * cols, stack)


@kernel
def trace_rows(start, stop, camera, world, lighting, options, textures, out, scratch):
    """Rows ``[start, stop)`` of ``out``: every pixel's colour, window depth, face and barycentrics.

    camera : ``(clip_from_world, world_from_clip, width, height, row0, col0, columns)``; ``out``
        row ``i``, column ``j`` is image pixel ``(row0 + i, col0 + j)`` (a whole frame: 0, 0,
        width; explain: one pixel)
    options : ``(k, max_depth, fresnel, flat, whitted, background, chunk, shade)``; without
        ``shade`` only the first hit is found (the depth and face-id views need no more)
    textures : the world's texture maps, or ``None`` (see :func:`trace_tree`)
    out : ``(color (·, ·, 3), depth, face_id, bary (·, ·, 3))``
    scratch : per-chunk ``(terms, bvh stacks, ray stacks)``, then ``(log, log count)``, then
        per-chunk packets (:func:`raster_edu.raytrace.packets.packet_scratch`) and material rows

    The rays through the pixel centres go in tiles of TILE × TILE, one packet each; the
    jittered rays of ``samples > 1`` one by one.
    """
    clip_from_world, world_from_clip, width, height, row0, col0, columns = camera
    k, chunk, shade = options[0], options[6], options[7]
    color, depth, face_id, bary = out
    slot = start // chunk
    own = (scratch[0][slot], scratch[1][slot], scratch[2][slot], scratch[3], scratch[4], scratch[6][slot])
    rays = scratch[5][slot]
    cell, scale = 1.0 / k, 1.0 / (k * k)
    for tile_row in range(start, stop, TILE):
        rows = smaller(TILE, stop - tile_row)
        for tile_col in range(col0, col0 + columns, TILE):
            cols = smaller(TILE, col0 + columns - tile_col)
            primary_tile(
                world, world_from_clip, width, height, row0 + tile_row, rows, tile_col, cols, rays, own[1]
            )
            for p in range(rows * cols):
                i, col = tile_row + p // cols, tile_col + p % cols
                o = (rays[P_O, p], rays[P_O + 1, p], rays[P_O + 2, p])
                d = (rays[P_D, p], rays[P_D + 1, p], rays[P_D + 2, p])
                length = rays[P_T_MAX, p]
                first_hit = nearer_shape(
                    world, o, d, 0.0, np.int64(rays[P_FACE, p]), rays[P_T, p], rays[P_U, p], rays[P_V, p]
                )
                r, g, b = 0.0, 0.0, 0.0
                for sample in range(k * k if shade else 0):
                    if k == 1:  # the pixel centre, whose first hit the packet found
                        o_s, d_s, length_s, hit_s = o, d, length, first_hit
                    else:
                        pixel = (row0 + i) * width + col
                        jx = (sample % k + unit_hash(pixel, sample, 0)) * cell
                        jy = (sample // k + unit_hash(pixel, sample, 1)) * cell
                        x_ndc = 2.0 * (col + jx) / width - 1.0
                        y_ndc = 2.0 * (height - 1 - (row0 + i) + jy) / height - 1.0
                        o_s, d_s, length_s = camera_ray(world_from_clip, x_ndc, y_ndc)
                        hit_s = (UNKNOWN, length_s, 0.0, 0.0)
                    rgb = trace_tree(
                        world, lighting, options, textures, o_s, d_s, length_s, sample, own, hit_s
                    )[0]
                    r, g, b = r + rgb[0], g + rgb[1], b + rgb[2]
                face, t, u, v = first_hit  # the buffers come from the ray through the pixel centre
                j = col - col0
                color[i, j, 0], color[i, j, 1], color[i, j, 2] = r * scale, g * scale, b * scale
                face_id[i, j] = face
                if face < 0:
                    depth[i, j] = 1.0
                    bary[i, j, 0], bary[i, j, 1], bary[i, j, 2] = 0.0, 0.0, 0.0
                else:
                    hit = (o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2])
                    depth[i, j] = window_depth(clip_from_world, hit)
                    bary[i, j, 0], bary[i, j, 1], bary[i, j, 2] = 1.0 - u - v, u, v
