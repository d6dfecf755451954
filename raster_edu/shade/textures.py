"""Texture maps in the shading kernels: mipmap pyramids, sampling, level of detail, normal maps.

OpenGL's conventions throughout. ``(u, v) = (0, 0)`` is the bottom-left corner of the image and
``(1, 1)`` the top-right; a level of ``w × h`` texels has texel ``(i, j)`` (column ``i``, row ``j``
counted from the *bottom*) centred at ``((i + ½)/w, (j + ½)/h)``.

- **wrap**, applied to texel indices as OpenGL does: ``repeat`` takes ``i mod w`` (the texture
  tiles the plane); ``clamp`` clamps ``i`` to ``[0, w − 1]`` (``GL_CLAMP_TO_EDGE``).
- **nearest** (``GL_NEAREST``): texel ``(⌊u·w⌋, ⌊v·h⌋)``.
- **bilinear** (``GL_LINEAR``): with ``x = u·w − ½``, ``y = v·h − ½``, ``i = ⌊x⌋``, ``j = ⌊y⌋``,
  ``α = x − i``, ``β = y − j``: ``(1−α)(1−β)·t[i,j] + α(1−β)·t[i+1,j] + (1−α)β·t[i,j+1] + αβ·t[i+1,j+1]``.
- **trilinear** (``GL_LINEAR_MIPMAP_LINEAR``, magnification ``GL_LINEAR``): the level of detail
  ``λ = log₂ ρ``, ``ρ = max(‖(∂u/∂x·w, ∂v/∂x·h)‖, ‖(∂u/∂y·w, ∂v/∂y·h)‖)`` — how many texels of
  the base level one pixel step covers (OpenGL 4.6 §8.14.1, w and h of level 0). ``λ ≤ 0`` is
  magnification: bilinear in level 0. Otherwise ``λ`` is clamped to the last level ``q``, and
  bilinear lookups in levels ``⌊λ⌋`` and ``⌊λ⌋ + 1`` (at most ``q``) are blended by ``λ − ⌊λ⌋``.

**Derivatives, as a GPU's 2×2 quad takes them.** A GPU shades pixels in 2×2 quads and takes
``∂uv/∂x`` as the difference of the UVs of the quad's two pixels in a row (the right one minus
the left one), ``∂uv/∂y`` of its two pixels in a column; a quad pixel the triangle does not cover
is still evaluated ("helper pixel"): its UV is the triangle's attribute plane extended. Here, at
pixel ``(x, y)``, the partner pixels ``(x ⊕ 1, y)`` and ``(x, y ⊕ 1)`` (⊕: the other pixel of the
pair) get the weights of the same triangle (:func:`raster_edu.raster.rasterize.source_weights`,
which is defined everywhere in the window, not only inside the triangle), so
``∂u/∂x = u(x₀ + 1, y) − u(x₀, y)`` with ``x₀ = 2⌊x/2⌋``, and likewise in y. With perspective-
correct weights this is exactly a GPU's "fine" derivative; with affine ones it is the constant
slope of the affine UV. Where the extended plane has no finite UV (it passes behind the eye),
the derivative is not finite and the lookup is treated as magnification.

**Mipmaps** are built by a box filter: a texel of level ``l + 1`` (``⌊w/2⌋ × ⌊h/2⌋``, at least 1)
is the mean of the level-``l`` texels in its footprint (2 × 2; 3 wide along an odd side's last
texel), down to 1 × 1.

**Compiling.** The lookups are ordinary (not inlined) helpers: inlined into the shading kernel
at each of their call sites, the three map slots' filters made that kernel many times slower to
compile, for no measurable gain per textured pixel.

**Roughness maps** are grey: the mean of a texel's three channels scales the material's
roughness at the pixel (:func:`raster_edu.shade.reflection.roughen`: Cook-Torrance's and
Torrance-Sparrow's ``roughness``, the Gaussian's ``m``, Oren-Nayar's ``σ``, Ward's ``αx`` and
``αy``), so a constant map of ½ renders the material with its roughness halved.

**Normal maps** hold tangent-space normals as colours ``(n + 1)/2``: x along the tangent ``T``
(the direction u grows), y along the bitangent ``B = w·N × T`` (v grows), z along the
interpolated normal ``N``. At a pixel, ``T`` is interpolated, made perpendicular to ``N`` again
(Gram-Schmidt) and ``N' = normalize(x·T + y·B + z·N)`` (:mod:`raster_edu.scene.uvs` computes
``T`` and ``w``).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from raster_edu.core.scalars import clamp, larger, smaller
from raster_edu.core.vec import cross, dot, normalize
from raster_edu.core.workers import helper
from raster_edu.raster.rasterize import source_weights
from raster_edu.scene.choices import TEXTURE_FILTERS, TEXTURE_WRAPS
from raster_edu.scene.texture_images import MAP_KEYS, map_image
from raster_edu.shade.lighting import M_COLOR, M_PARAMS, M_SPECULAR
from raster_edu.shade.reflection import roughen

# Map slots (the order of raster_edu.scene.texture_images.MAP_KEYS).
COLOR_MAP, NORMAL_MAP, SPECULAR_MAP, ROUGHNESS_MAP = 0, 1, 2, 3
MAP_SLOTS = 4
NEAREST, BILINEAR, TRILINEAR = (
    TEXTURE_FILTERS["nearest"],
    TEXTURE_FILTERS["bilinear"],
    TEXTURE_FILTERS["trilinear"],
)
REPEAT, CLAMP = TEXTURE_WRAPS["repeat"], TEXTURE_WRAPS["clamp"]
# Bounds that keep u·w far inside int64 (see _bounded).
CLAMP_RANGE = 2.0
MAX_TURNS = 2.0**20


class TextureTable(NamedTuple):
    """Every texture of a render and which material uses which.

    texels : (N, 3) float64, every level of every texture, each level's rows bottom first
    levels : (L, 3) int64, ``[first texel, width, height]`` of each level
    textures : (T, 2) int64, ``[first level, level count]`` of each texture
    maps : (k, MAP_SLOTS) int64, per material row the texture of each slot (``COLOR_MAP``,
        ``NORMAL_MAP``, ``SPECULAR_MAP``, ``ROUGHNESS_MAP``), −1 for none
    modes : (k, 2) int64, per material row its filter (``NEAREST`` …) and wrap (``REPEAT``, ``CLAMP``)
    """

    texels: np.ndarray
    levels: np.ndarray
    textures: np.ndarray
    maps: np.ndarray
    modes: np.ndarray


def mip_pyramid(image: np.ndarray) -> list[np.ndarray]:
    """The mipmap levels of an ``(h, w, 3)`` image, level 0 first, each from the one before by
    the box filter of the module docstring (rows in the image's order)."""
    levels = [np.asarray(image, dtype=np.float64)]
    while levels[-1].shape[0] > 1 or levels[-1].shape[1] > 1:
        last = levels[-1]
        h, w = last.shape[:2]
        rows = np.arange(max(1, h // 2)) * h // max(1, h // 2)
        cols = np.arange(max(1, w // 2)) * w // max(1, w // 2)
        sums = np.add.reduceat(np.add.reduceat(last, rows, axis=0), cols, axis=1)
        counts = np.diff(np.append(rows, h))[:, None] * np.diff(np.append(cols, w))[None, :]
        levels.append(sums / counts[..., None])
    return levels


def pack_textures(maps: list[list], modes: list[tuple[int, int]]) -> TextureTable:
    """The :class:`TextureTable` of per-material-row maps: ``maps[row][slot]`` is an ``(H, W, 3)``
    image with row 0 at the top (the same array object twice is stored once) or ``None``;
    ``modes[row]`` its ``(filter id, wrap id)``."""
    texels, levels, textures = [], [], []
    ids: dict[int, int] = {}
    first_texel = 0
    table = np.full((len(maps), MAP_SLOTS), -1, dtype=np.int64)
    for row, slots in enumerate(maps):
        for slot, image in enumerate(slots):
            if image is None:
                continue
            if id(image) not in ids:
                pyramid = mip_pyramid(np.asarray(image, dtype=np.float64)[::-1])  # bottom row first
                ids[id(image)] = len(textures)
                textures.append((len(levels), len(pyramid)))
                for level in pyramid:
                    levels.append((first_texel, level.shape[1], level.shape[0]))
                    texels.append(level.reshape(-1, 3))
                    first_texel += level.shape[0] * level.shape[1]
            table[row, slot] = ids[id(image)]
    return TextureTable(
        np.concatenate(texels) if texels else np.zeros((0, 3)),
        np.array(levels, dtype=np.int64).reshape(-1, 3),
        np.array(textures, dtype=np.int64).reshape(-1, 2),
        table,
        np.array(modes, dtype=np.int64).reshape(len(maps), 2),
    )


def has_maps(materials: list[dict]) -> bool:
    """Whether any of the validated material dicts has a texture map."""
    return any(key in material for material in materials for key in MAP_KEYS)


def material_textures(materials: list[dict], base_dir: str, sections: list[str]) -> TextureTable:
    """The :class:`TextureTable` of validated material dicts, one per material row: their maps
    loaded (:func:`raster_edu.scene.texture_images.map_image`, paths relative to ``base_dir``;
    errors name ``sections[row].key``), with each row's filter (default trilinear) and wrap
    (default repeat)."""
    maps = [
        [
            map_image(material[key], base_dir, f"{section}.{key}", srgb=key == "color_map")
            if key in material
            else None
            for key in MAP_KEYS
        ]
        for material, section in zip(materials, sections)
    ]
    modes = [
        (
            TEXTURE_FILTERS[material.get("texture_filter", "trilinear")],
            TEXTURE_WRAPS[material.get("texture_wrap", "repeat")],
        )
        for material in materials
    ]
    return pack_textures(maps, modes)


def no_textures(material_rows: int) -> TextureTable:
    """A table in which no material has a map."""
    return pack_textures(
        [[None] * MAP_SLOTS for _ in range(material_rows)], [(TRILINEAR, REPEAT)] * material_rows
    )


@helper(inline=True)
def _bounded(coordinate, wrap):
    """A texture coordinate kept where ``u·w`` is exact in int64: a non-finite one becomes 0; a
    huge repeating one drops its whole turns (which repeat ignores anyway); a clamped one stops
    at ±CLAMP_RANGE (which clamp reads as the edge anyway)."""
    if not np.isfinite(coordinate):
        return 0.0
    if wrap == REPEAT:
        if abs(coordinate) > MAX_TURNS:
            return coordinate - np.floor(coordinate)
        return coordinate
    return clamp(coordinate, -CLAMP_RANGE, CLAMP_RANGE)


@helper(inline=True)
def _index(i, size, wrap):
    if wrap == REPEAT:
        return i % size
    return clamp(i, 0, size - 1)


@helper(inline=True)
def fetch(table, level, i, j, wrap):
    """Texel ``(i, j)`` of ``level`` (a row of ``table.levels``), indices wrapped, as a 3-tuple."""
    first, width, height = table.levels[level, 0], table.levels[level, 1], table.levels[level, 2]
    k = first + _index(j, height, wrap) * width + _index(i, width, wrap)
    return table.texels[k, 0], table.texels[k, 1], table.texels[k, 2]


@helper
def nearest(table, level, u, v, wrap):
    """``GL_NEAREST`` in ``level``: the texel whose square holds ``(u, v)``."""
    width, height = table.levels[level, 1], table.levels[level, 2]
    i = np.int64(np.floor(_bounded(u, wrap) * width))
    j = np.int64(np.floor(_bounded(v, wrap) * height))
    return fetch(table, level, i, j, wrap)


@helper
def bilinear(table, level, u, v, wrap):
    """``GL_LINEAR`` in ``level``: the four texels around ``(u, v)`` weighted by nearness."""
    x = _bounded(u, wrap) * table.levels[level, 1] - 0.5
    y = _bounded(v, wrap) * table.levels[level, 2] - 0.5
    fx, fy = np.floor(x), np.floor(y)
    a, b = x - fx, y - fy
    i, j = np.int64(fx), np.int64(fy)
    t00 = fetch(table, level, i, j, wrap)
    t10 = fetch(table, level, i + 1, j, wrap)
    t01 = fetch(table, level, i, j + 1, wrap)
    t11 = fetch(table, level, i + 1, j + 1, wrap)
    w00, w10, w01, w11 = (1.0 - a) * (1.0 - b), a * (1.0 - b), (1.0 - a) * b, a * b
    return (
        w00 * t00[0] + w10 * t10[0] + w01 * t01[0] + w11 * t11[0],
        w00 * t00[1] + w10 * t10[1] + w01 * t01[1] + w11 * t11[1],
        w00 * t00[2] + w10 * t10[2] + w01 * t01[2] + w11 * t11[2],
    )


@helper(inline=True)
def level_of_detail(width, height, dudx, dvdx, dudy, dvdy):
    """``λ = log₂ ρ``, ``ρ`` the longer of the pixel's two steps measured in base-level texels
    (−inf for a zero step; NaN where a derivative is not finite)."""
    along_x = np.sqrt((dudx * width) ** 2 + (dvdx * height) ** 2)
    along_y = np.sqrt((dudy * width) ** 2 + (dvdy * height) ** 2)
    rho = larger(along_x, along_y)
    if rho == 0.0:
        return -np.inf
    return np.log2(rho)


@helper
def sample(table, texture, filter_mode, wrap, u, v, dudx, dvdx, dudy, dvdy):
    """Texture ``texture`` at ``(u, v)`` with the filter and wrap ids, as a 3-tuple; the
    derivatives are read by trilinear filtering only."""
    first, count = table.textures[texture, 0], table.textures[texture, 1]
    if filter_mode == NEAREST:
        return nearest(table, first, u, v, wrap)
    if filter_mode == BILINEAR:
        return bilinear(table, first, u, v, wrap)
    lod = level_of_detail(table.levels[first, 1], table.levels[first, 2], dudx, dvdx, dudy, dvdy)
    if not lod > 0.0:  # magnification (or no finite derivative)
        return bilinear(table, first, u, v, wrap)
    lod = smaller(lod, count - 1.0)
    d = np.int64(np.floor(lod))
    blend = lod - d
    near = bilinear(table, first + d, u, v, wrap)
    if blend == 0.0:
        return near
    far = bilinear(table, first + d + 1, u, v, wrap)
    return (
        near[0] + blend * (far[0] - near[0]),
        near[1] + blend * (far[1] - near[1]),
        near[2] + blend * (far[2] - near[2]),
    )


@helper(inline=True)
def corner_blend(uvs, f, w):
    """``(u, v)`` at barycentric weights ``w`` of face ``f`` from its corner UVs."""
    return (
        w[0] * uvs[f, 0, 0] + w[1] * uvs[f, 1, 0] + w[2] * uvs[f, 2, 0],
        w[0] * uvs[f, 0, 1] + w[1] * uvs[f, 1, 1] + w[2] * uvs[f, 2, 1],
    )


@helper
def _uv_at(visibility, uvs, t, f, col, window_row):
    """``(u, v)`` of triangle ``t`` (source face ``f``) at the centre of pixel ``col``,
    ``window_row``, which need not show it (a quad partner). One compiled function for both
    partners: the weights' code pasted twice more into the pixel's lookup doubled its compile."""
    tri, window, perspective = visibility.triangles, visibility.window, visibility.perspective
    return corner_blend(uvs, f, source_weights(tri, window, perspective, t, col, window_row))


@helper
def pixel_uv(visibility, uvs, t, f, col, window_row, w):
    """``(u, v, ∂u/∂x, ∂v/∂x, ∂u/∂y, ∂v/∂y)`` at pixel ``col``, ``window_row`` of triangle ``t``
    (source face ``f``, weights ``w`` there), the derivatives across the pixel's 2×2 quad."""
    u, v = corner_blend(uvs, f, w)
    ux, vx = _uv_at(visibility, uvs, t, f, col ^ 1, window_row)
    uy, vy = _uv_at(visibility, uvs, t, f, col, window_row ^ 1)
    sx = 1.0 if col % 2 == 0 else -1.0  # right minus left, whichever of the pair this pixel is
    sy = 1.0 if window_row % 2 == 0 else -1.0
    return u, v, sx * (ux - u), sx * (vx - v), sy * (uy - u), sy * (vy - v)


@helper(inline=True)
def map_sample(table, m, slot, u, v, dudx, dvdx, dudy, dvdy):
    """Material row ``m``'s map in ``slot`` at ``(u, v)``, with the row's filter and wrap."""
    return sample(
        table, table.maps[m, slot], table.modes[m, 0], table.modes[m, 1], u, v, dudx, dvdx, dudy, dvdy
    )


@helper
def perturbed_normal(n, tangents, f, w, texel):
    """The normal map's normal at weights ``w`` of face ``f``: ``texel`` (a colour ``(n + 1)/2``)
    in the frame of the interpolated tangent (``tangents (m, 3, 4)``: T and handedness per
    corner) and unit normal ``n``. A frame that degenerates leaves ``n`` as it is."""
    t = (
        w[0] * tangents[f, 0, 0] + w[1] * tangents[f, 1, 0] + w[2] * tangents[f, 2, 0],
        w[0] * tangents[f, 0, 1] + w[1] * tangents[f, 1, 1] + w[2] * tangents[f, 2, 1],
        w[0] * tangents[f, 0, 2] + w[1] * tangents[f, 1, 2] + w[2] * tangents[f, 2, 2],
    )
    along = dot(n, t)
    t = normalize((t[0] - along * n[0], t[1] - along * n[1], t[2] - along * n[2]))
    if dot(t, t) == 0.0:
        return n
    b = cross(n, t)
    handed = tangents[f, 0, 3]
    x, y, z = 2.0 * texel[0] - 1.0, 2.0 * texel[1] - 1.0, 2.0 * texel[2] - 1.0
    mapped = normalize(
        (
            x * t[0] + handed * y * b[0] + z * n[0],
            x * t[1] + handed * y * b[1] + z * n[1],
            x * t[2] + handed * y * b[2] + z * n[2],
        )
    )
    if dot(mapped, mapped) == 0.0:
        return n
    return mapped


class SurfaceTextures(NamedTuple):
    """What the shading kernels need to texture a surface: the :class:`TextureTable`, the mesh's
    corner UVs and, for normal maps, its world-space tangent frames.

    table : :class:`TextureTable`
    uvs : (F, 3, 2) float64 corner UVs of the merged mesh (``(0, 3, 2)`` when no material has a map)
    tangents : (F, 3, 4) float64 world-space ``T`` and handedness per corner
        (:func:`raster_edu.scene.uvs.tangent_frames`; ``(0, 3, 4)`` when no material has a normal map)
    """

    table: TextureTable
    uvs: np.ndarray
    tangents: np.ndarray


def untextured(material_rows: int) -> SurfaceTextures:
    """The :class:`SurfaceTextures` of a render in which no material has a map."""
    return SurfaceTextures(no_textures(material_rows), np.zeros((0, 3, 2)), np.zeros((0, 3, 4)))


@helper(inline=True)
def is_textured(table, m):
    """Whether material row ``m`` has any map."""
    return (
        table.maps[m, COLOR_MAP] >= 0
        or table.maps[m, NORMAL_MAP] >= 0
        or table.maps[m, SPECULAR_MAP] >= 0
        or table.maps[m, ROUGHNESS_MAP] >= 0
    )


@helper
def textured_material(surface, visibility, t, f, m, model, col, window_row, w, material, n, out_material):
    """Per-pixel (Phong) texturing at pixel ``col``, ``window_row`` of triangle ``t`` (source face
    ``f``, weights ``w``, material row ``m`` of reflection model ``model``): the lookups of
    :func:`mapped_material` at the pixel's UV, with its 2×2-quad derivatives."""
    u, v, dudx, dvdx, dudy, dvdy = pixel_uv(visibility, surface.uvs, t, f, col, window_row, w)
    return mapped_material(surface, f, m, model, w, u, v, dudx, dvdx, dudy, dvdy, material, n, out_material)


@helper
def mapped_material(surface, f, m, model, w, u, v, dudx, dvdx, dudy, dvdy, material, n, out_material):
    """Material row ``m``'s maps at ``(u, v)`` (derivatives as :func:`sample` takes them) on
    face ``f`` at weights ``w``: ``out_material`` gets a copy of the packed ``material`` with
    ``C`` multiplied by the colour map, ``S`` by the specular map and the roughness of ``model``
    scaled by the roughness map (:func:`raster_edu.shade.reflection.roughen`); returns the
    normal, perturbed by the normal map (``n`` without one)."""
    for k in range(material.shape[0]):
        out_material[k] = material[k]
    table = surface.table
    if table.maps[m, COLOR_MAP] >= 0:
        texel = map_sample(table, m, COLOR_MAP, u, v, dudx, dvdx, dudy, dvdy)
        for c in range(3):
            out_material[M_COLOR + c] *= texel[c]
    if table.maps[m, SPECULAR_MAP] >= 0:
        texel = map_sample(table, m, SPECULAR_MAP, u, v, dudx, dvdx, dudy, dvdy)
        for c in range(3):
            out_material[M_SPECULAR + c] *= texel[c]
    if table.maps[m, ROUGHNESS_MAP] >= 0:
        texel = map_sample(table, m, ROUGHNESS_MAP, u, v, dudx, dvdx, dudy, dvdy)
        roughen(out_material[M_PARAMS:], model, (texel[0] + texel[1] + texel[2]) / 3.0)
    if table.maps[m, NORMAL_MAP] >= 0:
        texel = map_sample(table, m, NORMAL_MAP, u, v, dudx, dvdx, dudy, dvdy)
        return perturbed_normal(n, surface.tangents, f, w, texel)
    return n


@helper
def modulated(surface, visibility, t, f, m, col, window_row, w, color):
    """Flat and Gouraud texturing: the lit ``color`` (a 3-tuple) times the colour map at the
    pixel, as fixed-function OpenGL's ``GL_MODULATE`` does; unchanged without a colour map."""
    table = surface.table
    if table.maps[m, COLOR_MAP] < 0:
        return color
    u, v, dudx, dvdx, dudy, dvdy = pixel_uv(visibility, surface.uvs, t, f, col, window_row, w)
    texel = map_sample(table, m, COLOR_MAP, u, v, dudx, dvdx, dudy, dvdy)
    return color[0] * texel[0], color[1] * texel[1], color[2] * texel[2]
