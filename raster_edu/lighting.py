"""Lights and the lighting equation.

    c = ka·I_a·C + Σ_l att_l · spot_l · I_l · (kd·C·diffuse_l + ks·S·specular_l),  clamped to [0, 1]

``diffuse_l`` and ``specular_l`` come from the reflection model (:mod:`raster_edu.reflection`).
Kernels receive lights and material as flat float64 arrays; the ``L_*`` and ``M_*`` constants
name their columns. :func:`pack_lights` and :func:`pack_material` build them.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from raster_edu.reflection import dot, normalize, reflection_factors

# Light types (ambient lights are summed into one I_a before kernels run).
DIRECTIONAL, POINT = 0, 1
LIGHT_TYPES = {"directional": DIRECTIONAL, "point": POINT}

# Columns of a packed light row.
L_TYPE = 0
L_COLOR = 1  # 3 values: color · intensity
L_POSITION = 4  # 3 values
L_DIRECTION = 7  # 3 values: unit direction the light travels
L_ATTENUATION = 10  # 3 values: constant, linear, quadratic
L_WIDTH = 16

# Layout of a packed material.
M_COLOR = 0  # 3 values: C
M_SPECULAR = 3  # 3 values: S
M_KA, M_KD, M_KS = 6, 7, 8
M_PARAMS = 9  # the reflection model's parameter vector starts here


def pack_lights(lights: list[dict]) -> tuple[np.ndarray, np.ndarray]:
    """``(I_a (3,), rows (k, L_WIDTH))`` from validated light dicts (see :mod:`raster_edu.scene`)."""
    ambient = np.zeros(3)
    rows = []
    for light in lights:
        radiance = np.asarray(light["color"], dtype=float) * float(light["intensity"])
        if light["type"] == "ambient":
            ambient += radiance
            continue
        row = np.zeros(L_WIDTH)
        row[L_TYPE] = LIGHT_TYPES[light["type"]]
        row[L_COLOR : L_COLOR + 3] = radiance
        if light["type"] == "directional":
            row[L_DIRECTION : L_DIRECTION + 3] = normalize(np.asarray(light["direction"], dtype=float))
        else:
            row[L_POSITION : L_POSITION + 3] = light["position"]
            row[L_ATTENUATION : L_ATTENUATION + 3] = light["attenuation"]
        rows.append(row)
    return ambient, np.array(rows).reshape(len(rows), L_WIDTH)


def pack_material(material: dict, params: np.ndarray) -> np.ndarray:
    """The flat material vector ``[C, S, ka, kd, ks, params...]`` from a validated material dict."""
    head = np.concatenate(
        [material["color"], material["specular_color"], [material["ka"], material["kd"], material["ks"]]]
    )
    return np.concatenate([head, params]).astype(np.float64)


@njit(cache=True, inline="always")
def light_direction(light, p):
    """``(L, distance)``: unit vector from ``p`` towards the light, and how far away it is
    (``inf`` for a directional light, whose ``L = −direction`` is the same everywhere)."""
    if light[L_TYPE] == DIRECTIONAL:
        return (-light[L_DIRECTION], -light[L_DIRECTION + 1], -light[L_DIRECTION + 2]), np.inf
    to_light = (light[L_POSITION] - p[0], light[L_POSITION + 1] - p[1], light[L_POSITION + 2] - p[2])
    distance = np.sqrt(dot(to_light, to_light))
    return normalize(to_light), distance


@njit(cache=True, inline="always")
def attenuation(light, distance):
    """Distance falloff ``1 / (c + l·d + q·d²)`` of a point light; 1 for a directional light."""
    if light[L_TYPE] == DIRECTIONAL:
        return 1.0
    c = light[L_ATTENUATION]
    lin = light[L_ATTENUATION + 1]
    quad = light[L_ATTENUATION + 2]
    return 1.0 / (c + lin * distance + quad * distance * distance)


@njit(cache=True, _nrt=False)
def light_sample(light, p, n, v, material, model):
    """One light's share at one point, with every intermediate value a lesson may show.

    Returns ``(l, distance, att, spot, diffuse, specular)``: the unit vector to the light, its
    distance, the distance attenuation, the spot factor (1 for lights without a cone) and the
    reflection model's two factors. The light adds
    ``att · spot · I_l · (kd·C·diffuse + ks·S·specular)``.
    """
    l, distance = light_direction(light, p)
    diffuse, specular = reflection_factors(model, n, l, v, material[M_PARAMS:])
    return l, distance, attenuation(light, distance), 1.0, diffuse, specular


@njit(cache=True, inline="always")
def light_terms(p, n, v, material, model, ambient, lights, out):
    """The three terms of the lighting equation at one point, unclamped.

    ``out`` is a ``(3, 3)`` array that receives the ambient, diffuse and specular RGB sums.
    The sums run channel by channel on scalars: no temporary arrays in a per-pixel kernel.
    """
    for c in range(3):
        out[0, c] = material[M_KA] * ambient[c] * material[M_COLOR + c]
        out[1, c] = 0.0
        out[2, c] = 0.0
    for i in range(lights.shape[0]):
        light = lights[i]
        _, _, att, spot, diffuse, specular = light_sample(light, p, n, v, material, model)
        for c in range(3):
            scale = att * spot * light[L_COLOR + c]
            out[1, c] += scale * material[M_KD] * material[M_COLOR + c] * diffuse
            out[2, c] += scale * material[M_KS] * material[M_SPECULAR + c] * specular


@njit(cache=True, inline="always")
def clamped_sum(terms):
    """``terms[0] + terms[1] + terms[2]`` (ambient + diffuse + specular) clamped to [0, 1], as
    an ``(r, g, b)`` tuple: the last step of the lighting equation."""
    return (
        min(max(terms[0, 0] + terms[1, 0] + terms[2, 0], 0.0), 1.0),
        min(max(terms[0, 1] + terms[1, 1] + terms[2, 1], 0.0), 1.0),
        min(max(terms[0, 2] + terms[1, 2] + terms[2, 2], 0.0), 1.0),
    )


@njit(cache=True)
def shade(p, n, v, material, model, ambient, lights):
    """The lit colour ``(r, g, b)`` at one point: ambient + diffuse + specular, clamped to [0, 1].

    The renderer's kernels call :func:`light_terms` and :func:`clamped_sum` themselves, with one
    scratch array per chunk of pixels instead of this one per call.
    """
    terms = np.empty((3, 3))
    light_terms(p, n, v, material, model, ambient, lights, terms)
    return clamped_sum(terms)
