# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 22: anti-aliasing — samples, coverage, and why MSAA shades once
#
# Every figure so far asked one question per pixel: *is the pixel centre inside the triangle?*
# A pixel is a little square, though, and an edge that crosses it covers some fraction of it.
# Answering all-or-nothing at one point turns every sloping edge into a staircase. That is
# **aliasing**: the edge holds detail finer than the pixel grid can show (a step from 0 to 1
# has every frequency), and sampling it once per pixel folds that detail into false, coarse
# patterns — stair steps, crawling edges in an animation, thin triangles that break into dashes.
#
# The cure is to sample more finely and average: test **several samples per pixel** and give
# the pixel the mean of what they see (a *box filter* over the pixel). `[render] antialiasing`
# chooses how (`raster_edu/raster/samples.py`, `raster_edu/shade/antialiasing.py`):
#
# - `"ssaa"`, **supersampling**: every sample is rasterized *and shaded*, at its own position.
#   Edges, textures and highlights are all anti-aliased; it costs S times the shading.
# - `"msaa"`, **multisampling**: coverage and depth are tested at every sample, but each
#   triangle is shaded **once per pixel**, at the pixel centre, and that colour goes to every
#   sample it covers. Edges are smooth for about the cost of the extra coverage tests.
#
# `[render] samples` says how many (1, 2, 4, 8 or 16; 4 when left out). The positions are the
# standard ones of Direct3D and Vulkan, which OpenGL drivers use too: the 4× pattern is
# (0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875), measured from the pixel's
# top-left corner with y down. The tests cross-check every sample against OpenGL's own MSAA
# (`tests/test_opengl_antialiasing.py`).

# %%
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Polygon, Rectangle

from raster_edu import load_scene, render
from raster_edu.raster.rasterize import visible_samples
from raster_edu.raster.samples import sample_positions
from raster_edu.render import transform_mesh
from raster_edu.teaching.course import predict, setup
from raster_edu.teaching.plotting import image_grid

lesson = setup("22")

# %% [markdown]
# ## The sample patterns
# Why not a regular grid? A 2 × 2 grid has only two distinct x positions, so a nearly vertical
# edge sweeping across the pixel changes the coverage in two big steps. The standard patterns
# are *rotated*: no two samples share a row or a column of the 1/16-pixel grid, so such an edge
# meets the samples one at a time and the coverage takes S + 1 levels.

# %%
figure = Figure(figsize=(10.0, 2.6), layout="constrained")
for ax, count in zip(figure.subplots(1, 5), (1, 2, 4, 8, 16)):
    positions = sample_positions(count)
    ax.add_patch(Rectangle((0, 0), 1, 1, fill=False, lw=1.5))
    ax.plot(0.5, 0.5, "+", color="gray", ms=10)
    ax.scatter(positions[:, 0], positions[:, 1], s=28, color="tab:red", zorder=3)
    for k, (x, y) in enumerate(positions):
        ax.annotate(str(k), (x, y), textcoords="offset points", xytext=(3, 3), fontsize=7)
    ax.set_xlim(-0.05, 1.05)
    ax.set_ylim(1.05, -0.05)  # y down, as the pattern tables give it
    ax.set_aspect("equal")
    ax.set_xticks([0, 0.5, 1])
    ax.set_yticks([0, 0.5, 1])
    ax.set_title(f"{count} sample{'s' if count > 1 else ''}")
figure.suptitle("Standard sample positions in one pixel (y down; + marks the centre)")
lesson.save(figure, "patterns")

# %% [markdown]
# ## Exercise 1: coverage of one pixel, by hand
# A vertical edge at x = 0.3 of the way across a pixel; the triangle lies to its left. Which
# of the 4× samples are covered, so what is the pixel's value — a white triangle on black?
# (The true area is 0.3; each sample stands for 1/S of the pixel.)

# %%
my_coverage_4x = None  # your prediction: a fraction

