# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 20: a scene of several objects
#
# Until now a scene had one `[mesh]` and one `[material]`. A real scene has many objects, each
# with its own material — and, in this renderer, its own reflection model. A scene file lists
# them as `[[objects]]` tables: each takes the keys `[mesh]` takes (a primitive, a file or inline
# vertices; `translate`, `rotate_deg`, `scale`) and an `[objects.material]` sub-table with the
# keys `[material]` takes, plus `model` (an object whose material names none uses `render.model`).
#
# The rasterizer draws all objects in one pass: their meshes are placed in the world and
# merged, and every face keeps the index of its object (`face_material`). The visibility buffer
# holds a face per pixel; the shading kernel looks up that face's object and lights the pixel with
# *its* row of the materials table (`raster_edu/shade/lighting.py::Materials`: one packed
# material and one model id per object). A `Frame` reports both numbers per pixel:
# `object_id` (which object, −1 for the background) and `face_id` (which face *within* it).

# %%
import numpy as np

from raster_edu import load_scene, render
from raster_edu.shade.views import face_colors
from raster_edu.teaching.course import predict, scene_path, setup
from raster_edu.teaching.explain import explain
from raster_edu.teaching.plotting import component_grid, image_grid

lesson = setup("20")
scene = load_scene(scene_path("several_objects.toml")).with_values(
    {"image.width": lesson.size, "image.height": lesson.size * 5 // 8, "render.shadow_map_size": 512}
)
for index, (material, model) in enumerate(scene.object_materials()):
    print(f"{scene.object_label(index)}: {model}, colour {material['color']}")

# %% [markdown]
# ## What the rasterizer found: object id and face id
# Left the image, then each pixel's object (one colour per object), then each pixel's face id
# coloured by its number. Face 0 of the teapot, of the sphere, of the cube and of the floor get
# the same colour: the face ids count again from 0 in every object.

# %%
frame = render(scene)
palette = np.array([[0.85, 0.3, 0.25], [0.95, 0.75, 0.3], [0.4, 0.6, 0.9], [0.55, 0.55, 0.55]])
drawn = frame.object_id >= 0
object_image = np.where(drawn[..., None], palette[np.maximum(frame.object_id, 0)], 0.0)
face_image = np.where(drawn[..., None], face_colors(int(frame.face_id.max()) + 1)[frame.face_id], 0.0)
lesson.save(
    image_grid(
        [[frame.color, object_image, face_image]], [["colour", "object_id", "face_id within its object"]]
    ),
    "object_and_face_ids",
)

# %% [markdown]
# ## Exercise 1: predict, then check — how many faces does the cube have?
# The cube is object 2. Each of its six sides is a square of two triangles. What is the largest
# `face_id` a pixel of the cube can show? (Its faces are numbered from 0.)

# %%
your_guess = None  # a whole number
counts = scene.object_face_counts()
predict("largest face id of the cube", your_guess, counts[2] - 1)
cube = frame.object_id == 2
assert frame.face_id[cube].max() <= counts[2] - 1 == 11
# the floor is a plane of 8 × 8 squares: its ids run to 127, far past the cube's
assert frame.face_id[frame.object_id == 3].max() > 11

# %% [markdown]
# ## Models side by side in one image
# The teapot follows `render.model` (Blinn-Phong), the sphere is a gold Cook-Torrance metal, the
# cube Oren-Nayar clay and the floor Lambertian. The three terms of the lighting equation show
# which model gives a highlight: the floor and the cube have none (Lambert and Oren-Nayar have no
# specular term), the metal sphere's diffuse term is nearly gone (`metallic` moves its light
# into the specular term).

# %%
lesson.save(component_grid(scene), "terms_per_object")

# %% [markdown]
# ## Exercise 2: which objects have a specular term?
# Read it off the specular view, object by object.

# %%
specular = render(scene, output="specular").color
peak = {scene.object_label(k): float(specular[frame.object_id == k].max()) for k in range(4)}
for label, value in peak.items():
    print(f"{label:>24}: brightest specular {value:.3f}")
assert peak["objects[2] (cube)"] == 0.0 and peak["objects[3] (plane)"] == 0.0
assert peak["objects[0] (teapot)"] > 0.05 and peak["objects[1] (icosphere)"] > 0.05

# %% [markdown]
# ## One model for everything, or each its own
# Set every object's model to Blinn-Phong (`objects.N.material.model`, the parameters it does not
# read are dropped and its own take their defaults) and compare: the sphere loses its metal look
# (without `metallic` its diffuse term comes back), the cube trades Oren-Nayar's flat clay for
# Lambert's falloff and a faint highlight, and the floor hardly changes (its mirror highlight
# falls outside the view).

# %%
same = scene
for index in range(len(scene.objects)):
    same = same.with_values({f"objects.{index}.material.model": "blinn-phong"})
uniform = render(same)
difference = np.abs(uniform.color.astype(float) - frame.color).max(axis=2)
lesson.save(
    image_grid(
        [[frame.color, uniform.color, difference]],
        [["each object its own model", "all Blinn-Phong", "difference (white: large)"]],
    ),
    "own_model_or_one",
)
# shadows, depth and ids stay: only the lighting changed
np.testing.assert_array_equal(uniform.object_id, frame.object_id)
assert difference[frame.object_id == 1].mean() > difference[frame.object_id == 0].mean()

# %% [markdown]
# ## Exercise 3: explain names the object
# `explain` traces one pixel through the renderer; on a scene of objects it says which object
# the pixel shows, which face of it, and lights it with that object's material and model.

# %%
rows, cols = np.nonzero(frame.object_id == 1)
row, col = int(rows[len(rows) // 2]), int(cols[len(cols) // 2])
explanation = explain(scene, col, row)
print(str(explanation).splitlines()[1])
assert explanation.data["object"]["name"] == "objects[1] (icosphere)"
assert explanation.data["model"] == "cook-torrance" and explanation.data["face"] == frame.face_id[row, col]
assert np.array_equal(explanation.color, frame.color[row, col])
