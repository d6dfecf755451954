# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 01: triangles and edge functions (the top-left rule)
#
# A rasterizer answers one question for every pixel: *which triangle, if any, covers my
# centre?* raster_edu answers it with **edge functions**. For an edge from corner `a` to
# corner `b`, and a point `p`,
#
#     E_ab(p) = (b − a) × (p − a) = (bx − ax)(py − ay) − (by − ay)(px − ax)
#
# is twice the signed area of the triangle `a, b, p`: positive when `p` lies to the left of the
# edge, zero on it, negative to the right. With the corners counter-clockwise, the interior is
# where all three edge functions are ≥ 0.
#
# Window coordinates are snapped to 1/256 of a pixel, so the edge functions are exact integers.
# That matters for pixels whose centre lies *exactly* on an edge shared by two triangles: it
# must be drawn once — not twice (a visible seam when blending) and not zero times (a crack).
# The **top-left rule** decides: a centre on an edge belongs to the triangle only if that edge is
# a *top* edge (horizontal, the triangle below it) or a *left* edge.

# %%
import numpy as np

from raster_edu import render
from raster_edu.raster.edges import edge_bias, edge_value
from raster_edu.teaching.course import setup
from raster_edu.teaching.explain import explain
from raster_edu.teaching.plotting import coverage_figure

lesson = setup("01")

# %% [markdown]
# Two triangles sharing an edge, drawn into a 16 × 12 window with an orthographic camera. Each
# dot is a pixel centre; black dots were covered, and the cell takes the colour of its triangle.

# %%
quad = {
    "image": {"width": 16, "height": 12},
    "camera": {"projection": "orthographic", "height": 2.0},
    "mesh": {
        "vertices": [[-0.8, -0.7, 0], [0.9, -0.3, 0], [0.1, 0.8, 0], [-0.9, 0.6, 0]],
        "faces": [[0, 1, 2], [0, 2, 3]],
    },
}
lesson.save(coverage_figure(quad), "coverage")

# %% [markdown]
# ## Exercise 1: an edge function by hand
# Edge from a = (1, 1) to b = (5, 2). Is p = (2, 4) left of it, and what is E? Work it out
# first: (5 − 1)(4 − 1) − (2 − 1)(2 − 1) = 12 − 1 = **11 > 0**, so p is on the left.

# %%
answer = 11
assert edge_value(1, 1, 5, 2, 2, 4) == answer
assert edge_value(1, 1, 5, 2, 3, 1.5) == 0  # a point on the line itself

# %% [markdown]
# ## Exercise 2: which edges are top or left?
# With y pointing **up** (window coordinates) and counter-clockwise corners, a left edge runs
# downwards and a top edge runs in the −x direction. `edge_bias` is 0 for those and −1 otherwise;
# the inclusion test is `E + bias ≥ 0`.

# %%
assert edge_bias(0, 10, 0, 0) == 0  # downwards: a left edge
assert edge_bias(10, 5, 0, 5) == 0  # horizontal, towards −x: a top edge
assert edge_bias(0, 0, 10, 0) == -1  # horizontal, towards +x: a bottom edge
assert edge_bias(0, 0, 0, 10) == -1  # upwards: a right edge

# %% [markdown]
# ## Exercise 3: a shared diagonal is drawn exactly once
# A square split along its diagonal fills an 8 × 8 window; the diagonal passes exactly through
# the 8 centres `(i + ½, i + ½)`. Below the diagonal there are 28 pixels, above it 28, and the
# 8 on it must all go to **one** of the two triangles: the counts must be 28 and 36, and every
# pixel must be covered.

# %%
square = {
    "image": {"width": 8, "height": 8},
    "camera": {"projection": "orthographic"},
    "mesh": {"primitive": "plane"},
}
face_id = render(square).face_id
counts = sorted(np.bincount(face_id.ravel(), minlength=2).tolist())
assert counts == [28, 36], counts
print("pixels per triangle:", counts)

# %% [markdown]
# `explain` reports the decision for one of those centres: one edge function is exactly 0 and
# the edge is top-left for the triangle that got the pixel.

# %%
data = explain(square, 2, 5).data
on_edge = [edge for edge in data["coverage"]["edges"] if edge["value"] == 0]
assert len(on_edge) == 1 and on_edge[0]["top_or_left"]
print(explain(square, 2, 5))
