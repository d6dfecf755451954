"""The images a material's texture maps are made of: image files (Pillow) or procedural patterns.

A map (``color_map``, ``normal_map``, ``specular_map``, ``roughness_map``) is either a path to
an image, relative to the scene file, or a table naming a pattern:

- ``{ pattern = "checker", squares = [8, 8], colors = [[0.9, 0.9, 0.9], [0.1, 0.1, 0.1]] }``:
  ``squares[0]`` across by ``squares[1]`` up, the first colour in the bottom-left square;
- ``{ pattern = "grid", lines = [8, 8], width = 2, colors = [line, background] }``: lines
  ``width`` texels wide along the left and bottom edge of each of the ``lines`` cells;
- ``{ pattern = "uv-test" }``: red = u, green = v, under a ``squares`` checker of light and dark,
  the usual picture for seeing where UVs stretch, flip or jump.

Every pattern takes ``size = [width, height]`` in texels (default 256 × 256). Pattern colours
are linear, as ``material.color`` is. An image file's colours are sRGB-encoded (as every 8-bit
image is): a ``color_map`` is decoded to linear (the sRGB curve) before it multiplies
``material.color``; a normal, specular or roughness map holds data, not colours, and stays as
stored (a roughness map is read as grey: the mean of its three channels).
Images are ``(H, W, 3) float64`` with row 0 at the top (as the file has it); alpha is dropped.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from functools import lru_cache

import numpy as np

from raster_edu.core.errors import SceneError
from raster_edu.scene.choices import TEXTURE_PATTERNS
from raster_edu.scene.validation import as_choice, as_color, as_int, check_keys, check_regular_file

MAP_KEYS = ("color_map", "normal_map", "specular_map", "roughness_map")
MAX_TEXTURE_SIDE = 8192
MAX_TEXELS = 4096 * 4096
PATTERN_KEYS = {
    "checker": ("squares", "colors", "size"),
    "grid": ("lines", "width", "colors", "size"),
    "uv-test": ("squares", "size"),
}
PATTERN_DEFAULTS = {
    "squares": [8, 8],
    "lines": [8, 8],
    "width": 2,
    "size": [256, 256],
    "checker colors": [[0.9, 0.9, 0.9], [0.1, 0.1, 0.1]],
    "grid colors": [[0.1, 0.1, 0.1], [0.9, 0.9, 0.9]],
}


def validate_map(value, field: str):
    """A map's value checked: a path string, or a pattern table with every key filled in."""
    if isinstance(value, str):
        if not value:
            raise SceneError(f"{field}: an empty path names no image")
        return value
    if not isinstance(value, Mapping):
        raise SceneError(f"{field}: {value!r} must be a path to an image or a pattern table")
    pattern = as_choice(value.get("pattern"), TEXTURE_PATTERNS, f"{field}.pattern")
    check_keys(value, ["pattern", *PATTERN_KEYS[pattern]], field)
    checked: dict = {"pattern": pattern}
    size = _pair(value.get("size", PATTERN_DEFAULTS["size"]), f"{field}.size", 1, MAX_TEXTURE_SIDE)
    if size[0] * size[1] > MAX_TEXELS:
        raise SceneError(f"{field}.size: {size[0]}x{size[1]} texels; at most {MAX_TEXELS:,}")
    checked["size"] = size
    for key in ("squares", "lines"):
        if key in PATTERN_KEYS[pattern]:
            checked[key] = _pair(value.get(key, PATTERN_DEFAULTS[key]), f"{field}.{key}", 1, 4096)
    if "width" in PATTERN_KEYS[pattern]:
        checked["width"] = as_int(value.get("width", PATTERN_DEFAULTS["width"]), f"{field}.width", 1, 4096)
    if "colors" in PATTERN_KEYS[pattern]:
        colors = value.get("colors", PATTERN_DEFAULTS[f"{pattern} colors"])
        if isinstance(colors, (str, bytes)) or not isinstance(colors, (list, tuple)) or len(colors) != 2:
            raise SceneError(f"{field}.colors: {colors!r} must be two RGB colours")
        checked["colors"] = [as_color(c, f"{field}.colors[{i}]").tolist() for i, c in enumerate(colors)]
    return checked


