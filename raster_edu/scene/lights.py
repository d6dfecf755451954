"""Lights in a scene file: which keys each light type takes, their defaults and their checks.

:func:`validate_lights` turns the ``[[lights]]`` tables of a scene (see :mod:`raster_edu.scene.schema`)
into plain dicts that :func:`raster_edu.shade.lighting.pack_lights` packs for the kernels. The checks
reject what the lighting equation cannot use: negative intensities, an attenuation that is zero
everywhere, a spot cone wider than a hemisphere, an area light whose ``up`` is parallel to its
normal or whose sample count is not a square (the samples are the cells of a k x k grid).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from raster_edu.core.errors import SceneError
from raster_edu.scene.validation import (
    as_choice,
    as_color,
    as_direction,
    as_int,
    as_number,
    as_vector,
    check_keys,
)

LIGHT_KEYS = {
    "ambient": {"type", "color", "intensity"},
    "directional": {"type", "color", "intensity", "direction"},
    "point": {"type", "color", "intensity", "position", "attenuation"},
    "spot": {"type", "color", "intensity", "position", "direction", "inner_deg", "outer_deg", "attenuation"},
    "area": {"type", "color", "intensity", "position", "normal", "up", "size", "samples", "attenuation"},
}
LIGHT_DEFAULTS = {
    "color": [1.0, 1.0, 1.0],
    "intensity": 1.0,
    "attenuation": [1.0, 0.0, 0.0],
    "inner_deg": 20.0,
    "outer_deg": 30.0,
    "up": [0.0, 1.0, 0.0],
    "size": [1.0, 1.0],
    "samples": 16,
}
MAX_SPOT_DEG = 89.0  # a cone up to a hemisphere; the spot's shadow map needs a frustum below 180°
MAX_AREA_SAMPLES = 1024


def validate_lights(value) -> list[dict]:
    """The scene's ``[[lights]]`` tables, checked and completed with :data:`LIGHT_DEFAULTS`.

    value : list of Mapping, one per light, each with a ``type`` of :data:`LIGHT_KEYS`
    Returns one plain dict per light (lists, floats, ints), in the scene's order; a bad key or
    value is a ``SceneError`` naming ``lights[i].<key>``.
    """
    if not isinstance(value, list):
        raise SceneError("lights: expected a list of [[lights]] tables")
    lights = []
    for index, table in enumerate(value):
        field = f"lights[{index}]"
        if not isinstance(table, Mapping) or "type" not in table:
            raise SceneError(f"{field}.type: every light needs a type ({', '.join(LIGHT_KEYS)})")
        kind = as_choice(table["type"], LIGHT_KEYS, f"{field}.type")
        check_keys(table, sorted(LIGHT_KEYS[kind]), field)
        t = {**{k: v for k, v in LIGHT_DEFAULTS.items() if k in LIGHT_KEYS[kind]}, **table}
        light = {
            "type": kind,
            "color": as_color(t["color"], f"{field}.color").tolist(),
            "intensity": as_number(t["intensity"], f"{field}.intensity", minimum=0.0),
        }
        for key, what in (("direction", "the direction it travels"), ("position", "a position")):
            if key in LIGHT_KEYS[kind] and key not in t:
                raise SceneError(f"{field}.{key}: a {kind} light needs {what}")
        if "direction" in t:
            light["direction"] = _direction(t["direction"], f"{field}.direction")
        if "position" in t:
            light["position"] = as_vector(t["position"], 3, f"{field}.position").tolist()
        if "attenuation" in t:
            light["attenuation"] = _attenuation(t["attenuation"], f"{field}.attenuation")
        if kind == "spot":
            light.update(_cone(t, field))
        elif kind == "area":
            light.update(_panel(t, field))
        lights.append(light)
    return lights


def _direction(value, field: str) -> list:
    return as_direction(value, field).tolist()


def _attenuation(value, field: str):
    """``"inverse-square"`` (1/d²) or ``[constant, linear, quadratic]`` of 1/(c + l·d + q·d²)."""
    if isinstance(value, str):
        return as_choice(value, ("inverse-square",), field)
    att = as_vector(value, 3, field)
    if np.any(att < 0) or not np.any(att > 0):
        raise SceneError(f'{field}: {att.tolist()} must be >= 0 and not all zero (or "inverse-square")')
    return att.tolist()


def _cone(t: Mapping, field: str) -> dict:
    inner = as_number(t["inner_deg"], f"{field}.inner_deg", minimum=0.0, maximum=MAX_SPOT_DEG)
    outer = as_number(t["outer_deg"], f"{field}.outer_deg", minimum=0.0, maximum=MAX_SPOT_DEG)
    if outer < inner:
        raise SceneError(f"{field}.outer_deg: {outer} must be >= inner_deg ({inner})")
    return {"inner_deg": inner, "outer_deg": outer}


def _panel(t: Mapping, field: str) -> dict:
    """An area light's rectangle: normal, up (not parallel to it), size and a square sample count."""
    if "normal" not in t:
        raise SceneError(f"{field}.normal: an area light needs the normal of its emitting side")
    normal = np.asarray(_direction(t["normal"], f"{field}.normal"))
    up = np.asarray(_direction(t["up"], f"{field}.up"))
    if np.linalg.norm(np.cross(normal, up)) < 1e-9 * np.linalg.norm(normal) * np.linalg.norm(up):
        raise SceneError(f"{field}.up: {up.tolist()} must not be parallel to normal {normal.tolist()}")
    size = as_vector(t["size"], 2, f"{field}.size")
    if np.any(size <= 0):
        raise SceneError(f"{field}.size: {size.tolist()} must be two positive numbers [width, height]")
    samples = as_int(t["samples"], f"{field}.samples", 1, MAX_AREA_SAMPLES)
    if round(np.sqrt(samples)) ** 2 != samples:
        raise SceneError(
            f"{field}.samples: {samples} must be a square number (1, 4, 9, 16, ...): "
            "the samples are the cells of a k x k grid"
        )
    return {"normal": normal.tolist(), "up": up.tolist(), "size": size.tolist(), "samples": samples}
