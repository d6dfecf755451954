# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 21: textures, mipmapping and normal maps
#
# A texture map gives every point of a surface its own colour (or normal, or specular
# strength) by looking it up in an image. Three questions make up this lesson:
#
# 1. **Where** on the image does a pixel look? Each face corner carries texture coordinates
#    `(u, v)`, interpolated across the triangle — perspective-correctly, or the floor bends.
# 2. **How** does it read the image? One texel (*nearest*), the four nearest blended
#    (*bilinear*), or a blend from a pre-shrunk copy of the image (*trilinear mipmapping*) when
#    one pixel covers many texels, which otherwise shimmer as moiré.
# 3. How does a **normal map** bend the normal, and what breaks when its frame is wrong?
#
# The code: `raster_edu/scene/uvs.py` (UVs and tangents), `raster_edu/shade/textures.py`
# (pyramid, filters, level of detail), `raster_edu/shade/shading.py` (where the maps enter).

# %%
import numpy as np
from PIL import Image

from raster_edu import load_scene, render
from raster_edu.shade import textures
from raster_edu.teaching.course import predict, setup
from raster_edu.teaching.plotting import image_grid

lesson = setup("21")
size = lesson.size - lesson.size % 8  # a multiple of 8, for the exact mipmap check below
lesson.out.mkdir(parents=True, exist_ok=True)

UV_TEST = {"pattern": "uv-test", "squares": [8, 8], "size": [256, 256]}


def scene(mesh, material, camera=None, **render_keys):
    """A small scene: one mesh, one material, a white ambient light and a point light."""
    return load_scene(
        {
            "image": {"width": size, "height": size, "background": [0.05, 0.05, 0.08]},
            "camera": camera or {"eye": [0.0, 1.0, 3.2], "target": [0.0, 0.0, 0.0], "fov_y": 40.0},
            "mesh": mesh,
            "material": {"ka": 0.25, "kd": 0.75, "ks": 0.0, "color": [1.0, 1.0, 1.0], **material},
            "lights": [
                {"type": "ambient", "intensity": 1.0},
                {"type": "directional", "direction": [-0.4, -0.6, -0.7], "intensity": 1.0},
            ],
            "render": {"shading": "phong", "model": "lambert", **render_keys},
        },
        base_dir=lesson.out,
    )


# %% [markdown]
# ## 1. Texture coordinates
# Every primitive brings its own parametrisation: the teapot its 32 Bézier patches' `(s, t)`
# (so the texture repeats once per patch), the sphere longitude and latitude, the cube one
# square per side, the knot its length and its angle around the tube. The *uv-test* texture
# paints `u` red and `v` green, under a checkerboard, so stretching, seams and mirroring show.

# %%
meshes = {
    "teapot (Bézier patches)": {"primitive": "teapot", "subdivisions": 6},
    "icosphere (latitude, longitude)": {"primitive": "icosphere", "subdivisions": 4},
    "cube (a square per side)": {"primitive": "cube", "size": 1.4, "rotate_deg": [20.0, 35.0, 0.0]},
    "torus knot (along, around)": {"primitive": "torus_knot", "segments": 256, "sides": 24},
}
uv_images = [render(scene(mesh, {"color_map": UV_TEST})).color for mesh in meshes.values()]
lesson.save(image_grid([uv_images[:2], uv_images[2:]], [list(meshes)[:2], list(meshes)[2:]]), "uvs")

# %% [markdown]
# ## 2. Affine versus perspective-correct interpolation
# Screen-space barycentric weights are linear on the *screen*; `u` and `v` are linear on the
# *surface*, and the perspective divide bends one into the other. Interpolating `u/w`, `v/w` and
# `1/w` linearly and dividing (what `source_weights` does) undoes the bend. A floor of two big
# triangles, with `render.interpolation = "affine"`, shows what goes wrong without it: the
# checkerboard's lines kink along the diagonal where the two triangles meet — each triangle
# gets its own wrong mapping.

