"""Lesson-ready views of shadow mapping: what a light sees, and shadow acne.

- :func:`light_shadow_maps` and :func:`shadow_map_image`: the depth image that the shadow test
  reads, rendered from one light exactly as :func:`raster_edu.render` renders it.
- :func:`shadow_acne`: the same scene with several depth biases. With no bias a lit surface
  compares its own depth against itself, rounded to the texel grid, and loses about half the
  time: stripes of false shadow (*acne*). A constant bias cures flat-on surfaces; the slope
  term cures tilted ones.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from raster_edu.render import render, shadow_pass, transform_mesh
from raster_edu.scene.schema import load_scene
from raster_edu.shade.lighting import pack_lights
from raster_edu.shade.shadows import ShadowMaps

ACNE_THRESHOLD = 1.0 / 255.0  # darker than this, in linear colour, counts as shadowed


def light_shadow_maps(scene, light: int) -> ShadowMaps:
    """The shadow map(s) of scene light ``light`` (1 for directional and spot, 6 cube faces for a
    point light, 6 per sample of an area light), with the scene's map size, bias and PCF."""
    scene = load_scene(scene)
    if not 0 <= light < len(scene.lights) or scene.lights[light]["type"] == "ambient":
        casting = [i for i, entry in enumerate(scene.lights) if entry["type"] != "ambient"]
        raise ValueError(f"light: {light} is not a light that casts shadows (those are {casting})")
    _, lights = pack_lights(scene.lights, only=light)
    return shadow_pass(scene, transform_mesh(scene), lights)


def shadow_map_image(scene, light: int, face: int = 0) -> np.ndarray:
    """``(S, S) float64`` window depth seen from a light (row 0 = top; 1 where it sees nothing).

    ``face`` picks one map of a cube (order +x, −x, +y, −y, +z, −z) or of an area light's
    samples (sample ``face // 6``, cube face ``face % 6``).
    """
    maps = light_shadow_maps(scene, light)
    if not 0 <= face < len(maps.window_depth):
        raise ValueError(f"face: {face} must be between 0 and {len(maps.window_depth) - 1} for light {light}")
    return maps.window_depth[face]


@dataclass(frozen=True)
class AcneView:
    """One render of :func:`shadow_acne`.

    bias : (constant, slope); color : (H, W, 3) the shadowed render; acne : (H, W) bool, pixels
    darker than without shadows; fraction : acne pixels / covered pixels
    """

    bias: tuple
    color: np.ndarray
    acne: np.ndarray
    fraction: float


def shadow_acne(scene, biases=((0.0, 0.0), (0.002, 0.0), (0.002, 2.0))) -> list[AcneView]:
    """Render ``scene`` with shadows on, once per ``(constant, slope)`` bias, and mark the pixels
    the shadow test darkened.

    On a convex mesh (the default icosphere) nothing can shadow a lit point, so every darkened
    pixel is acne; on other meshes the marks also include true shadows.
    """
    scene = load_scene(scene).with_values({"render.shadows": True})
    unshadowed = render(scene, shadows=False).color
    views = []
    for bias in biases:
        frame = render(scene, shadow_bias=[float(b) for b in bias])
        covered = frame.face_id >= 0
        acne = covered & np.any(frame.color < unshadowed - ACNE_THRESHOLD, axis=-1)
        views.append(AcneView(tuple(bias), frame.color, acne, float(acne.sum() / max(covered.sum(), 1))))
    return views
