# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 10: shadows
#
# There are two kinds of shadow. An **attached** shadow is the side of an object that faces away
# from the light: `N·L ≤ 0`, so the diffuse and specular terms vanish and only ambient light is
# left. The lighting equation produces it by itself. A **cast** shadow falls on a surface because
# *another* surface blocks the light; to draw it the renderer must ask, for every point, whether
# the light can see it — with a *shadow map*, a depth image rendered from the light by the same
# rasterizer (`[render] shadows = true`, `raster_edu/shadows.py`). The first half of this lesson
# is about attached shadows, the second about cast shadows, their bias and shadow acne.

# %%
import numpy as np

from raster_edu import render
from raster_edu.course import setup
from raster_edu.explain import explain
from raster_edu.meshes import plane
from raster_edu.plotting import component_grid, image_grid, render_component
from raster_edu.shadow_views import shadow_acne, shadow_map_image

lesson = setup("10")
side_lit = {
    "image": {"width": lesson.size, "height": lesson.size},
    "lights": [{"type": "ambient", "intensity": 0.6}, {"type": "directional", "direction": [-1.0, 0.0, 0.0]}],
}

# %%
lesson.save(component_grid(side_lit, shadings=("phong",)), "attached_shadow")

# %% [markdown]
# ## Exercise 1: in the attached shadow only ambient light is left
# The light travels towards −x, so the left half of the sphere faces away from it. Wherever the
# diffuse term is zero, the pixel must equal the ambient term alone.

# %%
frame = render(side_lit)
diffuse = render_component(side_lit, "diffuse")
ambient = render_component(side_lit, "ambient")
shadowed = (frame.face_id >= 0) & (diffuse.max(axis=2) == 0.0)
assert shadowed.sum() > 0.3 * (frame.face_id >= 0).sum()
assert np.allclose(frame.color[shadowed], ambient[shadowed])
assert shadowed[:, : lesson.size // 2].sum() > 10 * shadowed[:, lesson.size // 2 :].sum()

# %% [markdown]
# ## Exercise 2: explain agrees
# At a pixel on the dark side, N·L is negative and the light's terms are zero.

# %%
row, col = np.argwhere(shadowed)[len(np.argwhere(shadowed)) // 2]
light = explain(side_lit, col, row).data["points"][0]["lights"][0]
assert light["N.L"] <= 0 and light["diffuse_factor"] == 0 and light["specular_factor"] == 0
print(f"N.L = {light['N.L']:.3f}; shadow test: {light['shadow']}")

# %% [markdown]
# ## Cast shadows: a shadow map
# A square lid hovers one unit above a floor, and the sun shines at 45° (travelling towards +x).
# First the renderer draws the scene *from the sun* and keeps only depth: the shadow map. Then,
# shading a floor point, it projects the point into that map: if the map holds something nearer
# the sun than the point, the point is in shadow. The lid's shadow lands one unit to the right.

# %%
floor, lid = plane(size=4.0, subdivisions=16), plane(size=1.0)
stage = {
    "image": {"width": lesson.size, "height": lesson.size},
    "camera": {"projection": "orthographic", "height": 4.0, "eye": [0.0, 0.0, 5.0]},
    "mesh": {
        "vertices": np.concatenate([floor.vertices, lid.vertices + [0.0, 0.0, 1.0]]).tolist(),
        "faces": np.concatenate([floor.faces, lid.faces + len(floor.vertices)]).tolist(),
    },
    "material": {"ks": 0.0},
    "lights": [{"type": "ambient", "intensity": 0.5}, {"type": "directional", "direction": [1.0, 0.0, -1.0]}],
    "render": {"shadows": True, "shadow_map_size": 256},
}
depth_seen_by_sun = shadow_map_image(stage, 1)
lesson.save(
    image_grid(
        [[render(stage, shadows=False).color, render(stage).color, np.repeat(depth_seen_by_sun[..., None], 3, -1)]],
        [["shadows off", "shadows on", "the sun's depth image"]],
    ),
    "shadow_map",
)

# %% [markdown]
# ## Exercise 3: a point in full shadow gets only ambient light
# Below the lid's shadow (x from 0.5 to 1.5, |y| < 0.5) nothing of the sun arrives: the pixel
# equals the ambient term. `explain` shows the shadow factor the lighting equation used.

# %%
centres = (np.arange(lesson.size) + 0.5) / lesson.size * 4.0 - 2.0
x, y = np.meshgrid(centres, -centres)
umbra = (x > 0.7) & (x < 1.3) & (np.abs(y) < 0.3)
assert np.array_equal(render(stage).color[umbra], render(stage, output="ambient").color[umbra])
row, col = np.argwhere(umbra)[0]
sun = explain(stage, col, row).data["points"][0]["lights"][0]
print(f"at pixel ({col}, {row}): N.L = {sun['N.L']:.3f}, shadow factor = {sun['shadow']}")
assert sun["N.L"] > 0.7 and sun["shadow"] == 0.0

# %% [markdown]
# ## Exercise 4: shadow acne, and the bias that cures it
# A sphere cannot shadow the side that faces the light, so any shadow there is an error. Without
# a bias each point is compared with its own depth, rounded to the map's texel grid, and loses
# about half the time: stripes ("acne"). A constant bias helps where the light hits the surface
# head-on; near the terminator the depth changes fast across one texel, which only the
# slope-scaled term `slope · texel · tan θ` follows.

# %%
sphere = {
    "image": {"width": lesson.size, "height": lesson.size},
    "lights": [{"type": "ambient", "intensity": 0.2}, {"type": "directional", "direction": [-1, -1, -1]}],
    "render": {"shadow_map_size": 128, "pcf": 1},
}
views = shadow_acne(sphere, biases=[(0.0, 0.0), (0.02, 0.0), (0.005, 1.0)])
lesson.save(
    image_grid([[v.color for v in views]], [[f"bias {v.bias}: {v.fraction:.0%} acne" for v in views]]), "acne"
)
assert views[0].fraction > 0.2 > views[1].fraction > views[2].fraction
