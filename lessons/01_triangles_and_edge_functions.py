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
from raster_edu.teaching.course import predict, setup
from raster_edu.teaching.explain import explain
from raster_edu.teaching.plotting import coverage_figure

lesson = setup("01")

# %% [markdown]
# Two triangles sharing an edge, drawn into a 16 × 12 window with an orthographic camera. Each
# dot is a pixel centre; black dots were covered, and the cell takes the colour of its triangle.
# No centre here lies exactly on an edge, so the top-left rule never has to decide: that takes
# the square below.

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
# ## Exercise 1: predict an edge function
# The edge runs from a = (1, 1) to b = (5, 2). Is p = (2, 4) to its left, and what is E_ab(p)?
# Work it out with the formula above, write your number in `my_edge_value`, then run the check.

# %%
my_edge_value = None  # your E_ab(p) for a = (1, 1), b = (5, 2), p = (2, 4)

# %%
predict("E_ab(p)", my_edge_value, edge_value(1, 1, 5, 2, 2, 4))
assert edge_value(1, 1, 5, 2, 3, 1.5) == 0  # a point on the line itself: E is exactly 0

# %% [markdown]
# Now write it yourself: `raster-edu exercise start edge-function edge.py` writes a file with
# `def edge(ax, ay, bx, by, px, py)` to fill in; then run
# `raster-edu exercise check edge-function edge.py --figure edge.png`. The checker tries your
# function on 145 inputs (ties on the edge among them), then lets it decide the pixels of the
# square below and compares them with the rasterizer's.

# %% [markdown]
# ## Exercise 2: which edges are top or left?
# With y pointing **up** (window coordinates) and counter-clockwise corners the inside is on the
# left of each edge. Predict, for each of these four edges, whether it is a top or left edge
# (True) or not (False), in order: (0,10)→(0,0), (10,5)→(0,5), (0,0)→(10,0), (0,0)→(0,10).

# %%
my_top_left = None  # e.g. [True, False, False, True]

# %%
edges = [(0, 10, 0, 0), (10, 5, 0, 5), (0, 0, 10, 0), (0, 0, 0, 10)]
predict("top or left", my_top_left, [edge_bias(*edge) == 0 for edge in edges])
# edge_bias is 0 for a top or left edge and −1 otherwise; a centre is inside when E + bias ≥ 0.
# (raster-edu exercise check top-left FILE.py grades your own is_top_left.)

# %% [markdown]
# ## Exercise 3: a shared diagonal is drawn exactly once
# A square split along its diagonal fills an 8 × 8 window; the diagonal passes exactly through
# the 8 centres `(i + ½, i + ½)`, ringed in red below. 28 centres lie strictly below the
# diagonal and 28 above it. Predict the two triangles' pixel counts (smaller first) if each tie
# goes to exactly one triangle, then look at the figure: which triangle took the ties, and why?

# %%
square = {
    "image": {"width": 8, "height": 8},
    "camera": {"projection": "orthographic"},
    "mesh": {"primitive": "plane"},
}
lesson.save(coverage_figure(square, title="the 8 ties on the shared diagonal go to one triangle"), "ties")
my_counts = None  # [smaller, larger]

# %%
face_id = render(square).face_id
counts = sorted(np.bincount(face_id.ravel(), minlength=2).tolist())
predict("pixels per triangle", my_counts, counts)
assert counts == [28, 36] and (face_id >= 0).all()  # no crack, no pixel drawn twice

# %% [markdown]
# `explain` reports the decision for one of those centres: one edge function is exactly 0 and
# the edge is top-left for the triangle that got the pixel.

# %%
data = explain(square, 2, 5).data
on_edge = [edge for edge in data["coverage"]["edges"] if edge["value"] == 0]
assert len(on_edge) == 1 and on_edge[0]["top_or_left"]
print(explain(square, 2, 5))