size = 16
left_of = {
    "image": {"width": size, "height": size, "background": [0, 0, 0]},
    "camera": {"projection": "orthographic", "eye": [0, 0, 3], "height": 2.0},
    # x = 6.3 pixels from the left edge of the image: column 6, 0.3 of the way across
    "mesh": {"vertices": [[-2, -2, 0], [6.3 / size * 2 - 1, -2, 0], [6.3 / size * 2 - 1, 2, 0]]},
    "material": {"color": [1, 1, 1], "ka": 1.0, "kd": 0.0, "ks": 0.0},
    "lights": [{"type": "ambient", "intensity": 1.0}],
    "render": {"shading": "flat", "antialiasing": "msaa"},
}
value_4x = float(render(left_of).color[0, 6, 0])
predict("coverage at 4x", my_coverage_4x, value_4x)
value_16x = float(render(left_of, samples=16).color[0, 6, 0])
print(f"4x: {value_4x}, 16x: {value_16x}, true area: 0.3")
assert value_4x == 0.25  # only sample 2, at x = 0.125, is left of 0.3
assert value_16x == 5 / 16  # the samples at x = 0.0, 0.0625, 0.125, 0.1875, 0.25
assert float(render(left_of, antialiasing="none").color[0, 6, 0]) == 0.0  # the centre is right of it

# %% [markdown]
# ## Coverage per sample
# The rasterizer tests each sample with the same exact integer edge functions as the pixel
# centre. A sample at offset (dx, dy) from the centre sees what the centre would see if the
# triangle moved by (−dx, −dy); the patterns are multiples of 1/16 pixel and window coordinates
# are fixed point in 1/256 pixel, so that move is exact, and the **top-left rule holds at every
# sample**: a sample exactly on an edge shared by two triangles belongs to exactly one of them.
# Below: one small triangle, each of the four samples' coverage, and the resolved fraction.

# %%
small = {
    "image": {"width": 12, "height": 12},
    "camera": {"projection": "orthographic", "eye": [0, 0, 3], "height": 2.0},
    "mesh": {"vertices": [[-0.8, -0.7, 0], [0.75, -0.25, 0], [-0.35, 0.8, 0]]},
}
geometry = transform_mesh(load_scene(small))
samples, fragments = visible_samples(geometry.vertices_clip, geometry.faces, 12, 12, samples=4)
covered = samples.face_id >= 0
triangle_px = (geometry.vertices_clip[:, :2] + 1) / 2 * 12
triangle_px[:, 1] = 12 - triangle_px[:, 1]  # image rows, y down
figure = Figure(figsize=(12.0, 2.9), layout="constrained")
axes = figure.subplots(1, 5)
for k, ax in enumerate(axes[:4]):
    ax.imshow(covered[k], cmap="Greys", vmin=0, vmax=1.6, extent=(0, 12, 12, 0))
    x, y = sample_positions(4)[k]
    cols, rows = np.nonzero(covered[k].T)
    ax.scatter(cols + x, rows + y, s=6, color="tab:red")
    ax.set_title(f"sample {k} at ({x}, {y})")
axes[4].imshow(covered.mean(axis=0), cmap="gray", vmin=0, vmax=1, extent=(0, 12, 12, 0))
axes[4].set_title("resolved: covered fraction")
for ax in axes:
    ax.add_patch(Polygon(triangle_px, fill=False, color="tab:blue", lw=1))
    ax.set_xticks(range(0, 13, 4))
    ax.set_yticks(range(0, 13, 4))
figure.suptitle("One triangle, tested at each of the 4 samples of every pixel")
lesson.save(figure, "coverage_per_sample")

# %% [markdown]
# ## Exercise 2: one sample is no anti-aliasing at all
# The 1-sample pattern is the pixel centre, so MSAA with `samples = 1` must give the plain
# image bit for bit — colour, depth and face ids.

# %%
teapot = {
    "image": {"width": lesson.size, "height": lesson.size},
    "mesh": {"primitive": "teapot"},
    "camera": {"eye": [0.5, 1.2, 2.4]},
    "render": {"gamma": "srgb"},
}
plain = render(teapot)
one = render(teapot, antialiasing="msaa", samples=1)
assert np.array_equal(one.color, plain.color) and np.array_equal(one.face_id, plain.face_id)

# %% [markdown]
# ## Zoomed edges
# The teapot plain, with 4× SSAA, 4× MSAA and 16× MSAA, and a crop of its edges blown up so
# that each pixel is a block. The staircase of the plain image becomes a ramp of in-between values.
# (Resolving happens in linear light, before the sRGB encoding: averaging encoded values would
# make the ramps too dark in the middle.)

