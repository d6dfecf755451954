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
from raster_edu.scene.choices import DENOMINATORS, DISTRIBUTIONS, GEOMETRIES, MODEL_KEYS
from raster_edu.scene.validation import as_choice, as_color, as_direction, as_number, check_keys

# Reflection-model parameters: default and how each is checked. ``ior`` has no default: it is the
# alternative to ``f0`` (f0 = ((ior − 1)/(ior + 1))²).
MATERIAL_PARAMETERS: dict = {
    "shininess": (32.0, lambda v, f: as_number(v, f, minimum=0.0)),
    "m": (0.3, lambda v, f: as_number(v, f, minimum=0.0, maximum=1.0, exclusive_minimum=True)),
    # Roughness, αx and αy stop at 0.01: below it D's peak 1/(π α²) grows without bound.
    "roughness": (0.3, lambda v, f: as_number(v, f, minimum=0.01, maximum=1.0)),
    "metallic": (0.0, lambda v, f: as_number(v, f, minimum=0.0, maximum=1.0)),
    "f0": (0.04, lambda v, f: as_number(v, f, minimum=0.0, maximum=1.0)),
    "ior": (None, lambda v, f: as_number(v, f, minimum=1.0)),
    "distribution": ("beckmann", lambda v, f: as_choice(v, DISTRIBUTIONS, f)),
    "geometry": ("cook-torrance", lambda v, f: as_choice(v, GEOMETRIES, f)),
    "denominator": ("four", lambda v, f: as_choice(v, DENOMINATORS, f)),
    "sigma": (0.3, lambda v, f: as_number(v, f, minimum=0.0, maximum=np.pi / 2)),
    "alpha_x": (0.1, lambda v, f: as_number(v, f, minimum=0.01, maximum=1.0)),
    "alpha_y": (0.3, lambda v, f: as_number(v, f, minimum=0.01, maximum=1.0)),
    "tangent_axis": ([0.0, 1.0, 0.0], lambda v, f: as_direction(v, f)),
}


def validate_material(table: Mapping, model: str, defaults: Mapping) -> dict:
    """The scene's ``[material]`` table, checked for reflection model ``model``.

    table : Mapping of the keys the scene file gives
    model : a key of :data:`raster_edu.shade.reflection.MODELS` (``render.model``)
    defaults : the lighting equation's coefficients (``color``, ``specular_color``, ``ka``,
        ``kd``, ``ks``) used where ``table`` leaves them out
    Returns a plain dict with those coefficients and exactly the parameters ``model`` reads
    (:data:`raster_edu.shade.reflection.MODEL_KEYS`), defaults filled in from
    :data:`MATERIAL_PARAMETERS`.
    """
    check_keys(table, [*defaults, *MATERIAL_PARAMETERS], "material")
    reads = MODEL_KEYS[model]
    for key in table:
        if key in MATERIAL_PARAMETERS and key not in reads:
            used = ", ".join(reads) or "no parameters"
            raise SceneError(f"material.{key}: not used by render.model {model!r} (it reads {used})")
    if "f0" in table and "ior" in table:
        raise SceneError("material.ior: give f0 or ior, not both (f0 = ((ior - 1)/(ior + 1))^2)")
    t = {**copy.deepcopy(defaults), **table}
    material = {
        "color": as_color(t["color"], "material.color").tolist(),
        "specular_color": as_color(t["specular_color"], "material.specular_color").tolist(),
    }
    for key in ("ka", "kd", "ks"):
        material[key] = as_number(t[key], f"material.{key}", minimum=0.0)
    for key in reads:
        default, check = MATERIAL_PARAMETERS[key]
        if key in t or default is not None:
            value = check(t.get(key, default), f"material.{key}")
            material[key] = value.tolist() if isinstance(value, np.ndarray) else value
    if "ior" in material:
        del material["f0"]
    return material