def _pair(value, field: str, low: int, high: int) -> list[int]:
    if isinstance(value, (str, bytes)) or not isinstance(value, (list, tuple)) or len(value) != 2:
        raise SceneError(f"{field}: {value!r} must be two whole numbers [x, y]")
    return [as_int(v, f"{field}[{i}]", low, high) for i, v in enumerate(value)]


def map_image(spec, base_dir: str, field: str, srgb: bool) -> np.ndarray:
    """The ``(H, W, 3) float64`` linear image of a validated map (row 0 at the top); ``srgb``
    decodes an image file's colours (a colour map's), else they stay as stored."""
    if isinstance(spec, str):
        path = os.path.abspath(os.path.join(base_dir, spec))
        check_regular_file(path, field)
        info = os.stat(path)
        return _cached_file(
            path, (info.st_ino, info.st_size, info.st_mtime_ns, info.st_ctime_ns), srgb, field
        )
    return _cached_pattern(json.dumps(spec, sort_keys=True))


@lru_cache(maxsize=16)
def _cached_file(path: str, version: tuple, srgb: bool, field: str) -> np.ndarray:
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as image:
            width, height = image.size
            if max(width, height) > MAX_TEXTURE_SIDE or width * height > MAX_TEXELS:
                raise SceneError(f"{field}: {path!r} is {width}x{height}; at most {MAX_TEXELS:,} texels")
            stored = np.asarray(image.convert("RGB"), dtype=np.float64) / 255.0
    except (UnidentifiedImageError, OSError) as error:
        raise SceneError(f"{field}: {path!r} could not be read as an image: {error}") from None
    image = srgb_to_linear(stored) if srgb else stored
    image.setflags(write=False)
    return image


@lru_cache(maxsize=16)
def _cached_pattern(key: str) -> np.ndarray:
    image = pattern_image(json.loads(key))
    image.setflags(write=False)
    return image


def srgb_to_linear(encoded: np.ndarray) -> np.ndarray:
    """The sRGB transfer curve undone: ``c/12.92`` up to 0.04045, ``((c + 0.055)/1.055)^2.4`` above."""
    return np.where(encoded <= 0.04045, encoded / 12.92, ((encoded + 0.055) / 1.055) ** 2.4)


def pattern_image(spec: Mapping) -> np.ndarray:
    """The ``(H, W, 3)`` image of a validated pattern table (row 0 at the top, v = 1)."""
    width, height = spec["size"]
    # Texel centres in UV, bottom row first, then flipped so that row 0 is the top.
    u = (np.arange(width) + 0.5) / width
    v = (np.arange(height) + 0.5) / height
    u, v = np.meshgrid(u, v)
    if spec["pattern"] == "grid":
        cells_x, cells_y = spec["lines"]
        on_x = np.floor(u * width) % (width / cells_x) < spec["width"]
        on_y = np.floor(v * height) % (height / cells_y) < spec["width"]
        line, background = (np.asarray(c, dtype=np.float64) for c in spec["colors"])
        image = np.where((on_x | on_y)[..., None], line, background)
        return image[::-1].copy()
    squares_x, squares_y = spec["squares"]
    odd = (np.floor(u * squares_x) + np.floor(v * squares_y)) % 2 == 1
    if spec["pattern"] == "checker":
        first, second = (np.asarray(c, dtype=np.float64) for c in spec["colors"])
        image = np.where(odd[..., None], second, first)
    else:  # uv-test
        image = np.stack([u, v, np.full_like(u, 0.5)], axis=-1) * np.where(odd, 0.55, 1.0)[..., None]
    return image[::-1].copy()
