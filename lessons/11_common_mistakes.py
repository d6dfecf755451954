# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 11: common mistakes, rendered
#
# Four classic bugs, each switched on in the real renderer with `render(scene, mistakes=(...))`
# (see `raster_edu/core/mistakes.py`). Seeing the wrong picture once makes the bug easy to recognise.
#
# 1. **Unnormalized normals** — the normal matrix of a scaled model scales the normals too; lit
#    with them, N·L is wrong. (And its cousin: transforming normals with the model matrix
#    itself instead of its inverse transpose, which turns them the wrong way under a
#    non-uniform scale — Exercise 1b.)
# 2. **Colours out of range** — the sum of the terms is not clamped to [0, 1]. Stored in 8 bits
#    without saturation, 1.2 wraps round to a dark 0.2 — and it does so *channel by channel*.
#    On this orange sphere red passes 1 first, then green, while blue stays below 1: the
#    highlight becomes a cyan ring (red wrapped to dark), then a blue one (red and green
#    wrapped), and at the centre, where all three have wrapped, a dim red: 1.54 − 1 is still more
#    than 1.06 − 1. (Values go below 0 when `max(N·L, 0)` is forgotten:
#    light from behind *subtracts*.)
# 3. **Wrong depth-buffer initialisation** — cleared to 0 (the near plane) instead of 1, so no
#    fragment is ever nearer and nothing is drawn.
# 4. **Forgetting to divide by w** — x and y go to the screen without the perspective divide: no
#    foreshortening, and everything is far too big.

# %%
import numpy as np

from raster_edu import render
from raster_edu.scene.meshes import icosphere
from raster_edu.scene.schema import load_scene
from raster_edu.teaching.course import predict, setup
from raster_edu.teaching.plotting import image_grid
from raster_edu.teaching.viewer import normals_image

lesson = setup("11")
size = {"width": lesson.size, "height": lesson.size}
small_sphere = {
    "image": size,
    "mesh": {"scale": 0.5},
    "material": {"ks": 0.2},
    "render": {"shading": "gouraud"},
}
bright = {"image": size, "material": {"ks": 0.9, "kd": 0.8}}
cube = {"image": size, "mesh": {"primitive": "cube", "size": 1.0, "rotate_deg": [30.0, 40.0, 0.0]}}


def wrapped_bytes(image):
    """What an 8-bit store without saturation keeps: the value modulo 256."""
    return (np.round(image * 255).astype(np.int64) % 256) / 255.0


renders = {
    "normals": (render(small_sphere), render(small_sphere, mistakes=("unnormalized_normals",))),
    "clamp": (render(bright), render(bright, mistakes=("no_clamp",))),
    "depth": (render(cube), render(cube, mistakes=("depth_cleared_to_near",))),
    "divide": (render(cube), render(cube, mistakes=("no_divide_by_w",))),
}
images = [
    [
        renders["normals"][0].color,
        renders["clamp"][0].color,
        renders["depth"][0].color,
        renders["divide"][0].color,
    ],
    [
        renders["normals"][1].color,
        wrapped_bytes(renders["clamp"][1].color),
        renders["depth"][1].color,
        renders["divide"][1].color,
    ],
]
titles = [
    ["normals renormalised", "sum clamped", "depth cleared to 1", "x/w, y/w"],
    ["unnormalized normals", "no clamp (8-bit wrap)", "depth cleared to 0", "no divide by w"],
]
lesson.save(image_grid(images, titles), "mistakes")

# %% [markdown]
# ## Exercise 1: scale 0.5 doubles the normals
# The normal matrix is the inverse transpose of the model matrix: for a uniform scale s it scales
# normals by 1/s. At scale 0.5 they have length 2, N·L doubles and Gouraud's diffuse light is too
# strong. Phong renormalises at every pixel, so the same mistake leaves its image unchanged.

# %%
right, wrong = renders["normals"]
covered = right.face_id >= 0
assert wrong.color[covered].mean() > 1.2 * right.color[covered].mean()
phong = {**small_sphere, "render": {"shading": "phong"}}
assert np.array_equal(render(phong).color, render(phong, mistakes=("unnormalized_normals",)).color)

