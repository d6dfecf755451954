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
from raster_edu.teaching.course import setup
from raster_edu.teaching.plotting import buffers_figure

lesson = setup("03")

# %% [markdown]
# A floor that runs under and behind the camera: most of its triangles cross the near plane.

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
print(tally)
lesson.save(buffers_figure(render(floor), "a floor running behind the camera"), "floor")

# %% [markdown]
# ## Exercise 1: where does an edge meet the near plane?
# A point is on the kept side of the near plane when `d = z + w ≥ 0`. Take the clip-space corners
# `a = (0, 0, 1, 2)` with `d_a = 3` (kept) and `b = (0, 0, −2, 1)` with `d_b = −1` (cut off).
# `d` is linear along the edge, so it is zero at `t = d_a / (d_a − d_b) = 3/4`.

# %%
a, b = np.array([0.0, 0.0, 1.0, 2.0]), np.array([0.0, 0.0, -2.0, 1.0])
d_a, d_b = a[2] + a[3], b[2] + b[3]
t = d_a / (d_a - d_b)
assert t == 0.75
crossing = a + t * (b - a)
assert np.isclose(crossing[2], -crossing[3])  # on the near plane

# %% [markdown]
# ## Exercise 2: clip a triangle with one corner behind the eye
# Keeping two corners and cutting off the third leaves a quadrilateral: **two** triangles. Every
# corner of the result lies on the kept side of every plane, and the new corners lie exactly on
# the near plane.

# %%
triangle = np.array([[-1.0, -1.0, 1.0, 2.0], [1.0, -1.0, 1.0, 2.0], [0.0, 1.0, -2.0, 1.0]])
vertices, weights, source = clipping.clip_faces(
    triangle, np.array([[0, 1, 2]], dtype=np.int32), np.array([0], dtype=np.int32), clipping.NEAR_AND_GUARD
)
assert len(source) == 2
assert np.all(vertices @ clipping.NEAR_AND_GUARD.T >= -1e-12)
on_near = np.isclose(vertices[:, 2], -vertices[:, 3])
assert on_near.sum() >= 2
assert np.allclose(weights.sum(axis=1), 1.0)  # barycentric weights in the original face
assert np.allclose(weights @ triangle, vertices)  # and they reproduce the corners
print(f"{len(source)} triangles; weights of the new corners:\n{weights[on_near].round(3)}")

# %% [markdown]
# ## Exercise 3: the clipped floor has no holes
# Looking down at a clipped floor from inside it, every pixel below the horizon must be covered.

# %%
face_id = render(floor).face_id
bottom_rows = face_id[-lesson.size // 4 :]
assert np.all(bottom_rows >= 0)
assert tally["clipped"] > 0
