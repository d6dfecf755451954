"""Materials in a scene file: the parameters each reflection model reads, their defaults and checks.

Every model reads the lighting equation's coefficients (``color``, ``specular_color``, ``ka``,
``kd``, ``ks``); the parameters of :data:`MATERIAL_PARAMETERS` are read only by the models that
name them in :data:`raster_edu.shade.reflection.MODEL_KEYS`. :func:`validate_material` rejects a
parameter the chosen model would ignore, so a scene file never holds a value that does nothing.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping

import numpy as np

from raster_edu.core.errors import SceneError
from raster_edu.scene.choices import (
    DENOMINATORS,
    DISTRIBUTIONS,
    GEOMETRIES,
    MODEL_KEYS,
    ROUGHNESS_KEYS,
    TEXTURE_FILTERS,
    TEXTURE_WRAPS,
)
from raster_edu.scene.texture_images import MAP_KEYS, validate_map
from raster_edu.scene.validation import (
    as_choice,
    as_color,
    as_direction,
    as_number,
    as_vector,
    check_keys,
)

MAX_LOBES = 4  # Lafortune lobes a material may have (each takes four slots of the kernels' vector)
# The default Lafortune lobe [-c, -c, c, n] is normalised Phong with n = 20: C·(u∘v) = c (R·V), and
# c^n = (n + 2)/(2π) makes it the BRDF (n + 2)/(2π) (R·V)^n (raster_edu.shade.reflection.lafortune).
_C20 = round(((20.0 + 2.0) / (2.0 * np.pi)) ** (1.0 / 20.0), 6)
DEFAULT_LOBES = [[-_C20, -_C20, _C20, 20.0]]


def as_lobes(value, field: str) -> list:
    """Lafortune lobes: a list of 1 to :data:`MAX_LOBES` entries ``[Cx, Cy, Cz, n]``, ``n ≥ 0``."""
    if isinstance(value, (str, bytes)) or not isinstance(value, (list, tuple)):
        raise SceneError(f"{field}: a {type(value).__name__} is not a list of [Cx, Cy, Cz, n] lobes")
    if not 1 <= len(value) <= MAX_LOBES:
        raise SceneError(f"{field}: {len(value)} lobes; give 1 to {MAX_LOBES}")
    lobes = []
    for i, lobe in enumerate(value):
        c = as_vector(lobe, 4, f"{field}[{i}]")
        as_number(float(c[3]), f"{field}[{i}][3] (the exponent n)", minimum=0.0, maximum=10000.0)
        lobes.append(c.tolist())
    return lobes


# Roughness, αx and αy stop here: below it D's peak 1/(π α²) grows without bound. A roughness map
# scales them down no further (raster_edu.shade.reflection.roughen).
MIN_ROUGHNESS = 0.01

# Reflection-model parameters: default and how each is checked. ``ior`` has no default: it is the
# alternative to ``f0`` (f0 = ((ior − 1)/(ior + 1))²).
MATERIAL_PARAMETERS: dict = {
    "shininess": (32.0, lambda v, f: as_number(v, f, minimum=0.0)),
    "m": (0.3, lambda v, f: as_number(v, f, minimum=0.0, maximum=1.0, exclusive_minimum=True)),
    "roughness": (0.3, lambda v, f: as_number(v, f, minimum=MIN_ROUGHNESS, maximum=1.0)),
    "metallic": (0.0, lambda v, f: as_number(v, f, minimum=0.0, maximum=1.0)),
    "f0": (0.04, lambda v, f: as_number(v, f, minimum=0.0, maximum=1.0)),
    "ior": (None, lambda v, f: as_number(v, f, minimum=1.0)),
    "distribution": ("beckmann", lambda v, f: as_choice(v, DISTRIBUTIONS, f)),
    "geometry": ("cook-torrance", lambda v, f: as_choice(v, GEOMETRIES, f)),
    "denominator": ("four", lambda v, f: as_choice(v, DENOMINATORS, f)),
    "sigma": (0.3, lambda v, f: as_number(v, f, minimum=0.0, maximum=np.pi / 2)),
    "alpha_x": (0.1, lambda v, f: as_number(v, f, minimum=MIN_ROUGHNESS, maximum=1.0)),
    "alpha_y": (0.3, lambda v, f: as_number(v, f, minimum=MIN_ROUGHNESS, maximum=1.0)),
    "tangent_axis": ([0.0, 1.0, 0.0], lambda v, f: as_direction(v, f)),
    "lobes": (DEFAULT_LOBES, as_lobes),
}


# Keys read by the ray tracer (raster_edu.raytrace), accepted with every reflection model and
# kept only when given (the tracer fills in the defaults): the mirror and transmission weights
# of the hit colour, the Beer-Lambert absorption coefficient per unit length (RGB) inside a
# transparent material, and the index of refraction ``ior`` (also the f0 source of the models
# that read it; default 1.5, glass).
TRACE_PARAMETERS = ("reflectivity", "transparency", "absorption", "ior")


def validate_trace_material(table: Mapping, section: str = "material") -> dict:
    """The ray tracer's keys that ``table`` gives, checked (``reflectivity + transparency ≤ 1``)."""
    checked: dict = {}
    for key in ("reflectivity", "transparency"):
        if key in table:
            checked[key] = as_number(table[key], f"{section}.{key}", minimum=0.0, maximum=1.0)
    if checked.get("reflectivity", 0.0) + checked.get("transparency", 0.0) > 1.0:
        raise SceneError(
            f"{section}.transparency: reflectivity {checked['reflectivity']} + transparency "
            f"{checked['transparency']} must not exceed 1 (the rest is the local colour's weight)"
        )
    if "absorption" in table:
        absorption = as_vector(table["absorption"], 3, f"{section}.absorption")
        if np.any(absorption < 0):
            raise SceneError(f"{section}.absorption: {absorption.tolist()} must be >= 0 (per unit length)")
        checked["absorption"] = absorption.tolist()
    if "ior" in table:
        checked["ior"] = as_number(table["ior"], f"{section}.ior", minimum=1.0)
    return checked