# %%
CHECKER = {"pattern": "checker", "squares": [16, 16], "size": [512, 512]}
floor_mesh = {
    "primitive": "plane",
    "size": 8.0,
    "rotate_deg": [-90.0, 0.0, 0.0],
    "translate": [0.0, -1.0, 0.0],
}
floor_camera = {"eye": [0.0, 0.2, 4.2], "target": [0.0, -0.9, 0.0], "fov_y": 50.0}
floor = scene(floor_mesh, {"color_map": CHECKER}, floor_camera)
perspective = render(floor).color
affine = render(floor, interpolation="affine").color
lesson.save(image_grid([[perspective, affine]], [["perspective-correct", "affine"]]), "perspective")

# %% [markdown]
# ## Exercise 1: predict, then check
# Seen through an *orthographic* camera, w is 1 at every vertex. How many pixels differ between
# affine and perspective-correct texturing then?

# %%
your_guess = None  # a number of pixels
ortho = floor.with_values({"camera.projection": "orthographic", "camera.height": 6.0})
differing = int(
    np.count_nonzero(np.any(render(ortho).color != render(ortho, interpolation="affine").color, axis=2))
)
predict("pixels that differ under an orthographic camera", your_guess, differing)
assert differing == 0 and np.abs(perspective - affine).mean() > 0.01

# %% [markdown]
# ## 3. Nearest, bilinear, trilinear
# Towards the horizon one pixel covers more and more texels. *Nearest* and *bilinear* read only
# the full-size image, so each far pixel shows whichever texel its centre happens to land on:
# the squares break up into moiré, and it crawls when the camera moves. *Trilinear*
# mipmapping reads a pre-filtered copy: the **pyramid** halves the image again and again (each
# texel the mean of a 2×2 block), and each pixel picks the level whose texels are about its own
# size — the far squares fade to their average grey instead of flickering. It pays with blur:
# ρ is the *larger* of the two steps, and on a floor seen at a slant one pixel spans many
# texels in depth but few across, so trilinear blurs across the floor too. (Anisotropic
# filtering, on every GPU since, takes several lookups along the longer step instead.)