# %%
variants = {
    "none": {"antialiasing": "none"},
    "4x SSAA": {"antialiasing": "ssaa", "samples": 4},
    "4x MSAA": {"antialiasing": "msaa", "samples": 4},
    "16x MSAA": {"antialiasing": "msaa", "samples": 16},
}
frames = {name: render(teapot, **keys) for name, keys in variants.items()}
# The crop: the quarter of the image with the most pixels that anti-aliasing changed (edges).
n, side = lesson.size, lesson.size // 4
changed = np.abs(frames["4x MSAA"].color - frames["none"].color).max(axis=2) > 0.02
corners = [
    (r, c)
    for r in range(0, n - side + 1, max(1, side // 2))
    for c in range(0, n - side + 1, max(1, side // 2))
]
top, left = max(corners, key=lambda rc: changed[rc[0] : rc[0] + side, rc[1] : rc[1] + side].sum())
rows, cols = slice(top, top + side), slice(left, left + side)
crops = [np.kron(frame.color[rows, cols], np.ones((8, 8, 1))) for frame in frames.values()]
lesson.save(
    image_grid(
        [[frame.color for frame in frames.values()], crops],
        [list(frames), [f"{name}, zoomed" for name in frames]],
        suptitle="Anti-aliasing: the same teapot, and the quarter with the most edges blown up",
    ),
    "zoomed_edges",
)

# %% [markdown]
# ## Why MSAA shades once — and what that costs
# Shading is usually the expensive part of a pixel. SSAA shades S times per pixel. MSAA shades
# each triangle that covers any sample of a pixel once, at the pixel centre (as OpenGL does
# without the `centroid` qualifier; a triangle that covers a sample but not the centre is
# evaluated on its plane just outside itself). Inside a triangle that is one shading per pixel,
# as without anti-aliasing; only edge pixels, where two or three triangles meet, shade more.
# Count the shadings:

# %%
sphere = {"image": {"width": lesson.size, "height": lesson.size}, "mesh": {"primitive": "icosphere"}}
sphere_geometry = transform_mesh(load_scene(sphere))
counts = {}
for count in (4, 16):
    samples, fragments = visible_samples(
        sphere_geometry.vertices_clip, sphere_geometry.faces, lesson.size, lesson.size, samples=count
    )
    counts[count] = {
        "plain (one per covered pixel)": int(np.count_nonzero(render(sphere).face_id >= 0)),
        "MSAA (one per fragment)": int(fragments.per_pixel().sum()),
        "SSAA (one per covered sample)": int(np.count_nonzero(samples.clipped_tri_id >= 0)),
    }
per_fragment = fragments.per_pixel()  # 16x: how many fragments each pixel has
figure = Figure(figsize=(10.0, 3.6), layout="constrained")
left, right = figure.subplots(1, 2, width_ratios=(1.6, 1))
width = 0.38
for offset, count in ((-width / 2, 4), (width / 2, 16)):
    values = list(counts[count].values())
    left.bar(np.arange(3) + offset, values, width, label=f"{count} samples")
left.set_xticks(range(3), [name.replace(" (", "\n(") for name in counts[4]], fontsize=8)
left.set_ylabel("shading evaluations")
left.legend()
left.set_title("How often the lighting equation runs")
shown = right.imshow(per_fragment, cmap="viridis", vmin=0)
figure.colorbar(shown, ax=right, shrink=0.8)
right.set_title("16x MSAA: fragments shaded per pixel")
lesson.save(figure, "shading_cost")
print(counts)

# %% [markdown]
# ## Exercise 3: MSAA sits between plain and SSAA
# MSAA shades at least once per covered pixel and at most once per covered sample; with 16
# samples SSAA shades far more than MSAA.

# %%
for row in counts.values():
    plain_n, msaa_n, ssaa_n = row.values()
    assert plain_n <= msaa_n <= ssaa_n
assert counts[16]["SSAA (one per covered sample)"] > 4 * counts[16]["MSAA (one per fragment)"]

# %% [markdown]
# ## What MSAA does not fix
# MSAA smooths **edges**: the places where coverage changes inside a pixel. A pattern *inside*
# a triangle — a sharp highlight, a fine texture — is still sampled once per pixel at the
# centre, so it aliases as before; SSAA (or filtering the texture, or a shader that filters
# itself) is what helps there. On this machine's benchmark (`benchmarks/bench_antialiasing.py`:
# 320k triangles at 1024²) MSAA costs the extra coverage tests and the extra fragments of edge
# pixels — with triangles of a few pixels each, most pixels are edge pixels — while SSAA's cost
# grows with S for every pixel.