# Texture maps, accepted with every reflection model and kept only when given (see
# raster_edu.scene.texture_images for the maps; the filter defaults to trilinear, the wrap to repeat).
TEXTURE_PARAMETERS = (*MAP_KEYS, "texture_filter", "texture_wrap")


def validate_texture_material(table: Mapping, section: str = "material") -> dict:
    """The texture keys that ``table`` gives, checked."""
    checked: dict = {key: validate_map(table[key], f"{section}.{key}") for key in MAP_KEYS if key in table}
    if "texture_filter" in table:
        checked["texture_filter"] = as_choice(
            table["texture_filter"], TEXTURE_FILTERS, f"{section}.texture_filter"
        )
    if "texture_wrap" in table:
        checked["texture_wrap"] = as_choice(table["texture_wrap"], TEXTURE_WRAPS, f"{section}.texture_wrap")
    return checked


def as_emission(value, field: str) -> list:
    """Emitted radiance (RGB, ≥ 0, any size: a lamp is far brighter than 1). The global-
    illumination methods light the scene with it; the rasterizer's local lighting does not."""
    emission = as_vector(value, 3, field)
    if np.any(emission < 0):
        raise SceneError(f"{field}: {emission.tolist()} must be >= 0 in every channel")
    return emission.tolist()


def validate_material(table: Mapping, model: str, defaults: Mapping, section: str = "material") -> dict:
    """The scene's ``[material]`` table, checked for reflection model ``model``.

    table : Mapping of the keys the scene file gives
    model : a key of :data:`raster_edu.shade.reflection.MODELS` (``render.model``)
    defaults : the lighting equation's coefficients (``color``, ``specular_color``, ``ka``,
        ``kd``, ``ks``) used where ``table`` leaves them out
    section : the name errors give the table (``objects[2].material`` for an object's)
    Returns a plain dict with those coefficients, ``emission`` and exactly the parameters ``model`` reads
    (:data:`raster_edu.shade.reflection.MODEL_KEYS`), defaults filled in from
    :data:`MATERIAL_PARAMETERS`.
    """
    check_keys(table, [*defaults, *MATERIAL_PARAMETERS, *TRACE_PARAMETERS, *TEXTURE_PARAMETERS], section)
    reads = MODEL_KEYS[model]
    for key in table:
        if key in MATERIAL_PARAMETERS and key not in reads and key not in TRACE_PARAMETERS:
            used = ", ".join(reads) or "no parameters"
            raise SceneError(f"{section}.{key}: not used by render.model {model!r} (it reads {used})")
    if "roughness_map" in table and model not in ROUGHNESS_KEYS:
        raise SceneError(
            f"{section}.roughness_map: render.model {model!r} has no roughness to scale (a roughness "
            f"map is for {', '.join(ROUGHNESS_KEYS)})"
        )
    if "f0" in table and "ior" in table:
        raise SceneError(f"{section}.ior: give f0 or ior, not both (f0 = ((ior - 1)/(ior + 1))^2)")
    t = {**copy.deepcopy(defaults), **table}
    material = {
        "color": as_color(t["color"], f"{section}.color").tolist(),
        "specular_color": as_color(t["specular_color"], f"{section}.specular_color").tolist(),
        "emission": as_emission(t["emission"], f"{section}.emission"),
    }
    for key in ("ka", "kd", "ks"):
        material[key] = as_number(t[key], f"{section}.{key}", minimum=0.0)
    for key in reads:
        default, check = MATERIAL_PARAMETERS[key]
        if key in t or default is not None:
            value = check(t.get(key, default), f"{section}.{key}")
            material[key] = value.tolist() if isinstance(value, np.ndarray) else value
    material.update(validate_trace_material(t, section))
    material.update(validate_texture_material(t, section))
    if "ior" in material:
        material.pop("f0", None)
    elif model == "torrance-sparrow" and material.get("f0", 0.0) >= 1.0:
        # Its Fresnel term is the exact dielectric one, through ior = (1 + √f0)/(1 − √f0): a
        # perfect mirror (f0 = 1) has no finite index.
        raise SceneError(f"{section}.f0: {material['f0']} must be < 1 for torrance-sparrow (a dielectric)")
    return material