# %%
far_floor = scene(
    {**floor_mesh, "size": 60.0},
    {"color_map": {**CHECKER, "squares": [60, 60], "size": [1024, 1024]}},
    {"eye": [0.0, 0.5, 3.0], "target": [0.0, -0.6, -10.0], "fov_y": 50.0},
)
filters = ("nearest", "bilinear", "trilinear")
filtered = {name: render(far_floor.with_values({"material.texture_filter": name})).color for name in filters}
horizon = int(np.argmax((render(far_floor).face_id >= 0).any(axis=1)))  # the floor's first row
band = slice(horizon, horizon + max(4, size // 6))  # the rows just below it: the far floor
crops = [np.kron(image[band, : size // 2], np.ones((2, 2, 1))) for image in filtered.values()]
lesson.save(image_grid([list(filtered.values())], [list(filters)]), "filters")
lesson.save(image_grid([crops], [[f"{name}: the far floor, 2× zoom" for name in filters]]), "filters_far")

# %% [markdown]
# ## Exercise 2: which filter flickers?
# In the far band, the average of the squares is a mid grey. A filter that aliases keeps
# showing full-contrast texels there; one that filters shows the grey. Rank the three by the
# spread (standard deviation) of their far-band pixels, then check.

# %%
spread = {name: float(image[band].std()) for name, image in filtered.items()}
print({name: round(value, 3) for name, value in spread.items()})
assert spread["trilinear"] < spread["nearest"]

# %% [markdown]
# ## 4. The level of detail, in numbers
# A GPU shades pixels in 2×2 quads and takes the screen-space derivatives of `(u, v)` as
# differences between neighbours in the quad. Measured in texels of the full image (`w × h`),
#
#   ρ = max( ‖(∂u/∂x·w, ∂v/∂x·h)‖, ‖(∂u/∂y·w, ∂v/∂y·h)‖ ),   λ = log₂ ρ
#
# is how many texels one pixel step crosses, and λ the pyramid level whose texels are one pixel
# wide (OpenGL 4.6 §8.14). λ ≤ 0 is magnification (bilinear in level 0); trilinear reads levels
# ⌊λ⌋ and ⌊λ⌋ + 1 and blends them by the fraction of λ. The pyramid itself:

# %%
checker_image = np.kron((np.indices((8, 8)).sum(axis=0) % 2)[..., None] * 0.8 + 0.1, np.ones((8, 8, 3)))
pyramid = textures.mip_pyramid(checker_image)
lesson.save(
    image_grid([pyramid[:4]], [[f"level {k}: {p.shape[1]}×{p.shape[0]}" for k, p in enumerate(pyramid[:4])]]),
    "pyramid",
)

# %% [markdown]
# ## Exercise 3: predict λ, then check it twice
# A square of side 2 fills the view of an orthographic camera of height 2, `size` pixels across:
# `u` grows by `1/size` per pixel. Its checkerboard texture has `4·size` texels across. What is λ?
# Check your number with the renderer's own function, then with an image: if λ is exactly that
# level, the trilinear render must equal a *bilinear* render of a texture that **is** that level
# (a checkerboard of the same squares at a quarter of the resolution, which the box filter
# reproduces exactly).

# %%
your_lambda = None
lam = textures.level_of_detail(4 * size, 4 * size, 1.0 / size, 0.0, 0.0, 1.0 / size)
predict("λ", your_lambda, lam)
square = {"primitive": "plane", "size": 2.0}
front = {"eye": [0.0, 0.0, 3.0], "target": [0.0, 0.0, 0.0], "projection": "orthographic", "height": 2.0}
fine = {"pattern": "checker", "squares": [8, 8], "size": [4 * size, 4 * size]}
coarse = {**fine, "size": [size, size]}
trilinear = render(scene(square, {"color_map": fine, "texture_filter": "trilinear"}, front)).color
level_two = render(scene(square, {"color_map": coarse, "texture_filter": "bilinear"}, front)).color
assert lam == 2.0 and np.abs(trilinear - level_two).max() < 1e-6

# %% [markdown]
# ## 5. Normal maps
# A normal map stores a normal per texel in the surface's own *tangent space*: x along the
# direction in which `u` grows (the tangent T), y along the direction of `v` (the bitangent
# B = w·N × T, w = ±1 for mirrored UVs), z along the normal N. `scene/uvs.py` finds T per face
# from how `(u, v)` changes along its edges, averages it at the vertices and makes it
# perpendicular to N (Gram-Schmidt); each pixel then reads
# `N' = normalize(x·T + y·B + z·N)`. The lighting sees bumps the geometry does not have —
# look at the silhouette, which stays perfectly round.
#
# Below, a height field of round bumps becomes a normal map (its slopes, stored as
# `(n + 1)/2`). The third sphere reads the same map with its green channel flipped — the
# "DirectX" convention, or equally a bitangent with the wrong sign: every bump is now lit
# from below in v, as if it were a dent. A wrong tangent frame is never an error message,
# only a picture that looks subtly inside out.


# %%
def normal_map_file(name, flip_green=False, bumps=8, texels=256):
    """A PNG normal map of a grid of round bumps, written beside the lesson's figures."""
    s, t = (np.indices((texels, texels)) + 0.5) / texels * bumps
    height = np.cos(np.pi * (s % 1 - 0.5)) ** 2 * np.cos(np.pi * (t % 1 - 0.5)) ** 2
    slope_v, slope_u = np.gradient(height * 0.15 * texels / bumps)  # per texel
    normal = np.stack([-slope_u, slope_v, np.ones_like(height)], axis=-1)  # row 0 is the top: v falls
    normal /= np.linalg.norm(normal, axis=-1, keepdims=True)
    if flip_green:
        normal[..., 1] *= -1.0
    Image.fromarray(np.round((normal + 1.0) / 2.0 * 255.0).astype(np.uint8)).save(lesson.out / name)
    return name


ball = {"primitive": "icosphere", "subdivisions": 4}
shiny = {"ks": 0.4, "color": [0.8, 0.5, 0.3]}
plain = scene(ball, shiny, model="blinn-phong")
bumpy = scene(ball, {**shiny, "normal_map": normal_map_file("bumps_normal_map.png")}, model="blinn-phong")
flipped = scene(
    ball,
    {**shiny, "normal_map": normal_map_file("bumps_normal_map_green_flipped.png", True)},
    model="blinn-phong",
)
spheres = [render(s).color for s in (plain, bumpy, flipped)]
normals_view = render(bumpy, output="normals").color
lesson.save(
    image_grid(
        [spheres + [normals_view]],
        [["no normal map", "normal map", "green flipped (wrong frame)", "the bent normals, (N + 1)/2"]],
    ),
    "normal_maps",
)

# %% [markdown]
# ## Exercise 4: what does a normal map leave alone?
# Which pixels can a normal map never change — think of what it does and does not touch —
# and check: compare the coverage (`face_id`) and the depth of the plain and the bumpy sphere.

# %%
plain_frame, bumpy_frame = render(plain), render(bumpy)
same_coverage = bool(np.array_equal(plain_frame.face_id, bumpy_frame.face_id))
same_depth = bool(np.array_equal(plain_frame.depth, bumpy_frame.depth))
print(f"same coverage: {same_coverage}, same depth: {same_depth}")
shading_changed = np.abs(spheres[1] - spheres[0]).max(axis=2)
flip_changed = np.abs(spheres[2] - spheres[1]).max(axis=2)
assert same_coverage and same_depth and shading_changed.max() > 0.1 and flip_changed.max() > 0.05

# %% [markdown]
# ## 6. Roughness maps
# A roughness map is grey: its value at a pixel multiplies the material's roughness there
# (`raster_edu/shade/reflection.py::roughen` — Cook-Torrance's `roughness`, the Gaussian's `m`,
# Oren-Nayar's σ, Ward's αx and αy). Dark squares make a tight, bright highlight; light ones
# leave the broad one. The map only scales a width, so a model without one (Phong) refuses it.
#
# The ray tracer (`render.method = "raytrace"`) reads the same maps at each hit, at the UV its
# barycentrics give. A ray has no footprint to choose a mipmap level with, so it reads the base
# level — its trilinear is bilinear, and a far floor aliases there as `nearest` does here.

# %%
metal = {"ka": 0.1, "kd": 0.5, "ks": 1.0, "color": [0.7, 0.75, 0.8], "roughness": 0.5}
patches = {"pattern": "checker", "squares": [8, 4], "colors": [[0.2, 0.2, 0.2], [1.0, 1.0, 1.0]]}
smooth = scene(ball, metal, model="cook-torrance")
patched = scene(ball, {**metal, "roughness_map": patches}, model="cook-torrance")
lesson.save(
    image_grid(
        [[render(smooth).color, render(patched).color]],
        [["roughness 0.5", "roughness 0.5 × a checker of 0.2 and 1"]],
    ),
    "roughness_map",
)

# %% [markdown]
# ## Exercise 5: a map of one grey
# What does a roughness map of a single grey, 0.5 everywhere, do to the picture? Predict the
# largest difference from the same sphere with `roughness = 0.25` and no map, then check.

# %%
your_guess = None  # the largest difference of a channel
half = {"pattern": "checker", "colors": [[0.5, 0.5, 0.5], [0.5, 0.5, 0.5]]}
halved = render(scene(ball, {**metal, "roughness_map": half}, model="cook-torrance")).color
quarter = render(scene(ball, {**metal, "roughness": 0.25}, model="cook-torrance")).color
largest = float(np.abs(halved - quarter).max())
predict("largest difference from roughness 0.25", your_guess, largest, tolerance=1e-3)
assert largest < 1e-5 and np.abs(halved - render(smooth).color).max() > 0.05