# %% [markdown]
# ## Exercise 1b: a non-uniform scale turns the normals
# Renormalising repairs the *length* of a normal, so a uniform scale hides the mistake above
# from Phong shading. A non-uniform scale changes *directions*. Stretch a sphere to
# (1.6, 0.6, 1): the surface gets flatter along x, so its normals must tilt *towards* x less —
# the inverse transpose `S⁻¹ n` does that. Transforming them with the model matrix itself,
# `S n`, tilts them the wrong way, and no renormalisation helps: the highlight and the
# shading move. Both images below are the renderer's Phong shading, given the two sets of
# normals explicitly. Predict first: which way does the wrong highlight move, towards the
# long ends or towards the middle?

# %%
ball = icosphere(subdivisions=3)
stretch = np.array([1.6, 0.6, 1.0])


def unit(vectors):
    return vectors / np.linalg.norm(vectors, axis=1, keepdims=True)


def ellipsoid(normals):
    return {
        "image": size,
        "mesh": {
            "vertices": (ball.vertices * stretch).tolist(),
            "faces": ball.faces.tolist(),
            "normals": unit(normals).tolist(),
        },
        "material": {"ks": 0.6, "shininess": 40.0},
        "lights": [
            {"type": "ambient", "intensity": 0.3},
            {"type": "directional", "direction": [-1.0, -0.6, -1.0]},
        ],
    }


right_ellipsoid = render(ellipsoid(ball.normals / stretch))  # the inverse transpose: S⁻¹ n
wrong_ellipsoid = render(ellipsoid(ball.normals * stretch))  # the model matrix: S n
lesson.save(
    image_grid(
        [[right_ellipsoid.color, wrong_ellipsoid.color]],
        [["normals by the inverse transpose S⁻¹n", "normals by the model matrix Sn"]],
    ),
    "nonuniform_scale",
)
my_direction = None  # "towards the ends" or "towards the middle"

# %%


def highlight_column(frame):
    spec = frame.color.sum(axis=2) * (frame.face_id >= 0)
    return np.unravel_index(np.argmax(spec), spec.shape)[1]


centre_col = lesson.size / 2
moved = abs(highlight_column(wrong_ellipsoid) - centre_col) > abs(
    highlight_column(right_ellipsoid) - centre_col
)
predict("the wrong highlight moves", my_direction, "towards the ends" if moved else "towards the middle")
assert not np.array_equal(right_ellipsoid.color, wrong_ellipsoid.color)

# %% [markdown]
# ## Exercise 2: where does the unclamped image exceed 1, and what does wrapping do there?

# %%
unclamped = renders["clamp"][1].color
peak = np.unravel_index(np.argmax(unclamped.sum(axis=2)), unclamped.shape[:2])
print("brightest pixel, unclamped:", unclamped[peak])
assert unclamped.max() > 1.0
assert wrapped_bytes(unclamped)[peak].min() < 0.5  # the highlight's centre turns dark

# %% [markdown]
# Forgetting `max(N·L, 0)` would give negative light wherever N·L < 0. From the normals the
# renderer uses, that is most of the far side of a sphere lit from the right:

# %%
normals = normals_image(load_scene({"image": size})) * 2 - 1
to_light = np.array([1.0, 0.0, 0.0])
signed = normals @ to_light
on_sphere = render({"image": size}).face_id >= 0
negative_share = (signed[on_sphere] < 0).mean()
print(f"{negative_share:.0%} of the visible sphere would get negative diffuse light")
assert 0.3 < negative_share < 0.7

# %% [markdown]
# ## Exercise 3: a depth buffer cleared to the near plane
# The depth test keeps a fragment only if it is nearer (LESS) than what the buffer holds. With
# the buffer cleared to 0 instead of 1, predict how many of the cube's pixels get drawn.

# %%
my_drawn_pixels = None

# %%
predict("pixels drawn", my_drawn_pixels, int((renders["depth"][1].face_id >= 0).sum()))
assert np.all(renders["depth"][1].face_id == -1)
assert np.all(renders["depth"][0].face_id[lesson.size // 2, lesson.size // 2] >= 0)

# %% [markdown]
# ## Exercise 4: without the divide the cube is drawn far too large
# The clip-space x of a point at distance 3 is about 2.4 times its view-space x (the 45° lens);
# the divide by w ≈ 3 brings it back down. Predict roughly how many times more pixels the cube
# covers without the divide (1.5, 3, 9?) — then check.

# %%
my_area_ratio = None

# %%
right, wrong = renders["divide"]
ratio = (wrong.face_id >= 0).sum() / (right.face_id >= 0).sum()
predict("covered pixels, no divide / divide", my_area_ratio, round(float(ratio), 1), tolerance=0.3)
assert (wrong.face_id >= 0).sum() > 2 * (right.face_id >= 0).sum()
