"""Lights and the lighting equation.

    c = ka·I_a·C + Σ_l att_l · spot_l · shadow_l · I_l · (kd·C·diffuse_l + ks·S·specular_l)

clamped to [0, 1] for display. ``diffuse_l`` and ``specular_l`` come from the reflection model
(:mod:`raster_edu.shade.reflection`), ``shadow_l`` from the light's shadow map
(:mod:`raster_edu.shade.shadows`; 1 without shadows). Kernels receive lights and materials as flat
float64 rows; the ``L_*`` and ``M_*`` constants name their columns. :func:`pack_lights` and
:func:`pack_material` build them; :func:`pack_materials` packs one material per object, with each
object's reflection model, as a :class:`Materials` table.

Lights
------
- directional: ``L = −direction`` everywhere, no falloff.
- point: ``att = 1/(c + l·d + q·d²)``; ``attenuation = "inverse-square"`` is ``1/d²``.
- spot: a point light whose *spot factor* is 1 inside the inner cone, 0 outside the outer cone
  and a smoothstep of ``cos θ`` between them (θ = angle between the spot's axis and −L).
- area: a rectangle sampled on a k×k grid of cell centres (a deterministic stratified
  pattern; ``samples = k²``). Each sample is a point light at the cell centre carrying
  ``1/k²`` of the light's colour·intensity (the intensity is the whole panel's, not per unit
  area, so changing ``samples`` or ``size`` keeps the total the same) and emitting like a
  Lambertian panel: its spot factor is ``max(cos θ_e, 0)``, θ_e between the panel normal and
  the direction to the lit point; nothing is emitted behind the panel. With one sample an area
  light is a point light at its centre times that emission cosine.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from raster_edu.core.scalars import clamp, larger
from raster_edu.core.vec import dot, inverse_length, normalize
from raster_edu.core.workers import helper
from raster_edu.shade.microfacet import metallic_material
from raster_edu.shade.reflection import MODELS, material_params, reflection_factors
from raster_edu.shade.shadows import light_views, visibility

# Light types (ambient lights are summed into one I_a before kernels run).
DIRECTIONAL, POINT, SPOT, AREA_SAMPLE = 0, 1, 2, 3
LIGHT_TYPES = {"directional": DIRECTIONAL, "point": POINT, "spot": SPOT, "area": AREA_SAMPLE}
INVERSE_SQUARE = (0.0, 0.0, 1.0)  # 1 / (0 + 0·d + 1·d²)

# Columns of a packed light row.
L_TYPE = 0
L_COLOR = 1  # 3 values: color · intensity (an area sample's share of it)
L_POSITION = 4  # 3 values
L_DIRECTION = 7  # 3 values: unit direction the light travels (spot axis, area panel normal)
L_ATTENUATION = 10  # 3 values: constant, linear, quadratic
L_CONE = 13  # 2 values: cos(inner half-angle), cos(outer half-angle)
L_SOURCE = 15  # index of the scene light this row comes from (an area light gives several rows)
L_SHADOW = 16  # 2 values: first shadow map, number of maps (−1, 0: no shadow)
L_WIDTH = 18
# Smallest falloff denominator (see attenuation): a point on the light is bright, not 1/0.
MIN_FALLOFF = 1e-12

# Layout of a packed material.
M_COLOR = 0  # 3 values: C
M_SPECULAR = 3  # 3 values: S
M_KA, M_KD, M_KS = 6, 7, 8
M_PARAMS = 9  # the reflection model's parameter vector starts here

# What the lighting kernels return at each evaluation point (see :func:`shade`).
OUT_COLOR, OUT_RADIANCE, OUT_AMBIENT, OUT_DIFFUSE, OUT_SPECULAR, OUT_NORMALS = range(6)


def attenuation_coefficients(value) -> np.ndarray:
    """``[c, l, q]`` from a validated scene value (a list or ``"inverse-square"``)."""
    return np.array(INVERSE_SQUARE if value == "inverse-square" else value, dtype=float)


def area_frame(light: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(normal, right, up)`` unit axes of an area light's rectangle.

    ``up`` is the given up vector made perpendicular to the normal; ``right = up × normal``, so a
    panel facing +z with up +y has right = +x. ``size = [w, h]`` runs along right and up.
    """
    normal = np.array(normalize(np.asarray(light["normal"], dtype=float)))
    up = np.asarray(light["up"], dtype=float)
    up = np.array(normalize(up - dot(up, normal) * normal))
    return normal, np.cross(up, normal), up


