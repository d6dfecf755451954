# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 03: clipping
#
# The perspective divide `x/w` is only meaningful for points in front of the eye (w > 0). A
# vertex behind the camera has w < 0; dividing by it flips the point to the opposite side of the
# screen and a triangle spanning the eye would be drawn as a huge inside-out shape. So, before
# the divide, every triangle that crosses the **near plane** `z = −w` is cut, in clip space,
# along that plane; what is left is a polygon with 3 or 4 corners, split back into triangles.
#
# raster_edu also cuts at a **guard band** far outside the screen (|x|, |y| ≤ 8·w), which keeps
# window coordinates small enough for exact fixed-point edge functions. Triangles entirely
# outside one plane of the view volume are simply dropped.
#
# Each new corner remembers its barycentric weights in the original face, so the shading later
# interpolates from the original vertices.

# %%
import numpy as np

from raster_edu import render
from raster_edu.raster import clipping
from raster_edu.raster.clipping import classify
from raster_edu.render import transform_mesh
from raster_edu.scene.schema import load_scene
from raster_edu.teaching.course import predict, setup
from raster_edu.teaching.plotting import buffers_figure, clipping_top_view

lesson = setup("03")

# %% [markdown]
# A floor that runs under and behind the camera, cut into 32 triangles. Before you run the next
# cell, predict: how many are drawn as they are, how many rejected (entirely outside one plane of
# the view volume: behind the camera or off to a side) and how many clipped?

# %%
my_tally = None  # e.g. {"drawn as is": 10, "rejected": 10, "clipped": 12}

# %%
floor = load_scene(
    {
        "image": {"width": lesson.size, "height": lesson.size},
        "camera": {"eye": [0.0, 0.5, 0.0], "target": [0.0, 0.3, -3.0], "near": 0.1},
        "mesh": {"primitive": "plane", "size": 20.0, "subdivisions": 4, "rotate_deg": [-90.0, 0.0, 0.0]},
        "lights": [
            {"type": "ambient", "intensity": 0.2},
            {"type": "point", "position": [0.0, 2.0, -3.0], "attenuation": [0.5, 0.0, 0.1]},
        ],
    }
)
geometry = transform_mesh(floor)
verdict = classify(geometry.vertices_clip, geometry.faces)
names = {clipping.DRAW: "drawn as is", clipping.REJECT: "rejected", clipping.CLIP: "clipped"}
tally = {names[k]: int((verdict == k).sum()) for k in names}
predict("drawn / rejected / clipped", my_tally, tally)
lesson.save(buffers_figure(render(floor), "a floor running behind the camera"), "floor")

# %% [markdown]
# Most of the floor is *rejected*, not clipped: the triangles behind the camera or outside the
# field of view lie wholly outside one plane and cost nothing. Only the 4 under the camera
# straddle the near plane and are cut. The image above cannot show the cut: it happens in front
# of the eye, outside the picture. Seen from above (view space, the camera at the origin looking
# along −z), the pieces that survive are the parts of those triangles inside the near plane and
# the guard band. In the close-up, the kept pieces stop at z ≈ −0.15, *before* the near plane
# (z = −0.1): the floor lies 0.5 below the eye, and there the guard band in y (|y| ≤ 8w) cuts
# first. Which plane cuts depends on the geometry; the clipper simply cuts against all of them.

# %%
lesson.save(clipping_top_view(floor), "clipped_from_above")

# %% [markdown]
# ## Exercise 1: where does an edge meet the near plane?
# A point is on the kept side of the near plane when `d = z + w ≥ 0`. Take the clip-space corners
# `a = (0, 0, 1, 2)` (kept) and `b = (0, 0, −2, 1)` (cut off). `d` is linear along the edge:
# predict the fraction t of the way from a to b where the edge meets the plane.
# (`raster-edu exercise check near-clip FILE.py` grades your own clipping of an edge.)

# %%
my_t = None

# %%
a, b = np.array([0.0, 0.0, 1.0, 2.0]), np.array([0.0, 0.0, -2.0, 1.0])
d_a, d_b = a[2] + a[3], b[2] + b[3]
t = d_a / (d_a - d_b)
predict("t at the near plane", my_t, t)
crossing = a + t * (b - a)
assert np.isclose(crossing[2], -crossing[3])  # on the near plane

# %% [markdown]
# ## Exercise 2: clip a triangle with one corner in front of the near plane
# The third corner below, `(0, 1, −2, 1)`, has w = 1 > 0: it is *in front of* the eye, but
# between the eye and the near plane (z < −w), so it is cut off all the same. (A corner behind the
# eye, w < 0, is cut the same way: the test is `z + w ≥ 0`, never the sign of w alone.) Keeping
# two corners and cutting off the third leaves a quadrilateral: how many triangles come out?

# %%
my_triangle_count = None

# %%
triangle = np.array([[-1.0, -1.0, 1.0, 2.0], [1.0, -1.0, 1.0, 2.0], [0.0, 1.0, -2.0, 1.0]])
vertices, weights, source = clipping.clip_faces(
    triangle, np.array([[0, 1, 2]], dtype=np.int32), np.array([0], dtype=np.int32), clipping.NEAR_AND_GUARD
)
predict("triangles after clipping", my_triangle_count, len(source))
assert len(source) == 2
assert np.all(vertices @ clipping.NEAR_AND_GUARD.T >= -1e-12)
on_near = np.isclose(vertices[:, 2], -vertices[:, 3])
assert on_near.sum() >= 2
assert np.allclose(weights.sum(axis=1), 1.0)  # barycentric weights in the original face
assert np.allclose(weights @ triangle, vertices)  # and they reproduce the corners
print(f"{len(source)} triangles; weights of the new corners:\n{weights[on_near].round(3)}")

# %% [markdown]
# ## Exercise 3: the clipped floor has no holes
# Looking along a clipped floor from just above it, every pixel below the horizon must be covered.

# %%
face_id = render(floor).face_id
bottom_rows = face_id[-lesson.size // 4 :]
assert np.all(bottom_rows >= 0)
assert tally["clipped"] > 0