def area_samples(light: dict) -> np.ndarray:
    """``(k², 3)`` sample points of an area light: the centres of a k×k grid of equal cells,
    row by row from the bottom-left corner (deterministic; one sample is the centre)."""
    k = int(round(np.sqrt(light["samples"])))
    _, right, up = area_frame(light)
    offsets = (np.arange(k) + 0.5) / k - 0.5
    u, r = np.meshgrid(offsets * light["size"][1], offsets * light["size"][0], indexing="ij")
    return np.asarray(light["position"], dtype=float) + r.reshape(-1, 1) * right + u.reshape(-1, 1) * up


def pack_lights(lights: list[dict], only: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``(I_a (3,), rows (k, L_WIDTH))`` from validated light dicts (see :mod:`raster_edu.scene.schema`).

    ``only`` keeps just that scene light (for the ``light:N`` view). Rows carry no shadow map
    (``L_SHADOW = −1``) until :func:`assign_shadow_maps` assigns them.
    """
    ambient = np.zeros(3)
    rows = []
    for index, light in enumerate(lights):
        if only is not None and index != only:
            continue
        radiance = np.asarray(light["color"], dtype=float) * float(light["intensity"])
        if light["type"] == "ambient":
            ambient += radiance
            continue
        row = np.zeros(L_WIDTH)
        row[L_TYPE] = LIGHT_TYPES[light["type"]]
        row[L_COLOR : L_COLOR + 3] = radiance
        row[L_SOURCE] = index
        row[L_SHADOW : L_SHADOW + 2] = -1, 0
        if light["type"] == "directional":
            row[L_DIRECTION : L_DIRECTION + 3] = normalize(np.asarray(light["direction"], dtype=float))
            rows.append(row)
            continue
        row[L_ATTENUATION : L_ATTENUATION + 3] = attenuation_coefficients(light["attenuation"])
        if light["type"] == "area":
            samples = area_samples(light)
            row[L_COLOR : L_COLOR + 3] = radiance / len(samples)
            row[L_DIRECTION : L_DIRECTION + 3] = area_frame(light)[0]
            for point in samples:
                sample_row = row.copy()
                sample_row[L_POSITION : L_POSITION + 3] = point
                rows.append(sample_row)
            continue
        row[L_POSITION : L_POSITION + 3] = light["position"]
        if light["type"] == "spot":
            row[L_DIRECTION : L_DIRECTION + 3] = normalize(np.asarray(light["direction"], dtype=float))
            row[L_CONE : L_CONE + 2] = np.cos(np.radians([light["inner_deg"], light["outer_deg"]]))
        rows.append(row)
    return ambient, np.array(rows).reshape(len(rows), L_WIDTH)


def assign_shadow_maps(rows: np.ndarray, centre, radius: float, size: int) -> list:
    """Give each packed light its shadow map(s): fills ``L_SHADOW`` of ``rows`` in place and
    returns the list of :class:`raster_edu.shade.shadows.LightView` the indices refer to."""
    views = []
    for row in rows:
        kind = {DIRECTIONAL: "directional", SPOT: "spot"}.get(int(row[L_TYPE]), "cube")
        half_angle = float(np.degrees(np.arccos(np.clip(row[L_CONE + 1], -1.0, 1.0))))
        position, direction = row[L_POSITION : L_POSITION + 3], row[L_DIRECTION : L_DIRECTION + 3]
        light_maps = light_views(kind, position, direction, half_angle, centre, radius, size)
        row[L_SHADOW : L_SHADOW + 2] = len(views), len(light_maps)
        views.extend(light_maps)
    return views


def pack_material(material: dict, params: np.ndarray) -> np.ndarray:
    """The flat material vector ``[C, S, ka, kd, ks, params...]`` from a validated material dict."""
    head = np.concatenate(
        [material["color"], material["specular_color"], [material["ka"], material["kd"], material["ks"]]]
    )
    return np.concatenate([head, params]).astype(np.float64)


class Materials(NamedTuple):
    """The materials of a render, one row per object (``[[objects]]`` order; one row in a
    one-object scene). A face finds its row through the mesh's ``face_material``.

    packed : (k, M_PARAMS + N_PARAMS) float64, rows of :func:`pack_material`
    model : (k,) int64, the reflection model of each row (an id of
        :data:`raster_edu.shade.reflection.MODELS`), so one image can set models side by side
    """

    packed: np.ndarray
    model: np.ndarray


def pack_materials(materials: list[tuple[dict, str]]) -> Materials:
    """The :class:`Materials` table of validated ``(material, model name)`` pairs, one per object
    (:meth:`raster_edu.scene.schema.Scene.object_materials`); ``metallic`` is applied here
    (:func:`raster_edu.shade.microfacet.metallic_material`)."""
    rows, models = [], []
    for material, model in materials:
        lit = metallic_material(material)
        rows.append(pack_material(lit, material_params(model, lit)))
        models.append(MODELS[model])
    return Materials(np.array(rows, dtype=np.float64), np.array(models, dtype=np.int64))


@helper(inline=True)
def light_direction(light, p):
    """``(L, distance)``: unit vector from ``p`` towards the light, and how far away it is
    (``inf`` for a directional light, whose ``L = −direction`` is the same everywhere)."""
    if light[L_TYPE] == DIRECTIONAL:
        return (-light[L_DIRECTION], -light[L_DIRECTION + 1], -light[L_DIRECTION + 2]), np.inf
    to_light = (light[L_POSITION] - p[0], light[L_POSITION + 1] - p[1], light[L_POSITION + 2] - p[2])
    squared = dot(to_light, to_light)
    distance = np.sqrt(squared)
    if distance == 0.0:  # p is on the light: no direction (as normalize answers)
        return (0.0, 0.0, 0.0), distance
    inverse = inverse_length(squared)  # normalize(to_light), keeping its length
    return (to_light[0] * inverse, to_light[1] * inverse, to_light[2] * inverse), distance


@helper(inline=True)
def attenuation(light, distance):
    """Distance falloff ``1 / (c + l·d + q·d²)`` of a positioned light; 1 for a directional light.

    ``[0, 0, 1]`` is the inverse-square law. The denominator is kept above MIN_FALLOFF so that a
    point sitting on the light itself is very bright rather than a division by zero.
    """
    if light[L_TYPE] == DIRECTIONAL:
        return 1.0
    c = light[L_ATTENUATION]
    lin = light[L_ATTENUATION + 1]
    quad = light[L_ATTENUATION + 2]
    return 1.0 / larger(c + lin * distance + quad * distance * distance, MIN_FALLOFF)


@helper(inline=True)
def cone_falloff(cos_angle, cos_inner, cos_outer):
    """A spot light's cone: 1 for ``cos θ ≥ cos(inner)``, 0 for ``cos θ ≤ cos(outer)``, and between
    them the smoothstep ``t²(3 − 2t)`` of ``t = (cos θ − cos outer) / (cos inner − cos outer)``,
    which starts and ends with zero slope so the rim of the light pool shows no edge."""
    if cos_angle >= cos_inner:
        return 1.0
    if cos_angle <= cos_outer:
        return 0.0
    t = (cos_angle - cos_outer) / (cos_inner - cos_outer)
    return t * t * (3.0 - 2.0 * t)


@helper(inline=True)
def axis_dot(light, l):
    """``direction · l``: the light's axis (spot) or panel normal (area sample) against ``l``."""
    return light[L_DIRECTION] * l[0] + light[L_DIRECTION + 1] * l[1] + light[L_DIRECTION + 2] * l[2]


@helper(inline=True)
def spot_factor(light, l):
    """How strongly a light emits towards the point that sees it in direction ``l``: the cone
    falloff of a spot, the emission cosine ``max(n_panel · −L, 0)`` of an area-light sample, 1
    otherwise."""
    kind = light[L_TYPE]
    if kind == SPOT:
        return cone_falloff(-axis_dot(light, l), light[L_CONE], light[L_CONE + 1])
    if kind == AREA_SAMPLE:
        return larger(-axis_dot(light, l), 0.0)
    return 1.0


@helper(inline=True)  # pasted in: as a call, it cost Phong shading ~5 % per light
def light_sample(light, p, n, v, material, model):
    """One light's share at one point, with every intermediate value a lesson may show.

    Returns ``(l, distance, att, spot, diffuse, specular)``: the unit vector to the light, its
    distance, the distance attenuation, the spot factor (:func:`spot_factor`) and the
    reflection model's two factors. The light adds
    ``att · spot · shadow · I_l · (kd·C·diffuse + ks·S·specular)``; the shadow factor is
    :func:`light_shadow`.
    """
    l, distance = light_direction(light, p)
    diffuse, specular = reflection_factors(model, n, l, v, material[M_PARAMS:])
    return l, distance, attenuation(light, distance), spot_factor(light, l), diffuse, specular


@helper(inline=True)
def light_shadow(light, p, n, l, shadows):
    """The fraction of ``light`` that reaches ``p`` past the mesh (its shadow map lookup).

    A light without shadow maps is answered here, without the call: passing the seven shadow
    arrays costs more than the rest of a light's share at a pixel."""
    if light[L_SHADOW] < 0:
        return 1.0
    return visibility(shadows, np.int64(light[L_SHADOW]), np.int64(light[L_SHADOW + 1]), p, n, l)


@helper(inline=True)
def ambient_term(material, ambient, out):
    """Start the three terms in ``out`` rows 0-2: ``ka·I_a·C`` in row 0, zero diffuse and specular."""
    for c in range(3):
        out[0, c] = material[M_KA] * ambient[c] * material[M_COLOR + c]
        out[1, c] = 0.0
        out[2, c] = 0.0


@helper(inline=True)
def add_light(light, reach, diffuse, specular, material, out):
    """Add one light's ``reach·I_l·(kd·C·diffuse + ks·S·specular)`` to rows 1 and 2 of ``out``;
    ``reach = att · spot · shadow``. Shared by the rasterizer's shading and the ray tracer, which
    get ``shadow`` from a shadow map or a shadow ray."""
    for c in range(3):
        scale = reach * light[L_COLOR + c]
        out[1, c] += scale * material[M_KD] * material[M_COLOR + c] * diffuse
        out[2, c] += scale * material[M_KS] * material[M_SPECULAR + c] * specular


@helper(inline=True)
def light_terms(p, n, v, material, model, ambient, lights, shadows, out):
    """The three terms of the lighting equation at one point, unclamped.

    ``out`` (at least ``(3, 3)``) receives the ambient, diffuse and specular RGB sums in its rows.
    The sums run channel by channel on scalars: no temporary arrays in a per-pixel kernel.
    """
    ambient_term(material, ambient, out)
    for i in range(lights.shape[0]):
        light = lights[i]
        l, _, att, spot, diffuse, specular = light_sample(light, p, n, v, material, model)
        if att * spot == 0.0 or (diffuse == 0.0 and specular == 0.0):
            continue  # contributes nothing: skip the shadow lookup
        add_light(light, att * spot * light_shadow(light, p, n, l, shadows), diffuse, specular, material, out)


@helper(inline=True)
def shade_with_scratch(p, n, v, material, model, ambient, lights, shadows, output, terms):
    """What ``output`` asks for at one point (an ``OUT_*`` id), as ``(r, g, b)``:

    OUT_COLOR ambient + diffuse + specular clamped to [0, 1]; OUT_RADIANCE the same sum clamped
    below only (for tone mapping, which needs values above 1); OUT_AMBIENT, OUT_DIFFUSE,
    OUT_SPECULAR one unclamped term; OUT_NORMALS the normal mapped to colours, ``(N + 1)/2``.

    ``terms`` is a ``(3, 3)`` scratch array for :func:`light_terms`: the kernels pass one per
    chunk of pixels, so that no pixel allocates (they run without reference counting, see
    :mod:`raster_edu.core.workers`). From Python, :func:`shade` is the same without it.
    """
    if output != OUT_NORMALS:
        light_terms(p, n, v, material, model, ambient, lights, shadows, terms)
    return output_of_terms(output, n, terms)


@helper(inline=True)
def output_of_terms(output, n, terms):
    """The ``output`` view (see :func:`shade_with_scratch`) of the terms :func:`light_terms` left
    in ``terms`` (not read for OUT_NORMALS)."""
    if output == OUT_NORMALS:
        return ((n[0] + 1.0) * 0.5, (n[1] + 1.0) * 0.5, (n[2] + 1.0) * 0.5)
    if output == OUT_AMBIENT or output == OUT_DIFFUSE or output == OUT_SPECULAR:
        k = output - OUT_AMBIENT  # the row of that term
        return (terms[k, 0], terms[k, 1], terms[k, 2])
    high = 1.0 if output == OUT_COLOR else np.inf
    return (
        clamp(terms[0, 0] + terms[1, 0] + terms[2, 0], 0.0, high),
        clamp(terms[0, 1] + terms[1, 1] + terms[2, 1], 0.0, high),
        clamp(terms[0, 2] + terms[1, 2] + terms[2, 2], 0.0, high),
    )


def shade(p, n, v, material, model, ambient, lights, shadows, output, terms=None):
    """:func:`shade_with_scratch` from Python, allocating the scratch array when none is given."""
    if terms is None:
        terms = np.empty((3, 3))
    return shade_with_scratch(p, n, v, material, model, ambient, lights, shadows, output, terms)
